#pragma once
/// \file types.h
/// Plain (torch-free) data exchanged with the learned stages.
#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "pcl_gaml/object_model.h"

namespace pcl_gaml::learn {

/// Row-major float matrix: one row per seed point.
using FeatureMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using IndexMatrix = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// What the backbone sees of one frame: N seed points with their pixels and neighbourhoods.
/// Built from an organized cloud by SeedInputBuilder (learn/seed_input.h).
struct SeedInput {
  FeatureMatrix xyz;      ///< N x 3, camera frame, metres
  FeatureMatrix normals;  ///< N x 3, unit, facing the camera
  FeatureMatrix rgb;      ///< N x 3, in [0, 1], R G B order
  IndexMatrix pixels;     ///< N x 2, (u, v) in `image`
  IndexMatrix neighbours; ///< N x K indices into the N seeds, nearest first (itself included)
  cv::Mat image;          ///< CV_8UC3 BGR, the frame the pixels refer to
  /// N x D precomputed features, used instead of the learned backbone by a
  /// non-learned backbone (e.g. FPFH + colour); empty otherwise.
  FeatureMatrix precomputed;

  int size() const { return static_cast<int>(xyz.rows()); }
};

/// Training labels of one frame's seeds (see filters/seed_labeler.h for their meaning).
struct SeedTargets {
  std::vector<uint8_t> is_object;  ///< N, 1 on the object
  FeatureMatrix offsets;           ///< N x 27: keypoint_u - p for u = 0..8 (x,y,z), 0 off-object
};

/// One annotated frame: backbone input plus labels.
struct LabeledFrame {
  SeedInput input;
  SeedTargets targets;
};

/// Where a registered object's context views came from.
enum class ContextSource {
  kViews,         ///< captured, annotated views (and files written before session 30)
  kMesh,          ///< views rendered from its mesh alone (AnnotatedView::rendered_from_mesh)
  kMeshAndViews,  ///< both
};
/// "views", "mesh" and "mesh+views", as embedding files write them.
const char* contextSourceName(ContextSource source);

/// A registered object: the CNP latents of its context and its canonical keypoints.
/// Computed once per object by GamlModel::encode and reusable across frames and runs.
struct ObjectEmbedding {
  FeatureMatrix z_kp;     ///< 9 x latent_dim, one latent per keypoint
  Eigen::VectorXf z_seg;  ///< latent_dim, for segmentation
  Keypoints keypoints{};  ///< object coordinates, metres
  double diameter = 0.0;  ///< metres (0 when unknown)
  int object_id = 0;
  std::string model_id;   ///< identity of the model that made it (refuses a mismatch)
  ContextSource context_source = ContextSource::kViews;
  /// Optional appearance from the context views: object-frame surface points and their
  /// chromaticity (r, g, b summing to 1), for the dense search's colour check. Same size.
  std::vector<Eigen::Vector3f> appearance_points, appearance_chroma;
  /// The object's surface points for the dense stages (object frame, metres): with them the
  /// embedding alone gives the whole pipeline (dense search and refinement), no mesh needed.
  /// Empty in files written before session 7 (the dense stage then needs the object's mesh).
  std::vector<Eigen::Vector3f> model_points;
  /// Optional: the same context encoded by a second model, the one for camera frames
  /// (GamlPoseEstimation::setCameraFrameModel): its latents and its identity. Empty
  /// (model_id "") when the object was registered without one.
  struct Latents {
    FeatureMatrix z_kp;
    Eigen::VectorXf z_seg;
    std::string model_id;
  };
  Latents camera_frames;
  /// This embedding with camera_frames' latents and model id in place of its own (camera_frames
  /// itself then empty): what that model decodes with. Throws InvalidInput when there are none.
  ObjectEmbedding forCameraFrames() const;

  /// Writes atomically; see load() for the checks on reading.
  void save(const std::string& path) const;
  /// Throws FormatError on a bad magic, version, size or checksum.
  static ObjectEmbedding load(const std::string& path);
};

/// Output of the meta-learner on one target frame.
struct Prediction {
  std::vector<float> object_probability;  ///< N, per seed
  std::vector<int> object_indices;        ///< seeds the segmentation chose (at most max_object_points)
  std::vector<int> decoded_indices;       ///< those passed to the keypoint decoder (max_decoded_points)
  FeatureMatrix offsets;                  ///< decoded_indices.size() x 27 (keypoint - point)
};

}  // namespace pcl_gaml::learn
