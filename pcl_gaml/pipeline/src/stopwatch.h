#pragma once
// Milliseconds since a point of the steady clock: the stage times the pipeline reports.
#include <chrono>

namespace pcl_gaml::detail {

using Clock = std::chrono::steady_clock;

inline double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

}  // namespace pcl_gaml::detail
