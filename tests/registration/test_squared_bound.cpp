// detail::squaredBound: comparing a squared float distance with it decides as comparing the
// distance (std::sqrt of the float) with the bound, on every float near the bound.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "../../registration/src/squared_bound.h"  // test-only: the private helper

using pcl_gaml::registration::detail::squaredBound;

TEST(SquaredBound, DecidesAsTheDistanceDoesOnEveryFloatNearTheBound) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> exponent(-12.0, 3.0);
  std::vector<double> bounds = {0.0, 1e-30, 0.02 * 0.18, 0.03 * 0.18, 0.3 * 0.18, 0.05 * 0.18, 1.0, 2.0, 0.1};
  for (int k = 0; k < 2000; ++k) bounds.push_back(std::pow(10.0, exponent(rng)));
  int admitted = 0;
  for (const double t : bounds) {
    const float b = squaredBound(t);
    // Every float within 64 steps of the bound, both ways, and of t * t.
    for (const float centre : {b, static_cast<float>(t * t)}) {
      float x = centre;
      for (int s = 0; s < 64 && x > 0.f; ++s) x = std::nextafter(x, 0.f);
      for (int s = 0; s < 129; ++s, x = std::nextafter(x, std::numeric_limits<float>::infinity())) {
        const bool by_distance = static_cast<double>(std::sqrt(x)) <= t;
        ASSERT_EQ(x <= b, by_distance) << "t " << t << ", x " << x;
        admitted += by_distance;
      }
    }
  }
  EXPECT_GT(admitted, 1000);
}

TEST(SquaredBound, EdgesAdmitNothingOrEverything) {
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(squaredBound(-1.0), -inf);
  EXPECT_EQ(squaredBound(std::nan("")), -inf);
  EXPECT_EQ(squaredBound(std::numeric_limits<double>::infinity()), inf);
  EXPECT_EQ(squaredBound(0.0), 0.f);  // only a zero distance
  EXPECT_EQ(squaredBound(1e30), std::numeric_limits<float>::max());  // every finite float's root is below 1e30
  const float nan = std::nanf("");
  EXPECT_FALSE(nan <= squaredBound(1.0));  // a NaN distance is within no bound, as its root is not
}
