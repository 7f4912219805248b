#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "pcl_gaml/error.h"
#include "pcl_gaml/registration/transformation_estimation_weighted_svd.h"
#include "pcl_gaml/registration/weighted_rigid_fit.h"
#include "synthetic_votes.h"

using namespace pcl_gaml;
using namespace pcl_gaml::registration;

namespace {

std::vector<Eigen::Vector3d> canonical(const test::SyntheticObject& obj) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& k : obj.keypoints) out.push_back(k.cast<double>());
  return out;
}

std::vector<Eigen::Vector3d> apply(const Pose& pose, const std::vector<Eigen::Vector3d>& pts) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : pts) out.push_back(pose * p);
  return out;
}

}  // namespace

TEST(WeightedRigidFit, RecoversPoseAndInverseExactly) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const auto src = canonical(test::makeObject(rng, 200));
    const Pose truth = test::randomPose(rng);
    const std::vector<double> w(src.size(), 1.0);
    const RigidFit fwd = fitWeightedRigid(src, apply(truth, src), w);
    EXPECT_LT(Pose::rotationError(fwd.pose, truth), 1e-6);
    EXPECT_LT(Pose::translationError(fwd.pose, truth), 1e-6);
    EXPECT_LT(fwd.rms, 1e-9);
    const RigidFit inv = fitWeightedRigid(apply(truth, src), src, w);
    EXPECT_LT(Pose::rotationError(inv.pose, truth.inverse()), 1e-6);
    EXPECT_LT(Pose::translationError(inv.pose, truth.inverse()), 1e-6);
    EXPECT_NEAR(inv.pose.R.determinant(), 1.0, 1e-9);
  }
}

TEST(WeightedRigidFit, ZeroWeightIgnoresABadKeypoint) {
  std::mt19937 rng(2);
  const auto src = canonical(test::makeObject(rng, 200));
  const Pose truth = test::randomPose(rng);
  auto tgt = apply(truth, src);
  tgt[3] += Eigen::Vector3d(0.2, -0.1, 0.05);
  std::vector<double> w(src.size(), 1.0);
  const RigidFit unweighted = fitWeightedRigid(src, tgt, w);
  EXPECT_GT(Pose::translationError(unweighted.pose, truth), 1e-3);
  w[3] = 0.0;
  const RigidFit weighted = fitWeightedRigid(src, tgt, w);
  EXPECT_LT(Pose::rotationError(weighted.pose, truth), 1e-6);
  EXPECT_LT(Pose::translationError(weighted.pose, truth), 1e-6);
}

TEST(WeightedRigidFit, PlanarPointsNeverGiveAReflection) {
  // Coplanar points are the case where the SVD admits a reflection with equal residual.
  const std::vector<Eigen::Vector3d> src = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0.1, 0.1, 0}};
  const Pose truth(Eigen::AngleAxisd(2.5, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
                   Eigen::Vector3d(0.1, 0.2, 0.7));
  const RigidFit fit = fitWeightedRigid(src, apply(truth, src), std::vector<double>(4, 1.0));
  EXPECT_NEAR(fit.pose.R.determinant(), 1.0, 1e-9);
  EXPECT_LT(Pose::rotationError(fit.pose, truth), 1e-6);
}

TEST(WeightedRigidFit, DegenerateInputsThrowInvalidInput) {
  const std::vector<double> w3(3, 1.0), w4(4, 1.0);
  const std::vector<Eigen::Vector3d> collinear = {{0, 0, 0}, {0.1, 0, 0}, {0.2, 0, 0}, {0.3, 0, 0}};
  const std::vector<Eigen::Vector3d> good = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0, 0, 0.1}};
  const std::vector<Eigen::Vector3d> same(4, Eigen::Vector3d(0.1, 0.2, 0.5));
  auto expectThrow = [](auto fn, const std::string& needle) {
    try {
      fn();
      ADD_FAILURE() << "no exception, expected one mentioning " << needle;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectThrow([&] { fitWeightedRigid(collinear, good, w4); }, "field 'src'");
  expectThrow([&] { fitWeightedRigid(good, collinear, w4); }, "field 'tgt'");
  expectThrow([&] { fitWeightedRigid(good, same, w4); }, "collinear");
  expectThrow([&] { fitWeightedRigid({}, {}, {}); }, "need >= 3");
  expectThrow([&] { fitWeightedRigid(good, good, w3); }, "sizes differ");
  auto nan = good;
  nan[1].x() = std::numeric_limits<double>::quiet_NaN();
  expectThrow([&] { fitWeightedRigid(good, nan, w4); }, "NaN");
  expectThrow([&] { fitWeightedRigid(good, good, {1, 1, 0, 0}); }, "need >= 3");
}

TEST(TransformationEstimationWeightedSVD, MatchesTheFreeFunctionThroughPclApi) {
  std::mt19937 rng(3);
  const auto src = canonical(test::makeObject(rng, 200));
  const Pose truth = test::randomPose(rng);
  pcl::PointCloud<pcl::PointXYZ> s, t;
  for (const auto& p : src) {
    s.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    const Eigen::Vector3f q = (truth * p).cast<float>();
    t.push_back(pcl::PointXYZ(q.x(), q.y(), q.z()));
  }
  t[0].x += 0.3f;  // a wrong keypoint, removed by its zero weight
  TransformationEstimationWeightedSVD est;
  std::vector<double> w(src.size(), 1.0);
  w[0] = 0.0;
  est.setWeights(w);
  Eigen::Matrix4f T;
  est.estimateRigidTransformation(s, t, T);
  const Pose got = Pose::fromMatrix(T.cast<double>());
  EXPECT_LT(Pose::rotationError(got, truth), 1e-5);  // float clouds
  EXPECT_LT(Pose::translationError(got, truth), 1e-5);
  pcl::Correspondences corr;
  for (int i = 0; i < static_cast<int>(src.size()); ++i) corr.emplace_back(i, i, 0.f);
  Eigen::Matrix4f T2;
  est.estimateRigidTransformation(s, t, corr, T2);
  EXPECT_TRUE(T2.isApprox(T, 1e-5f));
  est.setWeights({1.0, 1.0});
  EXPECT_THROW(est.estimateRigidTransformation(s, t, T), InvalidInput);
}
