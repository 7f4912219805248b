#include "pcl_gaml/io/image.h"

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "pcl_gaml/error.h"
#include "pcl_gaml/io/atomic_file.h"

namespace pcl_gaml::io {

namespace {

std::string describe(const cv::Mat& m) {
  static const char* depths[] = {"8-bit",      "8-bit signed", "16-bit",       "16-bit signed",
                                 "32-bit int", "32-bit float", "64-bit float", "16-bit float"};
  return std::string(depths[m.depth()]) + " " + std::to_string(m.channels()) + "-channel";
}

/// Decodes `path` as stored (any depth, any channel count).
cv::Mat readRaw(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw IoError(path, "image file not found");
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw FormatError(path, "image", std::string("cannot decode: ") + e.what());
  }
  if (image.empty()) throw FormatError(path, "image", "cannot decode (corrupt or unsupported image)");
  return image;
}

}  // namespace

cv::Mat readColor(const std::string& path) {
  cv::Mat image = readRaw(path);
  if (image.depth() == CV_16U) {
    image.convertTo(image, CV_8U, 1.0 / 257.0);
  } else if (image.depth() != CV_8U) {
    throw FormatError(path, "image", "expected an 8-bit colour image, got " + describe(image));
  }
  cv::Mat bgr;
  switch (image.channels()) {
    case 1:
      cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
      break;
    case 3:
      bgr = image;
      break;
    case 4:
      cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
      break;
    default:
      throw FormatError(path, "image", "expected 1, 3 or 4 channels, got " + describe(image));
  }
  return bgr;
}

cv::Mat readDepth(const std::string& path, double depth_scale_mm) {
  if (!(depth_scale_mm > 0.0) || !std::isfinite(depth_scale_mm))
    throw InvalidInput(path + ": depth scale must be positive, got " + std::to_string(depth_scale_mm));
  const cv::Mat raw = readRaw(path);
  if (raw.type() != CV_16UC1)
    throw FormatError(path, "depth", "expected a 16-bit single-channel depth image, got " + describe(raw));
  cv::Mat metres;
  raw.convertTo(metres, CV_32F, depth_scale_mm / 1000.0);
  return metres;
}

cv::Mat readMask(const std::string& path) {
  const cv::Mat raw = readRaw(path);
  cv::Mat any = raw;
  if (raw.channels() > 1) {
    // A colour mask (Linemod_preprocessed stores 3-channel ones): inside where any channel is set.
    std::vector<cv::Mat> planes;
    cv::split(raw, planes);
    any = planes[0] != 0;
    for (size_t i = 1; i < planes.size(); ++i) any |= planes[i] != 0;
  }
  cv::Mat mask = any != 0;  // CV_8UC1, 0 or 255
  return mask;
}

void writeImage(const std::string& path, const cv::Mat& image) {
  if (image.empty()) throw InvalidInput(path + ": cannot write an empty image");
  writeAtomically(path, [&](const std::string& tmp) {
    bool ok = false;
    try {
      ok = cv::imwrite(tmp, image);
    } catch (const cv::Exception& e) {
      throw IoError(path, std::string("cannot encode image: ") + e.what());
    }
    if (!ok) throw IoError(path, "cannot write image (unsupported extension or type?)");
  });
}

void writeDepth(const std::string& path, const cv::Mat& depth_m, double depth_scale_mm) {
  if (!(depth_scale_mm > 0.0) || !std::isfinite(depth_scale_mm))
    throw InvalidInput(path + ": depth scale must be positive, got " + std::to_string(depth_scale_mm));
  if (depth_m.empty() || depth_m.type() != CV_32FC1)
    throw InvalidInput(path + ": depth to write must be a non-empty CV_32FC1 image in metres");
  cv::Mat raw(depth_m.size(), CV_16UC1);
  const double to_units = 1000.0 / depth_scale_mm;
  for (int r = 0; r < depth_m.rows; ++r) {
    const float* in = depth_m.ptr<float>(r);
    uint16_t* out = raw.ptr<uint16_t>(r);
    for (int c = 0; c < depth_m.cols; ++c) {
      const double d = in[c];
      if (!std::isfinite(d) || d < 0.0)
        throw InvalidInput(path + ": depth at pixel (" + std::to_string(c) + ", " + std::to_string(r) +
                           ") is " + std::to_string(d) + "; use 0 for missing depth");
      const double units = std::round(d * to_units);
      if (units > 65535.0)
        throw InvalidInput(path + ": depth " + std::to_string(d) + " m at pixel (" + std::to_string(c) +
                           ", " + std::to_string(r) + ") overflows 16 bits at depth_scale " +
                           std::to_string(depth_scale_mm) + " mm (max " + std::to_string(65535.0 / to_units) +
                           " m)");
      out[c] = static_cast<uint16_t>(units);
    }
  }
  writeImage(path, raw);
}

}  // namespace pcl_gaml::io
