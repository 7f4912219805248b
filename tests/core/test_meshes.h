#pragma once
// Small meshes with known geometry, shared by the core and io suites.
#include <Eigen/Core>

#include "pcl_gaml/mesh.h"

namespace gaml_test {

/// Closed axis-aligned box [lo, hi], 8 vertices, 12 triangles, counter-clockwise from outside.
inline pcl_gaml::TriangleMesh makeBox(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  pcl_gaml::TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  const int faces[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                            {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  for (const auto& f : faces) m.faces.emplace_back(f[0], f[1], f[2]);
  return m;
}

/// The same box with its +z face replaced by an n x n grid of 2 n^2 small triangles.
inline pcl_gaml::TriangleMesh makeBoxWithFineTop(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                                                 int n) {
  pcl_gaml::TriangleMesh m = makeBox(lo, hi);
  m.faces.erase(m.faces.begin() + 2, m.faces.begin() + 4);  // the two +z triangles
  const int base = static_cast<int>(m.vertices.size());
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.vertices.emplace_back(lo.x() + (hi.x() - lo.x()) * i / n, lo.y() + (hi.y() - lo.y()) * j / n, hi.z());
  auto at = [&](int i, int j) { return base + j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.faces.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      m.faces.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  return m;
}

/// Distance of a point inside or on an axis-aligned box to the box's surface.
inline float distanceToBoxSurface(const Eigen::Vector3f& p, const Eigen::Vector3f& lo,
                                  const Eigen::Vector3f& hi) {
  const Eigen::Vector3f outside = (lo - p).cwiseMax(p - hi).cwiseMax(0.f);
  if (outside.squaredNorm() > 0.f) return outside.norm();
  return std::min((p - lo).minCoeff(), (hi - p).minCoeff());
}

}  // namespace gaml_test
