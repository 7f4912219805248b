#pragma once
/// \file model.h
/// The learned GAML model: backbone + CNP encoder + segmentation and keypoint decoders.
/// LibTorch stays inside learn/src; this header is torch-free.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pcl_gaml/learn/config.h"
#include "pcl_gaml/learn/types.h"

namespace pcl_gaml::learn {

/// Edits the object points of a prediction in place (see GamlModel::predict).
using ObjectIndicesRefiner = std::function<void(std::vector<int>& object_indices)>;

struct PredictOptions {
  /// Seeds whose object probability exceeds this are object points.
  float object_threshold = 0.5f;
  /// At most this many object points are kept (random, seeded): object_indices.
  int max_object_points = 400;
  /// At most this many of the object points are decoded (random, seeded; 0: every one): the
  /// offsets, and so the keypoint votes, come from them; object_indices stay the segmentation.
  /// 256 since session 27 (chosen on validation; the decoder's cost grows with the points).
  int max_decoded_points = 256;
  unsigned seed = 0;
  /// When non-empty, these seeds are the object points (ground-truth segmentation, as in
  /// the paper's LineMOD protocol) and the segmentation head is only reported.
  std::vector<int> given_object_indices;
  /// False: the segmentation only (object_indices chosen and subsampled as always, no
  /// offsets); decoding later with those as given_object_indices gives the same offsets.
  bool decode = true;
};

/// Inference API. Typical use:
///
///   GamlModel model = GamlModel::load("share/models/gaml.model");
///   ObjectEmbedding obj = model.encode(context_frames, object.keypoints);
///   Prediction p = model.predict(target_seeds, obj);
class GamlModel {
 public:
  /// A freshly initialised model (weights from `seed`).
  explicit GamlModel(const ModelConfig& config, unsigned seed = 0);
  ~GamlModel();
  GamlModel(GamlModel&&) noexcept;
  GamlModel& operator=(GamlModel&&) noexcept;

  /// Reads a model file; throws FormatError on a wrong magic, version, checksum, config or
  /// tensor shape, naming the file.
  static GamlModel load(const std::string& path);
  /// Writes atomically: magic, format version, config JSON, weights, CRC-32.
  void save(const std::string& path) const;

  const ModelConfig& config() const;
  /// A hash of config and weights; embeddings remember it so a mismatch is refused.
  std::string modelId() const;

  /// Per-seed features (N x feature_dim) from the backbone.
  FeatureMatrix features(const SeedInput& frame) const;
  /// CNP encoding of the context: max over every context point of h(x ⊕ offset_u ⊕ seg).
  /// Needs at least one frame with at least one object seed.
  ObjectEmbedding encode(const std::vector<LabeledFrame>& context, const Keypoints& keypoints) const;
  /// Segments the target seeds and predicts the offsets of the object points.
  ///
  /// `refine_object_indices` (optional) runs between the segmentation and the keypoint
  /// decoder: it may remove seeds from the thresholded object points (e.g. by appearance).
  /// It runs before the decoder because the decoder sees each point relative to the centroid
  /// of the object points, so points dropped later would still have shifted every offset.
  /// Not called with options.given_object_indices.
  Prediction predict(const SeedInput& target, const ObjectEmbedding& object, const PredictOptions& options = {},
                     const ObjectIndicesRefiner& refine_object_indices = nullptr) const;

  /// The same on the target's backbone features computed beforehand (features(target)): several
  /// objects in one frame share the backbone, the costly part. Bit-identical to predict().
  /// Throws InvalidInput when `features` is not N x feature_dim for the target's N seeds.
  ///
  ///   const FeatureMatrix f = model.features(target_seeds);
  ///   for (const auto& obj : objects) predictions.push_back(model.predict(target_seeds, f, obj));
  Prediction predict(const SeedInput& target, const FeatureMatrix& features, const ObjectEmbedding& object,
                     const PredictOptions& options = {}, const ObjectIndicesRefiner& refine_object_indices = nullptr) const;

  /// Runs the backbone, the segmentation head and the keypoint decoder once on a synthetic
  /// frame (`seeds` seeds in a 240 x 240 image, `decoded_points` of them decoded) and drops
  /// the answer. A process's first pass writes its buffers into memory it has never touched
  /// (page faults: on this project's machine 60-80 ms more than a later pass, most of it in
  /// the decoder's 10 MB rows), and oneDNN creates its kernels for the pass's shapes; a warmed
  /// model's first real frame is as fast as the ones after it. Nothing it computes stays:
  /// every later answer is the same bit for bit. The first call runs the pass; later calls,
  /// from any thread, return at once.
  ///
  ///   auto model = std::make_shared<GamlModel>(GamlModel::load("gaml.model"));
  ///   model->warmUp();  // GamlPoseEstimation does this itself (GamlPoseEstimationConfig::warm_up)
  void warmUp(int seeds = 1024, int decoded_points = 256) const;

  /// Changes k of the keypoint graph without touching weights (for the k ablation).
  void setGraphNeighbours(int k);

  /// For MetaTrainer (learn/trainer.h): the torch internals.
  struct Impl;
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

 private:
  explicit GamlModel(std::unique_ptr<Impl> impl);
  /// Throws InvalidInput when `object` was made by another model or has latents of the wrong size.
  void checkEmbedding(const ObjectEmbedding& object) const;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pcl_gaml::learn
