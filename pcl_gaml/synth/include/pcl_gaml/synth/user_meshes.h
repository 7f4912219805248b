#pragma once
/// \file user_meshes.h
/// A category from the user's own meshes: every .ply / .obj / .stl in a folder, loaded with
/// PCL's VTK-based polygon loader, triangulated and scaled to metres.
#include <string>
#include <vector>

#include "pcl_gaml/synth/categories.h"

namespace pcl_gaml::synth {

/// Loads one mesh file into a TriangleMesh (polygons split into fans, colours kept when the
/// file has rgb). `scale` converts its unit to metres (0.001 for millimetres).
/// Throws IoError naming the file when it cannot be read or has no triangles.
TriangleMesh loadUserMesh(const std::string& path, float scale = 1.f);

/// One SynthObject per mesh file in `dir` (sorted by name), category = the folder name,
/// ids starting at `first_id`. Meshes without colours get a random material from `seed`.
///   auto objs = loadUserCategory("my_parts/", 0.001f, 101, 7);
std::vector<SynthObject> loadUserCategory(const std::string& dir, float scale, int first_id, std::uint64_t seed);

}  // namespace pcl_gaml::synth
