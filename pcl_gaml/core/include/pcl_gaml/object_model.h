#pragma once
/// \file object_model.h
/// An object: its mesh in metres, diameter, box, 9 keypoints and symmetry.
#include <array>
#include <string>
#include <utility>

#include "pcl_gaml/mesh.h"
#include "pcl_gaml/symmetry.h"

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
  /// The object has a symmetry: the LineMOD rule scores it with ADD-S instead of ADD.
  /// setSymmetry() and detectSymmetry() keep it equal to !symmetry.empty(). It may also be
  /// true with `symmetry` empty: known to be symmetric, but not how (set by hand, or a
  /// dataset that flags objects by id).
  bool symmetric = false;
  /// Its symmetries in object coordinates (metres); empty when none (or unknown).
  ObjectSymmetry symmetry;

  /// Fills diameter, bbox and (when `compute_keypoints`) the keypoints from the mesh.
  void updateFromMesh(bool compute_keypoints, unsigned seed = 0);
  /// Sets `symmetry` and `symmetric` = !s.empty().
  void setSymmetry(ObjectSymmetry s) {
    symmetry = std::move(s);
    symmetric = !symmetry.empty();
  }
  /// setSymmetry(detectSymmetries(mesh, diameter, config)); diameter must be set
  /// (updateFromMesh). A few ms for the procedural objects (DESIGN.md).
  ///
  ///   model.updateFromMesh(true);
  ///   model.detectSymmetry();
  ///   if (model.symmetric) std::cout << model.symmetry.describe() << "\n";
  void detectSymmetry(const SymmetryDetectionConfig& config = {});
};

}  // namespace pcl_gaml
