#include "pcl_gaml/pipeline/surface_regions.h"

#include <pcl/console/print.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <climits>
#include <cmath>

#include "pcl_gaml/error.h"

namespace pcl_gaml {

namespace {
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

/// PCL's plane model reports every collinear sample RANSAC draws as an error on stderr; on a
/// strided pixel grid (whose rows are lines) that is routine, not a failure.
class QuietPcl {
 public:
  QuietPcl() : level_(pcl::console::getVerbosityLevel()) { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }
  ~QuietPcl() { pcl::console::setVerbosityLevel(level_); }
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL level_;
};

struct Cluster {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double colour_share = 0;
  int points = 0;
  cv::Rect2d box;  ///< its pixels' bounding box, a sample spacing wider each side
};
}  // namespace

std::vector<ObjectRegion> findSurfaceRegions(
    const filters::SeedCloud& cloud, const CameraIntrinsics& camera, double diameter,
    const std::function<bool(const filters::SeedPoint&)>& has_object_colour,
    const SurfaceRegionConfig& config) {
  if (!(diameter > 0)) throw InvalidInput("findSurfaceRegions: the object's diameter must be positive");
  if (!camera.valid()) throw InvalidInput("findSurfaceRegions: invalid camera");
  if (!cloud.isOrganized()) throw InvalidInput("findSurfaceRegions: the cloud must be organized");
  const int stride = std::max(1, config.pixel_stride);
  // The sampled points, and for each the pixel it came from.
  Cloud::Ptr points(new Cloud);
  std::vector<cv::Point> pixel;
  for (std::uint32_t v = 0; v < cloud.height; v += stride)
    for (std::uint32_t u = 0; u < cloud.width; u += stride) {
      const filters::SeedPoint& p = cloud(u, v);
      if (!std::isfinite(p.z) || !(p.z > 0)) continue;
      points->push_back(pcl::PointXYZ(p.x, p.y, p.z));
      pixel.emplace_back(static_cast<int>(u), static_cast<int>(v));
    }
  if (points->size() < static_cast<size_t>(std::max(3, config.min_points))) return {};
  // The dominant planes out, largest first.
  std::vector<int> left(points->size());
  for (size_t i = 0; i < left.size(); ++i) left[i] = static_cast<int>(i);
  const QuietPcl quiet;
  for (int k = 0; k < config.max_planes && left.size() >= 3; ++k) {
    // Deterministic: the model's own generator with its fixed seed (random = false).
    pcl::SampleConsensusModelPlane<pcl::PointXYZ>::Ptr model(
        new pcl::SampleConsensusModelPlane<pcl::PointXYZ>(points, left, false));
    pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, config.plane_fit_distance);
    ransac.setMaxIterations(config.ransac_iterations);
    if (!ransac.computeModel()) break;
    pcl::Indices inliers;
    ransac.getInliers(inliers);
    if (inliers.size() < config.min_plane_share * static_cast<double>(points->size())) break;
    Eigen::VectorXf plane;
    model->optimizeModelCoefficients(inliers, ransac.model_coefficients_, plane);
    const Eigen::Vector3f n = plane.head<3>();
    const float norm = n.norm();
    if (!(norm > 0)) break;
    std::vector<int> rest;
    for (int i : left) {
      const pcl::PointXYZ& p = (*points)[static_cast<size_t>(i)];
      const double distance = std::abs(n.dot(p.getVector3fMap()) + plane[3]) / norm;
      if (distance > config.off_plane * diameter + config.noise_per_z2 * p.z * p.z) rest.push_back(i);
    }
    left = std::move(rest);
  }
  if (left.size() < static_cast<size_t>(config.min_points)) return {};
  // What stands off the planes, in clusters.
  std::vector<float> z;
  for (int i : left) z.push_back((*points)[static_cast<size_t>(i)].z);
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  const double spacing = stride * z[z.size() / 2] / (0.5 * (camera.fx() + camera.fy()));
  const auto off_planes = std::make_shared<const pcl::Indices>(left.begin(), left.end());
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(points, off_planes);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> extract;
  extract.setInputCloud(points);
  extract.setIndices(off_planes);
  extract.setSearchMethod(tree);
  extract.setClusterTolerance(std::max(config.cluster_tolerance * diameter, 2.5 * spacing));
  extract.setMinClusterSize(config.min_points);
  std::vector<pcl::PointIndices> groups;
  extract.extract(groups);
  std::vector<Cluster> clusters;
  for (const pcl::PointIndices& g : groups) {
    Cluster c;
    for (int i : g.indices) c.mean += (*points)[static_cast<size_t>(i)].getVector3fMap().cast<double>();
    c.points = static_cast<int>(g.indices.size());
    c.mean /= c.points;
    double radius = 0;
    int coloured = 0;
    int u0 = INT_MAX, v0 = INT_MAX, u1 = INT_MIN, v1 = INT_MIN;
    for (int i : g.indices) {
      const cv::Point& px = pixel[static_cast<size_t>(i)];
      u0 = std::min(u0, px.x), v0 = std::min(v0, px.y), u1 = std::max(u1, px.x), v1 = std::max(v1, px.y);
      radius = std::max(radius,
                        ((*points)[static_cast<size_t>(i)].getVector3fMap().cast<double>() - c.mean).norm());
      coloured += has_object_colour && has_object_colour(cloud(px.x, px.y));
    }
    if (radius < config.min_extent * diameter || radius > config.max_extent * diameter) continue;
    c.box =
        cv::Rect2d(u0 - stride - 0.5, v0 - stride - 0.5, u1 - u0 + 2 * stride + 1, v1 - v0 + 2 * stride + 1);
    c.colour_share = has_object_colour ? static_cast<double>(coloured) / c.points : 0.0;
    clusters.push_back(c);
  }
  std::stable_sort(clusters.begin(), clusters.end(), [](const Cluster& a, const Cluster& b) {
    return a.colour_share != b.colour_share ? a.colour_share > b.colour_share : a.points > b.points;
  });
  ObjectRegionConfig rc;
  rc.centre_depth_offset = config.centre_depth_offset;
  std::vector<ObjectRegion> out;
  for (const Cluster& c : clusters) {
    if (static_cast<int>(out.size()) >= config.max_regions) break;
    ObjectRegion r = regionBehindSurface(c.mean, camera, diameter, rc);
    r.support = c.points;
    r.box = c.box;
    out.push_back(r);
  }
  return out;
}

}  // namespace pcl_gaml
