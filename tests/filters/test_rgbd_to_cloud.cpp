#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "pcl_gaml/error.h"
#include "pcl_gaml/filters/rgbd_to_cloud.h"
#include "synthetic_frames.h"

using namespace pcl_gaml;
using namespace pcl_gaml::filters;

namespace {

SeedCloud convert(const RgbdFrame& frame, const RgbdToCloud::Config& config = {},
                  const cv::Mat& mask = cv::Mat()) {
  RgbdToCloud to_cloud(config);
  to_cloud.setInputFrame(frame);
  to_cloud.setMask(mask);
  SeedCloud cloud;
  to_cloud.compute(cloud);
  return cloud;
}

}  // namespace

TEST(RgbdToCloud, PlaneXyzIsExactBackProjection) {
  const auto cam = CameraIntrinsics::mcmsDefault();
  const SeedCloud cloud = convert(test::planeFrame(cam, 0.8f));
  ASSERT_EQ(cloud.width, 240u);
  ASSERT_EQ(cloud.height, 240u);
  EXPECT_FALSE(cloud.is_dense);
  for (int v = 0; v < cam.height; v += 7)
    for (int u = 0; u < cam.width; u += 5) {
      const auto& p = cloud[pixelToIndex(u, v, cam.width)];
      const Eigen::Vector3d expected = cam.backproject(u, v, 0.8);
      EXPECT_NEAR(p.x, expected.x(), 1e-6);
      EXPECT_NEAR(p.y, expected.y(), 1e-6);
      EXPECT_FLOAT_EQ(p.z, 0.8f);
      // BGR image (10, 20, 30) -> b = 10, g = 20, r = 30.
      EXPECT_EQ(p.b, 10);
      EXPECT_EQ(p.g, 20);
      EXPECT_EQ(p.r, 30);
    }
}

TEST(RgbdToCloud, PlaneNormalsFaceTheCameraEverywhere) {
  for (const auto& cam : {CameraIntrinsics::mcmsDefault(), CameraIntrinsics::linemod()}) {
    const SeedCloud cloud = convert(test::planeFrame(cam, 0.8f));
    double worst = 0.0;
    for (const auto& p : cloud.points)
      worst = std::max(worst, test::angleDeg(p.getNormalVector3fMap().cast<double>(), {0, 0, -1}));
    EXPECT_LT(worst, 1.0) << cam.width << "x" << cam.height;
  }
}

namespace {

/// Worst angle (deg) between estimated and true radial normals on a rendered sphere, over
/// points where the surface faces the camera within 60 deg (near the silhouette the
/// smoothing window straddles the depth edge).
double sphereNormalError(RgbdToCloud::NormalMethod method, int* checked) {
  const auto cam = CameraIntrinsics::mcmsDefault();
  const Eigen::Vector3d centre(0.02, -0.01, 0.6);
  const double radius = 0.1;
  RgbdToCloud::Config config;
  config.normal_method = method;
  const SeedCloud cloud = convert(test::sphereFrame(cam, centre, radius), config);
  double worst = 0.0;
  *checked = 0;
  for (const auto& p : cloud.points) {
    if (!pcl::isFinite(p)) continue;
    const Eigen::Vector3d pos = p.getVector3fMap().cast<double>();
    EXPECT_NEAR((pos - centre).norm(), radius, 1e-4);
    const Eigen::Vector3d radial = (pos - centre).normalized();
    if (radial.dot(-pos.normalized()) < 0.5) continue;
    worst = std::max(worst, test::angleDeg(p.getNormalVector3fMap().cast<double>(), radial));
    ++*checked;
  }
  return worst;
}

}  // namespace

TEST(RgbdToCloud, SphereNormalsAreRadialAwayFromTheSilhouette) {
  for (auto method : {RgbdToCloud::NormalMethod::kAverage3DGradient,
                      RgbdToCloud::NormalMethod::kCovarianceMatrix}) {
    int checked = 0;
    EXPECT_LT(sphereNormalError(method, &checked), 3.0) << static_cast<int>(method);
    EXPECT_GT(checked, 5000);
  }
}

TEST(RgbdToCloud, ZeroDepthMaskAndRangeGiveNaNPoints) {
  const auto cam = CameraIntrinsics::mcmsDefault();
  RgbdFrame frame = test::planeFrame(cam, 0.8f);
  frame.depth.at<float>(10, 20) = 0.f;          // no depth
  frame.depth.at<float>(100, 100) = 2.5f;        // beyond max depth
  cv::Mat mask(cam.height, cam.width, CV_8UC1, cv::Scalar(255));
  mask.at<std::uint8_t>(50, 60) = 0;             // masked out
  RgbdToCloud::Config config;
  config.max_depth = 2.0f;
  const SeedCloud cloud = convert(frame, config, mask);
  for (const auto& [v, u] : {std::pair{10, 20}, std::pair{100, 100}, std::pair{50, 60}}) {
    const auto& p = cloud[pixelToIndex(u, v, cam.width)];
    EXPECT_TRUE(std::isnan(p.x) && std::isnan(p.y) && std::isnan(p.z)) << u << "," << v;
    EXPECT_TRUE(std::isnan(p.normal_x)) << u << "," << v;
  }
  EXPECT_EQ(countFinitePoints(cloud), cam.width * cam.height - 3);
  // Every finite point has a finite unit normal facing the camera.
  for (const auto& p : cloud.points) {
    if (!pcl::isFinite(p)) continue;
    const Eigen::Vector3f n = p.getNormalVector3fMap();
    ASSERT_TRUE(n.allFinite());
    EXPECT_NEAR(n.norm(), 1.0f, 1e-5f);
    EXPECT_LE(n.dot(p.getVector3fMap()), 0.f);
  }
}

TEST(RgbdToCloud, InvalidInputsThrow) {
  const auto cam = CameraIntrinsics::mcmsDefault();
  RgbdToCloud to_cloud;
  SeedCloud cloud;
  EXPECT_THROW(to_cloud.compute(cloud), InvalidInput);  // no frame

  RgbdFrame bad = test::planeFrame(cam, 0.8f);
  bad.depth.at<float>(3, 3) = std::nanf("");
  to_cloud.setInputFrame(bad);
  EXPECT_THROW(to_cloud.compute(cloud), InvalidInput);

  const RgbdFrame good = test::planeFrame(cam, 0.8f);
  to_cloud.setInputFrame(good);
  to_cloud.setMask(cv::Mat(10, 10, CV_8UC1, cv::Scalar(1)));
  try {
    to_cloud.compute(cloud);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("mask"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("plane"), std::string::npos) << e.what();
  }
  to_cloud.setMask(cv::Mat());
  to_cloud.setDepthRange(1.0f, 0.5f);
  EXPECT_THROW(to_cloud.compute(cloud), InvalidInput);
}

TEST(RgbdToCloud, PixelIndexRoundTrip) {
  const int width = 640;
  for (const auto& [u, v] : {std::pair{0, 0}, std::pair{639, 0}, std::pair{5, 479}}) {
    const int idx = pixelToIndex(u, v, width);
    EXPECT_EQ(idx, v * width + u);
    EXPECT_EQ(indexToPixel(idx, width), cv::Point(u, v));
  }
}

TEST(RgbdToCloud, MissingNormalsAreFilledOnlyWhenAsked) {
  const auto cam = CameraIntrinsics::mcmsDefault();
  const RgbdFrame frame = test::sphereFrame(cam, {0.0, 0.0, 0.6}, 0.1);
  RgbdToCloud::Config config;
  config.fill_missing_normals = false;
  const SeedCloud raw = convert(frame, config);
  const SeedCloud filled = convert(frame);
  int missing = 0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (!pcl::isFinite(raw[i])) continue;
    ASSERT_TRUE(filled[i].getNormalVector3fMap().allFinite());
    if (std::isnan(raw[i].normal_x)) {
      ++missing;
      // The fill is the viewing direction -p / |p|.
      const Eigen::Vector3d view = -raw[i].getVector3fMap().cast<double>().normalized();
      EXPECT_LT(test::angleDeg(filled[i].getNormalVector3fMap().cast<double>(), view), 1e-3);
    }
  }
  // PCL gives no normal at the rim, where the window crosses the depth edge.
  EXPECT_GT(missing, 0);
}

TEST(RgbdToCloud, ReusedConverterFollowsTheNewFrame) {
  const auto cam = CameraIntrinsics::mcmsDefault();
  const RgbdFrame sphere = test::sphereFrame(cam, {0.0, 0.0, 0.6}, 0.1);
  const RgbdFrame plane = test::planeFrame(cam, 0.5f);
  RgbdToCloud to_cloud;
  SeedCloud cloud;
  to_cloud.setInputFrame(sphere);
  to_cloud.compute(cloud);
  to_cloud.setInputFrame(plane);
  to_cloud.compute(cloud);
  EXPECT_EQ(countFinitePoints(cloud), cam.width * cam.height);
  for (const auto& p : cloud.points) {
    ASSERT_FLOAT_EQ(p.z, 0.5f);
    ASSERT_LT(test::angleDeg(p.getNormalVector3fMap().cast<double>(), {0, 0, -1}), 1.0);
  }
}

namespace {
// A sphere before a tilted plane, with a hole: depth edges, borders, invalid pixels.
RgbdFrame sphereBeforePlane() {
  const auto cam = CameraIntrinsics::mcmsDefault();
  RgbdFrame frame = test::sphereFrame(cam, {0.02, -0.01, 0.6}, 0.1);
  for (int v = 0; v < frame.depth.rows; ++v)
    for (int u = 0; u < frame.depth.cols; ++u) {
      float& z = frame.depth.at<float>(v, u);
      if (z <= 0.f) z = 0.9f + 0.001f * static_cast<float>(u) - 0.0005f * static_cast<float>(v);
      if (u > 20 && u < 40 && v > 180 && v < 200) z = 0.f;
    }
  return frame;
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

// The frame's cloud without normals, as the pipeline makes it before asking normalsAt.
SeedCloud bareCloud(const RgbdFrame& frame, RgbdToCloud::Config config) {
  config.estimate_normals = false;
  RgbdToCloud to_cloud(config);
  to_cloud.setInputFrame(frame);
  SeedCloud bare;
  to_cloud.compute(bare);
  return bare;
}
}  // namespace

TEST(RgbdToCloud, NormalsAtPointsAreTheWholeFramesBitForBit) {
  const RgbdFrame frame = sphereBeforePlane();
  pcl::Indices indices;
  for (int i = 0; i < frame.depth.rows * frame.depth.cols; i += 7) indices.push_back(i);
  for (int u = 0; u < frame.depth.cols; ++u) indices.push_back(u);  // the first row: the border
  indices.push_back(indices.front());                               // a point twice
  for (auto method : {RgbdToCloud::NormalMethod::kAverage3DGradient, RgbdToCloud::NormalMethod::kCovarianceMatrix,
                      RgbdToCloud::NormalMethod::kAverageDepthChange})
    for (bool fill : {true, false})
      for (bool depth_dependent : {false, true}) {
        RgbdToCloud::Config config;
        config.normal_method = method;
        config.fill_missing_normals = fill;
        config.depth_dependent_smoothing = depth_dependent;
        const SeedCloud whole = convert(frame, config);
        const SeedCloud bare = bareCloud(frame, config);
        const pcl::PointCloud<pcl::Normal> at = RgbdToCloud(config).normalsAt(bare, indices);
        ASSERT_EQ(at.size(), indices.size());
        int finite = 0, nan = 0;
        for (std::size_t k = 0; k < indices.size(); ++k) {
          const SeedPoint& w = whole[indices[k]];
          const SeedPoint& b = bare[indices[k]];
          ASSERT_TRUE(sameBits(w.z, b.z));
          EXPECT_TRUE(std::isnan(b.normal_x));  // the bare cloud has none
          for (int c = 0; c < 3; ++c) ASSERT_TRUE(sameBits(w.normal[c], at[k].normal[c])) << "point " << indices[k];
          ASSERT_TRUE(sameBits(w.curvature, at[k].curvature) || (std::isnan(w.curvature) && std::isnan(at[k].curvature)));
          (std::isfinite(at[k].normal_x) ? finite : nan) += 1;
        }
        EXPECT_GT(finite, 1000);
        EXPECT_GT(nan, 0);  // the hole, and without fill the depth edges
      }
}

TEST(RgbdToCloud, NormalsAtEveryPointAndAtNone) {
  const RgbdFrame frame = sphereBeforePlane();
  RgbdToCloud to_cloud;
  to_cloud.setInputFrame(frame);
  SeedCloud cloud;
  to_cloud.compute(cloud);
  pcl::Indices all(cloud.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(all.size() - 1 - i);  // reversed
  const pcl::PointCloud<pcl::Normal> at = to_cloud.normalsAt(cloud, all);
  ASSERT_EQ(at.size(), all.size());
  for (std::size_t k = 0; k < all.size(); k += 13)
    for (int c = 0; c < 3; ++c) ASSERT_TRUE(sameBits(cloud[all[k]].normal[c], at[k].normal[c]));
  EXPECT_TRUE(to_cloud.normalsAt(cloud, {}).empty());
  EXPECT_THROW(to_cloud.normalsAt(cloud, {static_cast<int>(cloud.size())}), InvalidInput);
  EXPECT_THROW(to_cloud.normalsAt(cloud, {-1}), InvalidInput);
  SeedCloud flat = cloud;
  flat.width = static_cast<std::uint32_t>(cloud.size());
  flat.height = 1;
  EXPECT_THROW(to_cloud.normalsAt(flat, {0}), InvalidInput);
}

namespace {
// sphereBeforePlane at another camera, with depth noise that grows with distance (a seeded
// generator), so that windows straddle real sensor-like steps.
RgbdFrame noisyFrame(const CameraIntrinsics& cam, unsigned seed) {
  RgbdFrame frame = test::sphereFrame(cam, {0.03, 0.02, 0.7}, 0.12);
  unsigned state = seed;
  auto next = [&state]() {
    state = state * 1664525u + 1013904223u;
    return static_cast<float>(state >> 8) / static_cast<float>(1u << 24) - 0.5f;
  };
  for (int v = 0; v < frame.depth.rows; ++v)
    for (int u = 0; u < frame.depth.cols; ++u) {
      float& z = frame.depth.at<float>(v, u);
      if (z <= 0.f) z = 1.1f + 0.0004f * static_cast<float>(u) - 0.0003f * static_cast<float>(v);
      z += 0.004f * z * z * next();
      if ((u / 9 + v / 7) % 23 == 0) z = 0.f;  // holes
    }
  return frame;
}
}  // namespace

// local_normals_at_points: PCL's gradient normals without its whole-frame integral images.
// Which points get a normal and over which window must be PCL's exactly; a component may
// differ only where the integral images' rounding moved its last bit.
TEST(RgbdToCloud, LocalNormalsAtPointsMatchPcl) {
  std::vector<RgbdFrame> frames = {sphereBeforePlane(), noisyFrame(CameraIntrinsics::mcmsDefault(), 1),
                                   noisyFrame(CameraIntrinsics::linemod(), 2)};
  long compared = 0, differing = 0;
  double worst = 0.0;
  for (const RgbdFrame& frame : frames) {
    const int w = frame.depth.cols, h = frame.depth.rows;
    pcl::Indices indices;
    for (int i = 0; i < w * h; i += 5) indices.push_back(i);
    for (int u = 0; u < w; ++u) indices.insert(indices.end(), {u, (h - 1) * w + u, w + u, (h - 2) * w + u});
    for (int v = 0; v < h; ++v) indices.insert(indices.end(), {v * w, v * w + w - 1, v * w + 1, v * w + w - 2});
    for (bool fill : {true, false}) {
      RgbdToCloud::Config config;
      config.fill_missing_normals = fill;
      const SeedCloud bare = bareCloud(frame, config);
      const pcl::PointCloud<pcl::Normal> expected = RgbdToCloud(config).normalsAt(bare, indices);
      config.local_normals_at_points = true;
      RgbdToCloud local(config);
      pcl::PointCloud<pcl::Normal> at = local.normalsAt(bare, indices);
      at = local.normalsAt(bare, indices);  // the buffers kept from the first call
      ASSERT_EQ(at.size(), indices.size());
      int finite = 0, nan = 0;
      for (std::size_t k = 0; k < indices.size(); ++k) {
        const pcl::Normal &e = expected[k], &a = at[k];
        ASSERT_EQ(std::isnan(e.normal_x), std::isnan(a.normal_x)) << "point " << indices[k] << " of a " << w << "x" << h;
        ASSERT_EQ(std::isnan(e.curvature), std::isnan(a.curvature));
        if (std::isnan(e.normal_x)) {
          ++nan;
          continue;
        }
        ++finite;
        for (int c = 0; c < 3; ++c) {
          ++compared;
          differing += !sameBits(e.normal[c], a.normal[c]);
          worst = std::max(worst, static_cast<double>(std::abs(e.normal[c] - a.normal[c])));
        }
      }
      EXPECT_GT(finite, 1000);
      EXPECT_GT(nan, 0);
    }
  }
  // A wrong window, border fold or sign would move thousands of components by far more.
  EXPECT_LT(worst, 1e-6);
  EXPECT_LE(static_cast<double>(differing), 1e-4 * static_cast<double>(compared)) << differing << " of " << compared;
  std::printf("local normals: %ld of %ld components differ from PCL's, by at most %.3g\n", differing, compared, worst);
}

// Where the local sums cannot follow PCL (another method, a depth-dependent window, a tiny
// frame), normalsAt keeps PCL's values bit for bit.
TEST(RgbdToCloud, LocalNormalsFallBackToPclElsewhere) {
  const RgbdFrame frame = sphereBeforePlane();
  pcl::Indices indices;
  for (int i = 0; i < frame.depth.rows * frame.depth.cols; i += 11) indices.push_back(i);
  for (int variant = 0; variant < 3; ++variant) {
    RgbdToCloud::Config config;
    if (variant == 0) config.normal_method = RgbdToCloud::NormalMethod::kCovarianceMatrix;
    if (variant == 1) config.depth_dependent_smoothing = true;
    if (variant == 2) config.normal_smoothing_size = 10.f;
    const SeedCloud bare = bareCloud(frame, config);
    const pcl::PointCloud<pcl::Normal> expected = RgbdToCloud(config).normalsAt(bare, indices);
    config.local_normals_at_points = true;
    const pcl::PointCloud<pcl::Normal> at = RgbdToCloud(config).normalsAt(bare, indices);
    for (std::size_t k = 0; k < indices.size(); ++k)
      for (int c = 0; c < 3; ++c) ASSERT_TRUE(sameBits(expected[k].normal[c], at[k].normal[c])) << "variant " << variant;
  }
}
