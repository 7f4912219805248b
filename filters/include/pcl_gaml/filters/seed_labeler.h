#pragma once
/// \file seed_labeler.h
/// Context labels of the seed points: segmentation and offsets to the 9 keypoints.
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <pcl/types.h>

#include "pcl_gaml/filters/rgbd_to_cloud.h"
#include "pcl_gaml/object_model.h"
#include "pcl_gaml/pose.h"

namespace pcl_gaml::filters {

/// Per-seed labels, one row per seed in the order of the seed indices.
///
/// Sign convention (project decision): the offset of point p to keypoint k is `k - p`
/// in camera coordinates (metres), so a vote is `p + offset`. GAML's reference code
/// stores p - k; pcl_gaml flips it so that votes are additions. Offsets are zero on
/// background points.
struct SeedLabels {
  /// Row-major N x 27: row i = seed i, columns [3u, 3u+3) = offset to keypoint u (x, y, z).
  using OffsetMatrix = Eigen::Matrix<float, Eigen::Dynamic, 3 * kNumKeypoints, Eigen::RowMajor>;

  /// 1 where the seed's pixel is inside the visible mask, else 0.
  std::vector<std::uint8_t> is_object;
  OffsetMatrix offsets;

  std::size_t size() const { return is_object.size(); }
  /// Offset of seed i to keypoint u.
  Eigen::Vector3f offset(std::size_t i, int u) const {
    return offsets.block<1, 3>(static_cast<Eigen::Index>(i), 3 * u).transpose();
  }
};

/// Labels the seeds of an organized cloud from the object's pose, mask and keypoints.
///
///   SeedLabeler labeler;
///   labeler.setInputCloud(cloud);
///   labeler.setSeedIndices(seeds);
///   labeler.setObject(pose, visible_mask, model.keypoints);
///   SeedLabels labels;
///   labeler.compute(labels);
class SeedLabeler {
 public:
  using Ptr = std::shared_ptr<SeedLabeler>;
  using ConstPtr = std::shared_ptr<const SeedLabeler>;

  /// Organized cloud (as from RgbdToCloud); its width x height must match the mask.
  void setInputCloud(const SeedCloud::ConstPtr& cloud) { cloud_ = cloud; }
  /// Indices into the organized cloud (as from SeedSampler); must be finite points.
  void setSeedIndices(const pcl::Indices& indices) { indices_ = indices; }
  /// The object: pose (object->camera), CV_8UC1 visible mask (non-zero on the object) and
  /// its 9 keypoints in object coordinates.
  void setObject(const Pose& object_to_camera, const cv::Mat& visible_mask,
                 const Keypoints& keypoints) {
    pose_ = object_to_camera;
    mask_ = visible_mask;
    keypoints_ = keypoints;
  }

  /// Fills `labels`. Throws InvalidInput naming the field ("cloud", "seed indices",
  /// "visible_mask") when a piece is missing, not organized, of the wrong size or type,
  /// or an index is out of range or points at a NaN point.
  void compute(SeedLabels& labels) const;

 private:
  SeedCloud::ConstPtr cloud_;
  pcl::Indices indices_;
  Pose pose_;
  cv::Mat mask_;
  Keypoints keypoints_{};
};

}  // namespace pcl_gaml::filters
