#pragma once
/// \file mesh_view_args.h
/// The flags of context views rendered from a mesh (synth::renderMeshViews), shared by
/// `gaml register --mesh` and `gaml eval --context-from-mesh`, and loading a user's mesh.
#include <string>

#include "cli.h"
#include "pcl_gaml/object_model.h"
#include "pcl_gaml/synth/mesh_views.h"

namespace gaml_cli {

/// Declares `<prefix>camera`, `<prefix>elevation`, `<prefix>depth-model`,
/// `<prefix>distractors` and `<prefix>up` ("" for register, "mesh-" for eval).
void declareMeshViewArgs(Args& args, const std::string& prefix);
/// The config those flags give (views and seed left for the caller); UsageError on bad values.
pcl_gaml::synth::MeshViewsConfig meshViewsConfig(const Args& args, const std::string& prefix);

/// A mesh file (any format Assimp reads) as an object: unit "m", "cm", "mm" or "in";
/// diameter, box, the 9 keypoints (as `gaml keypoints --mesh` computes them, seed 0)
/// and its symmetries computed. Errors name the file.
pcl_gaml::ObjectModel loadMeshObject(const std::string& path, const std::string& unit, int id);

}  // namespace gaml_cli
