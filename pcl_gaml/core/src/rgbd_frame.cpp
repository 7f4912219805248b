#include "pcl_gaml/rgbd_frame.h"

#include <cmath>

#include "pcl_gaml/error.h"

namespace pcl_gaml {

namespace {
std::string sizeOf(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}
}  // namespace

void RgbdFrame::validate() const {
  const std::string where = source.empty() ? std::string("frame") : source;
  if (!camera.valid()) throw InvalidInput(where + ": camera intrinsics are not set");
  const std::string expected = std::to_string(camera.width) + "x" + std::to_string(camera.height);
  if (rgb.empty()) throw InvalidInput(where + ": rgb image is empty");
  if (rgb.type() != CV_8UC3) throw InvalidInput(where + ": rgb must be 8-bit 3-channel");
  if (rgb.cols != camera.width || rgb.rows != camera.height)
    throw InvalidInput(where + ": rgb is " + sizeOf(rgb) + ", camera expects " + expected);
  if (depth.empty()) throw InvalidInput(where + ": depth image is empty");
  if (depth.type() != CV_32FC1) throw InvalidInput(where + ": depth must be CV_32FC1 metres");
  if (depth.cols != camera.width || depth.rows != camera.height)
    throw InvalidInput(where + ": depth is " + sizeOf(depth) + ", camera expects " + expected);
  int bad = 0;
  for (int r = 0; r < depth.rows; ++r) {
    const float* row = depth.ptr<float>(r);
    for (int c = 0; c < depth.cols; ++c)
      if (!std::isfinite(row[c]) || row[c] < 0.f) ++bad;
  }
  if (bad > 0)
    throw InvalidInput(where + ": depth has " + std::to_string(bad) +
                       " NaN, infinite or negative pixels (use 0 for missing depth)");
  if (validDepthCount() == 0) throw InvalidInput(where + ": depth has no valid (non-zero) pixel");
}

int RgbdFrame::validDepthCount() const {
  if (depth.empty() || depth.type() != CV_32FC1) return 0;
  int n = 0;
  for (int r = 0; r < depth.rows; ++r) {
    const float* row = depth.ptr<float>(r);
    for (int c = 0; c < depth.cols; ++c) n += (row[c] > 0.f && std::isfinite(row[c]));
  }
  return n;
}

}  // namespace pcl_gaml
