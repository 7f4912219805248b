#include "pcl_gaml/pipeline/multi_object_estimation.h"

#include <algorithm>
#include <numeric>

#include "pcl_gaml/error.h"
#include "pcl_gaml/pipeline/shared_surface.h"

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
  est->setCameraFrameModel(frame_model_);
  est->setObjectEmbedding(embedding, object);
  objects_.push_back(std::move(est));
  return size() - 1;
}

int MultiObjectPoseEstimation::addObject(const std::vector<AnnotatedView>& views, const ObjectModel& object) {
  auto est = std::make_unique<GamlPoseEstimation>(model_, config_);
  est->setCameraFrameModel(frame_model_);
  est->setContext(views, object);
  objects_.push_back(std::move(est));
  return size() - 1;
}

void MultiObjectPoseEstimation::setCameraFrameModel(std::shared_ptr<const learn::GamlModel> model) {
  for (auto& est : objects_) est->setCameraFrameModel(model);
  frame_model_ = std::move(model);
}

void MultiObjectPoseEstimation::setInputFrame(const RgbdFrame& frame) {
  frame.validate();
  frame_ = frame;
  has_input_ = true;
}

std::vector<size_t> MultiObjectPoseEstimation::estimationOrder() {
  std::vector<size_t> order(objects_.size());
  std::iota(order.begin(), order.end(), 0);
  if (!(config_.taken_seeds_share > 0) || objects_.size() < 2) return order;
  std::vector<double> presence;
  for (auto& est : objects_) presence.push_back(est->presence());
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return presence[a] > presence[b]; });
  return order;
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
  // With taken_seeds_share, the object the frame shows most strongly goes first, so that its
  // confident answer spares the others' searches (each answer stays at its object's index).
  std::vector<size_t> order = estimationOrder();
  std::vector<std::vector<GamlPoseResult>> results(objects_.size());
  // The surfaces of the confident answers so far (config taken_seeds_share): a later object
  // whose seeds lie on one is not searched.
  std::vector<TakenSurface> taken;
  for (size_t o : order) {
    GamlPoseEstimation& est = *objects_[o];
    est.setTakenSurfaces(taken);
    results[o] = est.estimateInstances(max_instances);
    est.shareFrameWork(nullptr);
    est.setTakenSurfaces({});
    for (TakenSurface& t : takenSurfaces(est, results[o])) taken.push_back(std::move(t));
  }
  // Two objects cannot both be the surface one pixel's depth shows (config taken_surface_share).
  std::vector<const GamlPoseEstimation*> owners;
  std::vector<GamlPoseResult*> answers;
  for (size_t o = 0; o < objects_.size(); ++o)
    for (GamlPoseResult& r : results[o]) {
      owners.push_back(objects_[o].get());
      answers.push_back(&r);
    }
  resolveSharedSurfaces(owners, answers, config_.taken_surface_share);
  return results;
}

}  // namespace pcl_gaml
