#include "pcl_gaml/synth/primitives.h"

#include <Eigen/Geometry>
#include <cmath>

namespace pcl_gaml::synth {
namespace {
constexpr float kTwoPi = 6.2831853f;

int addVertex(TriangleMesh& m, const Eigen::Vector3f& v) {
  m.vertices.push_back(v);
  return static_cast<int>(m.vertices.size()) - 1;
}
void addFace(TriangleMesh& m, int a, int b, int c) {
  if (a != b && b != c && a != c) m.faces.emplace_back(a, b, c);
}
/// Fan from the centroid of a ring of vertex indices; `flip` reverses the winding.
void capRing(TriangleMesh& m, const std::vector<int>& ring, bool flip) {
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  for (int i : ring) c += m.vertices[i];
  c /= static_cast<float>(ring.size());
  std::vector<int> copy;
  for (int i : ring) copy.push_back(addVertex(m, m.vertices[i]));
  const int ci = addVertex(m, c);
  const int n = static_cast<int>(copy.size());
  for (int i = 0; i < n; ++i) {
    const int a = copy[i], b = copy[(i + 1) % n];
    flip ? addFace(m, ci, b, a) : addFace(m, ci, a, b);
  }
}
}  // namespace

void orientOutward(TriangleMesh& mesh) {
  double volume = 0.0;
  for (const auto& f : mesh.faces)
    volume += mesh.vertices[f[0]].dot(mesh.vertices[f[1]].cross(mesh.vertices[f[2]]));
  if (volume < 0.0)
    for (auto& f : mesh.faces) std::swap(f[1], f[2]);
}

TriangleMesh makeBox() {
  TriangleMesh m;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      int idx[4];
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector3f p;
        p[axis] = 0.5f * sign;
        p[u] = (k == 1 || k == 2) ? 0.5f : -0.5f;
        p[v] = (k >= 2) ? 0.5f : -0.5f;
        idx[k] = addVertex(m, p);
      }
      // u x v = +axis, so (0,1,2) is counter-clockwise seen from +axis.
      if (sign > 0) { addFace(m, idx[0], idx[1], idx[2]); addFace(m, idx[0], idx[2], idx[3]); }
      else { addFace(m, idx[0], idx[2], idx[1]); addFace(m, idx[0], idx[3], idx[2]); }
    }
  }
  m.computeVertexNormals();
  return m;
}

TriangleMesh makeLathe(const std::vector<Eigen::Vector2f>& profile, bool smooth, int segments) {
  TriangleMesh m;
  std::vector<int> prev;
  for (size_t p = 0; p < profile.size(); ++p) {
    const int copies = (smooth || p == 0 || p + 1 == profile.size()) ? 1 : 2;
    for (int copy = 0; copy < copies; ++copy) {
      std::vector<int> ring;
      for (int j = 0; j <= segments; ++j) {
        const float a = kTwoPi * static_cast<float>(j % segments) / static_cast<float>(segments);
        ring.push_back(addVertex(m, {profile[p].x() * std::cos(a), profile[p].x() * std::sin(a), profile[p].y()}));
      }
      if (!prev.empty() && (copy == 0))
        for (int j = 0; j < segments; ++j) {
          addFace(m, prev[j], prev[j + 1], ring[j + 1]);
          addFace(m, prev[j], ring[j + 1], ring[j]);
        }
      prev = ring;
    }
  }
  m.computeVertexNormals();
  orientOutward(m);
  m.computeVertexNormals();
  return m;
}

TriangleMesh makeCylinder(int segments) { return makeFrustum(1.f, segments); }

TriangleMesh makeFrustum(float top_ratio, int segments) {
  return makeLathe({{0.f, -0.5f}, {0.5f, -0.5f}, {0.5f * top_ratio, 0.5f}, {0.f, 0.5f}}, false, segments);
}

TriangleMesh makeSphere(int segments, int rings) {
  std::vector<Eigen::Vector2f> profile;
  for (int i = 0; i <= rings; ++i) {
    const float a = -1.5707963f + 3.1415926f * static_cast<float>(i) / static_cast<float>(rings);
    profile.emplace_back(i == 0 || i == rings ? 0.f : 0.5f * std::cos(a), 0.5f * std::sin(a));
  }
  return makeLathe(profile, true, segments);
}

TriangleMesh makeTorus(float major, float minor, float arc, int segments, int sides) {
  TriangleMesh m;
  for (int i = 0; i <= segments; ++i) {
    const float a = arc * static_cast<float>(i) / static_cast<float>(segments);
    for (int j = 0; j < sides; ++j) {
      const float b = kTwoPi * static_cast<float>(j) / static_cast<float>(sides);
      const float r = major + minor * std::cos(b);
      addVertex(m, {r * std::cos(a), r * std::sin(a), minor * std::sin(b)});
    }
  }
  for (int i = 0; i < segments; ++i)
    for (int j = 0; j < sides; ++j) {
      const int a = i * sides + j, b = i * sides + (j + 1) % sides;
      addFace(m, a, a + sides, b + sides);
      addFace(m, a, b + sides, b);
    }
  orientOutward(m);
  m.computeVertexNormals();
  return m;
}

TriangleMesh makeExtrusion(const std::vector<Eigen::Vector2f>& polygon) {
  TriangleMesh m;
  const int n = static_cast<int>(polygon.size());
  std::vector<int> bottom, top;
  for (const auto& p : polygon) bottom.push_back(addVertex(m, {p.x(), p.y(), -0.5f}));
  for (const auto& p : polygon) top.push_back(addVertex(m, {p.x(), p.y(), 0.5f}));
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    const int a = addVertex(m, m.vertices[bottom[i]]), b = addVertex(m, m.vertices[bottom[j]]);
    const int c = addVertex(m, m.vertices[top[j]]), d = addVertex(m, m.vertices[top[i]]);
    addFace(m, a, b, c);
    addFace(m, a, c, d);
  }
  capRing(m, top, false);
  capRing(m, bottom, true);
  orientOutward(m);
  m.computeVertexNormals();
  return m;
}

TriangleMesh makeSweep(const std::vector<Eigen::Vector3f>& path, float radius, int sides) {
  TriangleMesh m;
  const int n = static_cast<int>(path.size());
  Eigen::Vector3f prev_t = (path[1] - path[0]).normalized();
  Eigen::Vector3f normal = prev_t.unitOrthogonal();
  std::vector<std::vector<int>> rings;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f t = (path[std::min(i + 1, n - 1)] - path[std::max(i - 1, 0)]).normalized();
    // Parallel transport: rotate the previous frame by the change of tangent.
    normal = Eigen::Quaternionf::FromTwoVectors(prev_t, t) * normal;
    normal = (normal - t * t.dot(normal)).normalized();
    const Eigen::Vector3f binormal = t.cross(normal);
    prev_t = t;
    std::vector<int> ring;
    for (int j = 0; j < sides; ++j) {
      const float a = kTwoPi * static_cast<float>(j) / static_cast<float>(sides);
      ring.push_back(addVertex(m, path[i] + radius * (std::cos(a) * normal + std::sin(a) * binormal)));
    }
    rings.push_back(ring);
  }
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j < sides; ++j) {
      const int k = (j + 1) % sides;
      addFace(m, rings[i][j], rings[i][k], rings[i + 1][k]);
      addFace(m, rings[i][j], rings[i + 1][k], rings[i + 1][j]);
    }
  capRing(m, rings.front(), true);
  capRing(m, rings.back(), false);
  orientOutward(m);
  m.computeVertexNormals();
  return m;
}

}  // namespace pcl_gaml::synth
