// The dense search's uniform rotation starts and its voxel-grid correspondences.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

#include "../../registration/src/model_point_index.h"  // test-only: the private index
#include "dense_search_scene.h"
#include "synthetic_votes.h"

using namespace pcl_gaml;
using namespace pcl_gaml::registration;
using namespace pcl_gaml::test;

namespace {
Fixture withUniformRotations(int count) {
  Fixture f;
  DensePoseSearchConfig c = f.search.config();
  c.uniform_rotations = count;
  f.search.setConfig(c);
  return f;
}
}  // namespace

TEST(DenseSearchStarts, UniformRotationsCoverAllOfSO3) {
  Fixture f = withUniformRotations(96);
  const std::vector<Pose> starts = f.search.starts(f.truth);
  ASSERT_EQ(starts.size(), 24u + 96u);
  double closest_pair = M_PI;
  for (size_t i = 24; i < starts.size(); ++i) {
    EXPECT_NEAR(starts[i].R.determinant(), 1.0, 1e-9);
    for (size_t j = 24; j < i; ++j) closest_pair = std::min(closest_pair, Pose::rotationError(starts[i], starts[j]));
  }
  // Spread out (no two alike) and covering: every random rotation has a start within 50
  // degrees (the widest gap between 96 rotations spread evenly is about 45).
  EXPECT_GT(closest_pair, 10.0 * M_PI / 180.0);
  std::mt19937 rng(3);
  double worst = 0.0;
  for (int k = 0; k < 500; ++k) {
    const Pose target{test::randomPose(rng).R, f.truth.t};
    double nearest = M_PI;
    for (size_t i = 24; i < starts.size(); ++i) nearest = std::min(nearest, Pose::rotationError(starts[i], target));
    worst = std::max(worst, nearest);
  }
  EXPECT_LT(worst, 50.0 * M_PI / 180.0);
  // The default search has them too.
  DensePoseSearch by_default;
  by_default.setModelPoints(f.model);
  EXPECT_EQ(by_default.starts(f.truth).size(), 24u + 144u);
  // Not with kNone: that refines the start alone.
  DensePoseSearchConfig none = f.search.config();
  none.hypotheses = RotationHypotheses::kNone;
  f.search.setConfig(none);
  EXPECT_EQ(f.search.starts(f.truth).size(), 1u);
}

// Starts turned obliquely (about no principal axis) by 60 to 120 degrees are not all near a
// turn of the principal frame: some the cube search cannot recover. With the uniform
// rotations every one of them is recovered.
TEST(DenseSearchStarts, ObliquelyTurnedStartsAreRecoveredWithUniformRotations) {
  Fixture cube_only;
  Fixture uniform = withUniformRotations(96);
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  int cube_failures = 0;
  for (int k = 0; k < 12; ++k) {
    const double angle = (60.0 + 5.0 * k) * M_PI / 180.0;
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(angle, Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized()).toRotationMatrix();
    const Pose turned{cube_only.truth.R * turn, cube_only.truth.t};
    if (add(cube_only.model, turned, cube_only.truth) < 0.2 * kDiameter) continue;
    cube_failures += add(cube_only.model, cube_only.search.search(turned).pose, cube_only.truth) > 0.1 * kDiameter;
    EXPECT_LT(add(uniform.model, uniform.search.search(turned).pose, uniform.truth), 0.02 * kDiameter) << k;
  }
  EXPECT_GE(cube_failures, 1);
  RecordProperty("cube_failures", cube_failures);
}

// The grid's answers against the kd-tree's: exact near the surface, and never farther than
// the exact nearest plus a cell's diagonal elsewhere; far queries fall back to the tree.
TEST(DenseSearchStarts, GridNearestPointsMatchTheKdTree) {
  Fixture f;
  std::vector<float> xyz;
  for (const auto& p : f.model) xyz.insert(xyz.end(), p.data(), p.data() + 3);
  const ModelPointIndex index(xyz);
  std::mt19937 rng(9);
  std::normal_distribution<float> near(0.f, 0.003f);
  std::uniform_real_distribution<float> anywhere(-0.4f, 0.4f);
  std::vector<float> surface, space;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3f& p = f.model[rng() % f.model.size()];
    for (int c = 0; c < 3; ++c) surface.push_back(p[c] + near(rng));
    for (int c = 0; c < 3; ++c) space.push_back(anywhere(rng));
  }
  std::vector<int> fast_i, exact_i;
  std::vector<float> fast_d2, exact_d2;
  index.nearestFast(surface, fast_i, fast_d2);
  index.nearest(surface, exact_i, exact_d2);
  int same = 0;
  for (size_t q = 0; q < fast_i.size(); ++q) same += std::abs(fast_d2[q] - exact_d2[q]) <= 1e-12f;
  EXPECT_GT(same, 1960) << "of 2000 queries within 3 mm of the surface";

  index.nearestFast(space, fast_i, fast_d2);
  index.nearest(space, exact_i, exact_d2);
  // Asked for the answers' coordinates too: the same answers, each with its model point's.
  for (const std::vector<float>* queries : {&surface, &space}) {
    std::vector<int> i_plain, i_xyz;
    std::vector<float> d_plain, d_xyz, xyz;
    index.nearestFast(*queries, i_plain, d_plain);
    index.nearestFast(*queries, i_xyz, d_xyz, std::numeric_limits<float>::infinity(), &xyz);
    ASSERT_EQ(i_xyz, i_plain);
    ASSERT_EQ(d_xyz, d_plain);
    ASSERT_EQ(xyz.size(), 3 * i_xyz.size());
    for (size_t q = 0; q < i_xyz.size(); ++q)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(xyz[3 * q + c], index.point(i_xyz[q])[c]) << q;
  }
  const float box_diagonal = 0.26f;  // the model's box diagonal is below this
  for (size_t q = 0; q < fast_i.size(); ++q) {
    ASSERT_GE(fast_d2[q], exact_d2[q] - 1e-9f);
    const Eigen::Vector3f m = f.model[fast_i[q]];
    ASSERT_NEAR((m - Eigen::Vector3f(space[3 * q], space[3 * q + 1], space[3 * q + 2])).squaredNorm(), fast_d2[q], 1e-6f);
    // Inside the grid: at most one cell diagonal farther. Outside: the tree's eps = 0.5.
    ASSERT_LE(std::sqrt(fast_d2[q]), std::max(std::sqrt(exact_d2[q]) + 1.74f * box_diagonal / 32.f,
                                              1.5f * std::sqrt(exact_d2[q]) + 1e-6f))
        << q;
  }
}

// With a bound the caller needs no farther answer than: the same answers inside the grid,
// and a query outside it gets -1 / infinity only when no model point is within the bound.
TEST(DenseSearchStarts, GridNearestWithABoundSkipsOnlyQueriesBeyondIt) {
  Fixture f;
  std::vector<float> xyz;
  for (const auto& p : f.model) xyz.insert(xyz.end(), p.data(), p.data() + 3);
  const ModelPointIndex index(xyz);
  const float beyond = 0.9f * index.gridMargin();
  ASSERT_GT(beyond, 0.f);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> anywhere(-0.6f, 0.6f);
  std::vector<float> space;
  for (int k = 0; k < 3000; ++k)
    for (int c = 0; c < 3; ++c) space.push_back(anywhere(rng));
  std::vector<int> bounded_i, free_i, exact_i;
  std::vector<float> bounded_d2, free_d2, exact_d2;
  index.nearestFast(space, bounded_i, bounded_d2, beyond);
  index.nearestFast(space, free_i, free_d2);
  index.nearest(space, exact_i, exact_d2);
  int skipped = 0;
  for (size_t q = 0; q < bounded_i.size(); ++q) {
    if (bounded_i[q] < 0) {
      ++skipped;
      EXPECT_TRUE(std::isinf(bounded_d2[q]));
      EXPECT_GT(std::sqrt(exact_d2[q]), beyond) << q;
    } else {
      EXPECT_EQ(bounded_i[q], free_i[q]) << q;
      EXPECT_EQ(bounded_d2[q], free_d2[q]) << q;
    }
  }
  EXPECT_GT(skipped, 100) << "most of a 1.2 m cube lies outside the model's grid";
  {
    std::vector<int> i_xyz;
    std::vector<float> d_xyz, xyz;
    index.nearestFast(space, i_xyz, d_xyz, beyond, &xyz);
    ASSERT_EQ(i_xyz, bounded_i);
    ASSERT_EQ(d_xyz, bounded_d2);
    for (size_t q = 0; q < i_xyz.size(); ++q)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(xyz[3 * q + c], i_xyz[q] < 0 ? 0.f : index.point(i_xyz[q])[c]) << q;
  }
  // A bound beyond the grid's margin: a query outside the grid is skipped only when the
  // model's box is farther than the bound; nearer ones get the tree's answer, as without one.
  const float wide = 2.f * index.gridMargin();
  Eigen::Vector3f lo = f.model[0], hi = f.model[0];
  for (const auto& p : f.model) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  index.nearestFast(space, bounded_i, bounded_d2, wide);
  int wide_skipped = 0, outside_answered = 0;
  for (size_t q = 0; q < bounded_i.size(); ++q) {
    const Eigen::Vector3f p(space[3 * q], space[3 * q + 1], space[3 * q + 2]);
    const Eigen::Vector3f out = (lo - p).cwiseMax(p - hi).cwiseMax(0.f);
    if (bounded_i[q] < 0) {
      ++wide_skipped;
      EXPECT_TRUE(std::isinf(bounded_d2[q]));
      EXPECT_GT(out.norm(), wide) << q;
    } else {
      EXPECT_EQ(bounded_i[q], free_i[q]) << q;
      EXPECT_EQ(bounded_d2[q], free_d2[q]) << q;
      // Past the grid's far edge (the margin plus at most one cell) on some axis.
      outside_answered += out.maxCoeff() > 1.2f * index.gridMargin();
    }
  }
  EXPECT_GT(wide_skipped, 100);
  EXPECT_GT(outside_answered, 0) << "queries outside the grid but within the bound still get their point";
}

// A model of more points than 16-bit indices hold takes the 32-bit grid.
TEST(DenseSearchStarts, GridNearestOfALargeModelMatchesTheKdTree) {
  std::mt19937 rng(2);
  std::normal_distribution<float> g(0.f, 1.f);
  std::vector<float> xyz;
  for (int k = 0; k < 70000; ++k) {  // a sphere of radius 5 cm
    Eigen::Vector3f p(g(rng), g(rng), g(rng));
    p = 0.05f * p.normalized();
    xyz.insert(xyz.end(), p.data(), p.data() + 3);
  }
  const ModelPointIndex index(xyz);
  std::vector<float> near;
  for (int k = 0; k < 1000; ++k) {
    Eigen::Vector3f p(g(rng), g(rng), g(rng));
    p = (0.05f + 0.002f * g(rng)) * p.normalized();
    near.insert(near.end(), p.data(), p.data() + 3);
  }
  std::vector<int> fast_i, exact_i;
  std::vector<float> fast_d2, exact_d2;
  index.nearestFast(near, fast_i, fast_d2);
  index.nearest(near, exact_i, exact_d2);
  // Cells hold 8 of the many points near them: the answer is the point it names, and off
  // the exact nearest by at most a cell's diagonal (box diagonal 0.17 m / 32).
  for (size_t q = 0; q < fast_i.size(); ++q) {
    ASSERT_GE(fast_i[q], 0);
    ASSERT_LT(fast_i[q], 70000);
    const Eigen::Vector3f m(xyz[3 * fast_i[q]], xyz[3 * fast_i[q] + 1], xyz[3 * fast_i[q] + 2]);
    ASSERT_NEAR((m - Eigen::Vector3f(near[3 * q], near[3 * q + 1], near[3 * q + 2])).squaredNorm(), fast_d2[q], 1e-9f);
    ASSERT_LE(std::sqrt(fast_d2[q]), std::sqrt(exact_d2[q]) + 1.74f * 0.1733f / 32.f) << q;
  }
}

// pointsNear: the points within the distance of the posed model surface, by the exact
// nearest distance (a few exactly at the boundary may go either way).
TEST(DenseSearchStarts, PointsNearThePosedModelAreThoseWithinTheDistance) {
  Fixture f;
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> around(-0.15f, 0.15f);
  std::vector<Eigen::Vector3f> points;
  const Eigen::Vector3d centre = f.truth * Eigen::Vector3d::Zero();
  for (int k = 0; k < 3000; ++k)
    points.push_back(centre.cast<float>() + Eigen::Vector3f(around(rng), around(rng), around(rng)));
  const double limit = 0.02;
  const std::vector<int> near = f.search.pointsNear(f.truth, points, limit);
  std::vector<bool> in(points.size(), false);
  for (int i : near) in[static_cast<size_t>(i)] = true;
  int agree = 0, inside = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d q = f.truth.inverse() * points[i].cast<double>();
    double best = 1e9;
    for (const auto& m : f.model) best = std::min(best, (m.cast<double>() - q).norm());
    inside += best <= limit;
    agree += in[i] == (best <= limit);
  }
  EXPECT_GT(inside, 200);
  EXPECT_GE(agree, static_cast<int>(points.size()) - 5);
}

TEST(DenseSearchStarts, GridCorrespondencesGiveTheKdTreesPose) {
  Fixture f;
  const Pose start = test::perturb(f.truth, 15.0 * M_PI / 180.0, 0.01, f.rng);
  const DensePoseSearchResult fast = f.search.search(start);
  DensePoseSearchConfig exact_config = f.search.config();
  exact_config.fast_correspondences = false;
  f.search.setConfig(exact_config);
  const DensePoseSearchResult exact = f.search.search(start);
  EXPECT_LT(add(f.model, fast.pose, f.truth), 0.01 * kDiameter);
  EXPECT_LT(add(f.model, fast.pose, exact.pose), 0.005 * kDiameter);
  EXPECT_NEAR(fast.score, exact.score, 0.01);
}

// The grid's cells are filled as queries reach them: an index's answers do not depend on
// which queries came first, and fresh indexes shared by several threads, each asking at
// once (as copies of a search do), answer as one thread alone.
TEST(DenseSearchStarts, GridCellsFilledOnFirstQueryAnswerTheSameInAnyOrderAndThread) {
  Fixture f;
  std::vector<float> xyz;
  for (const auto& p : f.model) xyz.insert(xyz.end(), p.data(), p.data() + 3);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> anywhere(-0.2f, 0.2f);
  std::vector<float> queries;
  for (int k = 0; k < 6000; ++k)
    for (int c = 0; c < 3; ++c) queries.push_back(anywhere(rng));
  std::vector<int> ref_i;
  std::vector<float> ref_d2;
  ModelPointIndex(xyz).nearestFast(queries, ref_i, ref_d2);
  // The same queries in reverse, in halves, on another fresh index.
  {
    const ModelPointIndex index(xyz);
    const size_t n = queries.size() / 3;
    std::vector<float> back;
    for (size_t q = n; q-- > 0;) back.insert(back.end(), &queries[3 * q], &queries[3 * q] + 3);
    std::vector<int> i1, i2;
    std::vector<float> d1, d2;
    index.nearestFast(std::vector<float>(back.begin() + back.size() / 2, back.end()), i2, d2);
    index.nearestFast(std::vector<float>(back.begin(), back.begin() + back.size() / 2), i1, d1);
    i1.insert(i1.end(), i2.begin(), i2.end());
    d1.insert(d1.end(), d2.begin(), d2.end());
    for (size_t q = 0; q < n; ++q) {
      ASSERT_EQ(i1[n - 1 - q], ref_i[q]) << q;
      ASSERT_EQ(d1[n - 1 - q], ref_d2[q]) << q;
    }
  }
  for (int round = 0; round < 3; ++round) {
    const ModelPointIndex index(xyz);
    std::vector<std::vector<int>> got_i(4);
    std::vector<std::vector<float>> got_d2(4);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
      threads.emplace_back([&, t] { index.nearestFast(queries, got_i[t], got_d2[t]); });
    for (auto& t : threads) t.join();
    for (int t = 0; t < 4; ++t) {
      EXPECT_EQ(got_i[t], ref_i) << "thread " << t;
      EXPECT_EQ(got_d2[t], ref_d2) << "thread " << t;
    }
  }
}
