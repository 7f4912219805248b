// Symmetry detection on meshes whose symmetries are known exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "pcl_gaml/error.h"
#include "pcl_gaml/object_model.h"
#include "pcl_gaml/symmetry.h"
#include "test_meshes.h"

using namespace pcl_gaml;
using gaml_test::makeBox;
using gaml_test::makeCylinder;
using gaml_test::makeSquarePyramid;
using gaml_test::transformed;

namespace {

constexpr double kPi = 3.14159265358979323846;

double angleOf(const Eigen::Isometry3d& t) { return Eigen::AngleAxisd(t.linear()).angle(); }
Eigen::Vector3d axisOf(const Eigen::Isometry3d& t) { return Eigen::AngleAxisd(t.linear()).axis(); }

/// Largest distance a transform moves `p` from where it should stay (a point on every axis).
double moves(const Eigen::Isometry3d& t, const Eigen::Vector3d& p) { return (t * p - p).norm(); }

/// The transforms that map the mesh onto itself must really do so.
void expectAllFit(const TriangleMesh& mesh, const std::vector<Eigen::Isometry3d>& transforms) {
  const double d = mesh.diameter();
  for (size_t i = 0; i < transforms.size(); ++i) {
    const SymmetryFit f = symmetryFit(mesh, d, transforms[i]);
    EXPECT_LT(f.mean, 0.005 * d) << "transform " << i;
    EXPECT_LT(f.quantile, 0.02 * d) << "transform " << i;
  }
}

/// An L of three boxes of different sizes: no symmetry at all.
TriangleMesh makeAsymmetric() {
  TriangleMesh m = makeBox({0.f, 0.f, 0.f}, {0.12f, 0.04f, 0.03f});
  m.append(makeBox({0.f, 0.04f, 0.f}, {0.03f, 0.09f, 0.03f}));
  m.append(makeBox({0.f, 0.f, 0.03f}, {0.02f, 0.02f, 0.05f}));
  return m;
}

}  // namespace

TEST(SymmetryDetection, CylinderCappedAtBothEndsIsContinuousWithAFlip) {
  const TriangleMesh cyl = makeCylinder(0.03f, -0.05f, 0.05f, 64);
  const ObjectSymmetry s = detectSymmetries(cyl, cyl.diameter());
  ASSERT_EQ(s.continuous.size(), 1u) << s.describe();
  EXPECT_GT(std::abs(s.continuous[0].axis.dot(Eigen::Vector3d::UnitZ())), 0.9999);
  EXPECT_LT(s.continuous[0].offset.head<2>().norm(), 1e-6);  // a point on the z axis
  // One flip stands for all (continuous turn x flip); it is a half turn about an axis in xy.
  ASSERT_EQ(s.discrete.size(), 1u) << s.describe();
  EXPECT_NEAR(angleOf(s.discrete[0]), kPi, 1e-6);
  EXPECT_LT(std::abs(axisOf(s.discrete[0]).z()), 1e-6);
  EXPECT_LT(moves(s.discrete[0], Eigen::Vector3d::Zero()), 1e-6);
  expectAllFit(cyl, s.expand(12));
  EXPECT_EQ(s.expand(12).size(), 23u);  // 12 turns x {identity, flip}, minus the identity
  EXPECT_EQ(s.expand(12, true).size(), 24u);
}

TEST(SymmetryDetection, OpenCupIsContinuousWithoutFlip) {
  const TriangleMesh cup = makeCylinder(0.03f, 0.f, 0.08f, 64, /*top_cap=*/false);
  const ObjectSymmetry s = detectSymmetries(cup, cup.diameter());
  ASSERT_EQ(s.continuous.size(), 1u) << s.describe();
  EXPECT_GT(std::abs(s.continuous[0].axis.z()), 0.9999);
  EXPECT_TRUE(s.discrete.empty()) << s.describe();
}

TEST(SymmetryDetection, BoxWithThreeSidesHasTheThreeHalfTurns) {
  const Eigen::Vector3f lo(-0.09f, -0.03f, 0.01f), hi(0.11f, 0.07f, 0.06f);
  const TriangleMesh box = makeBox(lo, hi);
  const ObjectSymmetry s = detectSymmetries(box, box.diameter());
  EXPECT_TRUE(s.continuous.empty());
  ASSERT_EQ(s.discrete.size(), 3u) << s.describe();
  const Eigen::Vector3d centre = (0.5f * (lo + hi)).cast<double>();
  bool about[3] = {false, false, false};
  for (const auto& t : s.discrete) {
    EXPECT_NEAR(angleOf(t), kPi, 1e-6);
    EXPECT_LT(moves(t, centre), 1e-6);  // about the box centre, not the origin
    for (int k = 0; k < 3; ++k) about[k] = about[k] || std::abs(axisOf(t)[k]) > 0.99999;
  }
  EXPECT_TRUE(about[0] && about[1] && about[2]);
  expectAllFit(box, s.discrete);
}

TEST(SymmetryDetection, CubeHasTheTwentyThreeRotations) {
  const TriangleMesh cube = makeBox({-0.05f, -0.05f, -0.05f}, {0.05f, 0.05f, 0.05f});
  const ObjectSymmetry s = detectSymmetries(cube, cube.diameter());
  EXPECT_TRUE(s.continuous.empty()) << s.describe();
  ASSERT_EQ(s.discrete.size(), 23u) << s.describe();
  int quarter = 0, third = 0, half = 0;
  for (const auto& t : s.discrete) {
    const double a = angleOf(t);
    quarter += std::abs(a - kPi / 2) < 1e-6;
    third += std::abs(a - 2 * kPi / 3) < 1e-6;
    half += std::abs(a - kPi) < 1e-6;
  }
  EXPECT_EQ(quarter, 6);  // +-90 degrees about 3 face axes
  EXPECT_EQ(third, 8);    // +-120 about 4 diagonals
  EXPECT_EQ(half, 9);     // 3 face axes + 6 edge axes
  expectAllFit(cube, s.discrete);
}

TEST(SymmetryDetection, SquarePyramidIsFourFoldWithoutFlips) {
  const TriangleMesh pyr = makeSquarePyramid(0.1f, 0.07f);
  const ObjectSymmetry s = detectSymmetries(pyr, pyr.diameter());
  EXPECT_TRUE(s.continuous.empty());
  ASSERT_EQ(s.discrete.size(), 3u) << s.describe();
  for (const auto& t : s.discrete) EXPECT_GT(std::abs(axisOf(t).z()), 0.99999);
  std::vector<double> angles;
  for (const auto& t : s.discrete) angles.push_back(angleOf(t));
  std::sort(angles.begin(), angles.end());
  EXPECT_NEAR(angles[0], kPi / 2, 1e-6);
  EXPECT_NEAR(angles[1], kPi / 2, 1e-6);  // +90 and -90 (270) both have angle 90
  EXPECT_NEAR(angles[2], kPi, 1e-6);
}

TEST(SymmetryDetection, AsymmetricShapeHasNone) {
  const TriangleMesh m = makeAsymmetric();
  const ObjectSymmetry s = detectSymmetries(m, m.diameter());
  EXPECT_TRUE(s.empty()) << s.describe();
  EXPECT_EQ(s.describe(), "none");
}

TEST(SymmetryDetection, SmallFeatureBreaksTheSymmetry) {
  // A box with a small block on one face: 2-fold about that face's axis only. The block is
  // 8% of the area, so the high percentile (not the mean) is what rejects the other turns.
  TriangleMesh m = makeBox({-0.1f, -0.05f, -0.03f}, {0.1f, 0.05f, 0.03f});
  m.append(makeBox({-0.02f, -0.02f, 0.03f}, {0.02f, 0.02f, 0.06f}));
  const ObjectSymmetry s = detectSymmetries(m, m.diameter());
  ASSERT_EQ(s.discrete.size(), 1u) << s.describe();
  EXPECT_GT(std::abs(axisOf(s.discrete[0]).z()), 0.99999);
  // The half turn about x puts the block under the box: its mean distance is small, the
  // 95th percentile is not.
  Eigen::Isometry3d flip_x = Eigen::Isometry3d::Identity();
  flip_x.linear() = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const SymmetryFit f = symmetryFit(m, m.diameter(), flip_x);
  EXPECT_LT(f.mean, 0.01 * m.diameter());
  EXPECT_GT(f.quantile, 0.03 * m.diameter());
}

TEST(SymmetryDetection, FoundInTheFrameOfAMovedMesh) {
  Eigen::Isometry3f move = Eigen::Isometry3f::Identity();
  move.linear() = (Eigen::AngleAxisf(0.7f, Eigen::Vector3f(1, 2, 3).normalized()) *
                   Eigen::AngleAxisf(-1.1f, Eigen::Vector3f::UnitX()))
                      .toRotationMatrix();
  move.translation() = Eigen::Vector3f(0.3f, -0.2f, 0.5f);
  const Eigen::Isometry3d moved = move.cast<double>();

  const TriangleMesh cyl = transformed(makeCylinder(0.03f, -0.05f, 0.05f, 64), move);
  const ObjectSymmetry sc = detectSymmetries(cyl, cyl.diameter());
  ASSERT_EQ(sc.continuous.size(), 1u) << sc.describe();
  const Eigen::Vector3d axis = moved.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_GT(std::abs(sc.continuous[0].axis.dot(axis)), 0.9999);
  // The offset lies on the moved axis.
  const Eigen::Vector3d off = sc.continuous[0].offset - moved.translation();
  EXPECT_LT((off - off.dot(axis) * axis).norm(), 1e-5);
  EXPECT_EQ(sc.discrete.size(), 1u);

  const Eigen::Vector3f lo(-0.09f, -0.03f, 0.01f), hi(0.11f, 0.07f, 0.06f);
  const TriangleMesh box = transformed(makeBox(lo, hi), move);
  const ObjectSymmetry sb = detectSymmetries(box, box.diameter());
  ASSERT_EQ(sb.discrete.size(), 3u) << sb.describe();
  const Eigen::Vector3d centre = moved * (0.5f * (lo + hi)).cast<double>();
  for (const auto& t : sb.discrete) {
    EXPECT_LT(moves(t, centre), 1e-5);
    // The symmetry seen in the original frame is a half turn about a coordinate axis.
    const Eigen::Vector3d a = moved.linear().transpose() * axisOf(t);
    EXPECT_GT(a.cwiseAbs().maxCoeff(), 0.99999);
  }

  const TriangleMesh cube = transformed(makeBox({-0.05f, -0.05f, -0.05f}, {0.05f, 0.05f, 0.05f}), move);
  EXPECT_EQ(detectSymmetries(cube, cube.diameter()).discrete.size(), 23u);
  const TriangleMesh pyr = transformed(makeSquarePyramid(0.1f, 0.07f), move);
  EXPECT_EQ(detectSymmetries(pyr, pyr.diameter()).discrete.size(), 3u);
}

TEST(SymmetryDetection, FitOfIdentityIsZeroAndOfAWrongTurnIsLarge) {
  const TriangleMesh box = makeBox({-0.1f, -0.03f, -0.02f}, {0.1f, 0.03f, 0.02f});
  const double d = box.diameter();
  EXPECT_LT(symmetryFit(box, d, Eigen::Isometry3d::Identity()).quantile, 1e-6);
  Eigen::Isometry3d quarter = Eigen::Isometry3d::Identity();
  quarter.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_GT(symmetryFit(box, d, quarter).mean, 0.03 * d);
}

TEST(SymmetryDetection, RejectsBadInput) {
  const TriangleMesh box = makeBox({0.f, 0.f, 0.f}, {0.1f, 0.1f, 0.2f});
  EXPECT_THROW(detectSymmetries(box, 0.0), InvalidInput);
  EXPECT_THROW(detectSymmetries(TriangleMesh{}, 1.0), InvalidInput);
  SymmetryDetectionConfig bad;
  bad.percentile = 1.5;
  EXPECT_THROW(detectSymmetries(box, box.diameter(), bad), InvalidInput);
  bad = {};
  bad.max_order = 1;
  EXPECT_THROW(detectSymmetries(box, box.diameter(), bad), InvalidInput);
}

TEST(ObjectSymmetry, ExpandAndValidate) {
  ObjectSymmetry s;
  EXPECT_TRUE(s.empty());
  EXPECT_TRUE(s.expand(10).empty());
  EXPECT_EQ(s.expand(10, true).size(), 1u);
  ContinuousSymmetry c;
  c.axis = Eigen::Vector3d::UnitX();
  c.offset = Eigen::Vector3d(0, 1, 0);
  s.continuous.push_back(c);
  EXPECT_FALSE(s.empty());
  const auto all = s.expand(8, true);
  ASSERT_EQ(all.size(), 8u);
  EXPECT_TRUE(all[0].isApprox(Eigen::Isometry3d::Identity()));
  for (size_t k = 0; k < all.size(); ++k) {
    EXPECT_NEAR(angleOf(all[k]), std::min(k, 8 - k) * kPi / 4, 1e-9);
    EXPECT_LT(moves(all[k], Eigen::Vector3d(5, 1, 0)), 1e-12);  // points on the axis stay
  }
  EXPECT_THROW(s.expand(0), InvalidInput);
  EXPECT_NO_THROW(s.validate("obj"));
  s.continuous[0].axis = Eigen::Vector3d(0, 0, 2);
  EXPECT_THROW(s.validate("obj"), InvalidInput);
  s.continuous.clear();
  Eigen::Isometry3d mirror = Eigen::Isometry3d::Identity();
  mirror.linear()(0, 0) = -1;  // a reflection is not a rigid motion
  s.discrete.push_back(mirror);
  EXPECT_THROW(s.validate("obj"), InvalidInput);
}

// The most expensive of the shapes above (23 accepted transforms, group closure): each one
// maps every corner of the cube onto a corner, and no two are the same. Its time is
// bench_core's BM_DetectSymmetriesCube.
TEST(SymmetryDetection, ACubeHasItsTwentyThreeTurnsEachMappingCornersOntoCorners) {
  const TriangleMesh cube = makeBox({-0.05f, -0.05f, -0.05f}, {0.05f, 0.05f, 0.05f});
  const ObjectSymmetry s = detectSymmetries(cube, cube.diameter());
  ASSERT_EQ(s.discrete.size(), 23u);
  EXPECT_TRUE(s.continuous.empty());
  std::vector<Eigen::Vector3d> corners;
  for (int k = 0; k < 8; ++k) corners.emplace_back(k & 1 ? 0.05 : -0.05, k & 2 ? 0.05 : -0.05, k & 4 ? 0.05 : -0.05);
  for (size_t i = 0; i < s.discrete.size(); ++i) {
    const Eigen::Isometry3d& T = s.discrete[i];
    EXPECT_GT((T.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-3) << "transform " << i << " is the identity";
    for (const Eigen::Vector3d& c : corners) {
      double nearest = 1e9;
      for (const Eigen::Vector3d& d : corners) nearest = std::min(nearest, (T * c - d).norm());
      EXPECT_LT(nearest, 1e-3) << "transform " << i << " moves corner " << c.transpose() << " off the cube";
    }
    for (size_t j = 0; j < i; ++j)
      EXPECT_GT((T.linear() - s.discrete[j].linear()).norm(), 1e-3) << "transforms " << i << " and " << j;
  }
}

TEST(ObjectModelSymmetry, DetectAndSetKeepTheFlagConsistent) {
  ObjectModel m;
  m.mesh = makeBox({-0.09f, -0.03f, 0.01f}, {0.11f, 0.07f, 0.06f});
  m.updateFromMesh(false);
  m.detectSymmetry();
  EXPECT_TRUE(m.symmetric);
  EXPECT_EQ(m.symmetry.discrete.size(), 3u);
  m.setSymmetry({});
  EXPECT_FALSE(m.symmetric);
  m.mesh = makeAsymmetric();
  m.updateFromMesh(false);
  m.symmetric = true;  // a flag set by hand...
  m.detectSymmetry();  // ...is replaced by what the mesh has
  EXPECT_FALSE(m.symmetric);
  ObjectModel unset;
  unset.mesh = m.mesh;  // diameter not set
  EXPECT_THROW(unset.detectSymmetry(), InvalidInput);
}
