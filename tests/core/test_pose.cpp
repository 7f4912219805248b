#include <gtest/gtest.h>

#include <cmath>

#include "pcl_gaml/camera.h"
#include "pcl_gaml/pose.h"

using namespace pcl_gaml;

namespace {

Pose somePose(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  return {Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(), t};
}

}  // namespace

TEST(Pose, InverseUndoesThePose) {
  const Pose p = somePose(0.7, {1, 2, 3}, {0.1, -0.2, 0.9});
  const Pose id = p * p.inverse();
  EXPECT_TRUE(id.R.isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_LT(id.t.norm(), 1e-12);
  const Eigen::Vector3d x(0.3, 0.01, -0.05);
  EXPECT_TRUE((p.inverse() * (p * x)).isApprox(x, 1e-12));
}

TEST(Pose, CompositionAppliesRightThenLeft) {
  const Pose a = somePose(0.4, {0, 0, 1}, {1, 0, 0});
  const Pose b = somePose(-1.1, {1, 1, 0}, {0, 0.5, 0.2});
  const Eigen::Vector3d x(0.2, -0.3, 0.4);
  EXPECT_TRUE(((a * b) * x).isApprox(a * (b * x), 1e-12));
  // Agrees with Eigen's isometries and with the 4x4 matrix form.
  EXPECT_TRUE((a * b).isometry().matrix().isApprox((a.isometry() * b.isometry()).matrix(), 1e-12));
  const Pose back = Pose::fromMatrix((a * b).isometry().matrix());
  EXPECT_TRUE(back.R.isApprox((a * b).R, 1e-12));
  EXPECT_TRUE(back.t.isApprox((a * b).t, 1e-12));
  const Eigen::Vector4f h = (a * b).matrix4f() * Eigen::Vector4f(0.2f, -0.3f, 0.4f, 1.f);
  EXPECT_TRUE(h.head<3>().cast<double>().isApprox((a * b) * x, 1e-6));
  const Pose from_iso(a.isometry());
  EXPECT_TRUE(from_iso.R.isApprox(a.R) && from_iso.t.isApprox(a.t));
}

TEST(Pose, RotationAndTranslationErrors) {
  const Pose a = somePose(0.3, {0, 1, 0}, {0, 0, 1});
  const Pose b = somePose(0.3 + 0.25, {0, 1, 0}, {0.03, 0.04, 1});
  EXPECT_NEAR(Pose::rotationError(a, b), 0.25, 1e-12);
  EXPECT_NEAR(Pose::translationError(a, b), 0.05, 1e-12);
  EXPECT_NEAR(Pose::rotationError(a, a), 0.0, 1e-7);
}

TEST(Camera, ProjectAndBackprojectAreInverse) {
  const CameraIntrinsics cam = CameraIntrinsics::mcmsDefault();
  EXPECT_TRUE(cam.project({0, 0, 1}).isApprox(Eigen::Vector2d(120, 120)));
  const Eigen::Vector3d p(0.05, -0.02, 0.7);
  const Eigen::Vector2d uv = cam.project(p);
  EXPECT_TRUE(cam.backproject(uv.x(), uv.y(), p.z()).isApprox(p, 1e-12));
  EXPECT_TRUE(cam.valid());
  EXPECT_FALSE(CameraIntrinsics().valid());
  const CameraIntrinsics lm = CameraIntrinsics::linemod();
  EXPECT_EQ(lm.width, 640);
  EXPECT_EQ(lm.height, 480);
  EXPECT_DOUBLE_EQ(lm.fx(), 572.4114);
}
