#pragma once
/// \file config.h
/// Sizes of the learned stages. Defaults are the paper's (METHOD.md) unless a comment says
/// why they differ for a 2-core CPU.
#include <array>
#include <string>
#include <vector>

namespace pcl_gaml::learn {

enum class KeypointDecoderType {
  kMlp,  ///< Vanilla-ML: [x ⊕ z_kp^u] -> 128, 128, 128, 3
  kGnn,  ///< GAML: messages over the keypoint graph, max over neighbours, then f_g
};

/// Which per-point feature extractor feeds the meta-learner.
enum class BackboneType {
  kLearned,   ///< small CNN on the image + edge convolutions on the seed cloud, fused
  kPrecomputed,  ///< features given in SeedInput::precomputed (e.g. FPFH + colour)
};

struct BackboneConfig {
  BackboneType type = BackboneType::kLearned;
  /// Output feature size (the paper's FFB6D gives 128 = 64 appearance + 64 geometry).
  int feature_dim = 128;
  /// Image branch: channels of its stride-2 convolutions (feature map at 1/8 resolution).
  std::vector<int> image_channels = {16, 32, 64};
  /// Optional coarse image branch: more stride-2 convolutions after image_channels, sampled
  /// at the seeds too and concatenated, so a point also sees its surroundings (about 15
  /// pixels of receptive field at 1/8 resolution, 60+ with two more). Empty: off (the
  /// session-1 architecture; files without the key load with it off).
  std::vector<int> image_context_channels = {};
  /// Point branch: widths of its two edge-convolution layers.
  std::vector<int> point_channels = {64, 64};
  /// Neighbours per seed used by the point branch (columns of SeedInput::neighbours used).
  int point_neighbours = 16;
  /// Input width when type == kPrecomputed.
  int precomputed_dim = 39;
};

struct MetaLearnerConfig {
  int latent_dim = 128;
  std::vector<int> encoder_layers = {128, 128, 128};  ///< h, ReLU after each
  std::vector<int> segmentation_layers = {128, 128, 128};  ///< g_S, then 2 logits
  std::vector<int> local_layers = {128, 128, 128};  ///< f_l (GNN) / hidden layers (MLP)
  std::vector<int> global_layers = {128, 128};  ///< f_g hidden layers (GNN), then 3
  KeypointDecoderType decoder = KeypointDecoderType::kGnn;
  /// Neighbours of each keypoint in the graph besides itself; the node itself is always
  /// included. 8 connects all 9 keypoints (the paper's default); 0 leaves only self-edges.
  int graph_neighbours = 8;
  /// Offsets and keypoint positions are multiplied by this inside the network so that
  /// table-top objects (0.1-0.5 m) give inputs of order one; predictions are divided back.
  float geometry_scale = 10.f;
  /// Also give the keypoint decoder each object point's position relative to the centroid of
  /// the frame's object points: context beyond the backbone's small receptive field. Off in
  /// the session-1 model (files without the key load with it off).
  bool object_context = false;
  /// Also give the keypoint decoder a descriptor of the whole segmented object in the target:
  /// max over its points of an MLP on [feature ⊕ object context]. Orientation is a property of
  /// the whole view, which local features cannot see. Needs object_context; off in older files.
  bool global_context = false;
  /// Instance-level baseline (FFB6D-style): the latents are zero, so the heads learn the
  /// training objects from their features alone and the context views are ignored. It
  /// measures what meta-learning adds.
  bool context_free = false;
};

struct LossConfig {
  float segmentation_weight = 2.5f;
  float offset_weight = 1.0f;
  float focal_gamma = 2.f;
  /// Per-keypoint weights of the L1 term: the reference code uses 1.2 for the 8 surface
  /// keypoints and 1.0 for the centre.
  std::array<float, 9> keypoint_weights = {1.2f, 1.2f, 1.2f, 1.2f, 1.2f, 1.2f, 1.2f, 1.2f, 1.0f};
  /// Object points per target frame fed to the keypoint decoder in training (the reference
  /// code samples 30-200).
  int max_object_points = 128;
};

struct ModelConfig {
  BackboneConfig backbone;
  MetaLearnerConfig meta;
  LossConfig loss;
  /// Free-form identity, e.g. "gaml-gnn-learned"; stored with the weights.
  std::string name = "gaml";
};

/// Config <-> JSON text (used by the model file and by `gaml train --config`).
std::string toJson(const ModelConfig& config);
/// Throws FormatError(source, field) on unknown enums or wrong types.
ModelConfig modelConfigFromJson(const std::string& json, const std::string& source);

}  // namespace pcl_gaml::learn
