#include <gtest/gtest.h>

#include <limits>

#include "pcl_gaml/error.h"
#include "pcl_gaml/rgbd_frame.h"

using namespace pcl_gaml;

namespace {

RgbdFrame validFrame() {
  RgbdFrame f;
  f.camera = CameraIntrinsics::fromFocal(50, 50, 16, 12, 32, 24);
  f.rgb = cv::Mat(24, 32, CV_8UC3, cv::Scalar(10, 20, 30));
  f.depth = cv::Mat(24, 32, CV_32FC1, cv::Scalar(0.0f));
  f.depth(cv::Rect(4, 4, 10, 5)).setTo(0.8f);
  f.source = "scene_7/img_3";
  return f;
}

/// Expects validate() to throw InvalidInput whose message holds the source and `fragment`.
void expectInvalid(const RgbdFrame& f, const std::string& fragment) {
  try {
    f.validate();
    ADD_FAILURE() << "expected InvalidInput containing '" << fragment << "'";
  } catch (const InvalidInput& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(f.source.empty() ? "frame" : f.source), std::string::npos) << msg;
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
  }
}

}  // namespace

TEST(RgbdFrame, ValidFramePassesAndCountsDepth) {
  const RgbdFrame f = validFrame();
  EXPECT_NO_THROW(f.validate());
  EXPECT_EQ(f.validDepthCount(), 50);
}

TEST(RgbdFrame, ValidateRejectsEachKindOfBrokenFrame) {
  RgbdFrame f = validFrame();
  f.camera = CameraIntrinsics();
  f.camera.width = 0;
  expectInvalid(f, "camera");

  f = validFrame();
  f.rgb = cv::Mat();
  expectInvalid(f, "rgb image is empty");

  f = validFrame();
  f.rgb = cv::Mat(24, 32, CV_8UC1, cv::Scalar(0));
  expectInvalid(f, "8-bit 3-channel");

  f = validFrame();
  f.rgb = cv::Mat(12, 32, CV_8UC3, cv::Scalar(0));
  expectInvalid(f, "32x12");

  f = validFrame();
  f.depth = cv::Mat();
  expectInvalid(f, "depth image is empty");

  f = validFrame();
  f.depth.convertTo(f.depth, CV_16U, 1000.0);
  expectInvalid(f, "CV_32FC1");

  f = validFrame();
  f.depth = cv::Mat(24, 31, CV_32FC1, cv::Scalar(1.0f));
  expectInvalid(f, "31x24");

  f = validFrame();
  f.depth.at<float>(2, 3) = std::numeric_limits<float>::quiet_NaN();
  expectInvalid(f, "NaN");

  f = validFrame();
  f.depth.at<float>(2, 3) = -0.5f;
  f.depth.at<float>(2, 4) = std::numeric_limits<float>::infinity();
  expectInvalid(f, "2 NaN, infinite or negative");

  f = validFrame();
  f.depth.setTo(0.0f);
  expectInvalid(f, "no valid");
  EXPECT_EQ(f.validDepthCount(), 0);

  f.source.clear();
  expectInvalid(f, "no valid");  // then the message says "frame"
}
