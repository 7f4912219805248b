#pragma once
/// \file texture_colours.h
/// A texture, mapped by per-vertex texture coordinates, turned into per-vertex colours: what
/// the mesh loaders (PLY with texture_u / texture_v, the Assimp formats) give a textured mesh
/// so that the renderer, the model points and the dense search's colour check see it.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace pcl_gaml::io {

/// The file a mesh's texture reference `name` names (backslashes read as slashes): itself when
/// absolute, else beside the mesh, else beside the file the mesh's symbolic link points to.
/// Empty when none of them is a regular file.
std::string fileBesideMesh(const std::string& mesh_path, const std::string& name);

/// RGB in [0, 1] of an 8-bit BGR texture at texture coordinates (u, v): bilinear between
/// texel centres, repeating (OpenGL's default wrap); v = 0 is the image's bottom row (the
/// convention of PLY's texture_v, OBJ's vt and Assimp). Non-finite coordinates give NaN.
Eigen::Vector3f sampleTexture(const cv::Mat& bgr, float u, float v);

/// One colour per vertex: the texture's mean over the part of its triangles nearest it. Each
/// triangle is sampled at the centroids of a regular split into k x k equal sub-triangles (k
/// from 2 to 16, about one sample per 4 texels of its texture area), each sample going to the
/// corner of largest barycentric weight, weighted by the triangle's area. A dense scan keeps
/// its texture texel for texel; a coarse CAD part gets the texture's regional means, never a
/// colour its texture does not show near the vertex. A vertex of no (non-degenerate) triangle,
/// or whose samples are all at non-finite coordinates, keeps `fallback`.
///
///   const cv::Mat tex = cv::imread("obj_000001.png", cv::IMREAD_COLOR);
///   mesh.colors = textureVertexColours(mesh.vertices, mesh.faces, uvs, tex, {0.6f, 0.6f, 0.6f});
///
/// Throws InvalidInput when `uvs` is not one per vertex, a face indexes outside the vertices
/// or the texture is not 8-bit, 3-channel and non-empty.
std::vector<Eigen::Vector3f> textureVertexColours(const std::vector<Eigen::Vector3f>& vertices,
                                                  const std::vector<Eigen::Vector3i>& faces,
                                                  const std::vector<Eigen::Vector2f>& uvs, const cv::Mat& bgr,
                                                  const Eigen::Vector3f& fallback);

}  // namespace pcl_gaml::io
