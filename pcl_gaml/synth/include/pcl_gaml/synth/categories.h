#pragma once
/// \file categories.h
/// Procedural object categories (MCMS stand-in for ShapeNet): each category is a
/// parametric generator over primitives; one seed gives one instance.
#include <cstdint>
#include <string>
#include <vector>

#include "pcl_gaml/object_model.h"
#include "pcl_gaml/synth/textured_mesh.h"

namespace pcl_gaml::synth {

struct CategoryInfo {
  std::string name;
  float min_diameter;  ///< metres; instances get a uniform diameter in [min, max]
  float max_diameter;
};

/// All procedural categories, alphabetical.
const std::vector<CategoryInfo>& proceduralCategories();
bool isProceduralCategory(const std::string& name);

/// The paper's category splits (METHOD.md): `preset` is "toy", "pbr" or "occlusion";
/// `novel` picks the held-out categories. Throws InvalidInput on an unknown preset.
///   auto train = categorySplit("pbr", false);  // airplane, bag, bathtub, ...
std::vector<std::string> categorySplit(const std::string& preset, bool novel);

/// An object to render: its model (baked vertex colours, keypoints) and textured mesh.
struct SynthObject {
  ObjectModel model;
  TexturedMesh::ConstPtr render_mesh;
};

/// The textured mesh of one instance: centred on its box, scaled to a diameter drawn from
/// the category's range, materials scaled along. Deterministic in (category, seed).
/// Throws InvalidInput naming an unknown category.
TexturedMesh generateMesh(const std::string& category, std::uint64_t seed);

/// generateMesh + an ObjectModel with id, name, category, diameter, box, symmetry
/// (detectSymmetries at its defaults) and (when `keypoints`) the 9 keypoints.
///   SynthObject mug = generateObject("mug", 42, /*obj_id=*/1);
SynthObject generateObject(const std::string& category, std::uint64_t seed, int obj_id, bool keypoints = true);

/// Wraps an existing object (e.g. a user mesh) for rendering; `mesh` keeps its materials.
/// The model's symmetry is detected as in generateObject. The model's colours are the baked
/// albedo (TexturedMesh::bakeVertexColors(grey_vertex_pattern)).
SynthObject makeSynthObject(TexturedMesh mesh, int obj_id, const std::string& name,
                            const std::string& category, bool keypoints = true, bool grey_vertex_pattern = false);

}  // namespace pcl_gaml::synth
