// Scene presets: masks against depth, visib_fract, back-projection onto the mesh, determinism.
#include <gtest/gtest.h>

#include <algorithm>

#include "pcl_gaml/synth/renderer.h"
#include "pcl_gaml/synth/scene.h"

namespace pcl_gaml::synth {
namespace {

std::vector<TexturedMesh::ConstPtr> pool() {
  std::vector<TexturedMesh::ConstPtr> p;
  for (const char* c : {"table", "mug", "car", "bag", "sofa"}) p.push_back(std::make_shared<TexturedMesh>(generateMesh(c, 9)));
  return p;
}

SceneGenerator generator(Preset preset) {
  SceneConfig config;
  config.preset = preset;
  config.noise.enabled = false;
  return SceneGenerator(config);
}

double pointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) {
  // Closest point by projecting onto the plane, falling back to the edges when outside.
  const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
  const Eigen::Vector3d q = p - n * n.dot(p - a);
  const auto inside = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) { return (v - u).cross(q - u).dot(n) >= 0; };
  if (inside(a, b) && inside(b, c) && inside(c, a)) return (p - q).norm();
  const auto seg = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    const double t = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
    return (p - (u + t * (v - u))).norm();
  };
  return std::min({seg(a, b), seg(b, c), seg(c, a)});
}

TEST(Scene, MasksAndVisibFractMatchDepth) {
  const SynthObject obj = generateObject("chair", 5, 1, false);
  const auto distractors = pool();
  for (Preset preset : {Preset::Toy, Preset::Pbr, Preset::Occlusion}) {
    const SynthView view = generator(preset).render(obj, distractors, 77);
    const RenderOutput alone = Renderer(view.frame.camera).render({{obj.render_mesh, view.object_to_camera}}, false);
    ASSERT_EQ(cv::countNonZero(view.visible_mask), view.visible_pixels);
    ASSERT_EQ(cv::countNonZero(view.full_mask), view.full_pixels);
    EXPECT_DOUBLE_EQ(view.visib_fract, double(view.visible_pixels) / view.full_pixels);
    int occluded = 0;
    for (int v = 0; v < view.full_mask.rows; ++v)
      for (int u = 0; u < view.full_mask.cols; ++u) {
        const float scene_z = view.frame.depth.at<float>(v, u), alone_z = alone.depth.at<float>(v, u);
        ASSERT_EQ(view.full_mask.at<uchar>(v, u) != 0, alone_z > 0.f);
        if (view.visible_mask.at<uchar>(v, u) != 0) {
          ASSERT_NE(view.full_mask.at<uchar>(v, u), 0);
          ASSERT_FLOAT_EQ(scene_z, alone_z);
        } else if (view.full_mask.at<uchar>(v, u)) {
          ASSERT_LT(scene_z, alone_z);  // hidden by something nearer
          ++occluded;
        }
      }
    EXPECT_EQ(occluded, view.full_pixels - view.visible_pixels);
    if (preset != Preset::Occlusion) {
      EXPECT_EQ(view.visible_pixels, view.full_pixels) << presetName(preset);
    }
  }
}

TEST(Scene, OcclusionPresetVisibFractInRange) {
  const auto distractors = pool();
  int views = 0;
  for (const char* category : {"mug", "bed", "camera", "airplane"}) {
    const SynthObject obj = generateObject(category, 11, 1, false);
    for (std::uint64_t seed = 0; seed < 5; ++seed, ++views) {
      const SynthView view = generator(Preset::Occlusion).render(obj, distractors, seed);
      EXPECT_GE(view.visib_fract, 0.80) << category << " seed " << seed;
      EXPECT_LE(view.visib_fract, 0.95) << category << " seed " << seed;
    }
  }
  EXPECT_EQ(views, 20);
}

TEST(Scene, BackProjectedDepthLiesOnPosedMesh) {
  const SynthObject obj = generateObject("washer", 3, 1, false);
  const SynthView view = generator(Preset::Pbr).render(obj, pool(), 5);
  const TriangleMesh& mesh = obj.render_mesh->mesh;
  std::vector<Eigen::Vector3d> posed;
  for (const auto& v : mesh.vertices) posed.push_back(view.object_to_camera * v.cast<double>());
  std::vector<double> errors;
  int k = 0;
  for (int v = 0; v < view.visible_mask.rows; ++v)
    for (int u = 0; u < view.visible_mask.cols; ++u) {
      if (view.visible_mask.at<uchar>(v, u) == 0 || (k++ % 7) != 0) continue;
      const Eigen::Vector3d p = view.frame.camera.backproject(u, v, view.frame.depth.at<float>(v, u));
      double best = 1e9;
      for (const auto& f : mesh.faces) best = std::min(best, pointTriangleDistance(p, posed[f[0]], posed[f[1]], posed[f[2]]));
      errors.push_back(best);
    }
  ASSERT_GT(errors.size(), 100u);
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  EXPECT_LT(errors[errors.size() / 2], 1e-3);
}

TEST(Scene, SameSeedSameBytes) {
  const SynthObject obj = generateObject("bench", 2, 1, false);
  SceneConfig config;
  config.preset = Preset::Occlusion;  // noise on: its stream must be seeded too
  const SynthView a = SceneGenerator(config).render(obj, pool(), 123), b = SceneGenerator(config).render(obj, pool(), 123);
  const SynthView c = SceneGenerator(config).render(obj, pool(), 124);
  EXPECT_EQ(cv::norm(a.frame.rgb, b.frame.rgb, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.frame.depth, b.frame.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.visible_mask, b.visible_mask, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.frame.rgb, c.frame.rgb, cv::NORM_L1), 0.0);
}

}  // namespace
}  // namespace pcl_gaml::synth
