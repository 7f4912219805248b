#pragma once
/// \file multi_object_estimation.h
/// Several registered objects in one frame: the frame's cloud, seeds and backbone features are
/// computed once and each object's latent is decoded on them (GamlPoseEstimation with a
/// SharedFrameWork per frame), then each object gets its own pose stage. An answer whose
/// surface a more confident other object's answer already explains is "not here"
/// (config taken_surface_share, shared_surface.h). With config taken_seeds_share, the objects
/// are estimated in order of GamlPoseEstimation::presence, and an object whose segmented seeds
/// lie on an earlier confident answer is not searched; with config defer_search_below, one
/// whose first search scores low waits for the others before its second pass.
#include <memory>
#include <vector>

#include "pcl_gaml/pipeline/gaml_pose_estimation.h"

namespace pcl_gaml {

/// Several objects' estimators, each with one frame as its input, one after another in
/// `order` (indices into `objects`), as MultiObjectPoseEstimation estimates them: each is
/// given the surfaces of the confident answers before it (setTakenSurfaces, config
/// taken_seeds_share), and with config defer_search_below an object whose first search
/// (firstSearch) scores below that, unless it is the last, goes on after all the others, in
/// their order (its answers' `deferred` set). Returns each object's answers
/// (estimateInstances(max_instances)) at its index; the shared surfaces are not resolved here
/// (resolveSharedSurfaces).
///
///   auto answers = estimateInOrder({&mug_est, &laptop_est}, {1, 0}, 1);  // the laptop first
std::vector<std::vector<GamlPoseResult>> estimateInOrder(const std::vector<GamlPoseEstimation*>& objects,
                                                         const std::vector<size_t>& order, int max_instances);

/// Usage:
///
///   MultiObjectPoseEstimation est(model);
///   est.addObject(learn::ObjectEmbedding::load("mug.emb"));
///   est.addObject(learn::ObjectEmbedding::load("drill.emb"));
///   est.setInputFrame(frame);
///   std::vector<GamlPoseResult> r = est.estimate();  // r[i]: object i, found or not
class MultiObjectPoseEstimation {
 public:
  using Ptr = std::shared_ptr<MultiObjectPoseEstimation>;
  explicit MultiObjectPoseEstimation(std::shared_ptr<const learn::GamlModel> model,
                                     const GamlPoseEstimationConfig& config = {});

  /// Adds a registered object (see GamlPoseEstimation::setObjectEmbedding); returns its index.
  /// Throws InvalidInput when the embedding was made by another model. (Two embeddings of one
  /// object id are allowed here, e.g. two registrations to compare; `gaml estimate` refuses
  /// them, as its result rows could not be told apart.)
  int addObject(const learn::ObjectEmbedding& embedding, const ObjectModel* object = nullptr);
  /// Registers an object from annotated views (GamlPoseEstimation::setContext); its index.
  int addObject(const std::vector<AnnotatedView>& views, const ObjectModel& object);
  /// The model for camera frames of every object, added or to add
  /// (GamlPoseEstimation::setCameraFrameModel); null: the first model for every frame.
  void setCameraFrameModel(std::shared_ptr<const learn::GamlModel> model);
  int size() const { return static_cast<int>(objects_.size()); }
  /// The estimator of object `i` (its embedding, config, scorePose).
  GamlPoseEstimation& object(int i) { return *objects_.at(static_cast<size_t>(i)); }

  void setInputFrame(const RgbdFrame& frame);
  /// One result per object, in the order added ("not found" is an answer, as in
  /// GamlPoseEstimation::estimate). Each result's times are its own share: the first object
  /// to need the cloud and the backbone pays for them (with taken_seeds_share, the first
  /// estimated: the one of most presence). Throws InvalidInput without objects
  /// or input.
  std::vector<GamlPoseResult> estimate();
  /// Up to `max_instances` instances of each object (GamlPoseEstimation::estimateInstances):
  /// result[i] holds object i's, the first found or not, the others found.
  std::vector<std::vector<GamlPoseResult>> estimateInstances(int max_instances);

 private:
  /// The objects' indices in the order to estimate them (their input set).
  std::vector<size_t> estimationOrder();
  std::shared_ptr<const learn::GamlModel> model_, frame_model_;
  GamlPoseEstimationConfig config_;
  std::vector<std::unique_ptr<GamlPoseEstimation>> objects_;
  RgbdFrame frame_;
  bool has_input_ = false;
};

}  // namespace pcl_gaml
