#pragma once
/// \file pose.h
/// A rigid transform from object to camera coordinates, x_cam = R x_obj + t (metres).
#include <Eigen/Geometry>

namespace pcl_gaml {

struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();

  Pose() = default;
  Pose(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation)
      : R(rotation), t(translation) {}
  explicit Pose(const Eigen::Isometry3d& iso) : R(iso.linear()), t(iso.translation()) {}

  Eigen::Vector3d operator*(const Eigen::Vector3d& x) const { return R * x + t; }
  Pose operator*(const Pose& o) const { return {R * o.R, R * o.t + t}; }
  Pose inverse() const { return {R.transpose(), -(R.transpose() * t)}; }

  Eigen::Isometry3d isometry() const {
    Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
    iso.linear() = R;
    iso.translation() = t;
    return iso;
  }
  /// 4x4 float matrix, the form PCL's transformPointCloud and registration use.
  Eigen::Matrix4f matrix4f() const { return isometry().matrix().cast<float>(); }
  static Pose fromMatrix(const Eigen::Matrix4d& m) {
    return {m.topLeftCorner<3, 3>(), m.topRightCorner<3, 1>()};
  }

  /// Rotation angle (radians) and translation distance (metres) between two poses.
  static double rotationError(const Pose& a, const Pose& b) {
    return Eigen::AngleAxisd(a.R.transpose() * b.R).angle();
  }
  static double translationError(const Pose& a, const Pose& b) { return (a.t - b.t).norm(); }
};

}  // namespace pcl_gaml
