#include "pcl_gaml/registration/gaussian_mean_shift.h"

#include <array>
#include <cmath>
#include <set>
#include <string>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_gaml/error.h"

namespace pcl_gaml {
namespace registration {
namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr toCloud(const std::vector<Eigen::Vector3f>& pts) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->resize(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) (*cloud)[i].getVector3fMap() = pts[i];
  return cloud;
}

pcl::PointXYZ toPoint(const Eigen::Vector3f& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

void GaussianMeanShift::setConfig(const MeanShiftConfig& config) {
  if (!(config.bandwidth > 0.0) || !std::isfinite(config.bandwidth))
    throw InvalidInput("MeanShiftConfig: field 'bandwidth': must be > 0, got " +
                       std::to_string(config.bandwidth));
  if (!(config.support_radius >= 1.0))
    throw InvalidInput("MeanShiftConfig: field 'support_radius': must be >= 1 bandwidth");
  if (config.max_starts < 0)
    throw InvalidInput("MeanShiftConfig: field 'max_starts': must be >= 0 (0: every vote), got " +
                       std::to_string(config.max_starts));
  config_ = config;
}

MeanShiftResult GaussianMeanShift::compute() const {
  if (votes_.empty()) throw InvalidInput("GaussianMeanShift: field 'votes': empty input");
  for (std::size_t i = 0; i < votes_.size(); ++i)
    if (!votes_[i].allFinite())
      throw InvalidInput("GaussianMeanShift: field 'votes': vote " + std::to_string(i) +
                         " is NaN or infinite");

  const double bw = config_.bandwidth;
  const double radius = config_.support_radius * bw;
  const double inv_two_sigma2 = 1.0 / (2.0 * bw * bw);
  const double step_tol2 = std::pow(bw * config_.tolerance, 2);

  // Unsorted results: the kernel sum does not need them ordered, and sorting dominated.
  pcl::KdTreeFLANN<pcl::PointXYZ> votes_tree(false);
  votes_tree.setInputCloud(toCloud(votes_));

  // Neighbours are fetched within support + margin and reused until the vote has moved
  // more than the margin, so the truncated kernel stays exact while most iterations (tiny
  // steps near a mode) skip the kd-tree query.
  const double margin = 0.25 * bw;
  const double query_radius = radius + margin;
  const double radius2 = radius * radius;
  std::vector<Eigen::Vector3f> shifted = votes_;
  const std::size_t max_starts = static_cast<std::size_t>(config_.max_starts);
  if (max_starts > 0 && votes_.size() > max_starts) {  // evenly strided starts
    std::vector<Eigen::Vector3f> strided;
    strided.reserve(max_starts);
    for (std::size_t i = 0; i < max_starts; ++i) strided.push_back(votes_[i * votes_.size() / max_starts]);
    shifted = std::move(strided);
  }
  std::vector<char> converged(shifted.size(), 0);
  pcl::Indices nbrs;
  std::vector<float> d2;
  long iterations = 0;
  for (std::size_t i = 0; i < shifted.size(); ++i) {
    Eigen::Vector3d x = shifted[i].cast<double>();
    Eigen::Vector3d queried_at = x;
    int found = votes_tree.radiusSearch(toPoint(x.cast<float>()), query_radius, nbrs, d2);
    for (int it = 0; it < config_.max_iterations && found > 0; ++it) {
      ++iterations;
      if ((x - queried_at).norm() > margin) {
        queried_at = x;
        found = votes_tree.radiusSearch(toPoint(x.cast<float>()), query_radius, nbrs, d2);
        if (found == 0) break;
      }
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double wsum = 0.0;
      for (int j = 0; j < found; ++j) {
        const Eigen::Vector3d v = votes_[nbrs[j]].cast<double>();
        const double dist2 = (v - x).squaredNorm();
        if (dist2 > radius2) continue;
        const double w = std::exp(-dist2 * inv_two_sigma2);
        sum += w * v;
        wsum += w;
      }
      if (!(wsum > 0.0)) break;
      const Eigen::Vector3d next = sum / wsum;
      const double step2 = (next - x).squaredNorm();
      x = next;
      if (step2 < step_tol2) {
        converged[i] = 1;
        break;
      }
    }
    shifted[i] = x.cast<float>();
  }

  // Candidates for the mode: converged votes only (all of them if none converged).
  std::vector<Eigen::Vector3f> candidates;
  for (std::size_t i = 0; i < shifted.size(); ++i)
    if (converged[i]) candidates.push_back(shifted[i]);
  MeanShiftResult result;
  result.converged = static_cast<int>(candidates.size());
  result.iterations = iterations;
  if (candidates.empty()) candidates = shifted;

  pcl::KdTreeFLANN<pcl::PointXYZ> modes_tree(false);
  modes_tree.setInputCloud(toCloud(candidates));
  // Converged votes of one mode pile up within ~tolerance of each other; counting the
  // neighbours of one representative per (bandwidth x 1e-2) cell, not of each of them,
  // saves most kd-tree queries while changing the count by boundary votes at most.
  const double cell = 1e-2 * bw;
  std::set<std::array<long, 3>> seen_cells;
  int best = 0, best_count = -1;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const Eigen::Vector3d c = candidates[i].cast<double>() / cell;
    const std::array<long, 3> key = {std::lround(c.x()), std::lround(c.y()), std::lround(c.z())};
    if (!seen_cells.insert(key).second) continue;
    const int count = modes_tree.radiusSearch(toPoint(candidates[i]), bw, nbrs, d2);
    if (count > best_count) best = static_cast<int>(i), best_count = count;
  }
  result.mode = candidates[best];

  const int n = votes_tree.radiusSearch(toPoint(result.mode), bw, nbrs, d2);
  result.inliers.assign(nbrs.begin(), nbrs.begin() + n);
  double sq = 0.0;
  for (int j = 0; j < n; ++j) sq += d2[j];
  result.spread = n > 0 ? std::sqrt(sq / n) : 0.0;
  result.inlier_fraction = static_cast<double>(n) / static_cast<double>(votes_.size());
  return result;
}

}  // namespace registration
}  // namespace pcl_gaml
