#include "pcl_gaml/synth/mesh_views.h"

#include <cmath>
#include <memory>

#include "pcl_gaml/error.h"
#include "pcl_gaml/synth/categories.h"
#include "pcl_gaml/synth/rng.h"

namespace pcl_gaml::synth {

std::vector<ViewDirection> spreadViewDirections(int n, float min_elevation_deg, float max_elevation_deg,
                                                double turn_deg) {
  // Equal areas of the spherical zone: sin(elevation) uniform; azimuth by the golden angle.
  const double lo = std::sin(min_elevation_deg * M_PI / 180.0), hi = std::sin(max_elevation_deg * M_PI / 180.0);
  const double golden = 180.0 * (3.0 - std::sqrt(5.0));
  std::vector<ViewDirection> out;
  for (int i = 0; i < n; ++i) {
    ViewDirection d;
    d.elevation_deg = std::asin(lo + (hi - lo) * (i + 0.5) / n) * 180.0 / M_PI;
    d.azimuth_deg = std::fmod(turn_deg + i * golden, 360.0);
    out.push_back(d);
  }
  return out;
}

std::vector<AnnotatedView> renderMeshViews(const ObjectModel& object, const MeshViewsConfig& config) {
  const std::string what = "renderMeshViews: object " + std::to_string(object.id) +
                           (object.name.empty() ? "" : " (" + object.name + ")");
  if (object.mesh.faces.empty() || object.mesh.vertices.empty()) throw InvalidInput(what + " has no triangles");
  if (!(object.diameter > 0)) throw InvalidInput(what + " has no diameter (call updateFromMesh)");
  if (config.views < 1) throw InvalidInput(what + ": views must be at least 1");
  if (!(config.min_elevation_deg <= config.max_elevation_deg) || config.min_elevation_deg < 0.f ||
      config.max_elevation_deg > 85.f)
    throw InvalidInput(what + ": the elevation band must satisfy 0 <= min <= max <= 85 degrees");

  if (!(config.up.norm() > 0.f) || !config.up.allFinite()) throw InvalidInput(what + ": the up direction is zero");
  TexturedMesh tm;
  tm.mesh = object.mesh;
  if (tm.mesh.normals.size() != tm.mesh.vertices.size()) tm.mesh.computeVertexNormals();
  // Rendered with `up` turned to z; the poses are turned back into the mesh's frame below.
  const Eigen::Matrix3f to_z = Eigen::Quaternionf::FromTwoVectors(config.up.normalized(), Eigen::Vector3f::UnitZ())
                                   .toRotationMatrix();
  const bool turned = !to_z.isIdentity(1e-7f);
  if (turned) {
    for (auto& v : tm.mesh.vertices) v = to_z * v;
    for (auto& n : tm.mesh.normals) n = to_z * n;
  }
  Material m;  // plain grey where the mesh has no colours
  m.color_a = Eigen::Vector3f(0.6f, 0.6f, 0.6f);
  if (tm.mesh.colors.size() == tm.mesh.vertices.size()) m.pattern = Pattern::Vertex;
  tm.materials.push_back(m);
  tm.face_material.assign(tm.mesh.faces.size(), 0);
  tm.validate(what);
  SynthObject query;
  query.model = object;  // its own frame, keypoints and diameter: nothing is re-centred
  query.model.bbox = tm.mesh.boundingBox();
  if (turned)
    for (auto& k : query.model.keypoints) k = to_z * k;
  const Pose from_mesh(to_z.cast<double>(), Eigen::Vector3d::Zero());
  query.render_mesh = std::make_shared<const TexturedMesh>(std::move(tm));

  SceneConfig scene;
  scene.preset = Preset::Pbr;
  scene.camera = config.camera;
  scene.noise = config.noise;
  scene.distractors = config.distractors;
  scene.min_distance = config.min_distance;
  scene.max_distance = config.max_distance;
  scene.min_object_pixels = config.min_object_pixels;
  scene.max_object_pixels = config.max_object_pixels;
  const SceneGenerator generator(scene);

  Rng rng(hashSeed({config.seed, 0x3E5Au}));
  const auto& all = proceduralCategories();
  std::vector<TexturedMesh::ConstPtr> distractors;
  for (int k = 0; k < std::max(1, config.distractors); ++k)
    distractors.push_back(std::make_shared<TexturedMesh>(
        generateMesh(all[rng.integer(0, static_cast<int>(all.size()) - 1)].name, rng.next())));
  const std::vector<ViewDirection> directions =
      spreadViewDirections(config.views, config.min_elevation_deg, config.max_elevation_deg, rng.uniform(0.0, 360.0));

  std::vector<AnnotatedView> views;
  for (int i = 0; i < config.views; ++i) {
    const SynthView v = generator.render(query, distractors, hashSeed({config.seed, 0x71E3u, static_cast<std::uint64_t>(i)}),
                                         &directions[i]);
    AnnotatedView a;
    a.frame = v.frame;
    a.frame.source = "rendered view " + std::to_string(i) + " of object " + std::to_string(object.id);
    a.object_to_camera = v.object_to_camera * from_mesh;
    a.visible_mask = v.visible_mask;
    a.object_id = object.id;
    a.visible_fraction = v.visib_fract;
    a.rendered_from_mesh = true;
    views.push_back(std::move(a));
  }
  return views;
}

}  // namespace pcl_gaml::synth
