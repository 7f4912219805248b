#include "pcl_gaml/registration/keypoint_vote_clustering.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "pcl_gaml/error.h"

namespace pcl_gaml {
namespace registration {
namespace {

KeypointCluster toCluster(const MeanShiftResult& ms, int votes) {
  KeypointCluster c;
  c.position = ms.mode;
  c.votes = votes;
  c.inliers = static_cast<int>(ms.inliers.size());
  c.support = ms.inlier_fraction;
  c.spread = ms.spread;
  return c;
}

}  // namespace

double KeypointVoteClustering::bandwidth() const {
  if (config_.bandwidth > 0.0) return config_.bandwidth;
  if (!(diameter_ > 0.0) || !std::isfinite(diameter_))
    throw InvalidInput("KeypointVoteClustering: field 'diameter': must be > 0 for a relative "
                       "bandwidth, got " + std::to_string(diameter_));
  return std::clamp(config_.relative_bandwidth * diameter_, config_.min_bandwidth,
                    config_.max_bandwidth);
}

VoteClusteringResult KeypointVoteClustering::compute() const {
  votes_.validate();
  VoteClusteringResult result;
  result.bandwidth = bandwidth();
  MeanShiftConfig ms_config = config_.mean_shift;
  ms_config.bandwidth = result.bandwidth;
  GaussianMeanShift mean_shift;
  mean_shift.setConfig(ms_config);

  const int n = votes_.size();
  auto votesOf = [&](int k, const std::vector<int>& idx) {
    std::vector<Eigen::Vector3f> v;
    v.reserve(idx.size());
    for (int i : idx) v.push_back(votes_.vote(i, k));
    return v;
  };

  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  result.kept_points = all;

  mean_shift.setInput(votesOf(kCenterKeypoint, all));
  const MeanShiftResult center = mean_shift.compute();
  result.keypoints[kCenterKeypoint] = toCluster(center, n);
  if (config_.filter_by_center) {
    // Inlier indices of the centre run index `all`, i.e. they are point indices.
    result.kept_points = center.inliers;
    std::sort(result.kept_points.begin(), result.kept_points.end());
  }

  const int kept = static_cast<int>(result.kept_points.size());
  for (int k = 0; k < kNumKeypoints; ++k) {
    if (k == kCenterKeypoint) continue;
    mean_shift.setInput(votesOf(k, result.kept_points));
    result.keypoints[k] = toCluster(mean_shift.compute(), kept);
  }
  return result;
}

}  // namespace registration
}  // namespace pcl_gaml
