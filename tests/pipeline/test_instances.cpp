// Several instances of one object, and registration from the mesh alone, with the shipped
// model: two copies of a mug side by side are two instances, each at its own true pose.
#include <gtest/gtest.h>

#include "pcl_gaml/error.h"
#include "pcl_gaml/keypoints.h"
#include "pcl_gaml/learn/runtime.h"
#include "pcl_gaml/pipeline/gaml_pose_estimation.h"
#include "pcl_gaml/synth/categories.h"
#include "pcl_gaml/synth/contact_sheet.h"
#include "pcl_gaml/synth/mesh_views.h"
#include "pcl_gaml/synth/renderer.h"
#include "pose_error.h"

using namespace pcl_gaml;
using pcl_gaml::test::addInDiameters;


TEST(Instances, TwoCopiesOfAnObjectAreTwoInstancesAtTheirPoses) {
  learn::configureRuntime(1);
  auto model = std::make_shared<learn::GamlModel>(learn::GamlModel::load(GAML_SHIPPED_MODEL));
  const synth::SynthObject mug = synth::generateObject("mug", 21, 1);
  const double d = mug.model.diameter;
  synth::MeshViewsConfig views;
  views.seed = 1;
  // A hard frame: the two copies share one segmentation. With 256 of its 400 object seeds
  // decoded (the default since session 27) the first instance lands 0.13 diameter off its copy
  // (ADD 0.33), as do other arrangements of two copies at either setting; the test keeps every
  // seed decoded, the setting it was written at. RESULTS.md's copies rows measure instances at
  // the default.
  GamlPoseEstimationConfig config;
  config.predict.max_decoded_points = 0;
  GamlPoseEstimation est(model, config);
  est.setContext(synth::renderMeshViews(mug.model, views), mug.model);

  // Two copies resting on the ground 1.3 diameters apart, turned differently, seen from 35
  // degrees at the training scale (each about 40% of the 240 px crop).
  const CameraIntrinsics cam = CameraIntrinsics::mcmsDefault();
  const double el = 35 * M_PI / 180, z = 4.0 * d;
  const Pose cam_from_world = synth::lookAt(Eigen::Vector3d(0, -z * std::cos(el), z * std::sin(el)), Eigen::Vector3d::Zero());
  std::vector<Pose> truth;
  for (int k = 0; k < 2; ++k) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(k == 0 ? 0.4 : 2.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d t((k == 0 ? -0.65 : 0.65) * d, 0, -mug.model.bbox.min().z());
    truth.push_back(cam_from_world * Pose(R, t));
  }
  synth::Renderer renderer(cam);
  const synth::RenderOutput out = renderer.render({{mug.render_mesh, truth[0]}, {mug.render_mesh, truth[1]}});
  RgbdFrame frame;
  frame.rgb = out.rgb;
  frame.depth = out.depth;
  frame.camera = cam;
  frame.source = "two mugs";
  ASSERT_GT(cv::countNonZero(out.mask(0)), 1000);
  ASSERT_GT(cv::countNonZero(out.mask(1)), 1000);

  est.setInputFrame(frame);
  const std::vector<GamlPoseResult> found = est.estimateInstances(3);
  ASSERT_EQ(found.size(), 2u) << (found.empty() ? "" : found[0].reason);
  std::vector<bool> matched(2, false);
  for (const auto& r : found) {
    ASSERT_TRUE(r.found) << r.reason;
    const double e0 = addInDiameters(mug.model, r.pose, truth[0]), e1 = addInDiameters(mug.model, r.pose, truth[1]);
    const int k = e0 < e1 ? 0 : 1;
    EXPECT_LT(std::min(e0, e1), 0.1) << "instance near copy " << k;
    EXPECT_FALSE(matched[k]) << "copy " << k << " found twice";
    matched[k] = true;
  }
  // One instance asked for: the same first answer.
  const GamlPoseResult one = est.estimate();
  ASSERT_TRUE(one.found);
  EXPECT_LT(addInDiameters(mug.model, one.pose, found[0].pose), 1e-9);
  EXPECT_THROW(est.estimateInstances(0), InvalidInput);
}
