#include "pcl_gaml/io/image.h"

#include <cmath>
#include <cstdint>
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

/// Larger images are refused before decoding: 8192 x 8192. (OpenCV's own limit, 2^30 pixels,
/// lets a 100-byte PNG that claims 30000 x 30000 allocate 2.7 GB.)
constexpr uint64_t kMaxImagePixels = uint64_t(1) << 26;

/// Width and height a PNG or JPEG header claims; {0, 0} for other formats or no header.
std::pair<uint64_t, uint64_t> headerSize(const std::string& b) {
  const auto byte = [&](size_t i) -> uint64_t { return static_cast<unsigned char>(b[i]); };
  const auto be16 = [&](size_t i) { return byte(i) << 8 | byte(i + 1); };
  const auto be32 = [&](size_t i) { return be16(i) << 16 | be16(i + 2); };
  if (b.size() >= 24 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 && b.compare(12, 4, "IHDR") == 0)
    return {be32(16), be32(20)};
  if (b.size() >= 4 && byte(0) == 0xFF && byte(1) == 0xD8) {  // JPEG: the first SOFn segment
    size_t p = 2;
    while (p + 4 <= b.size() && byte(p) == 0xFF) {
      const uint64_t marker = byte(p + 1);
      if (marker == 0xFF) {  // fill byte
        ++p;
        continue;
      }
      if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC)
        return p + 9 <= b.size() ? std::make_pair(be16(p + 7), be16(p + 5)) : std::make_pair(uint64_t(0), uint64_t(0));
      const uint64_t length = be16(p + 2);
      if (length < 2) break;
      p += 2 + length;
    }
  }
  return {0, 0};
}

/// PNG, JPEG, BMP, PNM or TIFF, by signature. OpenCV would also hand any other file to the
/// decoder whose signature it matches (DICOM, JPEG 2000, OpenEXR, ...), where a hostile one
/// can abort inside the system library (Debian's GDCM asserts): those are refused.
bool decodableFormat(const std::string& b) {
  const auto starts = [&](const char* sig, size_t n) { return b.size() >= n && b.compare(0, n, sig, n) == 0; };
  return starts("\x89PNG", 4) || starts("\xff\xd8\xff", 3) || starts("BM", 2) || starts("II*\0", 4) ||
         starts("MM\0*", 4) || (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6');
}

/// Decodes `path` as stored (any depth, any channel count).
cv::Mat readRaw(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw IoError(path, "image file not found");
  const std::string bytes = readFile(path);
  const auto [w, h] = headerSize(bytes);
  if (bytes.size() > static_cast<size_t>(INT32_MAX)) throw FormatError(path, "image", "file is larger than 2 GB");
  if (w * h > kMaxImagePixels)  // both < 2^32: no overflow
    throw FormatError(path, "image", "the header claims " + std::to_string(w) + "x" + std::to_string(h) +
                                         " pixels, more than the " + std::to_string(kMaxImagePixels) +
                                         " this reader accepts");
  if (!decodableFormat(bytes))
    throw FormatError(path, "image", "not a PNG, JPEG, BMP, PNM or TIFF file (by its first bytes)");
  cv::Mat image;
  try {
    image = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data())),
                         cv::IMREAD_UNCHANGED);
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
