// Renderer against analytic geometry: planes and spheres, masks, back-projection.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pcl_gaml/synth/primitives.h"
#include "pcl_gaml/synth/renderer.h"

namespace pcl_gaml::synth {
namespace {

TexturedMesh::Ptr meshOf(const TriangleMesh& part, const Eigen::Affine3f& T = Eigen::Affine3f::Identity()) {
  auto m = std::make_shared<TexturedMesh>();
  m->materials.push_back(Material{});
  m->addPart(part, 0, T);
  return m;
}

// A tilted plane n.x = d in camera coordinates: depth along the ray through (u, v) is
// z = d / (n . K^-1 [u v 1]).
TEST(Renderer, TiltedPlaneDepthMatchesAnalytic) {
  const CameraIntrinsics cam = CameraIntrinsics::mcmsDefault();
  auto plane = meshOf(makeBox(), Eigen::Affine3f(Eigen::Scaling(4.f, 4.f, 1e-6f)));
  Eigen::Matrix3d R = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                      Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Pose pose(R, Eigen::Vector3d(0.05, -0.02, 1.2));
  Renderer renderer(cam);
  const RenderOutput out = renderer.render({{plane, pose, true}});
  const Eigen::Vector3d n = R.col(2);
  const double d = n.dot(pose.t);
  int checked = 0;
  double worst = 0.0;
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      ASSERT_EQ(out.instance.at<std::int16_t>(v, u), 0) << u << "," << v;
      const double z = d / n.dot(cam.backproject(u, v, 1.0));
      worst = std::max(worst, std::abs(out.depth.at<float>(v, u) - z));
      ++checked;
    }
  EXPECT_EQ(checked, cam.width * cam.height);
  EXPECT_LT(worst, 2e-5);
}

// Ray-sphere intersection gives the analytic depth; the tessellated sphere lies inside
// the true one by at most r (1 - cos(pi / segments)).
TEST(Renderer, SphereDepthMatchesAnalytic) {
  const CameraIntrinsics cam = CameraIntrinsics::mcmsDefault();
  const double r = 0.1;
  auto sphere = meshOf(makeSphere(256, 128), Eigen::Affine3f(Eigen::Scaling(2.f * static_cast<float>(r))));
  const Eigen::Vector3d c(0.02, 0.01, 0.6);
  Renderer renderer(cam);
  const RenderOutput out = renderer.render({{sphere, Pose(Eigen::Matrix3d::Identity(), c)}});
  // Depth error of the tessellation: the sag r (1 - cos(pi/128)) seen along the ray, i.e.
  // divided by the cosine of the incidence angle. Grazing rays (cos < 0.2) are skipped.
  const double sag = r * (1.0 - std::cos(3.14159265 / 128.0));
  int inside = 0, mismatched = 0, over_bound = 0;
  double worst = 0.0;
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d dir = cam.backproject(u, v, 1.0);
      // |s dir - c| = r  ->  a s^2 - 2 b s + (c.c - r^2) = 0, z = s.
      const double a = dir.squaredNorm(), b = dir.dot(c), disc = b * b - a * (c.squaredNorm() - r * r);
      if (disc <= 0.0) continue;
      const double z = (b - std::sqrt(disc)) / a;
      const double cos_inc = std::abs(dir.normalized().dot((z * dir - c) / r));
      if (cos_inc < 0.2) continue;
      if (out.instance.at<std::int16_t>(v, u) != 0) { ++mismatched; continue; }
      const double err = std::abs(out.depth.at<float>(v, u) - z);
      if (err > sag / cos_inc + 2e-6) ++over_bound;
      worst = std::max(worst, err);
      ++inside;
    }
  EXPECT_EQ(over_bound, 0);
  EXPECT_GT(inside, 3000);
  EXPECT_EQ(mismatched, 0);
  EXPECT_LT(worst, 1.5e-4);
}

}  // namespace
}  // namespace pcl_gaml::synth
