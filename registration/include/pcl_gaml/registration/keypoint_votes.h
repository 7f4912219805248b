#pragma once
/// \file keypoint_votes.h
/// Per-point keypoint votes: the input of the voting stage.
#include <Eigen/Core>

#include "pcl_gaml/object_model.h"

namespace pcl_gaml {
namespace registration {

/// The object points of one segmented instance and, for each of the 9 keypoints, the
/// predicted offset `k - p` (camera coordinates, metres). The vote of point p for
/// keypoint k is therefore `p + offset`.
struct KeypointVotes {
  /// N x 3, one object point per row (camera coordinates, metres).
  Eigen::MatrixX3f points;
  /// N x 27: row i, columns 3k..3k+2 hold the offset of point i to keypoint k
  /// (the layout of a network's per-point offset head).
  Eigen::MatrixXf offsets;

  /// Number of voting points.
  int size() const { return static_cast<int>(points.rows()); }

  /// Vote of point `i` for keypoint `k`: points.row(i) + offset(i, k).
  Eigen::Vector3f vote(int i, int k) const {
    return points.row(i).transpose() + offsets.block<1, 3>(i, 3 * k).transpose();
  }

  /// Allocates N points with zero offsets.
  void resize(int n) {
    points.setZero(n, 3);
    offsets.setZero(n, 3 * kNumKeypoints);
  }

  /// Throws InvalidInput (naming the field) when empty, when the shapes disagree
  /// or when any point/offset is NaN or infinite.
  void validate() const;
};

}  // namespace registration
}  // namespace pcl_gaml
