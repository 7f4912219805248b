#pragma once
// Analytic RGB-D fixtures: depth rendered exactly by ray casting a plane or a sphere.
#include <cmath>

#include <opencv2/core.hpp>

#include "pcl_gaml/rgbd_frame.h"

namespace pcl_gaml::test {

/// A fronto-parallel plane at depth z, rgb filled with one BGR colour.
inline RgbdFrame planeFrame(const CameraIntrinsics& cam, float z,
                            cv::Vec3b bgr = cv::Vec3b(10, 20, 30)) {
  RgbdFrame f;
  f.camera = cam;
  f.rgb = cv::Mat(cam.height, cam.width, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2]));
  f.depth = cv::Mat(cam.height, cam.width, CV_32FC1, cv::Scalar(z));
  f.source = "plane";
  return f;
}

/// A sphere of radius r centred at c (camera frame) on an empty (depth 0) background.
/// The ray through pixel (u, v) is s * d with d = ((u-cx)/fx, (v-cy)/fy, 1), so the
/// z-depth of the first hit is the smaller root s of |s d - c|^2 = r^2.
inline RgbdFrame sphereFrame(const CameraIntrinsics& cam, const Eigen::Vector3d& c, double r) {
  RgbdFrame f;
  f.camera = cam;
  f.rgb = cv::Mat(cam.height, cam.width, CV_8UC3, cv::Scalar(0, 128, 255));
  f.depth = cv::Mat(cam.height, cam.width, CV_32FC1, cv::Scalar(0.f));
  f.source = "sphere";
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d d((u - cam.cx()) / cam.fx(), (v - cam.cy()) / cam.fy(), 1.0);
      const double a = d.squaredNorm(), b = -2.0 * d.dot(c), k = c.squaredNorm() - r * r;
      const double disc = b * b - 4 * a * k;
      if (disc < 0) continue;
      f.depth.at<float>(v, u) = static_cast<float>((-b - std::sqrt(disc)) / (2 * a));
    }
  return f;
}

inline double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = a.normalized().dot(b.normalized());
  return std::acos(std::max(-1.0, std::min(1.0, c))) * 180.0 / EIGEN_PI;
}

}  // namespace pcl_gaml::test
