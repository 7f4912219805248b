#pragma once
/// \file camera.h
/// Pinhole camera intrinsics, as in BOP's scene_camera.json.
#include <Eigen/Core>

namespace pcl_gaml {

/// Pinhole intrinsics. Pixel (u, v) is column u, row v; the camera looks down +z.
///
///   CameraIntrinsics cam = CameraIntrinsics::fromFocal(375, 375, 120, 120, 240, 240);
///   Eigen::Vector2d uv = cam.project({0.0, 0.0, 1.0});   // (120, 120)
struct CameraIntrinsics {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  int width = 0;
  int height = 0;
  /// Raw depth unit in millimetres (BOP's depth_scale): depth_mm = raw * depth_scale.
  double depth_scale = 1.0;

  static CameraIntrinsics fromFocal(double fx, double fy, double cx, double cy, int width,
                                    int height, double depth_scale = 1.0) {
    CameraIntrinsics c;
    c.K << fx, 0, cx, 0, fy, cy, 0, 0, 1;
    c.width = width;
    c.height = height;
    c.depth_scale = depth_scale;
    return c;
  }
  /// The paper's MCMS camera: 240x240, fx = fy = 375, cx = cy = 120.
  static CameraIntrinsics mcmsDefault() { return fromFocal(375, 375, 120, 120, 240, 240); }
  /// LineMOD's camera: 640x480, depth in mm.
  static CameraIntrinsics linemod() {
    return fromFocal(572.4114, 573.57043, 325.2611, 242.04899, 640, 480);
  }

  double fx() const { return K(0, 0); }
  double fy() const { return K(1, 1); }
  double cx() const { return K(0, 2); }
  double cy() const { return K(1, 2); }

  /// Camera-frame point to pixel coordinates (no bounds check).
  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    return {fx() * p.x() / p.z() + cx(), fy() * p.y() / p.z() + cy()};
  }
  /// Pixel (u, v) at z-depth z (metres) to a camera-frame point.
  Eigen::Vector3d backproject(double u, double v, double z) const {
    return {(u - cx()) * z / fx(), (v - cy()) * z / fy(), z};
  }
  bool valid() const { return width > 0 && height > 0 && fx() > 0 && fy() > 0; }
};

}  // namespace pcl_gaml
