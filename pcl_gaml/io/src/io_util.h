#pragma once
// Private helpers shared by the io sources (not installed).
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>

#include "pcl_gaml/camera.h"

namespace pcl_gaml::io::detail {

/// Zero-padded decimal, e.g. padded(3, 6) == "000003".
std::string padded(int value, int width);

/// Parses a whole string as a decimal integer; false when it is not one.
bool parseInt(const std::string& text, int& out);

/// True for a proper rotation up to the ~8 digits datasets store (|R^T R - I| <= 1e-3, det > 0).
bool isRotation(const Eigen::Matrix3d& R);

/// Throws FormatError naming `path` when `image` is not camera.width x camera.height.
void checkImageSize(const cv::Mat& image, const CameraIntrinsics& camera, const std::string& path);

}  // namespace pcl_gaml::io::detail
