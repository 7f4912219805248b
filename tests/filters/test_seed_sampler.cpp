#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <set>

#include "pcl_gaml/error.h"
#include "pcl_gaml/filters/seed_sampler.h"
#include "pcl_gaml/keypoints.h"
#include "synthetic_frames.h"

using namespace pcl_gaml;
using namespace pcl_gaml::filters;

namespace {

SeedCloud::Ptr sphereCloud() {
  const auto frame = test::sphereFrame(CameraIntrinsics::mcmsDefault(), {0, 0, 0.6}, 0.1);
  RgbdToCloud to_cloud;
  to_cloud.setInputFrame(frame);
  auto cloud = std::make_shared<SeedCloud>();
  to_cloud.compute(*cloud);
  return cloud;
}

pcl::Indices sample(const SeedCloud::Ptr& cloud, int n, SeedSampler::Method method,
                    unsigned seed) {
  SeedSampler sampler;
  sampler.setInputCloud(cloud);
  sampler.setNumSeeds(n);
  sampler.setMethod(method);
  sampler.setSeed(seed);
  pcl::Indices out;
  sampler.filter(out);
  return out;
}

/// Largest distance from a finite point of the cloud to its nearest seed (brute force).
double coverageRadius(const SeedCloud& cloud, const pcl::Indices& seeds) {
  double worst = 0.0;
  for (const auto& p : cloud.points) {
    if (!pcl::isFinite(p)) continue;
    float best = std::numeric_limits<float>::max();
    for (const auto s : seeds)
      best = std::min(best, (p.getVector3fMap() - cloud[s].getVector3fMap()).squaredNorm());
    worst = std::max(worst, static_cast<double>(std::sqrt(best)));
  }
  return worst;
}

}  // namespace

TEST(SeedSampler, RandomGivesDistinctFiniteSeedsDeterministically) {
  const auto cloud = sphereCloud();
  const int valid = countFinitePoints(*cloud);
  ASSERT_GT(valid, 3600);
  const auto a = sample(cloud, 3600, SeedSampler::Method::kRandom, 7);
  ASSERT_EQ(a.size(), 3600u);
  EXPECT_EQ(std::set<pcl::index_t>(a.begin(), a.end()).size(), a.size());  // no replacement
  for (const auto i : a) ASSERT_TRUE(pcl::isFinite((*cloud)[i]));
  EXPECT_EQ(sample(cloud, 3600, SeedSampler::Method::kRandom, 7), a);
  EXPECT_NE(sample(cloud, 3600, SeedSampler::Method::kRandom, 8), a);
}

TEST(SeedSampler, PadsWithReplacementWhenShortOfPoints) {
  auto cloud = std::make_shared<SeedCloud>(*sphereCloud());
  // Keep only 50 finite points.
  int kept = 0;
  for (auto& p : cloud->points)
    if (pcl::isFinite(p) && ++kept > 50) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  ASSERT_EQ(countFinitePoints(*cloud), 50);
  for (auto method : {SeedSampler::Method::kRandom, SeedSampler::Method::kFarthestPoint}) {
    const auto seeds = sample(cloud, 120, method, 1);
    ASSERT_EQ(seeds.size(), 120u);
    const std::set<pcl::index_t> distinct(seeds.begin(), seeds.end());
    EXPECT_EQ(distinct.size(), 50u);  // every finite point at least once
    for (const auto i : seeds) ASSERT_TRUE(pcl::isFinite((*cloud)[i]));
  }
}

TEST(SeedSampler, FarthestPointCoversBetterThanRandom) {
  const auto cloud = sphereCloud();
  const auto fps = sample(cloud, 64, SeedSampler::Method::kFarthestPoint, 0);
  const auto rnd = sample(cloud, 64, SeedSampler::Method::kRandom, 0);
  ASSERT_EQ(fps.size(), 64u);
  EXPECT_EQ(std::set<pcl::index_t>(fps.begin(), fps.end()).size(), 64u);
  EXPECT_LT(coverageRadius(*cloud, fps), 0.8 * coverageRadius(*cloud, rnd));
}

TEST(SeedSampler, FarthestPointMatchesTheCoreImplementation) {
  const auto cloud = sphereCloud();
  std::vector<Eigen::Vector3f> points;
  pcl::Indices finite;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    if (!pcl::isFinite((*cloud)[i])) continue;
    finite.push_back(static_cast<pcl::index_t>(i));
    points.push_back((*cloud)[i].getVector3fMap());
    centroid += points.back().cast<double>();
  }
  centroid /= static_cast<double>(points.size());
  const auto expected = farthestPointSampling(points, 200, centroid.cast<float>());
  const auto fps = sample(cloud, 200, SeedSampler::Method::kFarthestPoint, 0);
  ASSERT_EQ(fps.size(), expected.size());
  for (std::size_t k = 0; k < fps.size(); ++k) EXPECT_EQ(fps[k], finite[expected[k]]) << k;
}

TEST(SeedSampler, IndicesNegativeAndRemoved) {
  const auto cloud = sphereCloud();
  // Restrict the candidates to the first finite points.
  auto candidates = std::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < cloud->size() && candidates->size() < 300; ++i)
    if (pcl::isFinite((*cloud)[i])) candidates->push_back(static_cast<pcl::index_t>(i));
  SeedSampler sampler(/*extract_removed_indices=*/true);
  sampler.setInputCloud(cloud);
  sampler.setIndices(candidates);
  sampler.setNumSeeds(100);
  pcl::Indices seeds;
  sampler.filter(seeds);
  const std::set<pcl::index_t> allowed(candidates->begin(), candidates->end());
  for (const auto i : seeds) EXPECT_TRUE(allowed.count(i)) << i;
  EXPECT_EQ(sampler.getRemovedIndices()->size(), 200u);

  sampler.setNegative(true);
  pcl::Indices rest;
  sampler.filter(rest);
  EXPECT_EQ(rest.size(), 200u);
  for (const auto i : rest) EXPECT_EQ(std::count(seeds.begin(), seeds.end(), i), 0);
}

TEST(SeedSampler, NoFinitePointOrBadCountThrows) {
  auto cloud = std::make_shared<SeedCloud>(4, 4);
  for (auto& p : cloud->points) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  SeedSampler sampler;
  sampler.setInputCloud(cloud);
  pcl::Indices out;
  EXPECT_THROW(sampler.filter(out), InvalidInput);
  (*cloud)[5].x = (*cloud)[5].y = 0.f;
  (*cloud)[5].z = 1.f;
  sampler.setNumSeeds(0);
  EXPECT_THROW(sampler.filter(out), InvalidInput);
  sampler.setNumSeeds(3);
  sampler.filter(out);
  EXPECT_EQ(out, pcl::Indices({5, 5, 5}));
}
