#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "pcl_gaml/error.h"
#include "pcl_gaml/keypoints.h"
#include "test_meshes.h"

using namespace pcl_gaml;
using gaml_test::makeBox;

namespace {

const Eigen::Vector3f kLo(-0.09f, -0.03f, 0.01f), kHi(0.11f, 0.07f, 0.06f);  // 0.2 x 0.1 x 0.05 m

float minPairwise(const std::vector<Eigen::Vector3f>& p) {
  float best = std::numeric_limits<float>::max();
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j) best = std::min(best, (p[i] - p[j]).norm());
  return best;
}

/// Which box face a surface point lies on: 0..5 = -x, +x, -y, +y, -z, +z.
int faceOf(const Eigen::Vector3f& p, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  int best = 0;
  float best_d = std::numeric_limits<float>::max();
  for (int axis = 0; axis < 3; ++axis) {
    const float d_lo = std::abs(p[axis] - lo[axis]), d_hi = std::abs(p[axis] - hi[axis]);
    if (d_lo < best_d) best_d = d_lo, best = 2 * axis;
    if (d_hi < best_d) best_d = d_hi, best = 2 * axis + 1;
  }
  return best;
}

std::array<double, 6> faceFractions(const std::vector<Eigen::Vector3f>& samples) {
  std::array<double, 6> f{};
  for (const auto& p : samples) f[faceOf(p, kLo, kHi)] += 1.0 / samples.size();
  return f;
}

}  // namespace

TEST(Keypoints, NinePointsEightOnTheSurfaceAndTheBoxCentre) {
  const TriangleMesh box = makeBox(kLo, kHi);
  const Keypoints kp = computeKeypoints(box, 0);
  ASSERT_EQ(kp.size(), 9u);
  for (int i = 0; i < kNumKeypoints - 1; ++i)
    EXPECT_LT(gaml_test::distanceToBoxSurface(kp[i], kLo, kHi), 1e-6f) << "keypoint " << i;
  const Eigen::Vector3f centre = 0.5f * (kLo + kHi);
  EXPECT_LT((kp[kCenterKeypoint] - centre).norm(), 1e-7f);
  // The 8 surface keypoints are distinct.
  EXPECT_GT(minPairwise({kp.begin(), kp.begin() + 8}), 1e-3f);
}

TEST(Keypoints, DeterministicForASeedAndDifferentForAnother) {
  const TriangleMesh box = makeBox(kLo, kHi);
  const Keypoints a = computeKeypoints(box, 7), b = computeKeypoints(box, 7), c = computeKeypoints(box, 8);
  bool differs = false;
  for (int i = 0; i < kNumKeypoints; ++i) {
    EXPECT_EQ(a[i], b[i]) << "keypoint " << i;
    differs = differs || a[i] != c[i];
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(a[kCenterKeypoint], c[kCenterKeypoint]);  // the centre never depends on the seed
}

TEST(Keypoints, FarthestPointSamplingSpreadsBetterThanRandomPicks) {
  const TriangleMesh box = makeBox(kLo, kHi);
  const Keypoints kp = computeKeypoints(box, 0);
  const float fps_spread = minPairwise({kp.begin(), kp.begin() + 8});
  // 8 uniformly random surface points, for 20 different seeds: FPS beats every one of them.
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const float random_spread = minPairwise(sampleSurface(box, 8, seed));
    EXPECT_GT(fps_spread, random_spread) << "seed " << seed;
  }
  // On a 0.2 x 0.1 x 0.05 box FPS lands near the corners: spread close to the smallest edge.
  EXPECT_GT(fps_spread, 0.03f);
}

TEST(Keypoints, SurfaceSamplesAreAreaWeightedNotTriangleWeighted) {
  const TriangleMesh coarse = makeBox(kLo, kHi);
  const TriangleMesh fine = gaml_test::makeBoxWithFineTop(kLo, kHi, 20);  // +z face: 800 triangles
  ASSERT_EQ(fine.faces.size(), 10u + 800u);
  EXPECT_NEAR(fine.surfaceArea(), coarse.surfaceArea(), 1e-6);
  const auto coarse_f = faceFractions(sampleSurface(coarse, 40000, 3));
  const auto fine_f = faceFractions(sampleSurface(fine, 40000, 4));
  const Eigen::Vector3f s = kHi - kLo;
  const double total = coarse.surfaceArea();
  const double expected[6] = {s.y() * s.z() / total, s.y() * s.z() / total, s.x() * s.z() / total,
                              s.x() * s.z() / total, s.x() * s.y() / total, s.x() * s.y() / total};
  for (int f = 0; f < 6; ++f) {
    EXPECT_NEAR(coarse_f[f], expected[f], 0.01) << "face " << f;
    EXPECT_NEAR(fine_f[f], coarse_f[f], 0.015) << "face " << f;
  }
}

TEST(Keypoints, SampleSurfaceStaysOnTheMesh) {
  const TriangleMesh box = makeBox(kLo, kHi);
  for (const auto& p : sampleSurface(box, 2000, 11))
    EXPECT_LT(gaml_test::distanceToBoxSurface(p, kLo, kHi), 1e-6f);
}

TEST(Keypoints, FarthestPointSamplingPicksTheFarthestFirstAndBreaksTiesLow) {
  const std::vector<Eigen::Vector3f> pts = {{0, 0, 0}, {1, 0, 0}, {-1, 0, 0}, {0, 2, 0}, {0, 0.5f, 0}};
  const std::vector<int> picked = farthestPointSampling(pts, 3, Eigen::Vector3f::Zero());
  ASSERT_EQ(picked.size(), 3u);
  EXPECT_EQ(picked[0], 3);  // farthest from the origin
  // From (0,2,0): (1,0,0) and (-1,0,0) tie at sqrt(5); the lower index wins.
  EXPECT_EQ(picked[1], 1);
  EXPECT_EQ(picked[2], 2);
}

TEST(Keypoints, BadInputsThrowInvalidInput) {
  TriangleMesh no_faces;
  no_faces.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_THROW(sampleSurface(no_faces, 10, 0), InvalidInput);
  TriangleMesh flat = no_faces;
  flat.vertices[2] = {2, 0, 0};  // collinear: zero area
  flat.faces.emplace_back(0, 1, 2);
  EXPECT_THROW(sampleSurface(flat, 10, 0), InvalidInput);
  EXPECT_THROW(sampleSurface(makeBox(kLo, kHi), 0, 0), InvalidInput);
  const std::vector<Eigen::Vector3f> three = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_THROW(farthestPointSampling(three, 4, Eigen::Vector3f::Zero()), InvalidInput);
  EXPECT_THROW(farthestPointSampling(three, 0, Eigen::Vector3f::Zero()), InvalidInput);
  EXPECT_THROW(computeKeypoints(makeBox(kLo, kHi), 0, /*surface_samples=*/5), InvalidInput);
}

TEST(ObjectModel, UpdateFromMeshFillsDiameterBoxAndKeypoints) {
  ObjectModel model;
  model.id = 3;
  model.mesh = makeBox(kLo, kHi);
  model.updateFromMesh(true, 0);
  EXPECT_NEAR(model.diameter, (kHi - kLo).norm(), 1e-6);
  EXPECT_TRUE(model.bbox.min().isApprox(kLo));
  EXPECT_TRUE(model.bbox.max().isApprox(kHi));
  const Keypoints expected = computeKeypoints(model.mesh, 0);
  for (int i = 0; i < kNumKeypoints; ++i) EXPECT_EQ(model.keypoints[i], expected[i]);

  ObjectModel broken;
  broken.name = "broken_mug";
  broken.mesh = makeBox(kLo, kHi);
  broken.mesh.faces.emplace_back(0, 1, 99);
  try {
    broken.updateFromMesh(true);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("broken_mug"), std::string::npos) << e.what();
  }
}
