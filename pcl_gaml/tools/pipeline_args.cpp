#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "pipeline_args.h"

#include "pcl_gaml/error.h"
#include "pcl_gaml/io/image.h"

namespace gaml_cli {

std::string defaultModelPath() { return shippedModelPath("gaml_pbr_gnn.model"); }

std::string defaultCameraFrameModelPath() { return shippedModelPath("gaml_pbr_gnn_frames.model"); }

std::string shippedModelPath(const std::string& file) {
  namespace fs = std::filesystem;
  const std::string name = "models/" + file;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  // Build tree: <src>/build/pcl_gaml/tools/gaml -> <src>/share; install: <prefix>/bin/gaml.
  for (fs::path dir = exe.parent_path(); !dir.empty() && dir != dir.root_path(); dir = dir.parent_path()) {
    if (fs::exists(dir / "share" / name)) return (dir / "share" / name).string();
    if (fs::exists(dir / "share/pcl_gaml" / name)) return (dir / "share/pcl_gaml" / name).string();
  }
#ifdef GAML_SOURCE_DIR
  if (fs::exists(fs::path(GAML_SOURCE_DIR) / "share" / name)) return (fs::path(GAML_SOURCE_DIR) / "share" / name).string();
#endif
  return "share/" + name;  // relative: the error message will name it
}

pcl_gaml::CameraIntrinsics cameraFromK(const std::string& command, const std::string& k_text, double depth_scale,
                                       const cv::Mat& rgb, const std::string& rgb_path) {
  std::vector<double> k;
  std::string item;
  std::stringstream list(k_text);
  while (std::getline(list, item, ',')) {
    try {
      size_t used = 0;
      k.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw UsageError("gaml " + command + ": --K: '" + item + "' is not a number");
    }
  }
  if (k.size() != 4) throw UsageError("gaml " + command + ": --K needs fx,fy,cx,cy");
  // Intrinsics of another resolution (a 640x480 calibration on a 320x240 image or the
  // reverse) put the principal point far from the image centre: every point would be wrong.
  // Real cameras have it within a few percent of the centre.
  if (!(k[0] > 0 && k[1] > 0) || std::abs(k[2] - 0.5 * rgb.cols) > 0.2 * rgb.cols ||
      std::abs(k[3] - 0.5 * rgb.rows) > 0.2 * rgb.rows)
    throw pcl_gaml::InvalidInput("--K " + k_text + ": focal lengths must be positive and the principal point "
                                 "within 20% of the centre of the " + std::to_string(rgb.cols) + "x" +
                                 std::to_string(rgb.rows) + " image " + rgb_path + " (intrinsics of another resolution?)");
  if (!(depth_scale > 0) || !std::isfinite(depth_scale))
    throw UsageError("gaml " + command + ": --depth-scale must be a positive number of mm");
  return pcl_gaml::CameraIntrinsics::fromFocal(k[0], k[1], k[2], k[3], rgb.cols, rgb.rows, depth_scale);
}

pcl_gaml::RgbdFrame loadFramePair(const std::string& command, const std::string& rgb, const std::string& depth,
                                  const std::string& k, double depth_scale) {
  pcl_gaml::RgbdFrame frame;
  frame.rgb = pcl_gaml::io::readColor(rgb);
  frame.camera = cameraFromK(command, k, depth_scale, frame.rgb, rgb);
  frame.depth = pcl_gaml::io::readDepth(depth, frame.camera.depth_scale);
  frame.source = depth;
  if (frame.depth.size() != frame.rgb.size())
    throw pcl_gaml::InvalidInput(depth + ": depth is " + std::to_string(frame.depth.cols) + "x" +
                                 std::to_string(frame.depth.rows) + " but " + rgb + " is " +
                                 std::to_string(frame.rgb.cols) + "x" + std::to_string(frame.rgb.rows));
  return frame;
}

}  // namespace gaml_cli
