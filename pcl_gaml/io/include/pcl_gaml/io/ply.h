#pragma once
/// \file ply.h
/// PLY triangle meshes (ASCII and binary little/big endian), as BOP ships its models.
#include <string>

#include "pcl_gaml/mesh.h"

namespace pcl_gaml::io {

/// Reads vertices (x,y,z; optional nx,ny,nz; optional red,green,blue[,alpha]) and faces
/// (vertex_indices or vertex_index lists, triangulated as fans). Units are kept as in the
/// file. Throws IoError when missing, FormatError naming the element/property when corrupt.
TriangleMesh readPly(const std::string& path);

/// Writes a binary little-endian PLY atomically, with normals and colours when present.
void writePly(const std::string& path, const TriangleMesh& mesh);

}  // namespace pcl_gaml::io
