#include "pcl_gaml/pipeline/multi_object_estimation.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "pcl_gaml/error.h"
#include "pcl_gaml/pipeline/shared_surface.h"

namespace pcl_gaml {

std::vector<std::vector<GamlPoseResult>> estimateInOrder(const std::vector<GamlPoseEstimation*>& objects,
                                                         const std::vector<size_t>& order, int max_instances) {
  std::vector<size_t> seen(objects.size(), 0);
  for (size_t o : order)
    if (o >= objects.size() || seen[o]++ > 0)
      throw InvalidInput("estimateInOrder: the order must name each of the " + std::to_string(objects.size()) +
                         " objects once");
  if (order.size() != objects.size())
    throw InvalidInput("estimateInOrder: an order of " + std::to_string(order.size()) + " for " +
                       std::to_string(objects.size()) + " objects");
  std::vector<std::vector<GamlPoseResult>> results(objects.size());
  // The surfaces of the confident answers so far (config taken_seeds_share): a later object
  // whose seeds lie on one is not searched.
  std::vector<TakenSurface> taken;
  auto finish = [&](size_t o) {
    GamlPoseEstimation& est = *objects[o];
    est.setTakenSurfaces(taken);
    results[o] = est.estimateInstances(max_instances);
    est.setTakenSurfaces({});
    for (TakenSurface& t : takenSurfaces(est, results[o])) taken.push_back(std::move(t));
  };
  // An object whose first search scores low (config defer_search_below) waits for the others:
  // their confident answers may show its seeds are theirs, and spare its second pass.
  std::vector<size_t> deferred;
  for (size_t k = 0; k < order.size(); ++k) {
    GamlPoseEstimation& est = *objects[order[k]];
    const GamlPoseEstimationConfig& c = est.config();
    if (c.defer_search_below > 0 && c.taken_seeds_share > 0 && k + 1 < order.size()) {
      est.setTakenSurfaces(taken);
      const double score = est.firstSearch();
      if (std::isfinite(score) && score < c.defer_search_below) {
        deferred.push_back(order[k]);
        continue;
      }
    }
    finish(order[k]);
  }
  for (size_t o : deferred) {
    finish(o);
    for (GamlPoseResult& r : results[o]) r.deferred = true;
  }
  return results;
}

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
  std::vector<GamlPoseEstimation*> objects;
  for (auto& est : objects_) objects.push_back(est.get());
  std::vector<std::vector<GamlPoseResult>> results = estimateInOrder(objects, estimationOrder(), max_instances);
  for (auto& est : objects_) est->shareFrameWork(nullptr);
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
