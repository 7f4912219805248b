// Several instances of one object, several objects, and registration from the mesh alone, with the shipped
// model: two copies of a mug side by side are two instances, each at its own true pose.
#include <gtest/gtest.h>

#include "pcl_gaml/error.h"
#include "pcl_gaml/keypoints.h"
#include "pcl_gaml/learn/runtime.h"
#include "pcl_gaml/pipeline/gaml_pose_estimation.h"
#include "pcl_gaml/pipeline/multi_object_estimation.h"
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
  GamlPoseEstimation est(model);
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

// Several objects in one frame: a pose found first explains the seeds near it, and an object
// whose segmented seeds mostly lie there is "not here" (explained_above) without a search.
// Here the one mug in the frame is registered twice, as objects 1 and 2 (views rendered with
// other seeds): whichever goes first finds it, the other is explained by it. With the rule off
// both find it; two registrations under one id both answer.
TEST(Instances, AnObjectWhoseSeedsLieOnAnEarlierPoseIsNotHere) {
  learn::configureRuntime(1);
  auto model = std::make_shared<learn::GamlModel>(learn::GamlModel::load(GAML_SHIPPED_MODEL));
  synth::SynthObject mug = synth::generateObject("mug", 21, 1);
  const double d = mug.model.diameter;
  auto embeddingOf = [&](int id, unsigned seed) {
    synth::MeshViewsConfig views;
    views.seed = seed;
    ObjectModel m = mug.model;
    m.id = id;
    GamlPoseEstimation est(model);
    est.setContext(synth::renderMeshViews(m, views), m);
    return est.objectEmbedding();
  };
  const learn::ObjectEmbedding one = embeddingOf(1, 1), two = embeddingOf(2, 2);
  const CameraIntrinsics cam = CameraIntrinsics::mcmsDefault();
  // The second copy of the test above, alone.
  const double el = 35 * M_PI / 180, z = 4.0 * d;
  const Pose truth = synth::lookAt(Eigen::Vector3d(0, -z * std::cos(el), z * std::sin(el)), Eigen::Vector3d::Zero()) *
                     Pose(Eigen::AngleAxisd(2.2, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                          Eigen::Vector3d(0.65 * d, 0, -mug.model.bbox.min().z()));
  const synth::RenderOutput out = synth::Renderer(cam).render({{mug.render_mesh, truth}});
  RgbdFrame frame;
  frame.rgb = out.rgb;
  frame.depth = out.depth;
  frame.camera = cam;
  frame.source = "one mug";

  auto run = [&](double explained_above, const learn::ObjectEmbedding& b) {
    GamlPoseEstimationConfig c;
    c.explained_above = explained_above;
    MultiObjectPoseEstimation multi(model, c);
    multi.addObject(one, &mug.model);
    multi.addObject(b, &mug.model);
    multi.setInputFrame(frame);
    return multi.estimate();
  };
  const std::vector<GamlPoseResult> on = run(0.5, two);
  ASSERT_EQ(on.size(), 2u);
  ASSERT_NE(on[0].found, on[1].found) << on[0].reason << " / " << on[1].reason;
  const int first = on[0].found ? 0 : 1;
  EXPECT_LT(addInDiameters(mug.model, on[first].pose, truth), 0.1);
  const std::string& why = on[1 - first].reason;
  EXPECT_EQ(why.rfind("not here: ", 0), 0u) << why;
  EXPECT_NE(why.find("% of the segmented seeds lie on object " + std::to_string(first + 1) + "'s pose"), std::string::npos)
      << why;
  EXPECT_TRUE(on[1 - first].object_indices.empty());  // nothing decoded

  const std::vector<GamlPoseResult> off = run(0.0, two);
  for (const GamlPoseResult& r : off) {
    ASSERT_TRUE(r.found) << r.reason;
    EXPECT_LT(addInDiameters(mug.model, r.pose, truth), 0.1);
  }
  learn::ObjectEmbedding same_id = two;
  same_id.object_id = 1;
  for (const GamlPoseResult& r : run(0.5, same_id)) EXPECT_TRUE(r.found) << r.reason;
}
