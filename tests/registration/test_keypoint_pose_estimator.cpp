#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "pcl_gaml/error.h"
#include "pcl_gaml/registration/keypoint_pose_estimator.h"
#include "synthetic_votes.h"

using namespace pcl_gaml;
using namespace pcl_gaml::registration;

namespace {

KeypointPoseResult run(const test::SyntheticObject& obj, const KeypointVotes& votes,
                       bool refine = true) {
  KeypointPoseEstimator est;
  KeypointPoseEstimatorConfig cfg;
  cfg.refine = refine;
  est.setConfig(cfg);
  est.setCanonicalKeypoints(obj.keypoints);
  est.setDiameter(obj.diameter);
  est.setVotes(votes);
  return est.estimate();
}

}  // namespace

TEST(KeypointPoseEstimator, NoiseFreeVotesRecoverPoseAndInverse) {
  std::mt19937 rng(6);
  for (int trial = 0; trial < 10; ++trial) {
    const auto obj = test::makeObject(rng);
    const Pose truth = test::randomPose(rng);
    // The inverse maps camera into object coords; place it in front of the camera too
    // by composing with a fixed offset, so both directions of the transform are tested.
    const Pose offset(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1.0));
    for (const Pose& pose : {truth, offset * truth.inverse()}) {
      const KeypointPoseResult r = run(obj, test::makeVotes(obj, pose, 200, 0.0, 0.0, rng));
      ASSERT_TRUE(r.found) << r.reason;
      // Votes are float (7 digits at ~1 m): 1e-6 m, and 1e-5 rad over ~5 cm lever arms.
      EXPECT_LT(Pose::rotationError(r.svd_pose, pose), 1e-5);
      EXPECT_LT(Pose::translationError(r.svd_pose, pose), 1e-6);
      EXPECT_LT(Pose::rotationError(r.pose, pose), 1e-5);
      EXPECT_LT(Pose::translationError(r.pose, pose), 1e-6);
      EXPECT_NEAR(r.confidence, 1.0, 1e-12);
    }
  }
}

TEST(KeypointPoseEstimator, Add01dIsPerfectOnHundredNoisyPoses) {
  std::mt19937 rng(7);
  int hits = 0;
  double worst = 0.0, sum_svd = 0.0, sum_refined = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const auto obj = test::makeObject(rng);
    const Pose truth = test::randomPose(rng);
    const KeypointPoseResult r = run(obj, test::makeVotes(obj, truth, 200, 0.002, 0.0, rng));
    ASSERT_TRUE(r.found) << r.reason;
    const double add = test::add(obj.points, r.pose, truth);
    hits += add < 0.1 * obj.diameter;
    worst = std::max(worst, add / obj.diameter);
    sum_svd += test::add(obj.points, r.svd_pose, truth);
    sum_refined += add;
  }
  EXPECT_EQ(hits, 100) << "worst ADD / diameter " << worst;
  // 2 mm noise over ~150 inlier votes: keypoints good to ~0.3 mm, so ADD stays sub-mm.
  EXPECT_LT(sum_refined / 100, 0.001);
  RecordProperty("mean_add_svd_um", static_cast<int>(sum_svd * 1e4));
  RecordProperty("mean_add_refined_um", static_cast<int>(sum_refined * 1e4));
}

TEST(KeypointPoseEstimator, DegenerateVotesThrowInvalidInput) {
  std::mt19937 rng(8);
  const auto obj = test::makeObject(rng);
  KeypointVotes same;
  same.resize(100);
  same.points.rowwise() = Eigen::RowVector3f(0.f, 0.f, 0.7f);  // offsets 0: all votes equal
  try {
    run(obj, same);
    ADD_FAILURE() << "identical votes must not give a pose";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos) << e.what();
  }

  test::SyntheticObject line = obj;  // canonical keypoints on one line
  for (int k = 0; k < kNumKeypoints; ++k) line.keypoints[k] = Eigen::Vector3f(0.01f * k, 0, 0);
  EXPECT_THROW(run(line, test::makeVotes(obj, test::randomPose(rng), 100, 0.0, 0.0, rng)),
               InvalidInput);

  EXPECT_THROW(run(obj, KeypointVotes{}), InvalidInput);
  KeypointVotes nan = test::makeVotes(obj, test::randomPose(rng), 100, 0.002, 0.0, rng);
  nan.offsets(17, 5) = std::numeric_limits<float>::quiet_NaN();
  try {
    run(obj, nan);
    ADD_FAILURE() << "NaN votes must be rejected";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("field 'offsets': row 17"), std::string::npos) << e.what();
  }
  test::SyntheticObject no_diameter = obj;
  no_diameter.diameter = 0.0;
  EXPECT_THROW(run(no_diameter, nan), InvalidInput);
}

TEST(KeypointPoseEstimator, TooFewOrTooDiffuseVotesAreNotFound) {
  std::mt19937 rng(9);
  const auto obj = test::makeObject(rng);
  const Pose truth = test::randomPose(rng);
  const KeypointPoseResult few = run(obj, test::makeVotes(obj, truth, 10, 0.002, 0.0, rng));
  EXPECT_FALSE(few.found);
  EXPECT_NE(few.reason.find("min_points"), std::string::npos) << few.reason;
  EXPECT_EQ(few.confidence, 0.0);

  // Vote noise sigma = bandwidth: no mode is tight enough to trust.
  const double bw = 0.2 * obj.diameter;
  const KeypointPoseResult diffuse = run(obj, test::makeVotes(obj, truth, 300, bw, 0.0, rng));
  EXPECT_FALSE(diffuse.found);
  EXPECT_FALSE(diffuse.reason.empty());

  // All votes random: the centre votes do not agree.
  const KeypointPoseResult noise = run(obj, test::makeVotes(obj, truth, 300, 0.0, 1.0, rng));
  EXPECT_FALSE(noise.found);
  EXPECT_NE(noise.reason.find("centre"), std::string::npos) << noise.reason;
}

// Clusters given from an earlier estimate on the same votes give the same answer bit for bit;
// clusters of other votes are taken as they are (the votes are not clustered again).
TEST(KeypointPoseEstimator, GivenClustersAreUsedInsteadOfClusteringAgain) {
  std::mt19937 rng(11);
  const auto obj = test::makeObject(rng);
  const Pose truth = test::randomPose(rng);
  const KeypointVotes votes = test::makeVotes(obj, truth, 200, 0.002, 0.2, rng);
  KeypointPoseEstimator est;
  est.setCanonicalKeypoints(obj.keypoints);
  est.setDiameter(obj.diameter);
  est.setVotes(votes);
  const KeypointPoseResult first = est.estimate();
  ASSERT_TRUE(first.found) << first.reason;
  est.setClustering(first.clustering);
  const KeypointPoseResult again = est.estimate();
  ASSERT_TRUE(again.found);
  EXPECT_TRUE(again.pose.R == first.pose.R && again.pose.t == first.pose.t);
  EXPECT_EQ(again.confidence, first.confidence);
  for (int k = 0; k < kNumKeypoints; ++k)
    EXPECT_EQ(again.clustering.keypoints[k].position, first.clustering.keypoints[k].position);

  // The clusters of the object moved by 5 cm along x: the pose follows them, not the votes.
  VoteClusteringResult moved = first.clustering;
  for (KeypointCluster& k : moved.keypoints) k.position.x() += 0.05f;
  est.setClustering(moved);
  const KeypointPoseResult shifted = est.estimate();
  ASSERT_TRUE(shifted.found);
  EXPECT_NEAR(shifted.svd_pose.t.x() - first.svd_pose.t.x(), 0.05, 1e-5);
  EXPECT_LT(Pose::rotationError(shifted.svd_pose, first.svd_pose), 1e-5);

  // Cleared: the votes are clustered again.
  est.clearClustering();
  const KeypointPoseResult fresh = est.estimate();
  EXPECT_TRUE(fresh.pose.R == first.pose.R && fresh.pose.t == first.pose.t);
}
