#pragma once
/// \file user_meshes.h
/// A category from the user's own meshes: every mesh file Assimp reads (.obj with .mtl, .ply,
/// .stl, .off, .dae, .3ds, .glb/.gltf, .ac, ...) in a folder, loaded through the Open Asset
/// Import Library (Assimp), triangulated and scaled to metres.
#include <cstdint>
#include <string>
#include <vector>

#include "pcl_gaml/synth/categories.h"

namespace pcl_gaml::synth {

/// The unit sanity check of loadUserMesh: after scaling, a bounding-box diagonal outside
/// [kMinUserMeshSize, kMaxUserMeshSize] metres is refused as a probable unit mistake.
constexpr double kMinUserMeshSize = 0.005;
constexpr double kMaxUserMeshSize = 5.0;

/// Loads one mesh file into a TriangleMesh: every mesh of the scene graph with its node
/// transform applied, polygons triangulated, points and lines dropped. `scale` converts its
/// unit to metres (0.001 for millimetres). Colours, per vertex: the file's vertex colours;
/// else the mean colour of the material's diffuse (or base-colour) texture when OpenCV can
/// read it; else the material's diffuse colour. A scene whose every material is Assimp's
/// default one (e.g. plain STL) has no colours (mesh.colors empty).
/// Throws IoError naming the file when Assimp cannot read it (with Assimp's message) or it has
/// no triangles; FormatError on a non-finite vertex; InvalidInput (naming the file and
/// suggesting --mesh-unit) when the scaled size fails the unit sanity check.
TriangleMesh loadUserMesh(const std::string& path, float scale = 1.f);

/// True when the file's extension is one Assimp can import (case-insensitive).
bool isMeshFile(const std::string& path);

/// One SynthObject per mesh file in `dir` (sorted by name), category = the folder name,
/// ids starting at `first_id`. Meshes without colours get a random material from `seed`.
///   auto objs = loadUserCategory("my_parts/", 0.001f, 101, 7);
std::vector<SynthObject> loadUserCategory(const std::string& dir, float scale, int first_id, std::uint64_t seed);

}  // namespace pcl_gaml::synth
