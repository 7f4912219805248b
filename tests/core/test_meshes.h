#pragma once
// Small meshes with known geometry, shared by the core and io suites.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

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

namespace gaml_test {

/// Closed (both caps) or open-topped cylinder about the z axis from z0 to z1, `segments`
/// around, caps fanned from a centre vertex.
inline pcl_gaml::TriangleMesh makeCylinder(float radius, float z0, float z1, int segments, bool top_cap = true) {
  pcl_gaml::TriangleMesh m;
  for (int i = 0; i < segments; ++i) {
    const float a = 6.28318530718f * static_cast<float>(i) / static_cast<float>(segments);
    m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), z0);
    m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), z1);
  }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0.f, 0.f, z0);
  const int top = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0.f, 0.f, z1);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    m.faces.emplace_back(2 * i, 2 * j, 2 * j + 1);
    m.faces.emplace_back(2 * i, 2 * j + 1, 2 * i + 1);
    m.faces.emplace_back(bottom, 2 * j, 2 * i);
    if (top_cap) m.faces.emplace_back(top, 2 * i + 1, 2 * j + 1);
  }
  return m;
}

/// Square pyramid: base [-a/2, a/2]^2 at z = 0, apex at (0, 0, h).
inline pcl_gaml::TriangleMesh makeSquarePyramid(float a, float h) {
  pcl_gaml::TriangleMesh m;
  const float s = 0.5f * a;
  m.vertices = {{-s, -s, 0.f}, {s, -s, 0.f}, {s, s, 0.f}, {-s, s, 0.f}, {0.f, 0.f, h}};
  m.faces = {{0, 2, 1}, {0, 3, 2}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  return m;
}

/// `mesh` with every vertex (and normal) moved by the rigid transform `t`.
inline pcl_gaml::TriangleMesh transformed(pcl_gaml::TriangleMesh mesh, const Eigen::Isometry3f& t) {
  for (auto& v : mesh.vertices) v = t * v;
  for (auto& n : mesh.normals) n = t.linear() * n;
  return mesh;
}

}  // namespace gaml_test
