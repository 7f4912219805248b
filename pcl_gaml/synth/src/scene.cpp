#include "pcl_gaml/synth/scene.h"

#include <cmath>

#include "pcl_gaml/error.h"
#include "pcl_gaml/synth/contact_sheet.h"
#include "pcl_gaml/synth/renderer.h"
#include "scene_parts.h"

namespace pcl_gaml::synth {
namespace {

struct Placed {
  TexturedMesh::ConstPtr mesh;
  Pose world;  ///< object to world
  float radius = 0.f;
};

bool touchesBorder(const cv::Mat& mask) {
  const int w = mask.cols - 1, h = mask.rows - 1;
  return cv::countNonZero(mask.row(0)) || cv::countNonZero(mask.row(h)) || cv::countNonZero(mask.col(0)) ||
         cv::countNonZero(mask.col(w));
}

/// Resting on the floor (z = 0) at (x, y) with a random yaw.
Placed onFloor(const SynthObject* obj, const TexturedMesh::ConstPtr& mesh, Rng& rng, double x, double y) {
  Placed p;
  p.mesh = obj ? obj->render_mesh : mesh;
  const Eigen::AlignedBox3f box = p.mesh->mesh.boundingBox();
  p.world.R = Eigen::AngleAxisd(rng.uniform(0.0, 6.2832), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.world.t = Eigen::Vector3d(x, y, -box.min().z());
  p.radius = 0.5f * box.sizes().head<2>().norm();
  return p;
}

TexturedMesh::ConstPtr scaledCopy(const TexturedMesh& mesh, float s) {
  auto copy = std::make_shared<TexturedMesh>(mesh);
  copy->centerAndScale(s);
  for (auto& m : copy->materials) m.frequency /= s;
  return copy;
}

/// Turns the camera (about its centre, by the smallest rotation) so that `centre` (world)
/// projects to a random pixel at least `radius_px` + 2 from every border; unchanged when the
/// frame is too small for that.
Pose aimedAway(const Pose& cam_from_world, const Eigen::Vector3d& centre, double radius_px, const CameraIntrinsics& cam,
               Rng& rng) {
  const double margin = radius_px + 2.0;
  if (2 * margin >= cam.width || 2 * margin >= cam.height) return cam_from_world;
  const double u = rng.uniform(margin, cam.width - margin), v = rng.uniform(margin, cam.height - margin);
  const Eigen::Vector3d now = (cam_from_world * centre).normalized();
  const Eigen::Vector3d wanted = cam.backproject(u, v, 1.0).normalized();
  const Eigen::Matrix3d turn = Eigen::Quaterniond::FromTwoVectors(now, wanted).toRotationMatrix();
  return Pose(turn, Eigen::Vector3d::Zero()) * cam_from_world;
}

/// Unit vector from the object towards a camera at elevation `el` and azimuth `az` (radians).
Eigen::Vector3d viewVector(double el, double az) {
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

std::vector<RenderItem> toCamera(const std::vector<Placed>& placed, const Pose& cam_from_world) {
  std::vector<RenderItem> items;
  for (const auto& p : placed) items.push_back({p.mesh, cam_from_world * p.world});
  return items;
}

}  // namespace

Preset parsePreset(const std::string& name) {
  if (name == "toy") return Preset::Toy;
  if (name == "pbr") return Preset::Pbr;
  if (name == "occlusion") return Preset::Occlusion;
  throw InvalidInput("synth: unknown preset '" + name + "' (expected toy, pbr or occlusion)");
}

std::string presetName(Preset preset) {
  return preset == Preset::Toy ? "toy" : preset == Preset::Pbr ? "pbr" : "occlusion";
}

SynthView SceneGenerator::render(const SynthObject& query, const std::vector<TexturedMesh::ConstPtr>& distractors,
                                 std::uint64_t seed, const ViewDirection* direction) const {
  const CameraIntrinsics& cam = config_.camera;
  if (!cam.valid() || !query.render_mesh) throw InvalidInput("SceneGenerator: invalid camera or object");
  Rng rng(seed);
  Renderer renderer(cam);
  const double qd = query.model.diameter;
  const bool room = config_.preset != Preset::Toy;
  std::vector<Placed> scene;  // room slabs first, then the query, then distractors
  const bool sized = config_.max_object_pixels > 0;
  const double focal = 0.5 * (cam.fx() + cam.fy());
  if (sized && !(config_.min_object_pixels > 0 && config_.min_object_pixels <= config_.max_object_pixels))
    throw InvalidInput("SceneGenerator: the object size range must be 0 < min <= max pixels");
  if (room) {
    // Sized scenes put the camera up to f * diameter / min_pixels away: the room must hold it.
    const double farthest = sized ? focal * qd / config_.min_object_pixels : 0.0;
    const float half = std::max(2.2f, static_cast<float>(farthest + 0.6));
    const float h = std::max(1.6f, static_cast<float>(farthest + 0.4));
    scene.push_back({detail::makeSlab({2 * half, 2 * half, 0.02f}, detail::randomSurface(rng)), Pose(Eigen::Matrix3d::Identity(), {0, 0, -0.01})});
    for (int k = 0; k < 4; ++k) {
      const Eigen::Matrix3d R = Eigen::AngleAxisd(k * M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      scene.push_back({detail::makeSlab({0.02f, 2 * half, h}, detail::randomSurface(rng)), Pose(R, R * Eigen::Vector3d(half, 0, 0.5 * h))});
    }
  } else {
    renderer.setBackground(detail::makeBackground(rng, cam.width, cam.height));
  }
  const size_t qi = scene.size();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  if (config_.min_copies < 1 || config_.max_copies < config_.min_copies)
    throw InvalidInput("SceneGenerator: copies must be 1 <= min_copies <= max_copies");
  if (config_.max_copies > 1 && !room) throw InvalidInput("SceneGenerator: copies of the object need the pbr or occlusion preset");
  const int copies = config_.max_copies > 1 ? rng.integer(config_.min_copies, config_.max_copies) : 1;
  for (int attempt = 0; attempt < config_.max_attempts; ++attempt) {
    scene.resize(qi);
    Pose cam_from_world;
    if (!room) {
      const Eigen::Matrix3d R = direction ? Eigen::Matrix3d::Identity() : detail::randomRotation(rng);
      scene.push_back({query.render_mesh, Pose(R, Eigen::Vector3d::Zero())});
      const double d = qd * rng.uniform(config_.min_distance, config_.max_distance);
      const double sx = rng.uniform(-0.08, 0.08) * d;
      const double sy = rng.uniform(-0.08, 0.08) * d;
      const Eigen::Vector3d shift(sx, sy, 0.0);
      if (direction) {
        const Eigen::Vector3d c = query.model.bbox.center().cast<double>();
        cam_from_world = lookAt(c + d * viewVector(direction->elevation_deg * M_PI / 180.0, direction->azimuth_deg * M_PI / 180.0), c);
        cam_from_world.t += shift;
      } else {
        cam_from_world = Pose(Eigen::Matrix3d::Identity(), shift + Eigen::Vector3d(0, 0, d));
      }
    } else {
      scene.push_back(onFloor(&query, nullptr, rng, 0.0, 0.0));
      centre = scene[qi].world * query.model.bbox.center().cast<double>();
      // More copies of the query, each beside one placed before it.
      for (int k = 1, tries = 0; k < copies && tries < 40; ++tries) {
        const Placed& next_to = scene[qi + rng.integer(0, k - 1)];
        const double a = rng.uniform(0.0, 6.2832);
        const double r = 2.0 * scene[qi].radius + std::max(0.021, qd * rng.uniform(0.01, 0.4));
        Placed p = onFloor(&query, nullptr, rng, next_to.world.t.x() + r * std::cos(a), next_to.world.t.y() + r * std::sin(a));
        bool free = true;
        for (size_t j = qi; j < scene.size() && free; ++j)
          free = (p.world.t - scene[j].world.t).head<2>().norm() > p.radius + scene[j].radius + 0.02;
        if (free) { scene.push_back(p); ++k; }
      }
      if (static_cast<int>(scene.size() - qi) < copies) continue;
      // The camera aims at the group of copies: their mean centre, their extent.
      double group_radius = 0.5 * qd;
      if (copies > 1) {
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (int k = 0; k < copies; ++k) mean += scene[qi + k].world * query.model.bbox.center().cast<double>();
        mean /= copies;
        for (int k = 0; k < copies; ++k)
          group_radius = std::max(group_radius, (scene[qi + k].world * query.model.bbox.center().cast<double>() - mean).norm() + 0.5 * qd);
        centre = mean;
      }
      // Fewer distractors as attempts fail, so crowded layouts cannot exhaust the budget.
      const int wanted = distractors.empty() ? 0 : std::max(0, config_.distractors - attempt / 12);
      for (int k = 0, tries = 0; k < wanted && tries < 40; ++tries) {
        const auto& source = distractors[rng.integer(0, static_cast<int>(distractors.size()) - 1)];
        const bool near = k < config_.near_distractors;
        const TexturedMesh::ConstPtr mesh =
            near ? scaledCopy(*source, static_cast<float>(qd * rng.uniform(0.5, 1.0) / source->mesh.boundingBox().sizes().norm()))
                 : source;
        const double a = rng.uniform(0.0, 6.2832);
        double r = rng.uniform(0.55, 1.6) * (qd + 0.3);
        if (near) {
          const Eigen::AlignedBox3f box = mesh->mesh.boundingBox();
          // At least the 2 cm the overlap check below keeps between any two objects.
          r = scene[qi].radius + 0.5 * box.sizes().head<2>().norm() + std::max(0.021, qd * rng.uniform(0.01, 0.4));
        }
        Placed p = onFloor(nullptr, mesh, rng, r * std::cos(a), r * std::sin(a));
        bool free = true;
        for (size_t j = qi; j < scene.size() && free; ++j)
          free = (p.world.t - scene[j].world.t).head<2>().norm() > p.radius + scene[j].radius + 0.02;
        if (free) { scene.push_back(p); ++k; }
      }
      double el = rng.uniform(config_.min_elevation_deg, config_.max_elevation_deg) * M_PI / 180.0;
      double az = rng.uniform(0.0, 2 * M_PI);
      if (direction) {
        // A requested direction is in the object's frame: add the yaw it was placed with.
        const Eigen::Matrix3d& Rq = scene[qi].world.R;
        el = direction->elevation_deg * M_PI / 180.0;
        az = direction->azimuth_deg * M_PI / 180.0 + std::atan2(Rq(1, 0), Rq(0, 0));
      }
      const Eigen::Vector3d dir = viewVector(el, az);
      const double d = sized ? focal * qd / rng.uniform(config_.min_object_pixels, config_.max_object_pixels)
                             : std::max(0.25, qd * rng.uniform(config_.min_distance, config_.max_distance));
      const Eigen::Vector3d target = centre + 0.08 * qd * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
      cam_from_world = lookAt(centre + d * dir, target);
      if (sized) cam_from_world = aimedAway(cam_from_world, centre, focal * group_radius / d, cam, rng);
    }
    const Pose query_pose = cam_from_world * scene[qi].world;
    const RenderOutput alone = renderer.render({{query.render_mesh, query_pose}}, false);
    const cv::Mat full = alone.mask(0);
    const int full_px = cv::countNonZero(full);
    if (full_px < 50 || touchesBorder(full)) continue;
    std::vector<RenderItem> items = toCamera(scene, cam_from_world);
    if (config_.preset == Preset::Occlusion) {
      // Bisection on the occluder's sideways offset: visibility grows as it moves aside.
      // The occluder is rescaled to the query's size so that any object can occlude any other.
      const auto& source = distractors.empty() ? query.render_mesh : distractors[rng.integer(0, static_cast<int>(distractors.size()) - 1)];
      const double od = qd * rng.uniform(0.5, 0.9);
      const auto mesh = scaledCopy(*source, static_cast<float>(od / source->mesh.boundingBox().sizes().norm()));
      const double cam_dist = query_pose.t.norm(), gap = 0.5 * (qd + od) + 0.01;
      if (cam_dist - gap < 0.5 * od + 0.05) continue;
      const Eigen::Vector3d c_cam = query_pose * query.model.bbox.center().cast<double>();
      const Eigen::Vector3d along = c_cam * (1.0 - gap / c_cam.norm());
      const double phi = rng.uniform(0.0, 2 * M_PI);
      const Eigen::Vector3d side = Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.0).cross(c_cam.normalized()).normalized();
      const Eigen::Matrix3d R = detail::randomRotation(rng);
      double lo = 0.0, hi = 0.6 * (qd + od), visib = -1.0;
      const double target_visib = 0.5 * (config_.min_visib + config_.max_visib);
      RenderItem occ{mesh, Pose(R, along)};
      for (int it = 0; it < 14; ++it) {
        const double s = 0.5 * (lo + hi);
        occ.pose.t = along + s * side;
        const RenderOutput pair = renderer.render({{query.render_mesh, query_pose}, occ}, false);
        visib = static_cast<double>(cv::countNonZero(pair.mask(0))) / full_px;
        if (visib >= config_.min_visib + 0.01 && visib <= config_.max_visib - 0.01) break;
        (visib < target_visib ? lo : hi) = s;
      }
      items.push_back(occ);
    }
    renderer.setLight(detail::randomLight(rng, cam_from_world.R));
    RenderOutput out = renderer.render(items, true);
    const cv::Mat visible = out.mask(static_cast<int>(qi));
    const int vis_px = cv::countNonZero(visible);
    const double visib = static_cast<double>(vis_px) / full_px;
    if (config_.preset == Preset::Pbr && vis_px != full_px) continue;
    if (config_.preset == Preset::Occlusion && (visib < config_.min_visib || visib > config_.max_visib)) continue;
    SynthView view;
    view.object_to_camera = query_pose;
    view.visible_mask = visible;
    view.full_mask = full;
    view.visible_pixels = vis_px;
    view.full_pixels = full_px;
    view.visib_fract = visib;
    bool copies_ok = true;
    for (int k = 1; k < copies && copies_ok; ++k) {
      CopyView c;
      c.object_to_camera = cam_from_world * scene[qi + k].world;
      c.full_mask = renderer.render({{query.render_mesh, c.object_to_camera}}, false).mask(0);
      c.visible_mask = out.mask(static_cast<int>(qi) + k);
      const int full = cv::countNonZero(c.full_mask);
      c.visib_fract = full > 0 ? static_cast<double>(cv::countNonZero(c.visible_mask)) / full : 0.0;
      copies_ok = full >= 50 && !touchesBorder(c.full_mask) && c.visib_fract >= 0.5;
      view.more_copies.push_back(std::move(c));
    }
    if (!copies_ok) continue;
    view.frame.rgb = out.rgb;
    view.frame.depth = out.depth;
    view.frame.camera = cam;
    applyDepthNoise(view.frame.depth, config_.noise, rng, view.frame.rgb);
    view.attempts = attempt + 1;
    return view;
  }
  throw NotFound("SceneGenerator: no valid " + presetName(config_.preset) + " view of '" + query.model.name +
                 "' in " + std::to_string(config_.max_attempts) + " attempts");
}

}  // namespace pcl_gaml::synth
