#include "io_util.h"

#include <Eigen/LU>
#include <cerrno>
#include <cstdlib>

#include "pcl_gaml/error.h"

namespace pcl_gaml::io::detail {

std::string padded(int value, int width) {
  std::string digits = std::to_string(value < 0 ? -value : value);
  if (static_cast<int>(digits.size()) < width) digits.insert(0, width - digits.size(), '0');
  return value < 0 ? "-" + digits : digits;
}

bool parseInt(const std::string& text, int& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (errno != 0 || end != text.c_str() + text.size() || v < INT32_MIN || v > INT32_MAX) return false;
  out = static_cast<int>(v);
  return true;
}

bool isRotation(const Eigen::Matrix3d& R) {
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= 1e-3 &&
         R.determinant() > 0.0;
}

void checkImageSize(const cv::Mat& image, const CameraIntrinsics& camera, const std::string& path) {
  if (image.cols != camera.width || image.rows != camera.height)
    throw FormatError(path, "size",
                      "image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                          ", the camera expects " + std::to_string(camera.width) + "x" +
                          std::to_string(camera.height));
}

}  // namespace pcl_gaml::io::detail
