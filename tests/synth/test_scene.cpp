// Scene presets: masks against depth, visib_fract, back-projection onto the mesh, determinism.
#include <gtest/gtest.h>

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "pcl_gaml/error.h"
#include "pcl_gaml/synth/depth_noise.h"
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

// A real camera's frame: the object's diameter projects to the asked size, it lies wholly in
// the frame, and not always in its middle; sensor depth is quantised and has holes.
TEST(Scene, CameraFramesPutTheObjectAtTheAskedSizeAnywhere) {
  const SynthObject obj = generateObject("mug", 4, 1, false);
  SceneConfig config;
  config.camera = CameraIntrinsics::linemod();
  config.min_object_pixels = 60;
  config.max_object_pixels = 120;
  config.noise.sensor = true;
  const SceneGenerator gen(config);
  const double f = 0.5 * (config.camera.fx() + config.camera.fy());
  double farthest_from_middle = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const SynthView v = gen.render(obj, pool(), seed);
    ASSERT_EQ(v.frame.rgb.cols, 640);
    ASSERT_EQ(v.frame.depth.rows, 480);
    const Eigen::Vector3d centre = v.object_to_camera * obj.model.bbox.center().cast<double>();
    const double projected = f * obj.model.diameter / centre.z();
    // The camera distance is drawn to the box centre's neighbourhood (it looks at the centre
    // of the resting object, ~8% of a diameter off): within a few percent of the range.
    EXPECT_GT(projected, 0.9 * config.min_object_pixels) << seed;
    EXPECT_LT(projected, 1.1 * config.max_object_pixels) << seed;
    EXPECT_EQ(v.visible_pixels, v.full_pixels);  // pbr: unoccluded, not truncated
    const cv::Rect box = cv::boundingRect(v.full_mask);
    EXPECT_GT(box.x, 0);
    EXPECT_LT(box.x + box.width, 640);
    const Eigen::Vector2d uv = config.camera.project(centre);
    farthest_from_middle = std::max(farthest_from_middle, (uv - Eigen::Vector2d(320, 240)).norm());
    EXPECT_GT(cv::countNonZero(v.frame.depth), 640 * 480 / 2);
  }
  EXPECT_GT(farthest_from_middle, 80.0);
}

TEST(Scene, CopiesOfTheObjectEachHaveTheirOwnTruthAndMasks) {
  const SynthObject obj = generateObject("mug", 4, 1, false);
  SceneConfig config;
  config.camera = CameraIntrinsics::linemod();
  config.min_object_pixels = 60;
  config.max_object_pixels = 120;
  config.noise.enabled = false;
  config.min_copies = 2;
  config.max_copies = 3;
  const SceneGenerator gen(config);
  int three = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const SynthView v = gen.render(obj, pool(), seed);
    ASSERT_GE(v.more_copies.size(), 1u) << seed;
    ASSERT_LE(v.more_copies.size(), 2u) << seed;
    three += v.more_copies.size() == 2;
    EXPECT_EQ(v.visible_pixels, v.full_pixels);  // the query stays unoccluded (pbr)
    std::vector<Pose> poses = {v.object_to_camera};
    for (const CopyView& c : v.more_copies) {
      // Its full mask is the object rendered alone at its pose; what shows of it is inside.
      const RenderOutput alone = Renderer(config.camera).render({{obj.render_mesh, c.object_to_camera}}, false);
      EXPECT_EQ(cv::countNonZero(alone.mask(0) != c.full_mask), 0);
      EXPECT_EQ(cv::countNonZero(c.visible_mask & ~c.full_mask), 0);
      EXPECT_GE(c.visib_fract, 0.5);
      EXPECT_DOUBLE_EQ(c.visib_fract, double(cv::countNonZero(c.visible_mask)) / cv::countNonZero(c.full_mask));
      // Where it shows, the frame's depth is its depth; and it shows apart from the query.
      for (int r = 0; r < c.visible_mask.rows; ++r)
        for (int col = 0; col < c.visible_mask.cols; ++col)
          if (c.visible_mask.at<uchar>(r, col)) {
            ASSERT_FLOAT_EQ(v.frame.depth.at<float>(r, col), alone.depth.at<float>(r, col));
            ASSERT_EQ(v.visible_mask.at<uchar>(r, col), 0);
          }
      poses.push_back(c.object_to_camera);
    }
    // Every copy rests upright on the floor, in a place of its own.
    for (size_t a = 0; a < poses.size(); ++a)
      for (size_t b = a + 1; b < poses.size(); ++b) {
        EXPECT_GT((poses[a].t - poses[b].t).norm(), 0.5 * obj.model.diameter) << seed;
        const Eigen::Vector3d up_a = poses[a].R.col(2), up_b = poses[b].R.col(2);
        EXPECT_GT(up_a.dot(up_b), 0.999) << seed;  // both upright on the floor
      }
  }
  EXPECT_GT(three, 0);  // the range is used
  SceneConfig one = config;
  one.min_copies = one.max_copies = 1;
  EXPECT_TRUE(SceneGenerator(one).render(obj, pool(), 3).more_copies.empty());
  config.preset = Preset::Toy;
  EXPECT_THROW(SceneGenerator(config).render(obj, pool(), 3), InvalidInput);
}

TEST(DepthNoise, SensorHolesOnDarkAndShinyPartsOnly) {
  cv::Mat depth(64, 64, CV_32FC1, cv::Scalar(1.0f));
  cv::Mat bgr(64, 64, CV_8UC3, cv::Scalar(128, 128, 128));
  bgr(cv::Rect(0, 0, 16, 64)).setTo(cv::Scalar(0, 0, 0));        // black
  bgr(cv::Rect(48, 0, 16, 64)).setTo(cv::Scalar(255, 255, 255)); // a highlight
  DepthNoiseConfig simple;
  cv::Mat a = depth.clone();
  Rng r1(3);
  applyDepthNoise(a, simple, r1);
  EXPECT_EQ(cv::countNonZero(a == 0.f), 0);  // the simple model ignores colour
  DepthNoiseConfig sensor;
  sensor.sensor = true;
  cv::Mat b = depth.clone();
  Rng r2(3);
  applyDepthNoise(b, sensor, r2, bgr);
  const int dark = cv::countNonZero(b(cv::Rect(0, 0, 16, 64)) == 0.f);
  const int grey = cv::countNonZero(b(cv::Rect(16, 0, 32, 64)) == 0.f);
  const int shiny = cv::countNonZero(b(cv::Rect(48, 0, 16, 64)) == 0.f);
  EXPECT_NEAR(dark, 0.8 * 16 * 64, 0.1 * 16 * 64);
  EXPECT_NEAR(shiny, 0.7 * 16 * 64, 0.1 * 16 * 64);
  EXPECT_LT(grey, 32 * 64 / 50);  // only along the stripes' (colour, not depth) borders: none
  EXPECT_THROW(applyDepthNoise(b, sensor, r2), InvalidInput);  // the sensor model needs colour
  // Quantised in disparity: a flat wall at 1 m reads a few levels ~2.9 mm apart, and one at
  // 2 m levels four times farther apart.
  for (const float wall : {1.0f, 2.0f}) {
    cv::Mat q(64, 64, CV_32FC1, cv::Scalar(wall));
    Rng r3(5);
    applyDepthNoise(q, sensor, r3, cv::Mat(64, 64, CV_8UC3, cv::Scalar(128, 128, 128)));
    std::vector<float> levels(q.begin<float>(), q.end<float>());
    levels.erase(std::remove(levels.begin(), levels.end(), 0.f), levels.end());
    std::sort(levels.begin(), levels.end());
    levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
    ASSERT_GE(levels.size(), 2u);
    EXPECT_LT(levels.size(), 12u);
    for (size_t i = 1; i < levels.size(); ++i)
      EXPECT_NEAR(levels[i] - levels[i - 1], sensor.quantisation_at_1m * wall * wall, 0.15 * sensor.quantisation_at_1m * wall * wall);
  }
}

}  // namespace
}  // namespace pcl_gaml::synth
