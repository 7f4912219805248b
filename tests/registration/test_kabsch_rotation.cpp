// detail::kabschRotation: known rotations recovered from exact correspondences (forward and
// inverse), the same rotation as JacobiSVD's Kabsch on every conditioning on both sides of
// its fast path's bound, det +1 for reflected data, and false for collinear or coincident points.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "../../registration/src/kabsch_rotation.h"  // test-only: the private solver

using pcl_gaml::registration::detail::kabschRotation;

namespace {

// The cross-covariance of centred correspondences, as PairSums makes it.
Eigen::Matrix3d crossCovariance(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt) {
  Eigen::Vector3d cs = Eigen::Vector3d::Zero(), ct = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < src.size(); ++i) {
    cs += src[i];
    ct += tgt[i];
  }
  cs /= static_cast<double>(src.size());
  ct /= static_cast<double>(src.size());
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < src.size(); ++i) h += (src[i] - cs) * (tgt[i] - ct).transpose();
  return h;
}

// The search's rotation before: JacobiSVD, with Kabsch's fix for a reflection.
bool jacobiKabsch(const Eigen::Matrix3d& h, Eigen::Matrix3d& r) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d sv = svd.singularValues();
  if (!(sv[0] > 1e-18) || !(sv[1] > 1e-6 * sv[0])) return false;
  Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
  fix(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  r = svd.matrixV() * fix * svd.matrixU().transpose();
  return true;
}

Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

// n points with spreads `axes` along the axes of a random frame.
std::vector<Eigen::Vector3d> cloud(std::mt19937& rng, const Eigen::Vector3d& axes, int n = 200) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Matrix3d frame = randomRotation(rng);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i)
    pts.push_back(frame * Eigen::Vector3d(axes[0] * u(rng), axes[1] * u(rng), axes[2] * u(rng)) +
                  Eigen::Vector3d(0.1, -0.2, 0.7));
  return pts;
}

}  // namespace

TEST(KabschRotation, RecoversKnownRotationsForwardAndInverse) {
  std::mt19937 rng(3);
  // A solid, a flat part (rank 2: a plane), and thin ones on both sides of the fast path's
  // bound (second singular value 1e-3 of the first: spreads 0.0316 apart) down to near
  // JacobiSVD's own (1e-6: spreads 1e-3 apart).
  const std::vector<Eigen::Vector3d> shapes = {{0.1, 0.07, 0.05},   {0.1, 0.06, 0.0},   {0.1, 0.004, 0.001},
                                               {0.1, 0.0033, 0.0},  {0.1, 0.0030, 0.0}, {0.1, 2e-4, 1e-5}};
  for (const Eigen::Vector3d& axes : shapes) {
    for (int trial = 0; trial < 20; ++trial) {
      const std::vector<Eigen::Vector3d> src = cloud(rng, axes);
      const Eigen::Matrix3d rot = randomRotation(rng);
      const Eigen::Vector3d t(0.3, -0.1, 0.9);
      std::vector<Eigen::Vector3d> tgt;
      for (const auto& p : src) tgt.push_back(rot * p + t);
      Eigen::Matrix3d got;
      ASSERT_TRUE(kabschRotation(crossCovariance(src, tgt), got)) << axes.transpose();
      EXPECT_LT((got - rot).cwiseAbs().maxCoeff(), 1e-9) << axes.transpose();
      // The inverse: target back onto source.
      Eigen::Matrix3d back;
      ASSERT_TRUE(kabschRotation(crossCovariance(tgt, src), back));
      EXPECT_LT((back - rot.transpose()).cwiseAbs().maxCoeff(), 1e-9) << axes.transpose();
    }
  }
}

TEST(KabschRotation, IsJacobiSvdsKabschOnNoisyCorrespondences) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  int fast = 0;
  for (const Eigen::Vector3d& axes : {Eigen::Vector3d(0.1, 0.07, 0.05), Eigen::Vector3d(0.1, 0.05, 0.0),
                                      Eigen::Vector3d(0.1, 0.004, 0.0), Eigen::Vector3d(0.1, 1e-4, 0.0)}) {
    for (int trial = 0; trial < 50; ++trial) {
      const std::vector<Eigen::Vector3d> src = cloud(rng, axes);
      const Eigen::Matrix3d rot = randomRotation(rng);
      std::vector<Eigen::Vector3d> tgt;
      for (const auto& p : src) tgt.push_back(rot * p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
      const Eigen::Matrix3d h = crossCovariance(src, tgt);
      Eigen::Matrix3d got, want;
      ASSERT_EQ(kabschRotation(h, got), jacobiKabsch(h, want));
      EXPECT_LT((got - want).cwiseAbs().maxCoeff(), 1e-12) << axes.transpose();
      EXPECT_NEAR(got.determinant(), 1.0, 1e-12);
      EXPECT_LT((got * got.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
      const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h);
      fast += svd.singularValues()[1] > 1e-3 * svd.singularValues()[0];
    }
  }
  EXPECT_GE(fast, 100);  // the fast path was taken (the first two shapes) ...
  EXPECT_LT(fast, 200);  // ... and the fallback too (the thinnest)
}

TEST(KabschRotation, ReflectedDataGetsARotationNotAMirror) {
  std::mt19937 rng(9);
  const std::vector<Eigen::Vector3d> src = cloud(rng, {0.1, 0.07, 0.05});
  std::vector<Eigen::Vector3d> tgt;
  for (const auto& p : src) tgt.push_back(Eigen::Vector3d(-p.x(), p.y(), p.z()));  // a mirror image
  const Eigen::Matrix3d h = crossCovariance(src, tgt);
  Eigen::Matrix3d got, want;
  ASSERT_TRUE(kabschRotation(h, got));
  ASSERT_TRUE(jacobiKabsch(h, want));
  EXPECT_NEAR(got.determinant(), 1.0, 1e-12);
  EXPECT_LT((got - want).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(KabschRotation, RefusesCollinearAndCoincidentPoints) {
  std::mt19937 rng(11);
  const std::vector<Eigen::Vector3d> line = cloud(rng, {0.1, 0.0, 0.0});
  Eigen::Matrix3d r;
  EXPECT_FALSE(kabschRotation(crossCovariance(line, line), r));
  const std::vector<Eigen::Vector3d> point(10, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_FALSE(kabschRotation(crossCovariance(point, point), r));
  EXPECT_FALSE(kabschRotation(Eigen::Matrix3d::Zero(), r));
}
