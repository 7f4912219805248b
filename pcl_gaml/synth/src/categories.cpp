#include "pcl_gaml/synth/categories.h"

#include <algorithm>
#include <functional>
#include <map>

#include "generators.h"
#include "pcl_gaml/error.h"

namespace pcl_gaml::synth {
namespace {

using Generator = std::function<TexturedMesh(Rng&)>;
struct Entry {
  CategoryInfo info;
  Generator make;
};

const std::vector<Entry>& registry() {
  using namespace detail;
  static const std::vector<Entry> table = {
      {{"airplane", 0.3f, 0.5f}, makeAirplane},   {{"bag", 0.25f, 0.45f}, makeBag},
      {{"basket", 0.2f, 0.4f}, makeBasket},       {{"bathtub", 0.3f, 0.5f}, makeBathtub},
      {{"bed", 0.3f, 0.5f}, makeBed},             {{"bench", 0.3f, 0.5f}, makeBench},
      {{"birdhouse", 0.15f, 0.35f}, makeBirdhouse}, {{"bookshelf", 0.3f, 0.5f}, makeBookshelf},
      {{"bus", 0.3f, 0.5f}, makeBus},             {{"cabinet", 0.3f, 0.5f}, makeCabinet},
      {{"camera", 0.1f, 0.18f}, makeCamera},      {{"cap", 0.15f, 0.25f}, makeCap},
      {{"car", 0.3f, 0.5f}, makeCar},             {{"chair", 0.3f, 0.5f}, makeChair},
      {{"earphone", 0.15f, 0.25f}, makeEarphone}, {{"helmet", 0.22f, 0.32f}, makeHelmet},
      {{"laptop", 0.3f, 0.45f}, makeLaptop},      {{"motorcycle", 0.3f, 0.5f}, makeMotorcycle},
      {{"mug", 0.1f, 0.16f}, makeMug},            {{"piano", 0.35f, 0.5f}, makePiano},
      {{"pillow", 0.3f, 0.45f}, makePillow},      {{"printer", 0.35f, 0.5f}, makePrinter},
      {{"remote", 0.12f, 0.22f}, makeRemote},     {{"sofa", 0.35f, 0.5f}, makeSofa},
      {{"table", 0.3f, 0.5f}, makeTable},         {{"train", 0.35f, 0.5f}, makeTrain},
      {{"vessel", 0.3f, 0.5f}, makeVessel},       {{"washer", 0.3f, 0.45f}, makeWasher},
  };
  return table;
}

const Entry& find(const std::string& name) {
  for (const auto& e : registry())
    if (e.info.name == name) return e;
  throw InvalidInput("synth: unknown category '" + name + "' (see `gaml synth --help` for the list)");
}

}  // namespace

const std::vector<CategoryInfo>& proceduralCategories() {
  static const std::vector<CategoryInfo> infos = [] {
    std::vector<CategoryInfo> v;
    for (const auto& e : registry()) v.push_back(e.info);
    return v;
  }();
  return infos;
}

bool isProceduralCategory(const std::string& name) {
  const auto& r = registry();
  return std::any_of(r.begin(), r.end(), [&](const Entry& e) { return e.info.name == name; });
}

std::vector<std::string> categorySplit(const std::string& preset, bool novel) {
  if (preset == "toy")
    return novel ? std::vector<std::string>{"bus", "cap", "laptop", "piano", "remote"}
                 : std::vector<std::string>{"airplane", "bag", "basket", "bathtub", "bed", "bench", "birdhouse",
                                            "bookshelf", "cabinet", "car", "camera", "chair", "helmet",
                                            "motorcycle", "mug", "pillow", "table", "train", "vessel", "washer"};
  if (preset == "pbr" || preset == "occlusion")
    return novel ? std::vector<std::string>{"birdhouse", "car", "laptop", "piano", "sofa"}
                 : std::vector<std::string>{"airplane", "bag", "bathtub", "bed", "bench", "bookshelf", "bus",
                                            "cabinet", "camera", "cap", "chair", "earphone", "motorcycle", "mug",
                                            "table", "train", "vessel", "washer", "printer"};
  throw InvalidInput("synth: unknown preset '" + preset + "' (expected toy, pbr or occlusion)");
}

TexturedMesh generateMesh(const std::string& category, std::uint64_t seed) {
  const Entry& entry = find(category);
  Rng rng(hashSeed({seed, hashString(category)}));
  TexturedMesh mesh = entry.make(rng);
  const double raw = mesh.mesh.diameter();
  if (!(raw > 0.0)) throw InvalidInput("synth: category '" + category + "' produced a degenerate mesh");
  const float target = rng.uniformf(entry.info.min_diameter, entry.info.max_diameter);
  const float s = static_cast<float>(target / raw);
  mesh.centerAndScale(s);
  for (auto& m : mesh.materials) m.frequency /= s;  // patterns keep their look per object
  return mesh;
}

SynthObject makeSynthObject(TexturedMesh mesh, int obj_id, const std::string& name,
                            const std::string& category, bool keypoints, bool grey_vertex_pattern) {
  if (mesh.mesh.normals.size() != mesh.mesh.vertices.size()) mesh.mesh.computeVertexNormals();
  mesh.validate(name);
  SynthObject obj;
  obj.model.id = obj_id;
  obj.model.name = name;
  obj.model.category = category;
  obj.model.mesh = mesh.mesh;
  TexturedMesh baked = mesh;
  baked.bakeVertexColors(grey_vertex_pattern);
  obj.model.mesh.colors = baked.mesh.colors;
  obj.model.updateFromMesh(keypoints, static_cast<unsigned>(obj_id));
  // Geometry's symmetries, so datasets written from these objects carry them (6 ms per
  // procedural object on average, 25 ms at most: DESIGN.md).
  obj.model.detectSymmetry();
  obj.render_mesh = std::make_shared<const TexturedMesh>(std::move(mesh));
  return obj;
}

SynthObject generateObject(const std::string& category, std::uint64_t seed, int obj_id, bool keypoints) {
  return makeSynthObject(generateMesh(category, seed), obj_id, category + "_" + std::to_string(obj_id), category,
                         keypoints);
}

}  // namespace pcl_gaml::synth
