#pragma once
/// \file mesh.h
/// A plain triangle mesh: the object model format of the whole library (metres).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace pcl_gaml {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  /// Per-vertex normals; empty or one per vertex.
  std::vector<Eigen::Vector3f> normals;
  /// Per-vertex colours in [0, 1]; empty or one per vertex.
  std::vector<Eigen::Vector3f> colors;
  /// Triangles as vertex indices, counter-clockwise seen from outside.
  std::vector<Eigen::Vector3i> faces;

  bool empty() const { return vertices.empty(); }

  Eigen::AlignedBox3f boundingBox() const {
    Eigen::AlignedBox3f box;
    for (const auto& v : vertices) box.extend(v);
    return box;
  }
  /// Sum of triangle areas (m^2).
  double surfaceArea() const;
  /// Largest distance between two vertices (BOP's definition of the diameter).
  double diameter() const;
  /// Scales every vertex by s (e.g. 0.001 for a BOP model in millimetres).
  void scale(float s) {
    for (auto& v : vertices) v *= s;
  }
  /// Appends another mesh, offsetting its face indices.
  void append(const TriangleMesh& other);
  /// Recomputes per-vertex normals as the area-weighted mean of face normals.
  void computeVertexNormals();
  /// Throws InvalidInput when faces index outside the vertices, a vertex is not
  /// finite, or attribute arrays have the wrong length. `what` names the mesh.
  void validate(const std::string& what) const;
};

}  // namespace pcl_gaml
