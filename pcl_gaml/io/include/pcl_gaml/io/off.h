#pragma once
/// \file off.h
/// OFF triangle meshes (Geomview's Object File Format, ASCII), as ModelNet, the Princeton
/// Shape Benchmark and many scanners write them.
#include <string>

#include "pcl_gaml/mesh.h"

namespace pcl_gaml::io {

/// Reads an ASCII OFF file: the header keyword `[ST][C][N][4][n]OFF` (optional; "OFF" glued to
/// the counts, as some ModelNet files have it, is accepted), the counts `vertices faces edges`,
/// one vertex per line (x y z, then normals when the keyword has N, then a colour when it
/// has C: 3 or 4 values, in [0, 1] or 0..255), and one face per line (`n i0 ... i(n-1)`,
/// triangulated as a fan, optionally followed by a face colour, which is given to the face
/// by splitting its vertices from their neighbours'). '#' starts a comment. Faces of fewer
/// than 3 vertices are skipped. Units are kept as in the file.
///
/// Throws IoError when the file is missing; FormatError naming the field ("header",
/// "counts", "vertices", "faces") when it is corrupt: binary OFF, 4-D or n-D vertices, a
/// count the file cannot hold, a number that is not one or not finite, an index outside
/// the vertices. No allocation is sized by a count before the file shows it holds that many.
///
/// \code
///   pcl_gaml::TriangleMesh mesh = pcl_gaml::io::readOff("chair_0001.off");
///   mesh.scale(0.001f);  // a file in millimetres
/// \endcode
TriangleMesh readOff(const std::string& path);

}  // namespace pcl_gaml::io
