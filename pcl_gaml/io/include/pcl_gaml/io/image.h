#pragma once
/// \file image.h
/// PNG/JPEG images in the library's conventions, with errors that name the file.
#include <opencv2/core.hpp>
#include <string>

namespace pcl_gaml::io {

/// 8-bit colour image, BGR. Grey images are expanded to 3 channels.
cv::Mat readColor(const std::string& path);
/// 16-bit depth PNG to CV_32FC1 metres: raw * depth_scale_mm / 1000.
cv::Mat readDepth(const std::string& path, double depth_scale_mm);
/// 8-bit mask, non-zero = inside.
cv::Mat readMask(const std::string& path);
/// Writes any image OpenCV can encode, atomically; the extension chooses the format.
void writeImage(const std::string& path, const cv::Mat& image);
/// CV_32FC1 metres to a 16-bit PNG in units of depth_scale_mm (BOP's convention).
void writeDepth(const std::string& path, const cv::Mat& depth_m, double depth_scale_mm);

}  // namespace pcl_gaml::io
