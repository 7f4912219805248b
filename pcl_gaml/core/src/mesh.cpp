#include "pcl_gaml/mesh.h"

#include <cmath>

#include "pcl_gaml/error.h"

namespace pcl_gaml {

double TriangleMesh::surfaceArea() const {
  double area = 0.0;
  for (const auto& f : faces) {
    const Eigen::Vector3f& a = vertices[f[0]];
    area += 0.5 * (vertices[f[1]] - a).cross(vertices[f[2]] - a).norm();
  }
  return area;
}

double TriangleMesh::diameter() const {
  // Exact O(N^2) over vertices; BOP meshes have at most a few 10^4 vertices and this
  // runs once per model. Squared distances in float are enough for a 1e-6 relative result.
  float best = 0.f;
  const size_t n = vertices.size();
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) best = std::max(best, (vertices[i] - vertices[j]).squaredNorm());
  return std::sqrt(static_cast<double>(best));
}

void TriangleMesh::append(const TriangleMesh& other) {
  const int offset = static_cast<int>(vertices.size());
  const bool keep_normals = normals.size() == vertices.size() && other.normals.size() == other.vertices.size();
  const bool keep_colors = colors.size() == vertices.size() && other.colors.size() == other.vertices.size();
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  if (keep_normals) normals.insert(normals.end(), other.normals.begin(), other.normals.end()); else normals.clear();
  if (keep_colors) colors.insert(colors.end(), other.colors.begin(), other.colors.end()); else colors.clear();
  for (const auto& f : other.faces) faces.emplace_back(f.array() + offset);
}

void TriangleMesh::computeVertexNormals() {
  normals.assign(vertices.size(), Eigen::Vector3f::Zero());
  for (const auto& f : faces) {
    // The unnormalised cross product weights each face by twice its area.
    const Eigen::Vector3f n = (vertices[f[1]] - vertices[f[0]]).cross(vertices[f[2]] - vertices[f[0]]);
    for (int k = 0; k < 3; ++k) normals[f[k]] += n;
  }
  for (auto& n : normals) {
    const float len = n.norm();
    n = len > 0.f ? Eigen::Vector3f(n / len) : Eigen::Vector3f::UnitZ();
  }
}

void TriangleMesh::validate(const std::string& what) const {
  if (vertices.empty()) throw InvalidInput(what + ": mesh has no vertices");
  if (!normals.empty() && normals.size() != vertices.size())
    throw InvalidInput(what + ": " + std::to_string(normals.size()) + " normals for " +
                       std::to_string(vertices.size()) + " vertices");
  if (!colors.empty() && colors.size() != vertices.size())
    throw InvalidInput(what + ": " + std::to_string(colors.size()) + " colours for " +
                       std::to_string(vertices.size()) + " vertices");
  for (size_t i = 0; i < vertices.size(); ++i)
    if (!vertices[i].allFinite())
      throw InvalidInput(what + ": vertex " + std::to_string(i) + " is not finite");
  const int n = static_cast<int>(vertices.size());
  for (size_t i = 0; i < faces.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (faces[i][k] < 0 || faces[i][k] >= n)
        throw InvalidInput(what + ": face " + std::to_string(i) + " indexes vertex " +
                           std::to_string(faces[i][k]) + " of " + std::to_string(n));
}

}  // namespace pcl_gaml
