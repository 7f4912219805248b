#include "pcl_gaml/pipeline/object_regions.h"

#include <algorithm>
#include <cmath>

#include "pcl_gaml/error.h"

namespace pcl_gaml {

ObjectRegion regionBehindSurface(const Eigen::Vector3d& surface_mean, const CameraIntrinsics& camera,
                                 double diameter, const ObjectRegionConfig& config) {
  ObjectRegion r;
  // Behind the visible surface, along the line of sight.
  r.centre = surface_mean + config.centre_depth_offset * diameter * surface_mean.normalized();
  const Eigen::Vector2d uv = camera.project(r.centre);
  r.u = uv.x();
  r.v = uv.y();
  r.projected_diameter = 0.5 * (camera.fx() + camera.fy()) * diameter / r.centre.z();
  return r;
}

std::vector<ObjectRegion> findObjectRegions(const std::vector<Eigen::Vector3f>& points, const CameraIntrinsics& camera,
                                            double diameter, const ObjectRegionConfig& config) {
  if (!(diameter > 0)) throw InvalidInput("findObjectRegions: the object's diameter must be positive");
  if (!camera.valid()) throw InvalidInput("findObjectRegions: invalid camera");
  const double r2 = std::pow(config.radius * diameter, 2), d2 = diameter * diameter;
  std::vector<bool> taken(points.size(), false);
  for (size_t i = 0; i < points.size(); ++i) taken[i] = !points[i].allFinite() || !(points[i].z() > 0);
  std::vector<ObjectRegion> out;
  // Peaks are looked for among at most ~256 seeds (a fixed stride), counted against all.
  const size_t stride = std::max<size_t>(1, points.size() / 256);
  while (static_cast<int>(out.size()) < config.max_regions) {
    int best = -1, best_count = 0;
    for (size_t i = 0; i < points.size(); i += stride) {
      if (taken[i]) continue;
      int count = 0;
      for (size_t j = 0; j < points.size(); ++j) count += !taken[j] && (points[i] - points[j]).squaredNorm() <= r2;
      if (count > best_count) best = static_cast<int>(i), best_count = count;
    }
    if (best < 0 || best_count < config.min_support) break;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (size_t j = 0; j < points.size(); ++j)
      if (!taken[j] && (points[best] - points[j]).squaredNorm() <= r2) mean += points[j].cast<double>();
    mean /= best_count;
    ObjectRegion region = regionBehindSurface(mean, camera, diameter, config);
    region.support = best_count;
    for (size_t j = 0; j < points.size(); ++j)
      if (!taken[j] && (points[j].cast<double>() - mean).squaredNorm() <= d2) taken[j] = true;
    out.push_back(region);
  }
  return out;
}

ObjectRegion regionOfBox(const cv::Rect& box, const cv::Mat& depth, const CameraIntrinsics& camera, double diameter,
                         const ObjectRegionConfig& config) {
  if (!(diameter > 0)) throw InvalidInput("regionOfBox: the object's diameter must be positive");
  if (depth.type() != CV_32FC1) throw InvalidInput("regionOfBox: depth must be CV_32FC1");
  const std::string where = "region " + std::to_string(box.x) + "," + std::to_string(box.y) + "," +
                            std::to_string(box.width) + "," + std::to_string(box.height);
  if (box.width <= 0 || box.height <= 0) throw InvalidInput(where + " is empty");
  if (box.x < 0 || box.y < 0 || box.x + box.width > depth.cols || box.y + box.height > depth.rows)
    throw InvalidInput(where + " is not inside the " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
                       " frame");
  const cv::Rect core(box.x + box.width / 4, box.y + box.height / 4, std::max(1, box.width / 2),
                      std::max(1, box.height / 2));
  std::vector<float> z;
  for (const cv::Rect& r : {core, box}) {
    for (int v = r.y; v < r.y + r.height; ++v)
      for (int u = r.x; u < r.x + r.width; ++u)
        if (depth.at<float>(v, u) > 0.f) z.push_back(depth.at<float>(v, u));
    if (!z.empty()) break;
  }
  if (z.empty()) throw InvalidInput(where + " holds no depth");
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  const double cu = box.x + 0.5 * (box.width - 1), cv = box.y + 0.5 * (box.height - 1);
  ObjectRegion region = regionBehindSurface(camera.backproject(cu, cv, z[z.size() / 2]), camera, diameter, config);
  // The box says where the object is; keep its centre pixel.
  region.u = cu;
  region.v = cv;
  region.support = static_cast<int>(z.size());
  return region;
}

ObjectRegion regionOfCentre(const Eigen::Vector3d& centre, const CameraIntrinsics& camera, double diameter) {
  if (!(centre.z() > 0) || !centre.allFinite())
    throw InvalidInput("regionOfCentre: the object's centre is not in front of the camera (z " +
                       std::to_string(centre.z()) + ")");
  ObjectRegion region;
  region.centre = centre;
  const Eigen::Vector2d uv = camera.project(centre);
  region.u = uv.x();
  region.v = uv.y();
  region.projected_diameter = 0.5 * (camera.fx() + camera.fy()) * diameter / centre.z();
  return region;
}

double regionRank(double score, int support, int most_support, double support_weight) {
  if (most_support < 1 || support > most_support)
    throw InvalidInput("regionRank: the largest support (" + std::to_string(most_support) +
                       ") must be at least 1 and at least the region's (" + std::to_string(support) + ")");
  return score + support_weight * support / most_support;
}

double zoomWindow(const ObjectRegion& region, const ViewScaleConfig& scale) {
  return region.projected_diameter / scale.fill;
}

bool atTrainingScale(int width, int height, const ViewScaleConfig& scale) {
  return !scale.enabled || std::max(width, height) <= scale.max_frame * scale.size;
}

}  // namespace pcl_gaml
