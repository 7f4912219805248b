#pragma once
// Torch modules of the GAML model. Private to learn/ (includes torch).
#include <torch/torch.h>

#include <vector>

#include "pcl_gaml/learn/config.h"
#include "pcl_gaml/learn/types.h"

namespace pcl_gaml::learn::detail {

/// Linear layers of the given widths, ReLU after each (and after the last if relu_last).
torch::nn::Sequential makeMlp(int in, const std::vector<int>& widths, bool relu_last);

/// Seeds of several frames concatenated, as tensors.
struct SeedTensors {
  torch::Tensor xyz, normals, rgb;  ///< P x 3 float
  torch::Tensor neighbours;         ///< P x K int64, global row indices
  torch::Tensor precomputed;        ///< P x D or undefined
  std::vector<torch::Tensor> images;  ///< per frame 1 x 3 x H x W float
  std::vector<torch::Tensor> grids;   ///< per frame 1 x 1 x N x 2 sampling grid in [-1, 1]
  std::vector<int64_t> frame_sizes;   ///< N per frame
};
SeedTensors toTensors(const std::vector<const SeedInput*>& frames, int neighbours, float geometry_scale);

/// Appearance (small strided CNN sampled at the seed pixels) + geometry (two edge
/// convolutions over seed neighbourhoods), fused by an MLP.
struct BackboneNetImpl : torch::nn::Module {
  explicit BackboneNetImpl(const BackboneConfig& config);
  torch::Tensor forward(const SeedTensors& seeds);

  BackboneConfig config;
  torch::nn::Sequential image_net{nullptr};
  torch::nn::Sequential image_context_net{nullptr};  ///< optional, on image_net's output
  // Edge convolution = per-point linear (gathered) + per-edge linear on relative position.
  torch::nn::Linear edge1_point{nullptr}, edge1_rel{nullptr}, edge2_point{nullptr}, edge2_rel{nullptr};
  torch::nn::Sequential post1{nullptr}, post2{nullptr}, fusion{nullptr};
  torch::nn::Linear projection{nullptr};  ///< kPrecomputed only
};
TORCH_MODULE(BackboneNet);

/// Encoder h, max aggregation and the two decoders.
struct MetaNetImpl : torch::nn::Module {
  MetaNetImpl(const MetaLearnerConfig& config, int feature_dim);

  /// x: P x D context features, offsets: P x 9 x 3 (scaled), seg: P. Returns z_kp (9 x L).
  torch::Tensor encode(const torch::Tensor& x, const torch::Tensor& offsets, const torch::Tensor& seg);
  /// x: N x D, z_seg: L -> N x 2 logits.
  torch::Tensor segment(const torch::Tensor& x, const torch::Tensor& z_seg);
  /// x: M x D, z_kp: 9 x L, keypoints: 9 x 3 (scaled) -> M x 9 x 3 scaled offsets.
  /// `relative` (M x 3, scaled point - object centroid) is used when config.object_context.
  torch::Tensor decode(const torch::Tensor& x, const torch::Tensor& z_kp, const torch::Tensor& keypoints,
                       const torch::Tensor& relative = {});

  /// Neighbour lists of the keypoint graph: 9 x (k + 1), self first.
  torch::Tensor graph(const torch::Tensor& keypoints) const;

  MetaLearnerConfig config;
  torch::nn::Linear enc_x{nullptr}, enc_label{nullptr};
  torch::nn::Sequential enc_rest{nullptr};
  torch::nn::Linear seg_x{nullptr}, seg_z{nullptr};
  torch::nn::Sequential seg_rest{nullptr};
  torch::nn::Linear dec_x{nullptr}, dec_z{nullptr}, dec_edge{nullptr}, dec_rel{nullptr};
  torch::nn::Sequential dec_rest{nullptr}, dec_global{nullptr};
  torch::nn::Sequential view_net{nullptr};  ///< global_context: per-point MLP before the max
  torch::nn::Linear dec_view{nullptr};
};
TORCH_MODULE(MetaNet);

}  // namespace pcl_gaml::learn::detail
