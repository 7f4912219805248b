#pragma once
/// \file rgbd_frame.h
/// One RGB-D image with its camera.
#include <opencv2/core.hpp>
#include <string>

#include "pcl_gaml/camera.h"

namespace pcl_gaml {

/// An RGB-D frame. Conventions, fixed across the library:
///  - `rgb` is CV_8UC3 in OpenCV's BGR channel order (what cv::imread gives);
///  - `depth` is CV_32FC1 z-depth in metres, 0 where the sensor gave nothing;
///  - both are camera.height x camera.width.
struct RgbdFrame {
  cv::Mat rgb;
  cv::Mat depth;
  CameraIntrinsics camera;
  /// Where the frame came from (file or "scene/image"), used in error messages.
  std::string source;

  /// Throws InvalidInput (naming `source`) when the images are missing, of the wrong type
  /// or size, when depth holds NaN, infinite or negative values, or has no valid pixel.
  void validate() const;
  /// Number of pixels with depth > 0.
  int validDepthCount() const;
};

}  // namespace pcl_gaml
