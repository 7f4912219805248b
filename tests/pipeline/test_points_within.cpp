// detail::pointsWithin (the second pass's "seeds near the posed model") against every point
// tried (the squared distance summed as FLANN's exact kd-tree, which it replaced, sums it):
// the same answer on every query, near the bound too.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../../pcl_gaml/pipeline/src/points_within.h"  // test-only: the pipeline's private helper

using pcl_gaml::detail::pointsWithin;

namespace {

// Each query against every point: the least squared distance, each summed as FLANN's
// L2_Simple<float> sums it, within max_distance^2 (in double, as NearestPoint::within asks).
std::vector<char> byEveryPoint(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& queries,
                               double max_distance) {
  std::vector<char> out(queries.size(), 0);
  for (size_t q = 0; q < queries.size(); ++q) {
    float least = INFINITY;
    for (const Eigen::Vector3f& p : points) {
      float d2 = 0.f;
      for (int c = 0; c < 3; ++c) {
        const float diff = queries[q][c] - p[c];
        d2 += diff * diff;
      }
      least = std::min(least, d2);
    }
    out[q] = static_cast<double>(least) <= max_distance * max_distance;
  }
  return out;
}

// Points on a 10 cm sphere (a posed model), 0.6 m in front of the camera.
std::vector<Eigen::Vector3f> sphere(std::mt19937& rng, int n) {
  std::normal_distribution<float> g(0.f, 1.f);
  std::vector<Eigen::Vector3f> out;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3f d(g(rng), g(rng), g(rng));
    out.push_back(Eigen::Vector3f(0.02f, -0.01f, 0.6f) + 0.05f * d.normalized());
  }
  return out;
}

}  // namespace

TEST(PointsWithin, AgreesWithEveryPointTriedOnEveryQuery) {
  std::mt19937 rng(3);
  const std::vector<Eigen::Vector3f> points = sphere(rng, 2000);
  std::uniform_real_distribution<float> box(-0.15f, 0.15f);
  std::normal_distribution<float> shell(0.f, 0.01f);
  std::vector<Eigen::Vector3f> queries;
  for (int i = 0; i < 3000; ++i) {
    // Near the surface (where the bound decides), anywhere around it, and far away.
    const Eigen::Vector3f& p = points[rng() % points.size()];
    queries.push_back(p + Eigen::Vector3f(shell(rng), shell(rng), shell(rng)));
    queries.push_back(Eigen::Vector3f(0.02f, -0.01f, 0.6f) + Eigen::Vector3f(box(rng), box(rng), box(rng)));
  }
  queries.push_back(Eigen::Vector3f(5.f, 5.f, 5.f));
  queries.push_back(points[7]);  // a point itself: distance 0
  for (const double distance : {0.0, 0.001, 0.005, 0.01, 0.05, 0.3}) {
    const std::vector<char> got = pointsWithin(points, queries, distance), want = byEveryPoint(points, queries, distance);
    ASSERT_EQ(got, want) << "at " << distance << " m";
    const auto inside = std::count(got.begin(), got.end(), 1);
    if (distance >= 0.005 && distance <= 0.05) {
      EXPECT_GT(inside, 500) << distance;
      EXPECT_LT(inside, static_cast<long>(queries.size()) - 500) << distance;
    }
  }
  EXPECT_EQ(pointsWithin(points, queries, 0.0)[queries.size() - 1], 1) << "a point is within 0 of itself";
}

// Queries placed at the bound itself, along each axis and diagonally from a point: the float
// distance lands on either side of it, and the answer must be the exhaustive one either way.
TEST(PointsWithin, AgreesWithEveryPointTriedAtTheBound) {
  std::mt19937 rng(8);
  const std::vector<Eigen::Vector3f> points = sphere(rng, 300);
  const double distance = 0.004;
  std::vector<Eigen::Vector3f> queries;
  std::normal_distribution<float> g(0.f, 1.f);
  for (const Eigen::Vector3f& p : points)
    for (int k = 0; k < 8; ++k) {
      Eigen::Vector3f d = k < 3 ? Eigen::Vector3f::Unit(k) : Eigen::Vector3f(g(rng), g(rng), g(rng)).normalized();
      if (k == 7) d = Eigen::Vector3f::Ones().normalized();
      const float scale = static_cast<float>(distance) * (1.f + (static_cast<int>(rng() % 5) - 2) * 1e-7f);
      queries.push_back(p + scale * d);
    }
  const std::vector<char> got = pointsWithin(points, queries, distance);
  EXPECT_EQ(got, byEveryPoint(points, queries, distance));
  const auto inside = std::count(got.begin(), got.end(), 1);
  EXPECT_GT(inside, 0);
}

TEST(PointsWithin, EmptyAndNonFiniteInputsAreNotNear) {
  const std::vector<Eigen::Vector3f> none, one = {Eigen::Vector3f(0.f, 0.f, 1.f)};
  const Eigen::Vector3f nan = Eigen::Vector3f::Constant(std::nanf(""));
  EXPECT_EQ(pointsWithin(none, one, 1.0), std::vector<char>{0});
  EXPECT_TRUE(pointsWithin(one, none, 1.0).empty());
  EXPECT_EQ(pointsWithin(one, {nan, Eigen::Vector3f(0.f, 0.f, 1.5f)}, 1.0), (std::vector<char>{0, 1}));
  EXPECT_EQ(pointsWithin(one, {Eigen::Vector3f(0.f, 0.f, 1.5f)}, std::nan("")), std::vector<char>{0});
  EXPECT_EQ(pointsWithin(one, {Eigen::Vector3f(0.f, 0.f, 1.5f)}, -1.0), std::vector<char>{0});
  // A bound far narrower than the points' box: cells wider than the bound, the same answers.
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-10.f, 10.f);
  std::vector<Eigen::Vector3f> wide, queries;
  for (int i = 0; i < 500; ++i) wide.emplace_back(u(rng), u(rng), u(rng));
  for (int i = 0; i < 500; ++i) queries.push_back(wide[i] + Eigen::Vector3f(0.0005f * (i % 3), 0.f, 0.f));
  EXPECT_EQ(pointsWithin(wide, queries, 0.0007), byEveryPoint(wide, queries, 0.0007));
}
