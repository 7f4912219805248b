// Context views rendered from a mesh alone: the directions asked for, exact poses and masks
// (the posed mesh re-rendered alone covers the mask and matches its depth), colours from the
// mesh, determinism, and errors.
#include <gtest/gtest.h>

#include <cmath>

#include "pcl_gaml/error.h"
#include "pcl_gaml/synth/categories.h"
#include "pcl_gaml/synth/mesh_views.h"
#include "pcl_gaml/synth/renderer.h"

namespace pcl_gaml::synth {
namespace {

ObjectModel mugModel() { return generateObject("mug", 3, 7).model; }

/// The direction from the object's box centre to the camera, in the object's frame.
Eigen::Vector3d cameraDirection(const AnnotatedView& v, const ObjectModel& m) {
  const Pose object_from_camera = v.object_to_camera.inverse();
  return (object_from_camera.t - m.bbox.center().cast<double>()).normalized();
}

TEST(MeshViews, DirectionsSpreadOverTheElevationBand) {
  const auto dirs = spreadViewDirections(8, 15.f, 70.f, 40.0);
  ASSERT_EQ(dirs.size(), 8u);
  for (size_t i = 0; i < dirs.size(); ++i) {
    EXPECT_GT(dirs[i].elevation_deg, 15.0);
    EXPECT_LT(dirs[i].elevation_deg, 70.0);
    if (i > 0) {
      EXPECT_GT(dirs[i].elevation_deg, dirs[i - 1].elevation_deg);
    }
  }
  // Every pair of directions is at least 20 degrees apart: spread, not clumped.
  auto vec = [](const ViewDirection& d) {
    const double el = d.elevation_deg * M_PI / 180, az = d.azimuth_deg * M_PI / 180;
    return Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  };
  for (size_t i = 0; i < dirs.size(); ++i)
    for (size_t j = i + 1; j < dirs.size(); ++j)
      EXPECT_GT(std::acos(std::clamp(vec(dirs[i]).dot(vec(dirs[j])), -1.0, 1.0)) * 180 / M_PI, 20.0) << i << " " << j;
}

TEST(MeshViews, PosesMasksAndDepthAreExact) {
  const ObjectModel mug = mugModel();
  MeshViewsConfig config;
  config.views = 4;
  config.noise.enabled = false;
  config.seed = 11;
  const auto views = renderMeshViews(mug, config);
  ASSERT_EQ(views.size(), 4u);
  TexturedMesh alone_mesh;
  alone_mesh.mesh = mug.mesh;
  alone_mesh.materials.push_back(Material());
  alone_mesh.face_material.assign(mug.mesh.faces.size(), 0);
  const auto mesh = std::make_shared<const TexturedMesh>(alone_mesh);
  const auto dirs = spreadViewDirections(4, config.min_elevation_deg, config.max_elevation_deg, 0.0);
  for (size_t i = 0; i < views.size(); ++i) {
    const AnnotatedView& v = views[i];
    EXPECT_EQ(v.object_id, 7);
    EXPECT_EQ(v.frame.rgb.size(), cv::Size(240, 240));
    // The camera looks from the i-th elevation of the band (the azimuths are turned by the seed;
    // the aim is jittered by 8% of the diameter, so allow a few degrees).
    const Eigen::Vector3d d = cameraDirection(v, mug);
    EXPECT_NEAR(std::asin(d.z()) * 180 / M_PI, dirs[i].elevation_deg, 4.0) << i;
    const RenderOutput alone = Renderer(v.frame.camera).render({{mesh, v.object_to_camera}}, false);
    int mask_px = 0, agree = 0;
    for (int y = 0; y < v.visible_mask.rows; ++y)
      for (int x = 0; x < v.visible_mask.cols; ++x) {
        const bool in_mask = v.visible_mask.at<uchar>(y, x) != 0;
        ASSERT_EQ(in_mask, alone.depth.at<float>(y, x) > 0.f) << "view " << i << " pixel " << x << "," << y;
        if (!in_mask) continue;
        ++mask_px;
        agree += std::abs(v.frame.depth.at<float>(y, x) - alone.depth.at<float>(y, x)) < 1e-5f;
      }
    EXPECT_GT(mask_px, 500);
    EXPECT_EQ(agree, mask_px);
    EXPECT_DOUBLE_EQ(v.visible_fraction, 1.0);
  }
}

// A y-up copy of the mug with `up` = y: the same views, the poses in the copy's own frame
// (the copy posed by them lands exactly on the masks).
TEST(MeshViews, AnotherUpAxisKeepsThePosesInTheMeshsFrame) {
  const ObjectModel mug = mugModel();
  ObjectModel y_up = mug;
  const Eigen::Matrix3f R = Eigen::AngleAxisf(-static_cast<float>(M_PI) / 2, Eigen::Vector3f::UnitX()).toRotationMatrix();
  for (auto& v : y_up.mesh.vertices) v = R * v;  // z up -> y up
  y_up.mesh.normals.clear();
  y_up.updateFromMesh(true, 7);
  MeshViewsConfig config;
  config.views = 2;
  config.noise.enabled = false;
  config.up = Eigen::Vector3f::UnitY();
  const auto views = renderMeshViews(y_up, config);
  TexturedMesh copy;
  copy.mesh = y_up.mesh;
  copy.materials.push_back(Material());
  copy.face_material.assign(copy.mesh.faces.size(), 0);
  const auto mesh = std::make_shared<const TexturedMesh>(copy);
  for (const auto& v : views) {
    const RenderOutput alone = Renderer(v.frame.camera).render({{mesh, v.object_to_camera}}, false);
    EXPECT_EQ(cv::countNonZero(alone.mask(0) != v.visible_mask), 0);
    // The camera looks down on the copy's y axis, from inside the elevation band.
    const Eigen::Vector3d from = v.object_to_camera.inverse().t - y_up.bbox.center().cast<double>();
    const double el = std::asin(from.normalized().y()) * 180 / M_PI;
    EXPECT_GT(el, config.min_elevation_deg - 5);
    EXPECT_LT(el, config.max_elevation_deg + 5);
  }
  config.up = Eigen::Vector3f::Zero();
  EXPECT_THROW(renderMeshViews(y_up, config), InvalidInput);
}

TEST(MeshViews, ColoursComeFromTheMeshOrArePlainGrey) {
  ObjectModel mug = mugModel();
  MeshViewsConfig config;
  config.views = 1;
  config.noise.enabled = false;
  for (auto& c : mug.mesh.colors) c = Eigen::Vector3f(0.9f, 0.1f, 0.1f);  // a red mug
  const AnnotatedView red = renderMeshViews(mug, config)[0];
  mug.mesh.colors.clear();
  const AnnotatedView grey = renderMeshViews(mug, config)[0];
  const cv::Scalar r = cv::mean(red.frame.rgb, red.visible_mask), g = cv::mean(grey.frame.rgb, grey.visible_mask);
  EXPECT_GT(r[2], 2.0 * r[1]);  // BGR: red dominates
  EXPECT_GT(r[2], 2.0 * r[0]);
  EXPECT_LT(std::abs(g[2] - g[1]), 0.2 * g[1] + 3);  // grey: channels alike (the light is tinted by up to 15%)
  EXPECT_LT(std::abs(g[0] - g[1]), 0.2 * g[1] + 3);
}

TEST(MeshViews, DeterministicInTheSeed) {
  const ObjectModel mug = mugModel();
  MeshViewsConfig config;
  config.views = 2;
  config.seed = 5;
  const auto a = renderMeshViews(mug, config), b = renderMeshViews(mug, config);
  config.seed = 6;
  const auto c = renderMeshViews(mug, config);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(cv::norm(a[i].frame.rgb, b[i].frame.rgb, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(a[i].frame.depth, b[i].frame.depth, cv::NORM_INF), 0.0);
    EXPECT_TRUE(a[i].object_to_camera.isometry().matrix().isApprox(b[i].object_to_camera.isometry().matrix()));
  }
  EXPECT_FALSE(a[0].object_to_camera.isometry().matrix().isApprox(c[0].object_to_camera.isometry().matrix(), 1e-3));
}

TEST(MeshViews, RefusesBadObjectsAndConfigs) {
  ObjectModel mug = mugModel();
  MeshViewsConfig config;
  config.max_elevation_deg = 89.f;
  EXPECT_THROW(renderMeshViews(mug, config), InvalidInput);
  config = MeshViewsConfig();
  config.views = 0;
  EXPECT_THROW(renderMeshViews(mug, config), InvalidInput);
  ObjectModel empty = mug;
  empty.mesh.faces.clear();
  EXPECT_THROW(renderMeshViews(empty, MeshViewsConfig()), InvalidInput);
  ObjectModel no_diameter = mug;
  no_diameter.diameter = 0;
  EXPECT_THROW(renderMeshViews(no_diameter, MeshViewsConfig()), InvalidInput);
}

}  // namespace
}  // namespace pcl_gaml::synth
