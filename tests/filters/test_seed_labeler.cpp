#include <gtest/gtest.h>

#include "pcl_gaml/error.h"
#include "pcl_gaml/filters/seed_labeler.h"
#include "pcl_gaml/filters/seed_sampler.h"
#include "synthetic_frames.h"

using namespace pcl_gaml;
using namespace pcl_gaml::filters;

namespace {

struct Scene {
  RgbdFrame frame = test::planeFrame(CameraIntrinsics::mcmsDefault(), 0.7f);
  SeedCloud::Ptr cloud = std::make_shared<SeedCloud>();
  cv::Mat mask = cv::Mat(240, 240, CV_8UC1, cv::Scalar(0));
  Pose pose{Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
            Eigen::Vector3d(0.05, -0.02, 0.7)};
  Keypoints kp{};
  pcl::Indices seeds;

  Scene() {
    RgbdToCloud to_cloud;
    to_cloud.setInputFrame(frame);
    to_cloud.compute(*cloud);
    mask(cv::Rect(80, 60, 70, 90)).setTo(255);
    for (int u = 0; u < kNumKeypoints; ++u)
      kp[u] = Eigen::Vector3f(0.01f * u, -0.02f + 0.005f * u, 0.03f - 0.004f * u);
    SeedSampler sampler;
    sampler.setInputCloud(cloud);
    sampler.setNumSeeds(3600);
    sampler.filter(seeds);
  }
};

}  // namespace

TEST(SeedLabeler, OffsetsPointFromSeedsToPosedKeypoints) {
  Scene s;
  SeedLabeler labeler;
  labeler.setInputCloud(s.cloud);
  labeler.setSeedIndices(s.seeds);
  labeler.setObject(s.pose, s.mask, s.kp);
  SeedLabels labels;
  labeler.compute(labels);
  ASSERT_EQ(labels.size(), s.seeds.size());
  ASSERT_EQ(labels.offsets.rows(), static_cast<Eigen::Index>(s.seeds.size()));
  int objects = 0;
  for (std::size_t i = 0; i < s.seeds.size(); ++i) {
    const cv::Point px = indexToPixel(s.seeds[i], 240);
    const bool inside = px.x >= 80 && px.x < 150 && px.y >= 60 && px.y < 150;
    ASSERT_EQ(labels.is_object[i], inside ? 1 : 0) << "seed " << i;
    const Eigen::Vector3f p = (*s.cloud)[s.seeds[i]].getVector3fMap();
    for (int u = 0; u < kNumKeypoints; ++u) {
      if (!inside) {
        EXPECT_EQ(labels.offset(i, u), Eigen::Vector3f::Zero());
        continue;
      }
      const Eigen::Vector3d kp_cam = s.pose * s.kp[u].cast<double>();
      EXPECT_LT(((labels.offset(i, u) + p).cast<double>() - kp_cam).norm(), 1e-6);
    }
    objects += inside;
  }
  // 70x90 of 240x240 pixels are object: ~11% of 3600 seeds.
  EXPECT_GT(objects, 250);
  EXPECT_LT(objects, 550);
}

TEST(SeedLabeler, BadInputsNameTheField) {
  Scene s;
  SeedLabeler labeler;
  SeedLabels labels;
  auto expectField = [&](const std::string& field) {
    try {
      labeler.compute(labels);
      FAIL() << "expected InvalidInput about " << field;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  expectField("cloud");
  labeler.setInputCloud(s.cloud);
  labeler.setSeedIndices(s.seeds);
  labeler.setObject(s.pose, cv::Mat(100, 240, CV_8UC1, cv::Scalar(0)), s.kp);
  expectField("visible_mask");
  labeler.setObject(s.pose, s.mask, s.kp);
  labeler.setSeedIndices({0, 240 * 240});
  expectField("seed indices");
  auto holed = std::make_shared<SeedCloud>(*s.cloud);
  (*holed)[3].x = (*holed)[3].y = (*holed)[3].z = std::numeric_limits<float>::quiet_NaN();
  labeler.setInputCloud(holed);
  labeler.setSeedIndices({3});
  expectField("seed indices");
}
