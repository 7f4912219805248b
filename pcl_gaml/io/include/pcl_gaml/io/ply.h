#pragma once
/// \file ply.h
/// PLY triangle meshes (ASCII and binary little/big endian), as BOP ships its models.
#include <string>

#include "pcl_gaml/mesh.h"

namespace pcl_gaml::io {

/// Reads vertices (x,y,z; optional nx,ny,nz; optional red,green,blue[,alpha]) and faces
/// (vertex_indices or vertex_index lists, triangulated as fans). Units are kept as in the
/// file. A mesh without vertex colours whose vertices have texture coordinates (texture_u,
/// texture_v or s, t) and whose header names a texture ("comment TextureFile obj.png", as
/// BOP's textured models and MeshLab write it, relative to the file) gets colours from that
/// texture when `texture_colours` and OpenCV reads it (textureVertexColours); else none.
/// Throws IoError when missing, FormatError naming the element/property when corrupt.
TriangleMesh readPly(const std::string& path, bool texture_colours = true);

/// Writes a binary little-endian PLY atomically, with normals and colours when present.
void writePly(const std::string& path, const TriangleMesh& mesh);

}  // namespace pcl_gaml::io
