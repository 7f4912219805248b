// The dense search's keypoint prior: the voted keypoints break the ties that geometry leaves
// between the turns of a symmetric shape.
#include <gtest/gtest.h>

#include <random>

#include "pcl_gaml/error.h"
#include "pcl_gaml/registration/dense_pose_search.h"
#include "dense_search_scene.h"

using namespace pcl_gaml;
using namespace pcl_gaml::registration;
using namespace pcl_gaml::test;

namespace {

// Keypoints of the plain box below: one per corner of its top face, four on the bottom
// face's edges, and the centre. Not symmetric under the box's half turns.
std::vector<Eigen::Vector3d> boxKeypoints() {
  return {{0.1, 0.05, 0.03},  {-0.1, 0.05, 0.03}, {0.1, -0.05, 0.03}, {-0.1, -0.05, 0.03}, {0.1, 0, -0.03},
          {-0.05, 0, -0.03},  {0, 0.05, -0.03},   {0.02, -0.05, -0.03}, {0, 0, 0}};
}

std::vector<Eigen::Vector3d> posed(const Pose& pose, const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& p : points) out.push_back(pose * p);
  return out;
}

struct SymmetricBox {
  std::mt19937 rng{8};
  Surface box;
  std::vector<Eigen::Vector3f> model;
  const double diameter = 0.235;
  const Pose truth{Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix(),
                   Eigen::Vector3d(-0.02, 0.04, 0.65)};
  // Half a turn about z: the same shape, the other keypoints.
  const Pose turned{truth.R * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix(), truth.t};
  DensePoseSearch search;
  SymmetricBox() {
    addBox(box, {0, 0, 0}, {0.10f, 0.05f, 0.03f}, 4000, rng);
    model = everyOther(box.points);
    search.setModelPoints(model);
    search.setScene(visibleScene(box, truth));
    search.setDiameter(diameter);
  }
};

}  // namespace

TEST(DenseSearchPrior, KeypointErrorIsTheCappedWeightedMeanDistanceInDiameters) {
  SymmetricBox f;
  const std::vector<Eigen::Vector3d> canonical = boxKeypoints();
  EXPECT_EQ(f.search.keypointError(f.truth), 0.0);  // no prior: no term
  std::vector<Eigen::Vector3d> voted = posed(f.truth, canonical);
  voted[0] += Eigen::Vector3d(0.02 * f.diameter, 0, 0);  // one keypoint 0.02 d off
  voted[1] += Eigen::Vector3d(0, 0, 3 * f.diameter);     // one far off: capped at 0.5 d
  std::vector<double> weights(canonical.size(), 1.0);
  weights[2] = 0.0;  // no support: ignored
  voted[2] += Eigen::Vector3d(0, f.diameter, 0);
  f.search.setKeypointPrior(canonical, voted, weights);
  EXPECT_NEAR(f.search.keypointError(f.truth), (0.02 + 0.5) / 8.0, 1e-9);
  EXPECT_NEAR(f.search.score(f.truth).keypoint_error, (0.02 + 0.5) / 8.0, 1e-9);
  // The term costs only what its weight says.
  DensePoseSearchConfig c = f.search.config();
  const DensePoseScore terms = f.search.score(f.turned);
  EXPECT_GT(terms.keypoint_error, 0.2);
  c.keypoint_weight = 0.0;
  const double without = terms.value(c);
  c.keypoint_weight = 0.5;
  EXPECT_NEAR(terms.value(c), without - 0.5 * terms.keypoint_error, 1e-12);
}

TEST(DenseSearchPrior, VotedKeypointsTellTheTurnsOfASymmetricShapeApart) {
  SymmetricBox f;
  ASSERT_GT(add(f.model, f.turned, f.truth), 0.3 * f.diameter);
  DensePoseSearchConfig c;
  // Geometry alone: the two turns score within noise of each other, and the turn stays.
  const DensePoseScore at_truth = f.search.score(f.truth), at_turn = f.search.score(f.turned);
  EXPECT_NEAR(at_truth.value(c), at_turn.value(c), 0.03);
  EXPECT_GT(add(f.model, f.search.search(f.turned).pose, f.truth), 0.3 * f.diameter);

  // Votes as poor as the network's (each keypoint up to 0.3 d off) still point at the truth.
  const std::vector<Eigen::Vector3d> canonical = boxKeypoints();
  std::vector<Eigen::Vector3d> voted = posed(f.truth, canonical);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.17, 0.17);
  for (Eigen::Vector3d& v : voted) v += f.diameter * Eigen::Vector3d(u(rng), u(rng), u(rng));
  f.search.setKeypointPrior(canonical, voted, std::vector<double>(canonical.size(), 1.0));
  c.keypoint_weight = 0.5;
  f.search.setConfig(c);
  for (const Pose& start : {f.turned, f.truth}) {
    const DensePoseSearchResult r = f.search.search(start);
    EXPECT_LT(add(f.model, r.pose, f.truth), 0.02 * f.diameter);
    EXPECT_LT(r.terms.keypoint_error, f.search.keypointError(f.turned));
  }
}

TEST(DenseSearchPrior, BadPriorIsRejected) {
  SymmetricBox f;
  const std::vector<Eigen::Vector3d> canonical = boxKeypoints();
  const std::vector<Eigen::Vector3d> voted = posed(f.truth, canonical);
  EXPECT_THROW(f.search.setKeypointPrior(canonical, {voted[0]}, std::vector<double>(9, 1.0)), InvalidInput);
  EXPECT_THROW(f.search.setKeypointPrior(canonical, voted, std::vector<double>(8, 1.0)), InvalidInput);
  std::vector<double> weights(9, 1.0);
  weights[4] = -1.0;
  EXPECT_THROW(f.search.setKeypointPrior(canonical, voted, weights), InvalidInput);
  std::vector<Eigen::Vector3d> nan_voted = voted;
  nan_voted[3].x() = NAN;
  EXPECT_THROW(f.search.setKeypointPrior(canonical, nan_voted, std::vector<double>(9, 1.0)), InvalidInput);
  // Empty turns it off again.
  f.search.setKeypointPrior(canonical, voted, std::vector<double>(9, 1.0));
  f.search.setKeypointPrior({}, {}, {});
  EXPECT_EQ(f.search.keypointError(f.turned), 0.0);
}
