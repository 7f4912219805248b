#pragma once
/// \file pose_symmetry.h
/// Poses equal up to an object's symmetry. For a symmetry S of the object (a rigid transform
/// of object coordinates that maps its surface onto itself, ObjectSymmetry::expand()), the
/// poses P and P * S put the same surface in the same place: no measurement can tell them
/// apart. DensePoseSearch::setSymmetries() uses these to merge such starts and to compare the
/// voted keypoints with the best equivalent.
///
///   const auto syms = object.symmetry.expand(36);
///   std::vector<size_t> keep = distinctUpToSymmetry(starts, syms, centre, 5.0, 0.05 * diameter);
///   int s = nearestEquivalent(answer, keypoint_pose, syms);   // answer * syms[s] is nearest
#include <Eigen/Geometry>
#include <vector>

#include "pcl_gaml/pose.h"

namespace pcl_gaml {
namespace registration {

/// Indices (ascending) of the `poses` to keep: pose j is dropped when some kept pose i < j,
/// composed with a symmetry S, is within `max_angle_deg` of it in rotation and within
/// `max_distance` (metres; <= 0: not checked) of it at the object point `centre`:
/// angle(R_i S_R, R_j) <= max_angle and |P_i S centre - P_j centre| <= max_distance. Pose 0 is
/// always kept; with no symmetry every pose is. Cost: poses^2 x symmetries / 2 quaternion
/// products at worst (about 2 ms for 168 poses and 72 symmetries).
std::vector<size_t> distinctUpToSymmetry(const std::vector<Pose>& poses, const std::vector<Eigen::Isometry3d>& symmetries,
                                         const Eigen::Vector3d& centre, double max_angle_deg, double max_distance);

/// The symmetry S (index into `symmetries`; -1 = the identity) for which pose * S is nearest
/// `target` in rotation angle (ties go to the identity, then the lowest index).
int nearestEquivalent(const Pose& pose, const Pose& target, const std::vector<Eigen::Isometry3d>& symmetries);

/// The principal frame `axes` (columns, right-handed) with each axis that lies within
/// `max_angle_deg` of a symmetry's rotation axis replaced by that axis, then made orthonormal
/// again (snapped axes first) and right-handed. Principal axes of surface samples are a few
/// degrees off the true ones; turns of the snapped frame are then exactly the symmetries'
/// turns, so distinctUpToSymmetry can merge them.
Eigen::Matrix3d symmetryAlignedAxes(const Eigen::Matrix3d& axes, const std::vector<Eigen::Isometry3d>& symmetries,
                                    double max_angle_deg = 20.0);

/// True when every transform is rigid (finite, rotation orthonormal to 1e-4 with det +1).
bool allRigid(const std::vector<Eigen::Isometry3d>& transforms, size_t* first_bad = nullptr);

}  // namespace registration
}  // namespace pcl_gaml
