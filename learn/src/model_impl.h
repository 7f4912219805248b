#pragma once
// GamlModel internals, shared by model.cpp and trainer.cpp. Includes torch.
#include <memory>
#include <mutex>
#include <string>

#include "networks.h"
#include "pcl_gaml/learn/model.h"

namespace pcl_gaml::learn {

struct GamlModel::Impl {
  Impl(const ModelConfig& config, unsigned seed);

  ModelConfig config;
  std::shared_ptr<torch::nn::Module> root;  ///< holds backbone and meta, for (de)serialisation
  detail::BackboneNet backbone{nullptr};
  detail::MetaNet meta{nullptr};
  mutable std::string model_id;  ///< cache; cleared whenever weights change
  std::once_flag warmed_up;      ///< GamlModel::warmUp's pass, once

  /// Backbone features of several frames, concatenated (P x D).
  torch::Tensor features(const std::vector<const SeedInput*>& frames);
  /// Context -> z_kp (9 x L), with gradients when enabled.
  torch::Tensor encodeContext(const std::vector<LabeledFrame>& context);
  /// GamlModel::predict on backbone features `x` (N x D) of `target`.
  Prediction predictFrom(const torch::Tensor& x, const SeedInput& target, const ObjectEmbedding& object,
                         const PredictOptions& options, const ObjectIndicesRefiner& refine_object_indices);
  /// Canonical keypoints, scaled, 9 x 3.
  torch::Tensor keypointTensor(const Keypoints& keypoints) const;

  std::string weights() const;
  void loadWeights(const std::string& blob, const std::string& path);
};

/// Eigen <-> torch copies.
torch::Tensor toTensor(const FeatureMatrix& m);
FeatureMatrix toMatrix(const torch::Tensor& t);

}  // namespace pcl_gaml::learn
