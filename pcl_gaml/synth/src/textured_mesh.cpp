#include "pcl_gaml/synth/textured_mesh.h"

#include "pcl_gaml/error.h"

namespace pcl_gaml::synth {

void TexturedMesh::addPart(const TriangleMesh& part, int material, const Eigen::Affine3f& T) {
  TriangleMesh moved;
  moved.vertices.reserve(part.vertices.size());
  for (const auto& v : part.vertices) moved.vertices.push_back(T * v);
  moved.faces = part.faces;
  // A mirroring transform turns the winding inside out.
  if (T.linear().determinant() < 0.f)
    for (auto& f : moved.faces) std::swap(f[1], f[2]);
  moved.computeVertexNormals();
  if (mesh.vertices.empty()) mesh.normals.clear();
  mesh.append(moved);
  face_material.insert(face_material.end(), moved.faces.size(), static_cast<std::uint8_t>(material));
}

void TexturedMesh::bakeVertexColors(bool grey_vertex_pattern) {
  // Pattern::Vertex reads the mesh's own colours (before session 28 it read the grey written
  // over them, so a user mesh's model was plain grey: grey_vertex_pattern keeps that).
  const Eigen::Vector3f grey(0.5f, 0.5f, 0.5f);
  const std::vector<Eigen::Vector3f> own = grey_vertex_pattern ? std::vector<Eigen::Vector3f>() : mesh.colors;
  mesh.colors.assign(mesh.vertices.size(), grey);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const Material& m = materials[face_material[f]];
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.faces[f][k];
      mesh.colors[v] = albedo(m, mesh.vertices[v], static_cast<size_t>(v) < own.size() ? own[v] : mesh.colors[v]);
    }
  }
}

void TexturedMesh::centerAndScale(float s) {
  const Eigen::Vector3f c = mesh.boundingBox().center();
  for (auto& v : mesh.vertices) v = (v - c) * s;
}

void TexturedMesh::validate(const std::string& what) const {
  mesh.validate(what);
  if (face_material.size() != mesh.faces.size())
    throw InvalidInput(what + ": " + std::to_string(face_material.size()) + " face materials for " +
                       std::to_string(mesh.faces.size()) + " faces");
  if (mesh.normals.size() != mesh.vertices.size())
    throw InvalidInput(what + ": renderer needs one normal per vertex");
  for (size_t f = 0; f < face_material.size(); ++f)
    if (face_material[f] >= materials.size())
      throw InvalidInput(what + ": face " + std::to_string(f) + " uses material " +
                         std::to_string(face_material[f]) + " of " + std::to_string(materials.size()));
}

}  // namespace pcl_gaml::synth
