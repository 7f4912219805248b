// Poses equal up to a symmetry: merged starts, the keypoint term, the symmetry reported.
#include <gtest/gtest.h>

#include <random>

#include "pcl_gaml/error.h"
#include "pcl_gaml/registration/dense_pose_search.h"
#include "pcl_gaml/registration/keypoint_pose_estimator.h"
#include "pcl_gaml/registration/pose_symmetry.h"
#include "dense_search_scene.h"

using namespace pcl_gaml;
using namespace pcl_gaml::registration;
using namespace pcl_gaml::test;

namespace {

Eigen::Isometry3d halfTurn(int axis) {
  Eigen::Isometry3d s = Eigen::Isometry3d::Identity();
  s.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
  return s;
}
Pose rotZ(double a) { return {Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(), Eigen::Vector3d::Zero()}; }

// The box of test_dense_search_prior.cpp (0.2 x 0.1 x 0.06 m about the origin) and its
// three half turns.
struct Box {
  std::mt19937 rng{8};
  Surface surface;
  std::vector<Eigen::Vector3f> model;
  const double diameter = 0.235;
  const std::vector<Eigen::Isometry3d> symmetries = {halfTurn(0), halfTurn(1), halfTurn(2)};
  const Pose truth{Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix(),
                   Eigen::Vector3d(-0.02, 0.04, 0.65)};
  const Pose turned = truth * Pose(halfTurn(2));
  DensePoseSearch search;
  explicit Box(RotationHypotheses h = RotationHypotheses::kCube, int uniform = 0) {
    addBox(surface, {0, 0, 0}, {0.10f, 0.05f, 0.03f}, 4000, rng);
    model = everyOther(surface.points);
    DensePoseSearchConfig c;
    c.hypotheses = h;
    c.uniform_rotations = uniform;
    c.relative_cluster_tolerance = 0.0;  // one position: every start counted is a turn
    search.setConfig(c);
    search.setModelPoints(model);
    search.setCenter(Eigen::Vector3d::Zero());  // the box centre, which the symmetries fix
    search.setScene(visibleScene(surface, truth));
    search.setDiameter(diameter);
  }
};

std::vector<Eigen::Vector3d> boxKeypoints() {  // not symmetric under the half turns
  return {{0.1, 0.05, 0.03},  {-0.1, 0.05, 0.03}, {0.1, -0.05, 0.03}, {-0.1, -0.05, 0.03}, {0.1, 0, -0.03},
          {-0.05, 0, -0.03},  {0, 0.05, -0.03},   {0.02, -0.05, -0.03}, {0, 0, 0}};
}

}  // namespace

TEST(PoseSymmetry, DistinctUpToSymmetryDropsEquivalentPoses) {
  const std::vector<Eigen::Isometry3d> syms = {halfTurn(2)};
  const Pose p{Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix(), Eigen::Vector3d(0, 0, 1)};
  Pose far_turned = p * Pose(syms[0]);
  far_turned.t += Eigen::Vector3d(0.05, 0, 0);
  const std::vector<Pose> poses = {
      p,
      p * Pose(syms[0]),                  // its symmetric equivalent: dropped
      p * rotZ(M_PI / 2),                 // a quarter turn: kept
      p * Pose(syms[0]) * rotZ(0.05),     // 2.9 degrees from the equivalent: dropped
      p * Pose(syms[0]) * rotZ(0.1),      // 5.7 degrees: kept
      far_turned,                         // the equivalent, 5 cm away: kept
      p * rotZ(M_PI / 2) * Pose(syms[0]), // equivalent to the quarter turn: dropped
  };
  EXPECT_EQ(distinctUpToSymmetry(poses, syms, Eigen::Vector3d::Zero(), 5.0, 0.01),
            (std::vector<size_t>{0, 2, 4, 5}));
  // Without a distance check the shifted one goes too; without symmetries nothing does.
  EXPECT_EQ(distinctUpToSymmetry(poses, syms, Eigen::Vector3d::Zero(), 5.0, 0.0), (std::vector<size_t>{0, 2, 4}));
  EXPECT_EQ(distinctUpToSymmetry(poses, {}, Eigen::Vector3d::Zero(), 5.0, 0.01).size(), poses.size());
  EXPECT_TRUE(distinctUpToSymmetry({}, syms, Eigen::Vector3d::Zero(), 5.0, 0.01).empty());
}

TEST(PoseSymmetry, NearestEquivalent) {
  const std::vector<Eigen::Isometry3d> syms = {halfTurn(0), halfTurn(2)};
  const Pose target{Eigen::AngleAxisd(1.1, Eigen::Vector3d(0, 1, 2).normalized()).toRotationMatrix(), Eigen::Vector3d(0, 0, 1)};
  EXPECT_EQ(nearestEquivalent(target, target, syms), -1);
  EXPECT_EQ(nearestEquivalent(target * Pose(syms[1]), target, syms), 1);  // S^-1 = S for a half turn
  EXPECT_EQ(nearestEquivalent(target * Pose(syms[0]) * rotZ(0.1), target, syms), 0);
  EXPECT_EQ(nearestEquivalent(target * Pose(syms[0]), target, {}), -1);
}

TEST(PoseSymmetry, PrincipalAxesSnapToTheSymmetryAxes) {
  const Eigen::Matrix3d off = Eigen::AngleAxisd(0.05, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d snapped = symmetryAlignedAxes(off, {halfTurn(0), halfTurn(1), halfTurn(2)});
  EXPECT_LT((snapped - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  // One symmetry axis (a cylinder's): that column is exact, the frame stays orthonormal.
  const Eigen::Matrix3d one = symmetryAlignedAxes(off, {halfTurn(2)});
  EXPECT_LT((one.col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_LT((one.transpose() * one - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(one.determinant(), 1.0, 1e-12);
  // Too far (45 degrees) or no symmetry: unchanged.
  const Eigen::Matrix3d diag = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_EQ(symmetryAlignedAxes(diag, {halfTurn(0)}), diag);
  EXPECT_EQ(symmetryAlignedAxes(off, {}), off);
}

TEST(PoseSymmetry, SetSymmetriesDropsTheIdentityAndRejectsReflections) {
  Box b;
  std::vector<Eigen::Isometry3d> with_identity = {Eigen::Isometry3d::Identity(), halfTurn(0)};
  b.search.setSymmetries(with_identity);
  EXPECT_EQ(b.search.symmetries().size(), 1u);
  Eigen::Isometry3d mirror = Eigen::Isometry3d::Identity();
  mirror.linear()(2, 2) = -1;
  EXPECT_THROW(b.search.setSymmetries({halfTurn(1), mirror}), InvalidInput);
  b.search.setSymmetries({});
  EXPECT_TRUE(b.search.symmetries().empty());
}

TEST(DenseSearchSymmetry, StartsEqualUpToTheBoxsHalfTurnsAreMergedBeforeIcp) {
  Box plain;
  const DensePoseSearchResult before = plain.search.search(plain.truth);
  EXPECT_EQ(before.starts, 24);
  EXPECT_EQ(before.merged, 0);

  Box b;
  b.search.setSymmetries(b.symmetries);
  // The 24 turns of the principal frame fall into 6 classes under the box's 4-element group.
  EXPECT_EQ(b.search.starts(b.truth).size(), 6u);
  const DensePoseSearchResult r = b.search.search(b.truth);
  EXPECT_EQ(r.starts, 6);
  EXPECT_EQ(r.merged, 18);
  EXPECT_LE(r.abandoned, r.starts);
  // The answer is still the box where it is (up to its symmetry).
  EXPECT_LT(std::min({add(b.model, r.pose, b.truth), add(b.model, r.pose, b.turned),
                      add(b.model, r.pose * Pose(b.symmetries[0]), b.truth), add(b.model, r.pose * Pose(b.symmetries[1]), b.truth)}),
            0.02 * b.diameter);
  EXPECT_EQ(r.start_symmetry, -1);  // started at the truth, ended there

  // Flips: the identity and the three half turns are all one start.
  Box flips(RotationHypotheses::kFlips);
  flips.search.setSymmetries(flips.symmetries);
  EXPECT_EQ(flips.search.search(flips.truth).starts, 1);
  // Uniform starts are not closed under the symmetry; only those within 5 degrees of an
  // equivalent go, but the cube turns' 18 always do.
  Box wide(RotationHypotheses::kCube, 144);
  wide.search.setSymmetries(wide.symmetries);
  const DensePoseSearchResult rw = wide.search.search(wide.truth);
  EXPECT_GE(rw.merged, 18);
  EXPECT_EQ(rw.starts + rw.merged, 168);
}

TEST(DenseSearchSymmetry, KeypointTermIsZeroForASymmetricEquivalentOfTheVotes) {
  Box b;
  const std::vector<Eigen::Vector3d> canonical = boxKeypoints();
  std::vector<Eigen::Vector3d> voted;
  for (const Eigen::Vector3d& k : canonical) voted.push_back(b.truth * k);
  b.search.setKeypointPrior(canonical, voted, std::vector<double>(canonical.size(), 1.0));
  EXPECT_GT(b.search.keypointError(b.turned), 0.2);  // charged for the half turn
  b.search.setSymmetries(b.symmetries);
  int which = -2;
  EXPECT_LT(b.search.keypointError(b.turned, &which), 1e-9);  // not any more
  EXPECT_EQ(which, 2);                                        // through the half turn about z
  EXPECT_LT(b.search.keypointError(b.truth, &which), 1e-9);
  EXPECT_EQ(which, -1);
  EXPECT_LT(b.search.score(b.turned).keypoint_error, 1e-9);
  // A wrong pose is still charged: a quarter turn matches no equivalent.
  EXPECT_GT(b.search.keypointError(b.truth * rotZ(M_PI / 2)), 0.1);

  // From the turned start the search keeps the turn (geometry and votes agree with it up to
  // the symmetry) and says which symmetry maps it onto the votes.
  const DensePoseSearchResult r = b.search.search(b.turned);
  EXPECT_LT(r.terms.keypoint_error, 0.01);
  ASSERT_GE(r.keypoint_symmetry, 0);
  const Pose equivalent = r.pose * Pose(b.symmetries[r.keypoint_symmetry]);
  EXPECT_LT(Pose::rotationError(equivalent, b.truth), 2.0 * M_PI / 180.0);
  EXPECT_EQ(r.start_symmetry, -1);  // nearest the start as it is
}

TEST(DenseSearchSymmetry, AsymmetricObjectIsRecoveredAsBefore) {
  // No symmetry set: the same 24 starts and the known pose from a wrong turn.
  Fixture f;
  f.search.setSymmetries({});
  const Pose wrong{f.truth.R * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix(), f.truth.t};
  const DensePoseSearchResult r = f.search.search(wrong);
  EXPECT_EQ(r.merged, 0);
  EXPECT_LT(add(f.model, r.pose, f.truth), 0.02 * kDiameter);
  EXPECT_EQ(r.start_symmetry, -1);
  EXPECT_EQ(r.keypoint_symmetry, -1);
}

TEST(DenseSearchSymmetry, EstimatorPassesTheSymmetriesToItsSearch) {
  // An axis-aligned ellipsoid about the origin: its three half turns are symmetries.
  std::mt19937 rng(16);
  const test::SyntheticObject obj = test::makeObject(rng, 2500);
  const Pose truth = test::randomPose(rng);
  const std::vector<Eigen::Vector3f> model(obj.points.begin(), obj.points.begin() + 1000);
  DensePoseSearch::Cloud::Ptr scene(new DensePoseSearch::Cloud);
  for (size_t i = 1000; i < obj.points.size(); ++i) {
    const Eigen::Vector3f x = (truth * obj.points[i].cast<double>()).cast<float>();
    scene->push_back(pcl::PointXYZ(x.x(), x.y(), x.z()));
  }
  KeypointPoseEstimator est;
  est.setCanonicalKeypoints(obj.keypoints);
  est.setDiameter(obj.diameter);
  est.setVotes(test::makeVotes(obj, truth, 200, 0.002, 0.2, rng));
  est.setModelPoints(model);
  est.setScene(scene);
  const KeypointPoseResult without = est.estimate();
  ASSERT_TRUE(without.found) << without.reason;
  EXPECT_EQ(without.search.merged, 0);

  const std::vector<Eigen::Isometry3d> syms = {halfTurn(0), halfTurn(1), halfTurn(2)};
  est.denseSearch().setSymmetries(syms);
  const KeypointPoseResult r = est.estimate();
  ASSERT_TRUE(r.found) << r.reason;
  EXPECT_GE(r.search.merged, 18);  // at least the cube turns' duplicates
  EXPECT_EQ(r.search.starts + r.search.merged, without.search.starts);
  // The answer or its equivalent the keypoints matched is the truth.
  const Pose matched = r.search.keypoint_symmetry < 0 ? r.pose : r.pose * Pose(syms[r.search.keypoint_symmetry]);
  EXPECT_LT(test::add(obj.points, matched, truth), 0.02 * obj.diameter);  // as without symmetries
  EXPECT_LT(test::add(obj.points, without.pose, truth), 0.02 * obj.diameter);
}
