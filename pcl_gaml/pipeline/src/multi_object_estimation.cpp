#include "pcl_gaml/pipeline/multi_object_estimation.h"

#include <algorithm>

#include "pcl_gaml/error.h"

namespace pcl_gaml {

MultiObjectPoseEstimation::MultiObjectPoseEstimation(std::shared_ptr<const learn::GamlModel> model,
                                                     const GamlPoseEstimationConfig& config)
    : model_(std::move(model)), config_(config) {
  if (!model_) throw InvalidInput("MultiObjectPoseEstimation: no model");
}

int MultiObjectPoseEstimation::addObject(const learn::ObjectEmbedding& embedding, const ObjectModel* object) {
  if (embedding.model_id != model_->modelId())
    throw InvalidInput("MultiObjectPoseEstimation: the embedding of object " + std::to_string(embedding.object_id) +
                       " was made by model " + embedding.model_id + ", this is model " + model_->modelId() +
                       "; register the object again with this model");
  auto est = std::make_unique<GamlPoseEstimation>(model_, config_);
  est->setObjectEmbedding(embedding, object);
  objects_.push_back(std::move(est));
  return size() - 1;
}

int MultiObjectPoseEstimation::addObject(const std::vector<AnnotatedView>& views, const ObjectModel& object) {
  auto est = std::make_unique<GamlPoseEstimation>(model_, config_);
  est->setContext(views, object);
  objects_.push_back(std::move(est));
  return size() - 1;
}

void MultiObjectPoseEstimation::setInputFrame(const RgbdFrame& frame) {
  frame.validate();
  frame_ = frame;
  has_input_ = true;
}

std::vector<GamlPoseResult> MultiObjectPoseEstimation::estimate() {
  std::vector<GamlPoseResult> results;
  for (auto& instances : estimateInstances(1)) results.push_back(std::move(instances.front()));
  return results;
}

std::vector<std::vector<GamlPoseResult>> MultiObjectPoseEstimation::estimateInstances(int max_instances) {
  if (objects_.empty()) throw InvalidInput("MultiObjectPoseEstimation::estimate: no object (call addObject)");
  if (!has_input_) throw InvalidInput("MultiObjectPoseEstimation::estimate: no target (call setInputFrame)");
  auto work = std::make_shared<SharedFrameWork>();
  work->frame_key = frame_.depth.data;
  for (auto& est : objects_) {
    est->setInputFrame(frame_);
    est->shareFrameWork(work);
  }
  // The likeliest objects first (most of their segmented seeds in their colours), so that a
  // present object's pose can explain the seeds an absent one's segmentation took from it
  // (config explained_above). Without the rule, in the order added.
  std::vector<StageTimes> first_look(objects_.size());
  std::vector<size_t> order(objects_.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  if (config_.explained_above > 0 && objects_.size() > 1) {
    std::vector<double> share;
    for (size_t i = 0; i < objects_.size(); ++i) share.push_back(objects_[i]->segmentedColourShare(&first_look[i]));
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return share[a] > share[b]; });
  }
  std::vector<std::vector<GamlPoseResult>> results(objects_.size());
  for (size_t i : order) {
    GamlPoseEstimation& est = *objects_[i];
    results[i] = est.estimateInstances(max_instances);
    StageTimes& t = results[i].front().times;  // the look that ordered them is this object's too
    t.cloud_and_seeds += first_look[i].cloud_and_seeds;
    t.network += first_look[i].network;
    t.voting_and_pose += first_look[i].voting_and_pose;
    t.total += first_look[i].total;
    const learn::ObjectEmbedding& e = est.objectEmbedding();
    if (config_.explained_above <= 0 || e.model_points.empty()) continue;
    for (const GamlPoseResult& r : results[i])
      if (r.found && !r.zoomed && r.details.search.starts > 0 && r.details.search.score >= config_.instance_min_score)
        work->claims.push_back({e.object_id, e.model_points, r.pose, config_.instance_exclusion * e.diameter});
  }
  for (auto& est : objects_) est->shareFrameWork(nullptr);
  return results;
}

}  // namespace pcl_gaml
