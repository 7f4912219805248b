#include "pcl_gaml/registration/keypoint_pose_estimator.h"

#include <cmath>
#include <string>

#include "pcl_gaml/error.h"
#include "pcl_gaml/registration/weighted_rigid_fit.h"

namespace pcl_gaml {
namespace registration {
namespace {

KeypointPoseResult notFound(KeypointPoseResult r, const std::string& why) {
  r.found = false;
  r.reason = why;
  r.confidence = 0.0;
  return r;
}

}  // namespace

KeypointPoseResult KeypointPoseEstimator::estimate() const {
  if (!(diameter_ > 0.0) || !std::isfinite(diameter_))
    throw InvalidInput("KeypointPoseEstimator: field 'diameter': must be > 0, got " +
                       std::to_string(diameter_));
  votes_.validate();
  KeypointPoseResult result;
  if (votes_.size() < config_.min_points)
    return notFound(result, "only " + std::to_string(votes_.size()) +
                                " voting points (min_points " +
                                std::to_string(config_.min_points) + ")");

  if (clustering_) {
    result.clustering = *clustering_;
  } else {
    KeypointVoteClustering clustering;
    clustering.setConfig(config_.clustering);
    clustering.setDiameter(diameter_);
    clustering.setVotes(votes_);
    result.clustering = clustering.compute();
  }
  const VoteClusteringResult& c = result.clustering;

  const double center_support = c.keypoints[kCenterKeypoint].support;
  if (center_support < config_.min_center_support)
    return notFound(result, "centre votes agree too little (support " +
                                std::to_string(center_support) + " < min_center_support " +
                                std::to_string(config_.min_center_support) + ")");
  if (static_cast<int>(c.kept_points.size()) < config_.min_points)
    return notFound(result, "only " + std::to_string(c.kept_points.size()) +
                                " points left after the centre filter");
  double mean_support = 0.0, mean_spread = 0.0;
  for (const KeypointCluster& k : c.keypoints) {
    mean_support += k.support / kNumKeypoints;
    mean_spread += k.spread / kNumKeypoints;
  }
  if (mean_spread > config_.max_relative_spread * c.bandwidth)
    return notFound(result, "votes too spread (mean spread " + std::to_string(mean_spread) +
                                " m > " + std::to_string(config_.max_relative_spread) +
                                " x bandwidth " + std::to_string(c.bandwidth) + " m)");

  std::vector<Eigen::Vector3d> canonical, voted;
  std::vector<double> weights;
  for (int k = 0; k < kNumKeypoints; ++k) {
    canonical.push_back(canonical_[k].cast<double>());
    voted.push_back(c.keypoints[k].position.cast<double>());
    weights.push_back(c.keypoints[k].support);
  }
  const RigidFit fit = fitWeightedRigid(canonical, voted, weights);
  result.svd_pose = fit.pose;
  result.svd_rms = fit.rms;
  result.pose = fit.pose;

  double dense_ratio = 1.0;
  if (config_.refine) {
    CeresPoseRefinement refinement;
    refinement.setConfig(config_.refinement);
    refinement.setDiameter(diameter_);
    refinement.setKeypoints(canonical, voted, weights);
    refinement.setModelPoints(model_points_);
    if (scene_ && !scene_->empty()) refinement.setScene(scene_, normals_);
    result.refinement = refinement.refine(fit.pose);
    result.pose = result.refinement.pose;
    dense_ratio = result.refinement.dense_inlier_ratio;
  }
  if (config_.dense_search && scene_ && !scene_->empty() && model_points_.size() >= 3) {
    DensePoseSearch search = search_;
    search.setConfig(config_.search);
    search.setModelPoints(model_points_);
    search.setCenter(canonical_[kCenterKeypoint].cast<double>());
    search.setScene(scene_);
    search.setDiameter(diameter_);
    search.setKeypointPrior(canonical, voted, weights);
    result.search = search.search(result.pose);
    result.pose = result.search.pose;
    dense_ratio = result.search.terms.inlier_ratio;
  }
  result.found = true;
  result.confidence = mean_support * dense_ratio;
  return result;
}

}  // namespace registration
}  // namespace pcl_gaml
