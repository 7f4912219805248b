#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "pcl_gaml/error.h"
#include "pcl_gaml/eval/metrics.h"

using namespace pcl_gaml;
using namespace pcl_gaml::eval;

namespace {

std::vector<Eigen::Vector3f> randomPoints(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  std::vector<Eigen::Vector3f> pts(n);
  for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
  return pts;
}

/// Rings of `per_ring` points around the z axis: symmetric under rotations by 2 pi / per_ring.
std::vector<Eigen::Vector3f> cylinder(int per_ring, int rings, float radius, float height) {
  std::vector<Eigen::Vector3f> pts;
  for (int r = 0; r < rings; ++r)
    for (int k = 0; k < per_ring; ++k) {
      const double a = 2.0 * EIGEN_PI * k / per_ring;
      pts.emplace_back(radius * std::cos(a), radius * std::sin(a),
                       height * (static_cast<float>(r) / (rings - 1) - 0.5f));
    }
  return pts;
}

Pose randomPose(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return {q.normalized().toRotationMatrix(), Eigen::Vector3d(0.1 * n(rng), 0.1 * n(rng), 0.8)};
}

Pose rotZ(double angle, const Eigen::Vector3d& t = Eigen::Vector3d(0, 0, 0.7)) {
  return {Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix(), t};
}

}  // namespace

TEST(Add, IdentityIsZeroAndTranslationIsItsNorm) {
  const auto pts = randomPoints(500, 1);
  std::mt19937 rng(3);
  const Pose gt = randomPose(rng);
  EXPECT_NEAR(add(pts, gt, gt), 0.0, 1e-12);
  Pose shifted = gt;
  shifted.t += Eigen::Vector3d(0.01, -0.02, 0.03);
  EXPECT_NEAR(add(pts, shifted, gt), std::sqrt(0.0014), 1e-12);
}

TEST(Add, RotationAboutAnAxisMatchesTheChordLength) {
  // Points at radius r from the z axis move by the chord 2 r sin(angle / 2).
  const auto pts = cylinder(36, 5, 0.05f, 0.1f);
  const double angle = 0.3;
  EXPECT_NEAR(add(pts, rotZ(angle), rotZ(0.0)), 2 * 0.05 * std::sin(angle / 2), 1e-7);
}

TEST(Adds, SymmetryRotationOfACylinderIsZeroWhileAddIsLarge) {
  const auto pts = cylinder(36, 5, 0.05f, 0.1f);
  const AddsEvaluator evaluator(pts);
  const Pose gt = rotZ(0.2);
  const Pose est = rotZ(0.2 + 2 * EIGEN_PI * 9 / 36);  // a quarter turn: a symmetry
  EXPECT_LT(evaluator.compute(est, gt), 1e-6);
  EXPECT_GT(evaluator.computeAdd(est, gt), 0.05);  // chord of 90 deg at r = 5 cm: 7 cm
  // Off-symmetry by half a step: every point is half a step's chord from a neighbour.
  const double half_step = EIGEN_PI / 36;
  const Pose off = rotZ(0.2 + half_step);
  EXPECT_NEAR(evaluator.compute(off, gt), 2 * 0.05 * std::sin(half_step / 2), 1e-6);
}

TEST(Adds, EqualsBruteForceOnRandomPoints) {
  const auto pts = randomPoints(400, 2);
  const AddsEvaluator evaluator(pts);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 5; ++trial) {
    const Pose gt = randomPose(rng), est = randomPose(rng);
    double brute = 0.0;
    for (const auto& x : pts) {
      const Eigen::Vector3d gx = gt * x.cast<double>();
      double best = std::numeric_limits<double>::max();
      for (const auto& y : pts) best = std::min(best, (gx - est * y.cast<double>()).norm());
      brute += best;
    }
    brute /= pts.size();
    EXPECT_NEAR(evaluator.compute(est, gt), brute, 1e-6) << "trial " << trial;
    EXPECT_NEAR(adds(pts, est, gt), brute, 1e-6);
    EXPECT_LE(evaluator.compute(est, gt), add(pts, est, gt) + 1e-9);
  }
}

TEST(Metrics, EmptyModelThrows) {
  EXPECT_THROW(add({}, Pose(), Pose()), InvalidInput);
  EXPECT_THROW(AddsEvaluator({}), InvalidInput);
  EXPECT_THROW(AddsEvaluator({Eigen::Vector3f(NAN, 0, 0)}), InvalidInput);
}

TEST(L1OffsetError, MeanOverPointsAndKeypointsOfTheL1Norm) {
  Eigen::MatrixXf gt = Eigen::MatrixXf::Zero(4, 27);
  Eigen::MatrixXf pred = gt;
  pred.row(0).setConstant(0.01f);  // |d| = 0.03 per keypoint on point 0
  pred(2, 3) = -0.09f;             // keypoint 1 of point 2: |d| = 0.09
  // (9 * 0.03 + 0.09) / (4 points * 9 keypoints)
  EXPECT_NEAR(l1OffsetError(pred, gt), (9 * 0.03 + 0.09) / 36.0, 1e-7);
  EXPECT_NEAR(l1OffsetError(pred, gt, {1, 0, 0, 0}), 0.03, 1e-7);
  EXPECT_EQ(l1OffsetError(pred, gt, {0, 0, 0, 0}), 0.0);
  EXPECT_THROW(l1OffsetError(pred, Eigen::MatrixXf::Zero(3, 27)), InvalidInput);
  EXPECT_THROW(l1OffsetError(Eigen::MatrixXf::Zero(2, 4), Eigen::MatrixXf::Zero(2, 4)),
               InvalidInput);
  EXPECT_THROW(l1OffsetError(pred, gt, {1, 0}), InvalidInput);
}

TEST(AccuracyAuc, KnownDistributions) {
  EXPECT_DOUBLE_EQ(accuracyAuc({0.0, 0.0}), 1.0);
  EXPECT_DOUBLE_EQ(accuracyAuc({0.1, 0.5, std::numeric_limits<double>::infinity()}), 0.0);
  EXPECT_DOUBLE_EQ(accuracyAuc({0.05}), 0.5);
  // Errors uniform on [0, 0.2]: accuracy(th) = th / 0.2 on [0, 0.1], area / 0.1 = 0.25.
  std::vector<double> uniform;
  for (int i = 0; i <= 20000; ++i) uniform.push_back(0.2 * i / 20000);
  EXPECT_NEAR(accuracyAuc(uniform), 0.25, 1e-4);
  // Against a direct Riemann sum of the accuracy curve.
  std::mt19937 rng(9);
  std::exponential_distribution<double> ex(30.0);
  std::vector<double> errors(300);
  for (auto& e : errors) e = ex(rng);
  double area = 0.0;
  const int steps = 20000;
  for (int s = 0; s < steps; ++s) {
    const double th = 0.1 * (s + 0.5) / steps;
    area += std::count_if(errors.begin(), errors.end(), [&](double e) { return e < th; }) /
            static_cast<double>(errors.size());
  }
  EXPECT_NEAR(accuracyAuc(errors), area / steps, 1e-3);
  EXPECT_EQ(accuracyAuc({}), 0.0);
  EXPECT_THROW(accuracyAuc({0.1}, 0.0), InvalidInput);
}

namespace {
/// The 8 corners of a 0.2 x 0.1 x 0.06 m box about the origin: each at 0.1118 m from z.
std::vector<Eigen::Vector3f> boxCorners() {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1 ? 0.1f : -0.1f, i & 2 ? 0.05f : -0.05f, i & 4 ? 0.03f : -0.03f);
  return pts;
}
Eigen::Isometry3d halfTurn(const Eigen::Vector3d& axis) {
  Eigen::Isometry3d s = Eigen::Isometry3d::Identity();
  s.linear() = Eigen::AngleAxisd(EIGEN_PI, axis).toRotationMatrix();
  return s;
}
}  // namespace

TEST(Mssd, SymmetricEquivalentIsZeroWhileAddIsNot) {
  const auto pts = boxCorners();
  const std::vector<Eigen::Isometry3d> syms = {halfTurn(Eigen::Vector3d::UnitZ())};
  std::mt19937 rng(7);
  const Pose gt = randomPose(rng);
  const Pose turned = gt * Pose(syms[0]);  // the same box, turned by its symmetry
  EXPECT_NEAR(mssd(pts, turned, gt, syms), 0.0, 1e-12);
  EXPECT_NEAR(addSymmetric(pts, turned, gt, syms), 0.0, 1e-12);
  // Every corner moves by 2 sqrt(0.1^2 + 0.05^2) under the half turn about z.
  EXPECT_NEAR(add(pts, turned, gt), 2 * std::sqrt(0.0125), 1e-6);
  // Without the symmetry MSSD is the largest point error, here the same for all corners.
  EXPECT_NEAR(mssd(pts, turned, gt, {}), 2 * std::sqrt(0.0125), 1e-6);
}

TEST(Mssd, ExactValuesOnHandMadePoses) {
  const auto pts = boxCorners();
  const std::vector<Eigen::Isometry3d> syms = {halfTurn(Eigen::Vector3d::UnitZ())};
  const Pose gt = rotZ(0.3);
  // A shift: MSSD = ADD = the shift, whichever symmetry.
  Pose shifted = gt;
  shifted.t += Eigen::Vector3d(0.0, 0.006, -0.008);
  EXPECT_NEAR(mssd(pts, shifted, gt, syms), 0.01, 1e-9);
  EXPECT_NEAR(addSymmetric(pts, shifted, gt, syms), 0.01, 1e-9);
  // The symmetric equivalent, shifted: still the shift.
  Pose turned_shifted = gt * Pose(syms[0]);
  turned_shifted.t += Eigen::Vector3d(0.0, 0.006, -0.008);
  EXPECT_NEAR(mssd(pts, turned_shifted, gt, syms), 0.01, 1e-9);
  EXPECT_NEAR(addSymmetric(pts, turned_shifted, gt, syms), 0.01, 1e-9);
  // A small turn about z: the farthest corner's chord, 2 r sin(a / 2) at r = sqrt(0.0125).
  EXPECT_NEAR(mssd(pts, rotZ(0.3 + 0.1), gt, syms), 2 * std::sqrt(0.0125) * std::sin(0.05), 1e-7);
  // Near the symmetric turn (pi + 0.1): the same, measured from the equivalent.
  EXPECT_NEAR(mssd(pts, rotZ(0.3 + EIGEN_PI + 0.1), gt, syms), 2 * std::sqrt(0.0125) * std::sin(0.05), 1e-7);
}

TEST(Mssd, IsTheMinOverSymmetriesOfTheMaxNotThePointwiseMin) {
  // p1 stays under the identity, p2 under the half turn about z; the estimate (a half turn
  // about x) matches p1 by the identity and p2 by the symmetry, but no single S matches both.
  const std::vector<Eigen::Vector3f> pts = {{0.1f, 0.f, 0.f}, {0.f, 0.05f, 0.f}};
  const std::vector<Eigen::Isometry3d> syms = {halfTurn(Eigen::Vector3d::UnitZ())};
  const Pose gt = rotZ(0.0);
  const Pose est = gt * Pose(halfTurn(Eigen::Vector3d::UnitX()));
  // S = I: p2 is off by 0.1; S = half turn: p1 is off by 0.2. BOP takes the better S: 0.1.
  EXPECT_NEAR(mssd(pts, est, gt, syms), 0.1, 1e-7);
  EXPECT_NEAR(addSymmetric(pts, est, gt, syms), 0.05, 1e-7);  // S = I: (0 + 0.1) / 2
}

TEST(Mssd, ContinuousSymmetrySampledTheBopWay) {
  ObjectSymmetry sym;
  sym.continuous.push_back({Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero()});
  sym.discrete.push_back(halfTurn(Eigen::Vector3d::UnitX()));
  const auto transforms = symmetryTransforms(sym);
  ASSERT_EQ(transforms.size(), 630u);  // ceil(pi / 0.01) = 315 turns x {identity, flip}
  EXPECT_TRUE(transforms[0].isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(symmetryTransforms(sym, 0.1).size(), 64u);  // ceil(31.4) = 32 turns
  EXPECT_THROW(symmetryTransforms(sym, 0.0), InvalidInput);

  const auto pts = cylinder(36, 5, 0.05f, 0.1f);
  const Pose gt = rotZ(0.2);
  const Pose est = rotZ(0.2 + 0.37);  // any turn about the axis
  // The nearest sample is within half a step (pi / 315) of 0.37 rad: a chord of at most
  // 2 r sin(pi / 630) at r = 5 cm.
  EXPECT_LT(mssd(pts, est, gt, transforms), 2 * 0.05 * std::sin(EIGEN_PI / 630) + 1e-9);
  EXPECT_GT(add(pts, est, gt), 0.015);
  // Upside down (the flip) is a symmetry too; a 10 degree tilt is not.
  const Pose flipped = gt * Pose(sym.discrete[0]);
  EXPECT_LT(mssd(pts, flipped, gt, transforms), 1e-9);
  const Pose tilted(gt.R * Eigen::AngleAxisd(0.1745, Eigen::Vector3d::UnitX()).toRotationMatrix(), gt.t);
  EXPECT_GT(mssd(pts, tilted, gt, transforms), 0.008);
  EXPECT_THROW(mssd({}, est, gt, transforms), InvalidInput);
}
