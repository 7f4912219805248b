// A camera frame's answer looked at again in a window of its own (config refocus), with the
// shipped model: a mug of about 100 px in a LineMOD-sized frame.
#include <gtest/gtest.h>

#include "pcl_gaml/error.h"
#include "pcl_gaml/keypoints.h"
#include "pose_error.h"
#include "shipped_mug.h"

using namespace pcl_gaml;
using pcl_gaml::test::addInDiameters;

namespace {
/// The shipped model, a mug registered from its mesh, and LineMOD's camera.
class Refocus : public pcl_gaml::test::ShippedMug {
 protected:
  RgbdFrame frameOf(const std::vector<Pose>& poses, const std::string& source) const {
    return ShippedMug::frameOf(cam, poses, source);
  }
  /// The estimate of `frame` under `c`, the mug registered from 8 views of its mesh.
  GamlPoseResult estimate(const GamlPoseEstimationConfig& c, const RgbdFrame& frame) const {
    GamlPoseEstimation est(model, c);
    est.setContext(meshViews(), mug.model);
    est.setInputFrame(frame);
    return est.estimate();
  }
  const double d = mug.model.diameter;
  const CameraIntrinsics cam = CameraIntrinsics::linemod();
  const double f = 0.5 * (cam.fx() + cam.fy());
};
}  // namespace

TEST_F(Refocus, TheSecondWindowIsTheAnswersOwnAndKeepsTheTruePose) {
  // The mug right of the image centre, about 100 px across, turned and seen from above.
  const double z = f * d / 100.0;
  const Pose truth(turn, Eigen::Vector3d(0.25 * z, -0.1 * z, z));
  const RgbdFrame frame = frameOf({truth}, "a mug at VGA");
  ASSERT_GT(cv::countNonZero(frame.depth > 0.f), 2000);

  auto estimateWith = [&](GamlPoseEstimationConfig::Refocus refocus) {
    GamlPoseEstimationConfig c;
    c.refocus = refocus;
    return estimate(c, frame);
  };
  const GamlPoseResult first = estimateWith(GamlPoseEstimationConfig::Refocus::kOff);
  ASSERT_TRUE(first.found) << first.reason;
  ASSERT_TRUE(first.zoomed);
  EXPECT_FALSE(first.refocused);
  EXPECT_LT(addInDiameters(mug.model, first.pose, truth), 0.1);

  // Always: the answer comes from a window centred on the first answer's centre, at the scale
  // of its depth, and the object's seeds lie in the first answer's projected box.
  const GamlPoseResult again = estimateWith(GamlPoseEstimationConfig::Refocus::kAlways);
  ASSERT_TRUE(again.found) << again.reason;
  EXPECT_TRUE(again.refocused);
  EXPECT_LT(addInDiameters(mug.model, again.pose, truth), 0.1);
  const Eigen::Vector3d centre = first.pose * mug.model.keypoints[kCenterKeypoint].cast<double>();
  const Eigen::Vector2d uv = cam.project(centre);
  const double projected = f * d / centre.z();
  EXPECT_NEAR(again.window.x + 0.5 * again.window.width, uv.x(), 1e-6);
  EXPECT_NEAR(again.window.y + 0.5 * again.window.height, uv.y(), 1e-6);
  EXPECT_NEAR(again.window.width, projected / GamlPoseEstimationConfig().view_scale.fill, 1e-6);
  double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
  for (const Eigen::Vector3f& p : mug.model.mesh.vertices) {
    const Eigen::Vector2d q = cam.project(first.pose * p.cast<double>());
    u0 = std::min(u0, q.x()), u1 = std::max(u1, q.x()), v0 = std::min(v0, q.y()), v1 = std::max(v1, q.y());
  }
  // The answer's object seeds are its second pass's (within 0.05 d of its own posed model, which
  // lies within 0.1 d of the first): the box grown by that too, and the zoom's rounding.
  const double grow = (GamlPoseEstimationConfig().refocus_margin + 0.15) * projected + 1.5;
  ASSERT_GE(again.object_indices.size(), 20u);
  for (auto i : again.object_indices) {
    const int u = i % cam.width, v = i / cam.width;
    ASSERT_TRUE(u >= u0 - grow && u <= u1 + grow && v >= v0 - grow && v <= v1 + grow) << u << "," << v;
  }
  // The first answer's regions are still told.
  EXPECT_EQ(again.regions_tried, first.regions_tried);
  EXPECT_EQ(again.region_attempts.size(), first.region_attempts.size());
  EXPECT_EQ(again.chosen_region, first.chosen_region);

  // An answer scoring refocus_below or more is not looked at again; one scoring less is.
  auto alwaysBelow = [&](double below) {
    GamlPoseEstimationConfig c;
    c.refocus = GamlPoseEstimationConfig::Refocus::kAlways;
    c.refocus_below = below;
    return estimate(c, frame);
  };
  const GamlPoseResult high = alwaysBelow(first.details.search.score);
  EXPECT_FALSE(high.refocused);
  EXPECT_LT(addInDiameters(mug.model, high.pose, first.pose), 1e-12);
  const GamlPoseResult low = alwaysBelow(first.details.search.score + 1e-9);
  EXPECT_TRUE(low.refocused);
  EXPECT_LT(addInDiameters(mug.model, low.pose, again.pose), 1e-12);

  // Better: the second window's answer only when it scores higher; otherwise the first answer.
  const GamlPoseResult better = estimateWith(GamlPoseEstimationConfig::Refocus::kBetter);
  ASSERT_TRUE(better.found);
  if (again.details.search.score > first.details.search.score) {
    EXPECT_TRUE(better.refocused);
    EXPECT_LT(addInDiameters(mug.model, better.pose, again.pose), 1e-12);
  } else {
    EXPECT_FALSE(better.refocused);
    EXPECT_LT(addInDiameters(mug.model, better.pose, first.pose), 1e-12);
  }

  // Names, both ways.
  for (auto r : {GamlPoseEstimationConfig::Refocus::kOff, GamlPoseEstimationConfig::Refocus::kBetter,
                 GamlPoseEstimationConfig::Refocus::kAlways})
    EXPECT_EQ(GamlPoseEstimationConfig::refocusFromName(GamlPoseEstimationConfig::refocusName(r)), r);
  EXPECT_THROW(GamlPoseEstimationConfig::refocusFromName("twice"), InvalidInput);
}

// Two copies of the mug in one camera frame, one nearer: the coarse pass proposes a region on
// each, the nearer with more object seeds. With a support weight no score difference can
// beat, the answer is the region of the most support.
TEST_F(Refocus, RegionsRankByTheirSupportWhenItIsWeighted) {
  const double z_near = f * d / 110.0, z_far = f * d / 75.0;
  const Pose near(turn, Eigen::Vector3d(-0.25 * z_near, 0.05 * z_near, z_near));
  const Pose far(turn, Eigen::Vector3d(0.3 * z_far, -0.1 * z_far, z_far));
  const RgbdFrame frame = frameOf({near, far}, "two mugs at VGA");
  auto estimateWith = [&](double weight) {
    GamlPoseEstimationConfig c;
    c.region_support_weight = weight;
    c.region_accept_score = 2.0;  // every region ranked and the full search on both
    return estimate(c, frame);
  };
  auto mostSupported = [](const GamlPoseResult& r) {
    int most = -1;
    for (size_t k = 0; k < r.region_attempts.size(); ++k)
      if (r.region_attempts[k].found &&
          (most < 0 || r.region_attempts[k].region.support > r.region_attempts[static_cast<size_t>(most)].region.support))
        most = static_cast<int>(k);
    return most;
  };
  const GamlPoseResult weighted = estimateWith(100.0);
  ASSERT_TRUE(weighted.found) << weighted.reason;
  ASSERT_GE(weighted.region_attempts.size(), 2u);
  EXPECT_EQ(weighted.chosen_region, mostSupported(weighted));
  const GamlPoseResult scores = estimateWith(0.0);
  ASSERT_TRUE(scores.found) << scores.reason;
  // Either way the answer is one of the copies at its true pose (here the nearer copy both
  // scores higher and has more support, so the two rankings agree; regionRank's own test has
  // the cases where they differ).
  for (const GamlPoseResult* r : {&weighted, &scores})
    EXPECT_LT(std::min(addInDiameters(mug.model, r->pose, near), addInDiameters(mug.model, r->pose, far)), 0.1);
}

// Instances are looked at again too, each in its own window: the two copies stay two
// instances, each at its own copy, none reported twice.
TEST_F(Refocus, EachInstanceKeepsItsOwnCopy) {
  const double z_near = f * d / 110.0, z_far = f * d / 90.0;
  const Pose near(turn, Eigen::Vector3d(-0.25 * z_near, 0.05 * z_near, z_near));
  const Pose far(turn, Eigen::Vector3d(0.3 * z_far, -0.1 * z_far, z_far));
  const RgbdFrame frame = frameOf({near, far}, "two mugs at VGA");
  GamlPoseEstimationConfig c;
  c.refocus = GamlPoseEstimationConfig::Refocus::kAlways;
  GamlPoseEstimation est(model, c);
  est.setContext(synth::renderMeshViews(mug.model, views), mug.model);
  est.setInputFrame(frame);
  const std::vector<GamlPoseResult> found = est.estimateInstances(3);
  ASSERT_EQ(found.size(), 2u) << found[0].reason;
  std::vector<bool> matched(2, false);
  for (const GamlPoseResult& r : found) {
    ASSERT_TRUE(r.found);
    EXPECT_TRUE(r.refocused);
    // Located: the centre within a quarter diameter of a copy's (the mug's near-symmetric
    // turns are not what this checks).
    const Eigen::Vector3d c0 = mug.model.keypoints[kCenterKeypoint].cast<double>();
    const double e_near = (r.pose * c0 - near * c0).norm() / d, e_far = (r.pose * c0 - far * c0).norm() / d;
    const int k = e_near < e_far ? 0 : 1;
    EXPECT_LT(std::min(e_near, e_far), 0.25) << "instance near copy " << k;
    EXPECT_FALSE(matched[static_cast<size_t>(k)]) << "copy " << k << " reported twice";
    matched[static_cast<size_t>(k)] = true;
  }
}

// camera_frame_uniform_rotations: a camera frame's searches start from that many uniform
// rotations in both passes (the answer's search counts 72 fewer starts than at the crops'
// 144) and still find the mug; a crop's searches keep the crops' counts.
TEST_F(Refocus, CameraFramesMayStartFromFewerRotationsThanCrops) {
  const double z = f * d / 100.0;
  const Pose truth(turn, Eigen::Vector3d(0.25 * z, -0.1 * z, z));
  const RgbdFrame frame = frameOf({truth}, "a mug at VGA");
  GamlPoseEstimationConfig c;
  const GamlPoseResult same = estimate(c, frame);
  c.camera_frame_uniform_rotations = 72;
  const GamlPoseResult fewer = estimate(c, frame);
  ASSERT_TRUE(same.found && fewer.found) << same.reason << " / " << fewer.reason;
  ASSERT_TRUE(fewer.zoomed);
  EXPECT_EQ(same.details.search.starts - fewer.details.search.starts, 144 - 72);
  EXPECT_LT(addInDiameters(mug.model, fewer.pose, truth), 0.1);

  const CameraIntrinsics crop_cam = CameraIntrinsics::mcmsDefault();
  const double crop_z = 0.5 * (crop_cam.fx() + crop_cam.fy()) * d / 110.0;
  const RgbdFrame crop = ShippedMug::frameOf(crop_cam, {Pose(turn, Eigen::Vector3d(0, 0, crop_z))}, "a mug crop");
  const GamlPoseResult crop_default = estimate(GamlPoseEstimationConfig(), crop), crop_set = estimate(c, crop);
  ASSERT_TRUE(crop_default.found && crop_set.found) << crop_default.reason;
  EXPECT_FALSE(crop_set.zoomed);
  EXPECT_EQ(crop_set.details.search.starts, crop_default.details.search.starts);
  EXPECT_LT(addInDiameters(mug.model, crop_set.pose, crop_default.pose), 1e-12);
}
