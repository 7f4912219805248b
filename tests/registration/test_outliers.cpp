#include <gtest/gtest.h>

#include <random>

#include "pcl_gaml/registration/keypoint_pose_estimator.h"
#include "synthetic_votes.h"

using namespace pcl_gaml;
using namespace pcl_gaml::registration;

namespace {

struct OutlierStats {
  int found = 0, add_hits = 0;
  double worst_add_rel = 0.0, mean_support = 0.0, mean_confidence = 0.0;
};

OutlierStats runTrials(double outliers, int trials, unsigned seed) {
  std::mt19937 rng(seed);
  OutlierStats s;
  for (int trial = 0; trial < trials; ++trial) {
    const auto obj = test::makeObject(rng);
    const Pose truth = test::randomPose(rng);
    KeypointPoseEstimator est;
    est.setCanonicalKeypoints(obj.keypoints);
    est.setDiameter(obj.diameter);
    est.setVotes(test::makeVotes(obj, truth, 200, 0.002, outliers, rng));
    const KeypointPoseResult r = est.estimate();
    if (!r.found) continue;
    ++s.found;
    const double rel = test::add(obj.points, r.pose, truth) / obj.diameter;
    s.add_hits += rel < 0.1;
    s.worst_add_rel = std::max(s.worst_add_rel, rel);
    s.mean_support += r.clustering.keypoints[kCenterKeypoint].support / trials;
    s.mean_confidence += r.confidence / trials;
  }
  return s;
}

}  // namespace

// Uniform outliers in a (2 d)^3 cube are sparse next to a 2 mm inlier cluster, so the
// MeanShift mode is still the inlier cluster: every pose is found and accurate.
TEST(KeypointPoseEstimatorOutliers, ThirtyPercentStillRecovered) {
  const OutlierStats s = runTrials(0.3, 30, 10);
  EXPECT_EQ(s.found, 30);
  EXPECT_EQ(s.add_hits, 30);
  EXPECT_LT(s.worst_add_rel, 0.02) << "ADD / diameter";
  // The centre support is the inlier share (0.7) plus the few outliers inside the ball.
  EXPECT_NEAR(s.mean_support, 0.7, 0.03);
}

// Measured behaviour at 50%: poses are still recovered (outliers are unstructured), but
// the support fraction -- hence the confidence -- halves. The centre filter keeps only
// ~50% of the points, and among those the other keypoints again see 50% outliers, so
// each non-centre keypoint is fitted from ~50 inlier votes: accuracy degrades gracefully.
TEST(KeypointPoseEstimatorOutliers, FiftyPercentRecoveredWithLowerConfidence) {
  const OutlierStats s = runTrials(0.5, 30, 11);
  EXPECT_EQ(s.found, 30);
  EXPECT_EQ(s.add_hits, 30);
  EXPECT_LT(s.worst_add_rel, 0.03);
  EXPECT_NEAR(s.mean_support, 0.5, 0.03);
  EXPECT_LT(s.mean_confidence, 0.6);
}

// What breaks: a coherent wrong cluster (e.g. votes of a look-alike part) holding more
// votes than the true one wins the mode -- MeanShift picks density, not correctness.
TEST(KeypointPoseEstimatorOutliers, DenserWrongCenterClusterWins) {
  std::mt19937 rng(12);
  const auto obj = test::makeObject(rng);
  const Pose truth = test::randomPose(rng);
  KeypointVotes votes = test::makeVotes(obj, truth, 200, 0.002, 0.0, rng);
  const Eigen::Vector3f shift(0.5f * static_cast<float>(obj.diameter), 0.f, 0.f);
  for (int i = 0; i < 110; ++i) votes.offsets.block<1, 3>(i, 3 * kCenterKeypoint) += shift.transpose();
  KeypointPoseEstimator est;
  est.setCanonicalKeypoints(obj.keypoints);
  est.setDiameter(obj.diameter);
  est.setVotes(votes);
  const KeypointPoseResult r = est.estimate();
  const Eigen::Vector3d true_center = truth * obj.keypoints[kCenterKeypoint].cast<double>();
  const Eigen::Vector3d voted_center = r.clustering.keypoints[kCenterKeypoint].position.cast<double>();
  const Eigen::Vector3d wrong_center = true_center + shift.cast<double>();
  // The Gaussian tail of the true cluster (2.5 bandwidths away, 90 votes) still pulls the
  // mode ~5% of the separation back towards it: measured 4 mm of 82 mm.
  EXPECT_LT((voted_center - wrong_center).norm(), 0.1 * shift.norm());
  EXPECT_GT((voted_center - true_center).norm(), 0.9 * shift.norm());
  EXPECT_EQ(r.clustering.kept_points.size(), 110u);
}
