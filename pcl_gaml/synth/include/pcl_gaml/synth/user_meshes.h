#pragma once
/// \file user_meshes.h
/// Categories from the user's own meshes: every mesh file Assimp reads (.obj with .mtl, .ply,
/// .stl, .off, .dae, .3ds, .glb/.gltf, .ac, ...) in a folder (or a folder tree, one category
/// per sub-folder), loaded through the Open Asset Import Library (Assimp) (.ply and .off
/// through the project's own readers, io::readPly and io::readOff: Assimp 5.2's loaders of
/// those two crash on some corrupt files), triangulated and scaled to metres.
#include <cstdint>
#include <string>
#include <vector>

#include "pcl_gaml/synth/categories.h"

namespace pcl_gaml::synth {

/// The unit sanity check of loadUserMesh: after scaling, a bounding-box diagonal outside
/// [kMinUserMeshSize, kMaxUserMeshSize] metres is refused as a probable unit mistake.
constexpr double kMinUserMeshSize = 0.005;
constexpr double kMaxUserMeshSize = 5.0;

/// How a user mesh's textures colour its vertices.
enum class MeshTextures {
  /// Each vertex of a mesh with texture coordinates: the texture's mean over the part of its
  /// faces nearest it (sampled about once per 4 texels), so that a scanned object keeps its
  /// appearance; a mesh without texture coordinates: the texture's mean. (Session 28.)
  kMapped,
  /// Every vertex of a textured material: the texture's mean colour (as before session 28).
  kMean,
};
/// "mapped" | "mean"; throws InvalidInput on another name.
MeshTextures meshTexturesFromName(const std::string& name);

/// How the user meshes of a dataset (loadUserCategory, loadUserCategories) are read and written.
struct UserMeshOptions {
  MeshTextures textures = MeshTextures::kMapped;
  /// The objects' models (what a dataset writes to models/, and so what --context-from-mesh
  /// renders) in plain grey instead of the mesh's colours, as every dataset made from user
  /// meshes before session 28 had them (a bug): only to reproduce those datasets.
  bool grey_models = false;
};

/// Loads one mesh file into a TriangleMesh: every mesh of the scene graph with its node
/// transform applied, polygons triangulated, points and lines dropped. `scale` converts its
/// unit to metres (0.001 for millimetres). Colours, per vertex: the file's vertex colours;
/// else the material's diffuse (or base-colour) texture when OpenCV can read it (`textures`:
/// mapped by the mesh's texture coordinates, or its mean); else the material's diffuse
/// colour (.off: its vertex or face colours; .ply: its vertex colours, textures not read). Materials
/// Assimp invents (named "DefaultMaterial", or any material of a .stl) are no colour; a scene
/// with no colour at all (e.g. plain STL) gives mesh.colors empty.
/// Throws IoError naming the file when Assimp cannot read it (with Assimp's message) or it has
/// no triangles; FormatError naming the field on a corrupt .ply or .off or a non-finite
/// vertex; InvalidInput (naming the file and
/// suggesting --mesh-unit) when the scaled size fails the unit sanity check.
TriangleMesh loadUserMesh(const std::string& path, float scale = 1.f, MeshTextures textures = MeshTextures::kMapped);

/// True when the file's extension is one Assimp can import (case-insensitive).
bool isMeshFile(const std::string& path);

/// One SynthObject per mesh file in `dir` (sorted by name), category = the folder name,
/// ids starting at `first_id`. Meshes without colours get a random material from `seed`.
///   auto objs = loadUserCategory("my_parts/", 0.001f, 101, 7);
std::vector<SynthObject> loadUserCategory(const std::string& dir, float scale, int first_id, std::uint64_t seed,
                                          const UserMeshOptions& options = {});

/// The mesh files of a folder grouped into categories. A folder with sub-folders: one
/// category per sub-folder (name = sub-folder name, sorted), of every mesh file found
/// recursively inside it (sorted by path); mesh files lying directly in `dir` are then
/// ignored; sub-folders without meshes give no category; symbolic links to folders are
/// followed. A folder without sub-folders: one category named after it, of its mesh files.
/// Throws IoError when `dir` is not a folder or no mesh file is found.
struct UserCategoryFiles {
  std::string category;
  std::vector<std::string> files;
};
std::vector<UserCategoryFiles> listUserMeshes(const std::string& dir);

/// listUserMeshes + loadUserMesh for each, ids first_id, first_id + 1, ... in that order
/// (categories sorted, files sorted within each). A flat folder is loadUserCategory. A mesh
/// that fails to load throws (as loadUserMesh).
///   auto objs = loadUserCategories("meshes/train", 1.f, 1, 7);  // meshes/train/<category>/...
std::vector<SynthObject> loadUserCategories(const std::string& dir, float scale, int first_id, std::uint64_t seed,
                                            const UserMeshOptions& options = {});

}  // namespace pcl_gaml::synth
