#include "points_within.h"

#include <algorithm>
#include <cmath>

namespace pcl_gaml::detail {

namespace {
// The squared distance as FLANN's L2_Simple<float> computes it.
inline float flannDistance2(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  float result = 0.f;
  for (int c = 0; c < 3; ++c) {
    const float diff = a[c] - b[c];
    result += diff * diff;
  }
  return result;
}
// Cells per axis at most: a grid of 262 144 cells (1 MB of offsets); a narrower distance
// over a large box gets wider cells, which is still exact, only slower.
constexpr double kMaxCellsPerAxis = 64.0;
}  // namespace

std::vector<char> pointsWithin(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& queries,
                               double max_distance) {
  std::vector<char> out(queries.size(), 0);
  if (points.empty() || queries.empty() || !(max_distance >= 0.0) || !std::isfinite(max_distance)) return out;
  const double limit = max_distance * max_distance;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  if (!(lo.x() <= hi.x())) return out;  // no finite point
  // A point within max_distance of a query differs from it by at most that in each
  // coordinate, so with cells at least that wide (and a little more, for the rounding of the
  // cell arithmetic) it lies in the query's cell or a neighbour.
  const double extent = (hi - lo).maxCoeff();
  const double cell = std::max({max_distance * (1.0 + 1e-6) + 1e-12, extent / kMaxCellsPerAxis, 1e-9});
  int dims[3];
  for (int c = 0; c < 3; ++c) dims[c] = static_cast<int>(std::floor((hi[c] - lo[c]) / cell)) + 1;
  const size_t cells = static_cast<size_t>(dims[0]) * dims[1] * dims[2];
  auto cellOf = [&](const Eigen::Vector3d& p, int c) { return static_cast<int>(std::floor((p[c] - lo[c]) / cell)); };
  // Counting sort of the points by cell (x fastest).
  std::vector<int> start(cells + 1, 0), at(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      at[i] = -1;
      continue;
    }
    const Eigen::Vector3d p = points[i].cast<double>();
    int ix = std::min(cellOf(p, 0), dims[0] - 1), iy = std::min(cellOf(p, 1), dims[1] - 1),
        iz = std::min(cellOf(p, 2), dims[2] - 1);
    at[i] = (iz * dims[1] + iy) * dims[0] + ix;
    ++start[at[i] + 1];
  }
  for (size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
  std::vector<Eigen::Vector3f> sorted(static_cast<size_t>(start[cells]));
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < points.size(); ++i)
      if (at[i] >= 0) sorted[fill[at[i]]++] = points[i];
  }
  for (size_t q = 0; q < queries.size(); ++q) {
    const Eigen::Vector3f& query = queries[q];
    if (!query.allFinite()) continue;
    const Eigen::Vector3d p = query.cast<double>();
    int from[3], to[3];
    bool outside = false;
    for (int c = 0; c < 3; ++c) {
      const double f = std::floor((p[c] - lo[c]) / cell);
      if (f < -1.0 || f > dims[c]) outside = true;  // farther than a cell from the box
      from[c] = static_cast<int>(std::max(0.0, f - 1.0));
      to[c] = static_cast<int>(std::min<double>(dims[c] - 1, f + 1.0));
    }
    if (outside) continue;
    bool found = false;
    for (int z = from[2]; z <= to[2] && !found; ++z)
      for (int y = from[1]; y <= to[1] && !found; ++y) {
        const int row = (z * dims[1] + y) * dims[0];
        for (int j = start[row + from[0]]; j < start[row + to[0] + 1]; ++j)
          if (static_cast<double>(flannDistance2(query, sorted[j])) <= limit) {
            found = true;
            break;
          }
      }
    out[q] = found;
  }
  return out;
}

}  // namespace pcl_gaml::detail
