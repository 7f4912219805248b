#pragma once
/// \file textured_mesh.h
/// A mesh with one material per face: what the renderer draws and the generators build.
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "pcl_gaml/mesh.h"
#include "pcl_gaml/synth/material.h"

namespace pcl_gaml::synth {

/// TriangleMesh (metres, with per-vertex normals) + per-face material index.
struct TexturedMesh {
  using Ptr = std::shared_ptr<TexturedMesh>;
  using ConstPtr = std::shared_ptr<const TexturedMesh>;

  TriangleMesh mesh;
  std::vector<std::uint8_t> face_material;  ///< one per face, indexes `materials`
  std::vector<Material> materials;

  /// Appends `part` transformed by `T`, all its faces using material `material`.
  /// Normals are recomputed on the transformed part, so non-uniform scales shade right.
  ///   m.addPart(makeBox(), 0, Eigen::Affine3f(Eigen::Scaling(0.1f, 0.2f, 0.05f)));
  void addPart(const TriangleMesh& part, int material, const Eigen::Affine3f& T);
  /// Fills mesh.colors with each vertex's albedo (so PLY exports carry the appearance); a
  /// Pattern::Vertex material gives the vertex its own colour (grey_vertex_pattern: plain grey,
  /// as every model of a user mesh was written before session 28, kept only to reproduce it).
  void bakeVertexColors(bool grey_vertex_pattern = false);
  /// Translates so that the bounding box is centred on the origin, then scales by `s`.
  void centerAndScale(float s);
  /// Throws InvalidInput (naming `what`) on an invalid mesh or material index.
  void validate(const std::string& what) const;
};

}  // namespace pcl_gaml::synth
