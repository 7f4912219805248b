#include "batch_clouds.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <regex>

#include <pcl/common/io.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/io/pcd_io.h>

#include "pcl_gaml/error.h"
#include "pcl_gaml/filters/rgbd_to_cloud.h"
#include "pcl_gaml/io/atomic_file.h"

namespace gaml_examples {

namespace fs = std::filesystem;
using pcl_gaml::filters::SeedCloud;

namespace {
template <typename Cloud>
void savePcd(const std::string& path, const Cloud& cloud) {
  pcl_gaml::io::writeAtomically(path, [&](const std::string& tmp) {
    if (pcl::io::savePCDFileBinary(tmp, cloud) < 0) throw pcl_gaml::IoError(path, "cannot write PCD");
  });
}

bool hasField(const pcl::PCLPointCloud2& blob, const std::string& name) {
  return std::any_of(blob.fields.begin(), blob.fields.end(), [&](const auto& f) { return f.name == name; });
}

// Normals of an organized XYZRGB cloud, the same estimator settings as RgbdToCloud's defaults.
void estimateNormals(const pcl::PointCloud<pcl::PointXYZRGB>::ConstPtr& rgb, SeedCloud& out) {
  pcl::PointCloud<pcl::Normal> normals;
  pcl::IntegralImageNormalEstimation<pcl::PointXYZRGB, pcl::Normal> ne;
  ne.setNormalEstimationMethod(ne.AVERAGE_3D_GRADIENT);
  ne.setMaxDepthChangeFactor(0.02f);
  ne.setNormalSmoothingSize(5.0f);
  ne.setInputCloud(rgb);
  ne.compute(normals);
  pcl::concatenateFields(*rgb, normals, out);
}
}  // namespace

std::vector<std::string> makeDemoFolder(const pcl_gaml::io::PoseDataset& dataset, const std::string& dir,
                                        int max_images) {
  std::vector<pcl_gaml::io::ImageKey> keys = dataset.images();
  if (max_images > 0 && static_cast<int>(keys.size()) > max_images) keys.resize(static_cast<size_t>(max_images));
  fs::create_directories(dir);
  pcl_gaml::filters::RgbdToCloud to_cloud;
  std::vector<std::string> written;
  for (const auto& key : keys) {
    const pcl_gaml::RgbdFrame frame = dataset.loadFrame(key);
    SeedCloud cloud;
    to_cloud.setInputFrame(frame);
    to_cloud.compute(cloud);
    char name[32];
    std::snprintf(name, sizeof(name), "%06d_%06d.pcd", key.scene_id, key.im_id);
    const std::string path = (fs::path(dir) / name).string();
    if (written.size() % 2 == 0) {
      savePcd(path, cloud);
    } else {
      pcl::PointCloud<pcl::PointXYZRGB> rgb;
      pcl::copyPointCloud(cloud, rgb);
      savePcd(path, rgb);
    }
    written.push_back(path);
  }
  return written;
}

SeedCloud::Ptr loadOrganizedCloud(const std::string& path) {
  // PCL 1.13's reader crashes on a file without a FIELDS line (e.g. a truncated download),
  // so the header is checked first.
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  if (reader.readHeader(path, blob) < 0 || blob.fields.empty())
    throw pcl_gaml::IoError(path, "cannot read PCD (no valid header)");
  if (blob.width * blob.height == 0) throw pcl_gaml::InvalidInput(path + ": the cloud is empty");
  if (reader.read(path, blob) < 0) throw pcl_gaml::IoError(path, "cannot read PCD");
  SeedCloud::Ptr cloud(new SeedCloud);
  if (hasField(blob, "normal_x")) {
    pcl::fromPCLPointCloud2(blob, *cloud);
  } else {
    pcl::PointCloud<pcl::PointXYZRGB>::Ptr rgb(new pcl::PointCloud<pcl::PointXYZRGB>);
    pcl::fromPCLPointCloud2(blob, *rgb);
    if (rgb->isOrganized() && !rgb->empty()) estimateNormals(rgb, *cloud);
    else pcl::copyPointCloud(*rgb, *cloud);
  }
  if (cloud->empty()) throw pcl_gaml::InvalidInput(path + ": the cloud is empty");
  if (!cloud->isOrganized())
    throw pcl_gaml::InvalidInput(path + ": the cloud is not organized (height 1, " + std::to_string(cloud->size()) +
                                 " points); GAML needs one point per pixel");
  if (pcl_gaml::filters::countFinitePoints(*cloud) == 0)
    throw pcl_gaml::InvalidInput(path + ": no finite point (all NaN)");
  // The seed features need a normal on every finite point: give the viewing direction where
  // the estimator had no neighbourhood (borders, depth jumps), as RgbdToCloud does.
  for (auto& p : cloud->points)
    if (pcl::isFinite(p) && !std::isfinite(p.normal_x)) {
      const Eigen::Vector3f n = -p.getVector3fMap().normalized();
      p.normal_x = n.x();
      p.normal_y = n.y();
      p.normal_z = n.z();
    }
  return cloud;
}

bool parseImageName(const std::string& path, int& scene_id, int& im_id) {
  static const std::regex pattern(R"((\d+)_(\d+)\.pcd)");
  std::smatch m;
  const std::string name = fs::path(path).filename().string();
  if (!std::regex_match(name, m, pattern)) return false;
  scene_id = std::stoi(m[1]);
  im_id = std::stoi(m[2]);
  return true;
}

BatchReport runBatch(const std::string& dir, pcl_gaml::GamlPoseEstimation& estimator, int obj_id, std::ostream* log) {
  if (!fs::is_directory(dir)) throw pcl_gaml::IoError(dir, "no such folder");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".pcd") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw pcl_gaml::InvalidInput(dir + ": no .pcd file");

  BatchReport report;
  for (size_t i = 0; i < files.size(); ++i) {
    ++report.files;
    int scene = 0, im = static_cast<int>(i);
    parseImageName(files[i], scene, im);
    try {
      const auto start = std::chrono::steady_clock::now();
      estimator.setInputCloud(loadOrganizedCloud(files[i]));
      const pcl_gaml::GamlPoseResult r = estimator.estimate();
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (!r.found) {
        ++report.not_found;
        if (log) *log << files[i] << ": object " << obj_id << " not found (" << r.reason << ")\n";
        continue;
      }
      report.results.push_back({scene, im, obj_id, r.confidence, r.pose, seconds});
      if (log) *log << files[i] << ": found, confidence " << r.confidence << "\n";
    } catch (const pcl_gaml::Error& e) {
      // The messages of loadOrganizedCloud already start with the file; the pipeline's do not.
      const std::string what = e.what();
      report.failures.push_back(what.rfind(files[i], 0) == 0 ? what : files[i] + ": " + what);
      if (log) *log << report.failures.back() << "\n";
    }
  }
  return report;
}

}  // namespace gaml_examples
