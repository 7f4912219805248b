#include <gtest/gtest.h>

#include <random>

#include "pcl_gaml/registration/keypoint_pose_estimator.h"
#include "synthetic_votes.h"

using namespace pcl_gaml;
using namespace pcl_gaml::registration;

namespace {

CeresPoseRefinement::Cloud::Ptr sceneOf(const std::vector<Eigen::Vector3f>& pts, const Pose& pose) {
  CeresPoseRefinement::Cloud::Ptr cloud(new CeresPoseRefinement::Cloud);
  for (const auto& p : pts) {
    const Eigen::Vector3f x = (pose * p.cast<double>()).cast<float>();
    cloud->push_back(pcl::PointXYZ(x.x(), x.y(), x.z()));
  }
  return cloud;
}

// An ellipsoid, its pose, votes from it, `model_points` of its samples as the model and the
// rest as the scene's source, and an estimator set up on them.
struct DenseCase {
  std::mt19937 rng;
  test::SyntheticObject obj;
  Pose truth;
  std::vector<Eigen::Vector3f> model, rest;
  KeypointPoseEstimator est;
  DenseCase(unsigned seed, size_t model_points, bool dense_search)
      : rng(seed), obj(test::makeObject(rng, 2500)), truth(test::randomPose(rng)),
        model(obj.points.begin(), obj.points.begin() + model_points),
        rest(obj.points.begin() + model_points, obj.points.end()) {
    KeypointPoseEstimatorConfig config;
    config.dense_search = dense_search;
    est.setConfig(config);
    est.setCanonicalKeypoints(obj.keypoints);
    est.setDiameter(obj.diameter);
    est.setVotes(test::makeVotes(obj, truth, 200, 0.002, 0.2, rng));
    est.setModelPoints(model);
  }
};

}  // namespace

// Confidence = mean keypoint support x dense inlier ratio: a scene that matches the voted
// pose keeps it high, a segment that does not (here: the scene is displaced by a
// diameter) drives it down while the keypoint answer is unchanged.
TEST(KeypointPoseEstimatorDense, ConfidenceCombinesSupportAndSceneAgreement) {
  DenseCase c(15, 500, false);  // the Ceres dense stage alone; the search is tested below
  const auto& obj = c.obj;
  const Pose& truth = c.truth;
  const auto& rest = c.rest;
  KeypointPoseEstimator& est = c.est;

  est.setScene(sceneOf(rest, truth));
  const KeypointPoseResult good = est.estimate();
  ASSERT_TRUE(good.found) << good.reason;
  EXPECT_TRUE(good.refinement.dense.ran);
  EXPECT_GT(good.refinement.dense_inlier_ratio, 0.95);
  double mean_support = 0.0;
  for (const auto& k : good.clustering.keypoints) mean_support += k.support / kNumKeypoints;
  EXPECT_NEAR(good.confidence, mean_support * good.refinement.dense_inlier_ratio, 1e-12);
  EXPECT_LT(test::add(obj.points, good.pose, truth), 0.01 * obj.diameter);

  const Pose displaced(truth.R, truth.t + Eigen::Vector3d(obj.diameter, 0, 0));
  est.setScene(sceneOf(rest, displaced));
  const KeypointPoseResult bad = est.estimate();
  ASSERT_TRUE(bad.found);
  EXPECT_LT(bad.refinement.dense_inlier_ratio, 0.2);
  EXPECT_LT(bad.confidence, 0.25 * good.confidence);
  // Correspondences beyond 0.1 d are ignored, so the far scene cannot drag the pose.
  EXPECT_LT(Pose::translationError(bad.pose, truth), 0.01 * obj.diameter);
}

// With the search on (the default), it runs after Ceres and its inlier ratio is the one in
// the confidence; on an ellipsoid seen whole it keeps the right pose.
TEST(KeypointPoseEstimatorDense, SearchRunsAfterRefinementAndSetsConfidence) {
  DenseCase c(16, 1000, true);
  c.est.setScene(sceneOf(c.rest, c.truth));
  const KeypointPoseResult r = c.est.estimate();
  ASSERT_TRUE(r.found) << r.reason;
  EXPECT_EQ(r.search.starts, 24 + DensePoseSearchConfig().uniform_rotations);
  double mean_support = 0.0;
  for (const auto& k : r.clustering.keypoints) mean_support += k.support / kNumKeypoints;
  EXPECT_NEAR(r.confidence, mean_support * r.search.terms.inlier_ratio, 1e-12);
  EXPECT_LT(test::add(c.obj.points, r.pose, c.truth), 0.02 * c.obj.diameter);
}
