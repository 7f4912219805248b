#include <gtest/gtest.h>

#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "io_test_util.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/image.h"

using namespace pcl_gaml;
using namespace gaml_test;

TEST(Image, ColourRoundTripAndGreyOrAlphaBecomeBgr) {
  TempDir dir;
  cv::Mat bgr(6, 9, CV_8UC3);
  for (int r = 0; r < bgr.rows; ++r)
    for (int c = 0; c < bgr.cols; ++c) bgr.at<cv::Vec3b>(r, c) = cv::Vec3b(r * 20, c * 10, 200);
  io::writeImage(dir("c.png"), bgr);
  const cv::Mat back = io::readColor(dir("c.png"));
  ASSERT_EQ(back.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(back, bgr, cv::NORM_INF), 0.0);

  const cv::Mat grey(4, 5, CV_8UC1, cv::Scalar(77));
  io::writeImage(dir("g.png"), grey);
  const cv::Mat g3 = io::readColor(dir("g.png"));
  ASSERT_EQ(g3.type(), CV_8UC3);
  EXPECT_EQ(g3.at<cv::Vec3b>(2, 3), cv::Vec3b(77, 77, 77));

  const cv::Mat bgra(4, 5, CV_8UC4, cv::Scalar(1, 2, 3, 4));
  io::writeImage(dir("a.png"), bgra);
  const cv::Mat a3 = io::readColor(dir("a.png"));
  ASSERT_EQ(a3.type(), CV_8UC3);
  EXPECT_EQ(a3.at<cv::Vec3b>(0, 0), cv::Vec3b(1, 2, 3));
}

TEST(Image, MissingIsIoErrorCorruptIsFormatErrorNamingTheFile) {
  TempDir dir;
  EXPECT_PRED2(contains, messageOf<IoError>([&] { io::readColor(dir("none.png")); }), "none.png");
  EXPECT_THROW(io::readDepth(dir("none.png"), 1.0), IoError);
  EXPECT_THROW(io::readMask(dir("none.png")), IoError);

  writeBytes(dir("corrupt.png"), "\x89PNG\r\n\x1a\n this is not really a png");
  for (auto read :
       {+[](const std::string& p) { io::readColor(p); }, +[](const std::string& p) { io::readDepth(p, 1.0); },
        +[](const std::string& p) { io::readMask(p); }}) {
    auto e = formatErrorOf([&] { read(dir("corrupt.png")); });
    ASSERT_TRUE(e);
    EXPECT_EQ(e->path(), dir("corrupt.png"));
  }
}

TEST(Image, DepthRoundTripsInDepthScaleUnits) {
  TempDir dir;
  cv::Mat depth(5, 7, CV_32FC1);
  for (int r = 0; r < depth.rows; ++r)
    for (int c = 0; c < depth.cols; ++c) depth.at<float>(r, c) = 0.3f + 0.01234f * (r * 7 + c);
  depth.at<float>(0, 0) = 0.f;  // missing stays missing
  for (double scale : {0.1, 1.0}) {
    const std::string path = dir("d" + std::to_string(scale) + ".png");
    io::writeDepth(path, depth, scale);
    const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(raw.type(), CV_16UC1);
    EXPECT_EQ(raw.at<uint16_t>(1, 1), static_cast<uint16_t>(std::lround((0.3 + 0.01234 * 8) * 1000 / scale)));
    const cv::Mat back = io::readDepth(path, scale);
    ASSERT_EQ(back.type(), CV_32FC1);
    EXPECT_EQ(back.at<float>(0, 0), 0.f);
    // Rounded to the nearest unit: at most half a unit off.
    EXPECT_LE(cv::norm(back, depth, cv::NORM_INF), 0.5 * scale / 1000 + 1e-6) << "scale " << scale;
  }
}

TEST(Image, WriteDepthRejectsOverflowAndInvalidValues) {
  TempDir dir;
  cv::Mat depth(2, 2, CV_32FC1, cv::Scalar(1.0f));
  depth.at<float>(1, 0) = 6.6f;  // 66000 units of 0.1 mm: beyond 16 bits
  EXPECT_PRED2(contains, messageOf<InvalidInput>([&] { io::writeDepth(dir("o.png"), depth, 0.1); }),
               "overflow");
  EXPECT_FALSE(fs::exists(dir("o.png")));
  EXPECT_NO_THROW(io::writeDepth(dir("ok.png"), depth, 1.0));  // 6600 mm fits
  depth.at<float>(1, 0) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(io::writeDepth(dir("n.png"), depth, 1.0), InvalidInput);
  depth.at<float>(1, 0) = -0.1f;
  EXPECT_THROW(io::writeDepth(dir("n.png"), depth, 1.0), InvalidInput);
  EXPECT_THROW(io::writeDepth(dir("n.png"), cv::Mat(2, 2, CV_16UC1, cv::Scalar(1)), 1.0), InvalidInput);
  EXPECT_THROW(io::writeDepth(dir("n.png"), cv::Mat(2, 2, CV_32FC1, cv::Scalar(1)), 0.0), InvalidInput);
}

TEST(Image, EightBitDepthIsAFormatErrorNamingTheFile) {
  TempDir dir;
  io::writeImage(dir("d8.png"), cv::Mat(3, 3, CV_8UC1, cv::Scalar(100)));
  auto e = formatErrorOf([&] { io::readDepth(dir("d8.png"), 1.0); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->path(), dir("d8.png"));
  EXPECT_PRED2(contains, e->what(), "16-bit");
  io::writeImage(dir("d16c3.png"), cv::Mat(3, 3, CV_16UC3, cv::Scalar(100, 100, 100)));
  EXPECT_THROW(io::readDepth(dir("d16c3.png"), 1.0), FormatError);
}

TEST(Image, MasksAreSingleChannelAndAnyNonZeroChannelIsInside) {
  TempDir dir;
  cv::Mat colour(4, 4, CV_8UC3, cv::Scalar(0, 0, 0));
  colour.at<cv::Vec3b>(1, 2) = cv::Vec3b(0, 0, 255);
  colour.at<cv::Vec3b>(3, 0) = cv::Vec3b(1, 0, 0);
  io::writeImage(dir("m3.png"), colour);
  const cv::Mat m = io::readMask(dir("m3.png"));
  ASSERT_EQ(m.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(m), 2);
  EXPECT_EQ(m.at<uint8_t>(1, 2), 255);
  EXPECT_EQ(m.at<uint8_t>(3, 0), 255);

  cv::Mat grey(4, 4, CV_8UC1, cv::Scalar(0));
  grey.at<uint8_t>(0, 1) = 3;
  io::writeImage(dir("m1.png"), grey);
  const cv::Mat g = io::readMask(dir("m1.png"));
  EXPECT_EQ(g.at<uint8_t>(0, 1), 255);
  EXPECT_EQ(cv::countNonZero(g), 1);
}

TEST(Image, WriteImageIsAtomicAndReportsFailures) {
  TempDir dir;
  EXPECT_THROW(io::writeImage(dir("x.png"), cv::Mat()), InvalidInput);
  EXPECT_THROW(io::writeImage(dir("x.unknown_ext"), cv::Mat(2, 2, CV_8UC1, cv::Scalar(0))), IoError);
  io::writeImage(dir("deep/er/x.png"), cv::Mat(2, 2, CV_8UC1, cv::Scalar(0)));
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir.path()))
    if (e.is_regular_file()) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"x.png"});
}
