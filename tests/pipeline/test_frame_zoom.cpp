// Frames zoomed to the training scale keep every 3D point and pose; candidate regions from
// segmented seeds; the training-scale test. Geometry only: no network.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "pcl_gaml/error.h"
#include "pcl_gaml/pipeline/frame_zoom.h"
#include "pcl_gaml/pipeline/object_regions.h"
#include "pcl_gaml/synth/categories.h"
#include "pcl_gaml/synth/renderer.h"

using namespace pcl_gaml;

namespace {

/// A mug rendered by the VGA LineMOD camera at `pose`.
struct Rendered {
  synth::SynthObject object;
  RgbdFrame frame;
  cv::Mat mask;
  Pose pose;
};

Rendered renderMug(const Eigen::Vector3d& t) {
  Rendered r;
  r.object = synth::generateObject("mug", 5, 1);
  r.pose = Pose(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 0.5).normalized()).toRotationMatrix(), t);
  synth::Renderer renderer(CameraIntrinsics::linemod());
  const synth::RenderOutput out = renderer.render({{r.object.render_mesh, r.pose}});
  r.frame.rgb = out.rgb;
  r.frame.depth = out.depth;
  r.frame.camera = CameraIntrinsics::linemod();
  r.frame.source = "mug";
  r.mask = out.mask(0);
  return r;
}

}  // namespace

TEST(FrameZoom, VirtualCameraKeepsPointsAndPoses) {
  const Rendered r = renderMug({0.12, -0.05, 0.9});
  const Eigen::Vector3d centre = r.pose * r.object.model.bbox.center().cast<double>();
  const Eigen::Vector2d uv = r.frame.camera.project(centre);
  const ZoomedFrame z = zoomFrame(r.frame, uv.x(), uv.y(), 120.0, 240);
  EXPECT_DOUBLE_EQ(z.scale, 2.0);
  ASSERT_EQ(z.frame.rgb.cols, 240);
  ASSERT_EQ(z.frame.depth.rows, 240);
  EXPECT_NO_THROW(z.frame.validate());
  // The object's centre lands in the middle of the zoomed frame.
  const Eigen::Vector2d zuv = z.frame.camera.project(centre);
  EXPECT_NEAR(zuv.x(), 119.5, 1e-9);
  EXPECT_NEAR(zuv.y(), 119.5, 1e-9);
  // Every zoomed pixel with depth is a point of the source surface: projected into the source
  // camera it lands where the source has (nearly) the same depth.
  int checked = 0, off = 0;
  for (int v = 0; v < 240; v += 3)
    for (int u = 0; u < 240; u += 3) {
      const float zd = z.frame.depth.at<float>(v, u);
      if (zd <= 0.f) continue;
      const Eigen::Vector3d p = z.frame.camera.backproject(u, v, zd);
      const Eigen::Vector2d s = r.frame.camera.project(p);
      const float sd = r.frame.depth.at<float>(static_cast<int>(std::lround(s.y())), static_cast<int>(std::lround(s.x())));
      ++checked;
      off += std::abs(sd - zd) > 0.005f;
    }
  EXPECT_GT(checked, 300);
  EXPECT_LT(off, checked / 50) << off << " of " << checked;
  // The model posed by the same pose projects onto the zoomed mask.
  const cv::Mat zmask = zoomMask(r.mask, z);
  int inside = 0, total = 0;
  for (size_t i = 0; i < r.object.model.mesh.vertices.size(); i += 7) {
    const Eigen::Vector2d q = z.frame.camera.project(r.pose * r.object.model.mesh.vertices[i].cast<double>());
    const int qu = static_cast<int>(std::lround(q.x())), qv = static_cast<int>(std::lround(q.y()));
    if (qu < 0 || qv < 0 || qu >= 240 || qv >= 240) continue;
    ++total;
    bool near = false;  // visible vertices are on the mask; hidden ones are inside its outline
    for (int dv = -2; dv <= 2 && !near; ++dv)
      for (int du = -2; du <= 2 && !near; ++du) {
        const int a = std::clamp(qu + du, 0, 239), b = std::clamp(qv + dv, 0, 239);
        near = zmask.at<uchar>(b, a) != 0;
      }
    inside += near;
  }
  ASSERT_GT(total, 50);
  EXPECT_GT(inside, 0.97 * total);
}

TEST(FrameZoom, MapsPixelsBackToTheSource) {
  const Rendered r = renderMug({0.0, 0.0, 0.8});
  const ZoomedFrame z = zoomFrame(r.frame, 300.0, 200.0, 80.0, 160);  // 2x
  // Virtual pixel (2u, 2v) + the origin's offset looks at source pixel origin + (u, v).
  for (int v = 0; v < 160; v += 17)
    for (int u = 0; u < 160; u += 13) {
      const int s = z.toSource(v * 160 + u);
      ASSERT_GE(s, 0);
      EXPECT_EQ(s % 640, static_cast<int>(std::lround(z.origin_u + u / 2.0)));
      EXPECT_EQ(s / 640, static_cast<int>(std::lround(z.origin_v + v / 2.0)));
    }
  EXPECT_EQ(z.toSource(-1), -1);
  EXPECT_EQ(z.toSource(160 * 160), -1);
  const cv::Rect2d w = z.window();
  EXPECT_NEAR(w.width, 80.0, 1e-9);
  EXPECT_NEAR(w.x + 0.5 * w.width, 300.0, 1e-9);
  // A window beyond the frame: outside pixels have no depth and map to -1.
  const ZoomedFrame edge = zoomFrame(r.frame, 5.0, 5.0, 100.0, 100);
  EXPECT_EQ(edge.toSource(0), -1);
  EXPECT_EQ(edge.frame.depth.at<float>(0, 0), 0.f);
  EXPECT_THROW(zoomFrame(r.frame, 5.0, 5.0, 0.0, 100), InvalidInput);
  EXPECT_THROW(zoomFrame(r.frame, 5.0, 5.0, 10.0, 2), InvalidInput);
  EXPECT_THROW(zoomMask(cv::Mat(10, 10, CV_8UC1), z), InvalidInput);
}

TEST(FrameZoom, DepthIsNotInventedAcrossEdges) {
  RgbdFrame f;
  f.camera = CameraIntrinsics::fromFocal(300, 300, 31.5, 31.5, 64, 64);
  f.rgb = cv::Mat(64, 64, CV_8UC3, cv::Scalar(50, 100, 150));
  f.depth = cv::Mat(64, 64, CV_32FC1, cv::Scalar(2.f));
  f.depth(cv::Rect(0, 0, 32, 64)).setTo(1.f);  // a step from 1 m to 2 m at column 32
  const ZoomedFrame z = zoomFrame(f, 31.5, 31.5, 16.0, 128);  // 8x around the step
  int near = 0, far = 0;
  for (int v = 0; v < 128; ++v)
    for (int u = 0; u < 128; ++u) {
      const float d = z.frame.depth.at<float>(v, u);
      ASSERT_TRUE(std::abs(d - 1.f) < 1e-6f || std::abs(d - 2.f) < 1e-6f) << d << " at " << u << "," << v;
      (d < 1.5f ? near : far)++;
    }
  EXPECT_NEAR(near, far, 128 * 4);  // the step stays in the middle
}

TEST(ObjectRegions, DensestGroupsOfTheObjectsSizeFirst) {
  const CameraIntrinsics cam = CameraIntrinsics::linemod();
  const double d = 0.1;
  std::vector<Eigen::Vector3f> pts;
  auto blob = [&](const Eigen::Vector3f& c, int n) {
    for (int i = 0; i < n; ++i)
      pts.push_back(c + 0.012f * Eigen::Vector3f(std::sin(i * 1.7f), std::cos(i * 2.3f), std::sin(i * 0.9f)));
  };
  blob({0.2f, 0.0f, 1.0f}, 12);   // a distractor the segmentation took
  blob({-0.1f, 0.1f, 0.8f}, 40);  // the object
  pts.push_back({0.5f, 0.5f, 1.5f});  // a stray seed
  const std::vector<ObjectRegion> regions = findObjectRegions(pts, cam, d);
  ASSERT_EQ(regions.size(), 2u);
  EXPECT_EQ(regions[0].support, 40);
  EXPECT_EQ(regions[1].support, 12);
  EXPECT_LT((regions[0].centre - Eigen::Vector3d(-0.1, 0.1, 0.8)).norm(), 0.025);  // 0.2 d behind the seeds
  const Eigen::Vector2d uv = cam.project(regions[0].centre);
  EXPECT_NEAR(regions[0].u, uv.x(), 1e-9);
  EXPECT_NEAR(regions[0].projected_diameter, 0.5 * (cam.fx() + cam.fy()) * d / regions[0].centre.z(), 1e-9);
  EXPECT_TRUE(findObjectRegions({pts.back()}, cam, d).empty());  // below min_support
  EXPECT_THROW(findObjectRegions(pts, cam, 0.0), InvalidInput);
}

TEST(ObjectRegions, BoxRegionAndTrainingScale) {
  const Rendered r = renderMug({0.1, 0.05, 0.9});
  const cv::Rect box = cv::boundingRect(r.mask);
  const ObjectRegion region = regionOfBox(box, r.frame.depth, r.frame.camera, r.object.model.diameter);
  const Eigen::Vector3d centre = r.pose * r.object.model.bbox.center().cast<double>();
  EXPECT_LT(std::abs(region.centre.z() - centre.z()), 0.3 * r.object.model.diameter);
  EXPECT_NEAR(region.u, box.x + 0.5 * (box.width - 1), 1e-9);
  ViewScaleConfig scale;
  // A VGA frame is never used as it is; a training crop is.
  EXPECT_FALSE(atTrainingScale(640, 480, scale));
  EXPECT_TRUE(atTrainingScale(240, 240, scale));
  EXPECT_TRUE(atTrainingScale(320, 240, scale));
  scale.enabled = false;
  EXPECT_TRUE(atTrainingScale(1280, 720, scale));
  ObjectRegion crop;
  crop.projected_diameter = 40.0;
  EXPECT_NEAR(zoomWindow(crop, scale), 40.0 / 0.76, 1e-9);
  EXPECT_THROW(regionOfBox(cv::Rect(0, 0, 0, 5), r.frame.depth, r.frame.camera, 0.1), InvalidInput);
  EXPECT_THROW(regionOfBox(cv::Rect(600, 400, 80, 10), r.frame.depth, r.frame.camera, 0.1), InvalidInput);
  EXPECT_THROW(regionOfBox(cv::Rect(0, 0, 5, 5), r.frame.depth, r.frame.camera, 0.1), InvalidInput);  // no depth
}

// An annotated pose's region: its centre's pixel and projected diameter, zoomed so that the
// object lands in the middle at the training fill; a centre behind the camera is refused.
TEST(ObjectRegions, RegionOfAKnownCentre) {
  const Rendered r = renderMug({-0.15, 0.08, 1.1});
  const Eigen::Vector3d centre = r.pose * r.object.model.bbox.center().cast<double>();
  const double d = r.object.model.diameter;
  const ObjectRegion region = regionOfCentre(centre, r.frame.camera, d);
  const Eigen::Vector2d uv = r.frame.camera.project(centre);
  EXPECT_NEAR(region.u, uv.x(), 1e-9);
  EXPECT_NEAR(region.v, uv.y(), 1e-9);
  EXPECT_NEAR(region.projected_diameter, 0.5 * (572.41 + 573.57) * d / 1.1, 0.02 * 572.0 * d);
  const ViewScaleConfig scale;
  const ZoomedFrame z = zoomFrame(r.frame, region.u, region.v, zoomWindow(region, scale), scale.size);
  const Eigen::Vector2d zuv = z.frame.camera.project(centre);
  EXPECT_NEAR(zuv.x(), 119.5, 1e-6);
  EXPECT_NEAR(zuv.y(), 119.5, 1e-6);
  EXPECT_NEAR(0.5 * (z.frame.camera.fx() + z.frame.camera.fy()) * d / centre.z(), scale.fill * 240, 1e-6);
  EXPECT_THROW(regionOfCentre({0.1, 0.0, -0.5}, r.frame.camera, d), InvalidInput);
  EXPECT_THROW(regionOfCentre({0.1, 0.0, 0.0}, r.frame.camera, d), InvalidInput);
}

// A look's regions ranked by score plus the support share: support breaks near ties, not
// clear wins; weight 0 is the score alone; an impossible largest support is refused.
TEST(ObjectRegions, RegionRankAddsTheSupportShare) {
  EXPECT_GT(regionRank(0.50, 100, 100, 0.1), regionRank(0.55, 40, 100, 0.1));  // 0.60 against 0.59
  EXPECT_LT(regionRank(0.50, 100, 100, 0.1), regionRank(0.70, 40, 100, 0.1));  // 0.60 against 0.74
  EXPECT_LT(regionRank(0.50, 100, 100, 0.0), regionRank(0.55, 40, 100, 0.0));
  EXPECT_DOUBLE_EQ(regionRank(0.37, 12, 50, 0.0), 0.37);
  EXPECT_DOUBLE_EQ(regionRank(-0.2, 25, 50, 0.1), -0.15);
  EXPECT_THROW(regionRank(0.5, 60, 50, 0.1), InvalidInput);
  EXPECT_THROW(regionRank(0.5, 0, 0, 0.1), InvalidInput);
}
