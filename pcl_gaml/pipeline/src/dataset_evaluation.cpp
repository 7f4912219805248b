#include "pcl_gaml/pipeline/dataset_evaluation.h"

#include <chrono>
#include <filesystem>
#include <algorithm>
#include <map>
#include <random>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "pcl_gaml/error.h"
#include "pcl_gaml/eval/metrics.h"
#include "pcl_gaml/io/atomic_file.h"
#include "pcl_gaml/io/image.h"
#include "pcl_gaml/pipeline/overlay.h"
#include "pcl_gaml/pipeline/multi_object_estimation.h"
#include "pcl_gaml/pipeline/shared_surface.h"

namespace pcl_gaml {

namespace {
using Clock = std::chrono::steady_clock;

/// The fields of a frame record that come from the answer alone (not from the truth).
void recordAnswer(const GamlPoseResult& r, FrameRecord& rec) {
  rec.found = r.found;
  if (!r.found) rec.reason = r.reason;
  rec.zoomed = r.zoomed;
  rec.zoom = r.zoom;
  rec.regions_found = r.regions_found;
  rec.regions_tried = r.regions_tried;
  rec.refocused = r.refocused;
  rec.first_model_fallback = r.frame_model_fallback;
  rec.search = r.details.search;
  rec.ms = r.times.total;
  rec.confidence = r.found || rec.surface_taken ? r.confidence : 0.0;  // a taken pose keeps its own
  rec.object_seeds = static_cast<int>(r.object_indices.size());
  rec.object_probability = r.mean_object_probability;
  rec.colour_match = r.colour_match;
  rec.visible_support = r.visible_support;
  rec.segmented_seeds = r.segmented_seeds;
  rec.presence = r.presence;
  rec.deferred = r.deferred;
}

void accumulate(StageTimes& sum, const StageTimes& t) {
  sum.cloud_and_seeds += t.cloud_and_seeds;
  sum.network += t.network;
  sum.voting_and_pose += t.voting_and_pose;
  sum.total += t.total;
}
}  // namespace

std::vector<Eigen::Vector3f> evaluationPoints(const TriangleMesh& mesh) {
  const size_t stride = std::max<size_t>(1, mesh.vertices.size() / 2000);
  std::vector<Eigen::Vector3f> pts;
  for (size_t i = 0; i < mesh.vertices.size(); i += stride) pts.push_back(mesh.vertices[i]);
  return pts;
}

eval::ImageResult scoreEstimate(const ObjectModel& model, const eval::AddsEvaluator& metric, const GamlPoseResult& r,
                                const Pose& ground_truth, const std::string& category, bool novel_category) {
  eval::ImageResult ir;
  ir.obj_id = model.id;
  ir.category = category;
  ir.novel_category = novel_category;
  ir.diameter = model.diameter;
  ir.symmetric = model.symmetric;
  ir.found = r.found;
  if (r.found) {
    ir.add = metric.computeAdd(r.pose, ground_truth);
    ir.adds = metric.compute(r.pose, ground_truth);
    // Over the same points; a model flagged symmetric without transforms counts as asymmetric.
    ir.mssd = eval::mssd(metric.points(), r.pose, ground_truth, eval::symmetryTransforms(model.symmetry));
  }
  return ir;
}

void writeFrameRecords(const std::string& path, const std::vector<FrameRecord>& frames) {
  std::ostringstream csv;
  csv << "scene_id,im_id,obj_id,found,add_d,adds_d,t_err_d,seg_precision,seg_recall,search_starts,search_chosen,"
         "search_positions,search_score,inlier_ratio,violation_ratio,colour_mismatch_ratio,see_through_ratio,"
         "keypoint_error,ms,gt_score,gt_inlier_ratio,gt_violation_ratio,gt_colour_mismatch_ratio,gt_see_through_ratio,"
         "gt_keypoint_error,gt_icp_add_d,zoomed,zoom,regions_found,regions_tried,region_on_object,chosen_region_on_object,mssd_d,gt_instances,found_instances,"
         "correct_instances,located_instances,refocused,first_model_fallback,confidence,object_seeds,object_probability,colour_match,visible_support,surface_share,surface_taken,seeds_share,segmented_seeds,presence,deferred,reason\n";
  for (const FrameRecord& f : frames) {
    char row[512];
    std::snprintf(row, sizeof(row), "%d,%d,%d,%d,%.4f,%.4f,%.4f,%.3f,%.3f,%d,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.1f",
                  f.key.scene_id, f.key.im_id, f.obj_id, f.found ? 1 : 0, f.add, f.adds, f.translation_error,
                  f.segmentation_precision, f.segmentation_recall, f.search.starts, f.search.chosen, f.search.clusters,
                  f.search.score, f.search.terms.inlier_ratio, f.search.terms.violation_ratio,
                  f.search.terms.colour_mismatch_ratio, f.search.terms.see_through_ratio, f.search.terms.keypoint_error, f.ms);
    csv << row;
    if (f.has_ground_truth_score) {
      const registration::DensePoseScore& g = f.ground_truth_search.terms;
      std::snprintf(row, sizeof(row), ",%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f", f.ground_truth_search.score, g.inlier_ratio,
                    g.violation_ratio, g.colour_mismatch_ratio, g.see_through_ratio, g.keypoint_error,
                    f.ground_truth_icp_add);
      csv << row;
    } else {
      csv << ",,,,,,,";
    }
    std::snprintf(row, sizeof(row), ",%d,%.3f,%d,%d,", f.zoomed ? 1 : 0, f.zoom, f.regions_found, f.regions_tried);
    csv << row;
    if (f.region_tried) csv << (f.region_on_object ? 1 : 0) << ',' << (f.chosen_region_on_object ? 1 : 0);
    else csv << ',';  // no region was tried: both cells empty
    std::snprintf(row, sizeof(row), ",%.4f,%d,%d,%d,%d,%d,%d,%.4f,%d,%.4f,%.4f,%.4f,%.4f,%d,%.4f,%d,%.4f,%d,", f.mssd, f.gt_instances,
                  f.found_instances, f.correct_instances, f.located_instances, f.refocused ? 1 : 0,
                  f.first_model_fallback ? 1 : 0, f.confidence, f.object_seeds, f.object_probability, f.colour_match,
                  f.visible_support, f.surface_share, f.surface_taken ? 1 : 0, f.seeds_share, f.segmented_seeds, f.presence, f.deferred ? 1 : 0);
    // The reason as one plain cell: every row keeps the header's count of commas.
    std::string reason = f.reason;
    for (char& c : reason) {
      if (c == ',') c = ';';
      if (c == '"' || c == '\n' || c == '\r') c = ' ';
    }
    csv << row << reason << '\n';
  }
  io::writeFileAtomically(path, csv.str());
}

std::vector<std::pair<std::string, int>> notFoundCauses(const std::vector<FrameRecord>& frames) {
  std::map<std::string, int> counts;
  for (const FrameRecord& f : frames) {
    if (f.found) continue;
    std::string cause = f.reason.substr(0, f.reason.find_first_of("0123456789:"));
    while (!cause.empty() && (cause.back() == ' ' || cause.back() == '(')) cause.pop_back();
    ++counts[cause.empty() ? "no reason given" : cause];
  }
  std::vector<std::pair<std::string, int>> causes(counts.begin(), counts.end());
  std::stable_sort(causes.begin(), causes.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  return causes;
}

FailureAnalysis analyseFailures(const std::vector<FrameRecord>& frames) {
  FailureAnalysis a;
  for (const FrameRecord& f : frames) {
    if (!f.found || f.add < 0.1) continue;
    ++a.failures;
    if (!f.has_ground_truth_score) continue;
    ++a.scored;
    if (f.ground_truth_icp_add >= 0.1)
      ++a.truth_drifts;
    else if (f.ground_truth_search.score > f.search.score)
      ++a.search_misses;
    else
      ++a.score_faults;
  }
  return a;
}

void segmentationQuality(const GamlPoseResult& result, const cv::Mat& visible_mask, double& precision,
                         double& recall) {
  auto inside = [&](int index) { return visible_mask.at<uchar>(index / visible_mask.cols, index % visible_mask.cols) != 0; };
  const auto hits = std::count_if(result.object_indices.begin(), result.object_indices.end(), inside);
  const auto in_mask = std::count_if(result.seed_indices.begin(), result.seed_indices.end(), inside);
  precision = result.object_indices.empty() ? 0.0 : static_cast<double>(hits) / result.object_indices.size();
  recall = in_mask == 0 ? 0.0 : static_cast<double>(hits) / in_mask;
}

std::vector<EvaluationItem> planEvaluation(const io::PoseDataset& dataset, const DatasetEvaluationConfig& config) {
  if (config.context_views < 1) throw InvalidInput("evaluation: need at least one context view");
  if (config.annotated_with_model < 0 || config.annotated_with_model > config.context_views)
    throw InvalidInput("evaluation: annotated_with_model must be between 0 and context_views (" +
                       std::to_string(config.context_views) + "), got " + std::to_string(config.annotated_with_model));
  if (config.annotated_with_model > 0 && !config.context_from_model)
    throw InvalidInput("evaluation: annotated_with_model needs context_from_model");
  std::vector<int> ids = config.object_ids.empty() ? dataset.objectIds() : config.object_ids;
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::vector<EvaluationItem> plan;
  for (int id : ids) {
    std::vector<io::ImageKey> keys = dataset.imagesOf(id);
    if (static_cast<int>(keys.size()) <= config.context_views) continue;
    std::mt19937_64 rng(config.seed * 1000003ull + static_cast<uint64_t>(id));
    for (size_t i = keys.size(); i > 1; --i) std::swap(keys[i - 1], keys[rng() % i]);
    if (config.max_targets_per_object > 0)
      keys.resize(std::min<size_t>(keys.size(), config.context_views + config.max_targets_per_object));
    plan.push_back({id, std::move(keys), {}});
  }
  if (config.absent_targets_per_object > 0) {
    if (config.gt_segmentation || config.gt_region)
      throw InvalidInput("evaluation: images without the object (absent targets) have no ground-truth mask or box: "
                         "not with the ground-truth segmentation or region");
    for (EvaluationItem& item : plan) {
      std::vector<std::pair<io::ImageKey, size_t>> others;  // an image, and the plan item it is of
      for (size_t o = 0; o < plan.size(); ++o) {
        const EvaluationItem& other = plan[o];
        if (other.obj_id == item.obj_id) continue;
        for (const io::ImageKey& key : other.keys) {
          const std::vector<io::GtInstance> gt = dataset.groundTruth(key);
          if (std::none_of(gt.begin(), gt.end(), [&](const io::GtInstance& g) { return g.obj_id == item.obj_id; }))
            others.emplace_back(key, o);
        }
      }
      std::mt19937_64 rng(config.seed * 1000003ull + static_cast<uint64_t>(item.obj_id) + 0x9e3779b9ull);
      for (size_t i = others.size(); i > 1; --i) std::swap(others[i - 1], others[rng() % i]);
      others.resize(std::min<size_t>(others.size(), static_cast<size_t>(config.absent_targets_per_object)));
      for (const auto& [key, o] : others) {
        item.absent_keys.push_back(key);
        item.absent_owners.push_back(plan[o].obj_id);
        item.absent_owner_context.emplace_back(plan[o].keys.begin(), plan[o].keys.begin() + config.context_views);
      }
    }
  }
  if (plan.empty()) throw InvalidInput("evaluation: no object has more than " + std::to_string(config.context_views) +
                                       " images");
  return plan;
}

namespace {
/// Config joint_absent: the image of absent target `a` estimated for its own object too,
/// registered as the absent object was (its context views, or config context_from_model), in
/// one call with the absent object as MultiObjectPoseEstimation makes it: in the order of
/// config joint_order (an earlier confident answer's surface is passed to the later
/// object, estimator config taken_seeds_share), then both answers resolved (shared_surface.h).
/// `absent_est` has the frame as its input; `absent` gets its answer (maybe "not here") and
/// `absent_rec` its shares. Returns the own object's record, scored against its ground truth
/// (a pose the absent object's took too); `right`: found, after that, with ADD < 0.1 d (as
/// the absent report counts the targets' right answers).
FrameRecord jointOwnObject(const io::PoseDataset& dataset, GamlPoseEstimation& absent_est,
                           const DatasetEvaluationConfig& config, const EvaluationItem& item, size_t a, const RgbdFrame& frame, GamlPoseResult& absent,
                           FrameRecord& absent_rec, bool& right) {
  const io::ImageKey& key = item.absent_keys[a];
  const int owner = item.absent_owners.at(a);
  const ObjectModel model = dataset.loadModel(owner);
  std::vector<AnnotatedView> context;
  const std::vector<io::ImageKey>& owner_keys = item.absent_owner_context.at(a);
  if (config.context_from_model) {
    context = config.context_from_model(model);
    for (int i = 0; i < config.annotated_with_model && i < static_cast<int>(owner_keys.size()); ++i)
      context.push_back(dataset.loadView(owner_keys[static_cast<size_t>(i)], owner));
  } else {
    for (const io::ImageKey& k : owner_keys) context.push_back(dataset.loadView(k, owner));
  }
  GamlPoseEstimation own(absent_est.model(), absent_est.config());
  own.setCameraFrameModel(absent_est.cameraFrameModel());
  own.setContext(context, model);
  own.setInputFrame(frame);
  // The later object sees the earlier one's answer when it is confident enough to claim.
  using Order = DatasetEvaluationConfig::JointOrder;
  bool own_first = config.joint_order == Order::kOwnFirst;
  if (config.joint_order == Order::kPresence) own_first = own.presence() > absent_est.presence();
  const std::vector<std::vector<GamlPoseResult>> answers =
      estimateInOrder({&own, &absent_est}, own_first ? std::vector<size_t>{0, 1} : std::vector<size_t>{1, 0}, 1);
  GamlPoseResult r = answers[0].front();
  absent = answers[1].front();
  FrameRecord rec;
  if (r.found && absent.found) {
    const ClaimedSurface mine = own.claimedSurface(r), theirs = absent_est.claimedSurface(absent);
    rec.surface_share = shareOn(mine, theirs);
    absent_rec.surface_share = shareOn(theirs, mine);
  }
  // Where each one's seeds lay before its search (config taken_seeds_share).
  if (absent.found) rec.seeds_share = shareOn({frame.rgb.cols, 1.0, r.segmented_pixels}, absent_est.claimedSurface(absent));
  if (r.found) absent_rec.seeds_share = shareOn({frame.rgb.cols, 1.0, absent.segmented_pixels}, own.claimedSurface(r));
  const bool own_found = r.found, absent_found = absent.found;
  resolveSharedSurfaces({&own, &absent_est}, {&r, &absent}, absent_est.config().taken_surface_share);
  rec.surface_taken = own_found && !r.found;
  absent_rec.surface_taken = absent_found && !absent.found;
  rec.key = key;
  rec.obj_id = owner;
  recordAnswer(r, rec);
  rec.found_instances = r.found ? 1 : 0;
  if (own_found) {  // a pose taken by the absent object's is scored too: was it right?
    Pose truth;
    bool has_truth = false;
    for (const io::GtInstance& g : dataset.groundTruth(key))
      if (g.obj_id == owner && !has_truth) truth = g.object_to_camera, has_truth = true;
    const eval::AddsEvaluator metric(evaluationPoints(model.mesh));
    rec.add = metric.computeAdd(r.pose, truth) / model.diameter;
    rec.adds = metric.compute(r.pose, truth) / model.diameter;
    rec.translation_error = (r.pose.t - truth.t).norm() / model.diameter;
    right = r.found && rec.add < 0.1;
  }
  return rec;
}
}  // namespace

ObjectOutcome evaluateObject(const io::PoseDataset& dataset, GamlPoseEstimation& estimator,
                             const DatasetEvaluationConfig& config, const EvaluationItem& item,
                             const std::function<void()>& target_done) {
  const int id = item.obj_id;
  const std::vector<io::ImageKey>& keys = item.keys;
  const std::map<int, std::string> categories = dataset.categories();
  ObjectOutcome out;
  out.obj_id = id;
  const ObjectModel model = dataset.loadModel(id);
  std::vector<AnnotatedView> context;
  const int annotated = config.context_from_model ? config.annotated_with_model : config.context_views;
  for (int i = 0; i < annotated; ++i) context.push_back(dataset.loadView(keys[i], id));
  const auto t0 = Clock::now();
  if (config.context_from_model) {
    std::vector<AnnotatedView> rendered = config.context_from_model(model);
    context.insert(context.begin(), rendered.begin(), rendered.end());
  }
  estimator.setContext(context, model);
  out.register_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  const eval::AddsEvaluator metric(evaluationPoints(model.mesh));
  const auto cat = categories.count(id) ? categories.at(id) : model.category;
  for (size_t i = config.context_views; i < keys.size(); ++i) {
    const AnnotatedView target = dataset.loadView(keys[i], id);
    estimator.setInputFrame(target.frame);
    estimator.setSegmentationMask(config.gt_segmentation ? target.visible_mask : cv::Mat());
    estimator.setRegionOfInterest(config.gt_region ? cv::boundingRect(target.visible_mask) : cv::Rect());
    const std::vector<GamlPoseResult> found =
        config.max_instances > 1 ? estimator.estimateInstances(config.max_instances)
                                 : std::vector<GamlPoseResult>{estimator.estimate()};
    const GamlPoseResult& r = found.front();
    // Every ground-truth instance of the object in the image (the target's is the first).
    std::vector<Pose> truths;
    cv::Mat object_mask = target.visible_mask;  // with copies: where any of them shows
    for (const io::GtInstance& g : dataset.groundTruth(keys[i]))
      if (g.obj_id == id) {
        if (!truths.empty()) object_mask = object_mask | dataset.loadVisibleMask(keys[i], g.gt_index);
        truths.push_back(g.object_to_camera);
      }
    if (truths.empty()) truths.push_back(target.object_to_camera);
    auto within = [&](const Pose& p, const Pose& truth) {
      const double e = model.symmetric ? metric.compute(p, truth) : metric.computeAdd(p, truth);
      return e < 0.1 * model.diameter;
    };
    // With copies, the first instance is scored against the copy it is nearest.
    Pose truth = target.object_to_camera;
    if (truths.size() > 1 && r.found)
      for (const Pose& p : truths)
        if (metric.computeAdd(r.pose, p) < metric.computeAdd(r.pose, truth)) truth = p;
    TargetOutcome t;
    t.times = r.times;
    FrameRecord& rec = t.record;
    segmentationQuality(r, object_mask, rec.segmentation_precision, rec.segmentation_recall);
    // One ADD / ADD-S computation serves the summary and the frame record.
    t.scored = scoreEstimate(model, metric, r, truth, cat, config.novel_categories.count(cat) > 0);
    rec.key = keys[i];
    rec.obj_id = id;
    recordAnswer(r, rec);
    if (r.found) {
      rec.add = t.scored.add / model.diameter;
      rec.adds = t.scored.adds / model.diameter;
      rec.mssd = t.scored.mssd / model.diameter;
      rec.translation_error = (r.pose.t - truth.t).norm() / model.diameter;
    }
    rec.gt_instances = static_cast<int>(truths.size());
    std::vector<bool> matched(truths.size(), false), placed(truths.size(), false);
    for (const GamlPoseResult& instance : found) {
      if (!instance.found) continue;
      ++rec.found_instances;
      for (size_t g = 0; g < truths.size(); ++g)
        if (!matched[g] && within(instance.pose, truths[g])) {
          matched[g] = true;
          ++rec.correct_instances;
          break;
        }
      for (size_t g = 0; g < truths.size(); ++g)
        if (!placed[g] && (instance.pose.t - truths[g].t).norm() < 0.5 * model.diameter) {
          placed[g] = true;
          ++rec.located_instances;
          break;
        }
    }
    t.coarse_retried = r.coarse_retried;
    t.surface_regions_looked = r.surface_regions_looked;
    if (!r.region_attempts.empty()) {
      const Eigen::Vector2d truth =
          target.frame.camera.project(target.object_to_camera * model.keypoints[kCenterKeypoint].cast<double>());
      auto on = [&](const GamlPoseResult::RegionAttempt& a) {
        return (Eigen::Vector2d(a.region.u, a.region.v) - truth).norm() < 0.5 * a.region.projected_diameter;
      };
      rec.region_tried = true;
      rec.region_on_object = std::any_of(r.region_attempts.begin(), r.region_attempts.end(), on);
      rec.chosen_region_on_object = r.chosen_region >= 0 && on(r.region_attempts[r.chosen_region]);
    }
    if (config.score_ground_truth && r.found && !r.object_indices.empty()) {
      rec.ground_truth_search = estimator.scorePose(r, truth);
      rec.ground_truth_icp_add = metric.computeAdd(rec.ground_truth_search.pose, truth) / model.diameter;
      rec.has_ground_truth_score = true;
    }
    if (r.found) {
      t.has_bop = true;
      t.bop = {keys[i].scene_id, keys[i].im_id, id, r.confidence, r.pose, r.times.total / 1000.0};
    }
    if (!config.overlay_dir.empty() && static_cast<int>(i) - config.context_views < config.overlays_per_object) {
      const cv::Mat img = drawPoseOverlay(target.frame.rgb, target.frame.camera, model, r.found ? &r.pose : nullptr,
                                          r.found ? &r.voted_keypoints : nullptr, &target.object_to_camera);
      const std::string path = (std::filesystem::path(config.overlay_dir) /
                                ("obj_" + std::to_string(id) + "_im_" + std::to_string(keys[i].im_id) + ".png"))
                                   .string();
      io::writeImage(path, img);
      out.overlays.push_back(path);
    }
    out.targets.push_back(std::move(t));
    if (target_done) target_done();
  }
  for (size_t a = 0; a < item.absent_keys.size(); ++a) {
    const io::ImageKey& key = item.absent_keys[a];
    const RgbdFrame frame = dataset.loadFrame(key);
    estimator.setInputFrame(frame);
    estimator.setSegmentationMask(cv::Mat());
    estimator.setRegionOfInterest(cv::Rect());
    GamlPoseResult r;
    FrameRecord rec;
    if (config.joint_absent) {
      bool right = false;
      out.joint.push_back(jointOwnObject(dataset, estimator, config, item, a, frame, r, rec, right));
      out.joint_right += right;
    } else {
      r = estimator.estimate();
    }
    rec.key = key;
    rec.obj_id = id;
    recordAnswer(r, rec);
    rec.gt_instances = 0;
    rec.found_instances = r.found ? 1 : 0;
    out.absent.push_back(std::move(rec));
    if (target_done) target_done();
  }
  return out;
}

DatasetEvaluation combineOutcomes(const std::vector<ObjectOutcome>& objects) {
  DatasetEvaluation out;
  StageTimes sum;
  double register_ms = 0;
  for (const ObjectOutcome& o : objects) {
    register_ms += o.register_ms;
    out.overlays.insert(out.overlays.end(), o.overlays.begin(), o.overlays.end());
    for (const TargetOutcome& t : o.targets) {
      accumulate(sum, t.times);
      out.mean_segmentation_precision += t.record.segmentation_precision;
      out.mean_segmentation_recall += t.record.segmentation_recall;
      out.summary.add(t.scored);
      out.zoomed_targets += t.record.zoomed;
      out.located_targets += t.record.found && t.record.translation_error < 1.0;
      out.region_on_object += t.record.region_on_object;
      out.chosen_region_on_object += t.record.chosen_region_on_object;
      out.coarse_retried += t.coarse_retried;
      out.refocused += t.record.refocused;
      out.first_model_fallback += t.record.first_model_fallback;
      out.surface_regions_looked += t.surface_regions_looked;
      out.gt_instances += t.record.gt_instances;
      out.found_instances += t.record.found_instances;
      out.correct_instances += t.record.correct_instances;
      out.located_instances += t.record.located_instances;
      out.frames.push_back(t.record);
      if (t.has_bop) out.bop.push_back(t.bop);
      ++out.targets;
    }
    for (const FrameRecord& f : o.absent) {
      out.absent.push_back(f);
      out.absent_reported += f.found;
    }
    for (const FrameRecord& f : o.joint) {
      out.joint.push_back(f);
      out.joint_taken += f.surface_taken;
    }
    out.joint_right += o.joint_right;
  }
  const double n = std::max(1, out.targets);
  out.mean_times = {sum.cloud_and_seeds / n, sum.network / n, sum.voting_and_pose / n, sum.total / n};
  out.mean_register_ms = register_ms / std::max<size_t>(1, objects.size());
  out.mean_segmentation_precision /= n;
  out.mean_segmentation_recall /= n;
  return out;
}

DatasetEvaluation evaluateDataset(const io::PoseDataset& dataset, GamlPoseEstimation& estimator,
                                  const DatasetEvaluationConfig& config, const EvaluationProgress& progress) {
  const std::vector<EvaluationItem> plan = planEvaluation(dataset, config);
  int total = 0, done = 0;
  for (const EvaluationItem& item : plan) total += item.targets(config);
  std::vector<ObjectOutcome> objects;
  for (const EvaluationItem& item : plan)
    objects.push_back(evaluateObject(dataset, estimator, config, item, [&] {
      if (progress) progress(++done, total);
    }));
  return combineOutcomes(objects);
}

}  // namespace pcl_gaml
