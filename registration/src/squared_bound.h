#pragma once
// A distance bound as a bound on squared float distances (private to registration/).
#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl_gaml::registration::detail {

/// The largest float x whose square root (std::sqrt of a float, compared in double) is at
/// most `t`: `std::sqrt(x) <= t` exactly when `x <= squaredBound(t)`, for every float x
/// (the float square root is correctly rounded, so it never decreases). ICP compares its
/// squared distances with such bounds and takes a root only for the weights that need one.
/// A negative or NaN `t` admits nothing (-infinity); +infinity admits every number.
inline float squaredBound(double t) {
  const float inf = std::numeric_limits<float>::infinity();
  if (std::isnan(t) || t < 0.0) return -inf;
  if (std::isinf(t)) return inf;
  auto within = [t](float x) { return static_cast<double>(std::sqrt(x)) <= t; };
  float x = static_cast<float>(std::min<double>(t * t, std::numeric_limits<float>::max()));
  while (x > 0.f && !within(x)) x = std::nextafter(x, 0.f);
  while (x < inf && within(std::nextafter(x, inf))) x = std::nextafter(x, inf);
  return x;
}

}  // namespace pcl_gaml::registration::detail
