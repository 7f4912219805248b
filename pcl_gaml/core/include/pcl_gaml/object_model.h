#pragma once
/// \file object_model.h
/// An object: its mesh in metres, diameter, box, 9 keypoints and symmetry.
#include <array>
#include <string>

#include "pcl_gaml/mesh.h"

namespace pcl_gaml {

/// Number of keypoints per object: 8 farthest-point samples plus the box centre.
constexpr int kNumKeypoints = 9;
/// Index of the centre keypoint in ObjectModel::keypoints.
constexpr int kCenterKeypoint = 8;

using Keypoints = std::array<Eigen::Vector3f, kNumKeypoints>;

struct ObjectModel {
  int id = 0;
  std::string name;
  /// Category name (e.g. "mug"); empty when unknown.
  std::string category;
  TriangleMesh mesh;  ///< metres, object coordinates
  double diameter = 0.0;  ///< metres
  Eigen::AlignedBox3f bbox;
  /// 8 FPS keypoints on the surface, then the box centre (object coordinates, metres).
  Keypoints keypoints{};
  bool symmetric = false;

  /// Fills diameter, bbox and (when `compute_keypoints`) the keypoints from the mesh.
  void updateFromMesh(bool compute_keypoints, unsigned seed = 0);
};

}  // namespace pcl_gaml
