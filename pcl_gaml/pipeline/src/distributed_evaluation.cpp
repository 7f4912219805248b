#include "pcl_gaml/pipeline/distributed_evaluation.h"

#include <map>
#include <stdexcept>

#include "pcl_gaml/parallel/archive.h"
#include "pcl_gaml/parallel/job_progress.h"
#include "pcl_gaml/parallel/partition.h"

namespace pcl_gaml {

namespace {
// Every field of an outcome, for both directions of the archive.
template <class A>
void fields(A& a, Pose& p) {
  a(p.R, p.t);
}
template <class A>
void fields(A& a, registration::DensePoseSearchResult& s) {
  fields(a, s.pose);
  a(s.score, s.terms.inlier_ratio, s.terms.violation_ratio, s.terms.colour_mismatch_ratio, s.terms.see_through_ratio,
    s.terms.keypoint_error, s.start_score, s.chosen, s.clusters, s.starts, s.abandoned, s.merged, s.start_symmetry,
    s.keypoint_symmetry);
}
template <class A>
void fields(A& a, FrameRecord& f) {
  a(f.key.scene_id, f.key.im_id, f.obj_id, f.found, f.add, f.adds, f.segmentation_precision, f.segmentation_recall,
    f.translation_error, f.zoomed, f.zoom, f.regions_found, f.regions_tried, f.region_tried, f.region_on_object,
    f.chosen_region_on_object, f.refocused, f.first_model_fallback);
  fields(a, f.search);
  a(f.has_ground_truth_score);
  fields(a, f.ground_truth_search);
  a(f.ground_truth_icp_add, f.ms, f.mssd, f.gt_instances, f.found_instances, f.correct_instances,
    f.located_instances, f.confidence, f.object_seeds, f.object_probability, f.colour_match, f.visible_support, f.surface_share, f.surface_taken, f.seeds_share, f.segmented_seeds, f.presence, f.deferred, f.reason);
}
template <class A>
void fields(A& a, TargetOutcome& t) {
  eval::ImageResult& i = t.scored;
  a(i.obj_id, i.category, i.novel_category, i.add, i.adds, i.diameter, i.symmetric, i.found, i.mssd);
  fields(a, t.record);
  a(t.times.cloud_and_seeds, t.times.network, t.times.voting_and_pose, t.times.total);
  a(t.has_bop, t.bop.scene_id, t.bop.im_id, t.bop.obj_id, t.bop.score);
  fields(a, t.bop.object_to_camera);
  a(t.bop.time, t.coarse_retried, t.surface_regions_looked);
}
template <class A>
void fields(A& a, ObjectOutcome& o) {
  std::uint64_t n = o.targets.size();
  a(o.obj_id, o.register_ms, o.overlays, n);
  if (n > (1u << 24)) throw std::runtime_error("evaluation outcomes: an object with " + std::to_string(n) + " targets");
  o.targets.resize(static_cast<size_t>(n));
  for (TargetOutcome& t : o.targets) fields(a, t);
  std::uint64_t m = o.absent.size();
  a(m);
  if (m > (1u << 24)) throw std::runtime_error("evaluation outcomes: an object with " + std::to_string(m) + " absent targets");
  o.absent.resize(static_cast<size_t>(m));
  for (FrameRecord& f : o.absent) fields(a, f);
  std::uint64_t j = o.joint.size();
  a(j, o.joint_right);
  if (j > (1u << 24)) throw std::runtime_error("evaluation outcomes: an object with " + std::to_string(j) + " joint targets");
  o.joint.resize(static_cast<size_t>(j));
  for (FrameRecord& f : o.joint) fields(a, f);
}
}  // namespace

std::string serializeOutcomes(const std::vector<ObjectOutcome>& objects) {
  parallel::ByteWriter w;
  w(static_cast<std::uint64_t>(objects.size()));
  for (ObjectOutcome o : objects) fields(w, o);  // a copy: fields() takes both directions' references
  return w.bytes();
}

std::vector<ObjectOutcome> deserializeOutcomes(const std::string& bytes) {
  parallel::ByteReader r(bytes, "evaluation outcomes");
  std::uint64_t n = 0;
  r(n);
  if (n > bytes.size()) throw std::runtime_error("evaluation outcomes: a count larger than the archive");
  std::vector<ObjectOutcome> objects(static_cast<size_t>(n));
  for (ObjectOutcome& o : objects) fields(r, o);
  if (!r.atEnd()) throw std::runtime_error("evaluation outcomes: bytes after the last object");
  return objects;
}

DatasetEvaluation evaluateDatasetDistributed(const io::PoseDataset& dataset, GamlPoseEstimation& estimator,
                                             const DatasetEvaluationConfig& config,
                                             const parallel::Communicator& comm, const EvaluationProgress& progress) {
  if (!comm.distributed()) return evaluateDataset(dataset, estimator, config, progress);
  const std::vector<EvaluationItem> plan = planEvaluation(dataset, config);
  // An object's cost: its targets, plus about one target's worth for registering it.
  std::vector<double> costs;
  int total = 0;
  for (const EvaluationItem& item : plan) {
    costs.push_back(item.targets(config) + 1.0);
    total += item.targets(config);
  }
  const std::vector<int> owner = parallel::partitionByCost(costs, comm.size());
  parallel::JobProgress job(comm, total, progress);
  std::vector<ObjectOutcome> mine;
  for (int i : parallel::itemsOf(owner, comm.rank()))
    mine.push_back(evaluateObject(dataset, estimator, config, plan[static_cast<size_t>(i)], [&] { job.add(); }));
  job.finish();
  const std::vector<std::string> parts = comm.gather(serializeOutcomes(mine));
  if (!comm.root()) return {};
  std::map<int, ObjectOutcome> by_id;
  for (const std::string& part : parts)
    for (ObjectOutcome& o : deserializeOutcomes(part)) by_id[o.obj_id] = std::move(o);
  std::vector<ObjectOutcome> ordered;
  for (const EvaluationItem& item : plan) ordered.push_back(std::move(by_id.at(item.obj_id)));
  return combineOutcomes(ordered);
}

}  // namespace pcl_gaml
