// Candidate regions from the geometry alone (surface_regions.h): a floor and a wall are taken
// out, and of the balls standing on the floor those of the object's size are the regions, the
// one with the object's colour first. Ray-cast scenes: the truth is known exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pcl_gaml/error.h"
#include "pcl_gaml/pipeline/surface_regions.h"

using namespace pcl_gaml;

namespace {

struct Ball {
  Eigen::Vector3d centre;
  double radius;
  std::uint8_t r, g, b;
};

/// An organized cloud of the VGA LineMOD camera looking at a floor 0.5 m below it (y down)
/// and a wall at z = 4 m, with balls resting on the floor.
filters::SeedCloud castScene(const CameraIntrinsics& cam, const std::vector<Ball>& balls) {
  filters::SeedCloud cloud(cam.width, cam.height);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d d((u - cam.cx()) / cam.fx(), (v - cam.cy()) / cam.fy(), 1.0);
      double best = std::numeric_limits<double>::infinity();
      std::uint8_t r = 0, g = 0, b = 0;
      if (d.y() > 0 && 0.5 / d.y() < best) best = 0.5 / d.y(), r = 40, g = 160, b = 40;  // floor
      if (4.0 < best) best = 4.0, r = 200, g = 200, b = 230;                             // wall
      for (const Ball& s : balls) {
        // |t d - c|^2 = R^2
        const double a = d.squaredNorm(), bq = -2 * d.dot(s.centre),
                     c = s.centre.squaredNorm() - s.radius * s.radius;
        const double disc = bq * bq - 4 * a * c;
        if (disc < 0) continue;
        const double t = (-bq - std::sqrt(disc)) / (2 * a);
        if (t > 0 && t < best) best = t, r = s.r, g = s.g, b = s.b;
      }
      filters::SeedPoint& p = cloud(u, v);
      p.x = p.y = p.z = nan;
      if (std::isfinite(best)) {
        const Eigen::Vector3d x = best * d;
        p.x = static_cast<float>(x.x()), p.y = static_cast<float>(x.y()), p.z = static_cast<float>(x.z());
      }
      p.r = r, p.g = g, p.b = b;
    }
  return cloud;
}

bool reddish(const filters::SeedPoint& p) { return p.r > 150 && p.g < 80; }

}  // namespace

TEST(SurfaceRegions, ObjectSizedClustersOffThePlanesColouredFirst) {
  const CameraIntrinsics cam = CameraIntrinsics::linemod();
  const double d = 0.1;
  const std::vector<Ball> balls = {
      {{-0.4, 0.5 - 0.05, 2.0}, 0.05, 120, 120, 120},  // object-sized, grey
      {{0.3, 0.5 - 0.05, 2.5}, 0.05, 220, 30, 30},     // object-sized, the object's red, far
      {{0.0, 0.5 - 0.35, 3.0}, 0.35, 120, 120, 120},   // far too big (its grazing rim may leave a sliver)
  };
  const filters::SeedCloud cloud = castScene(cam, balls);
  const std::vector<ObjectRegion> regions = findSurfaceRegions(cloud, cam, d, reddish);
  ASSERT_GE(regions.size(), 2u);
  // The red ball first; the grey one among the rest; nothing on the floor or the wall (a
  // region is a ball's, or a sliver of the big one's rim). Each centre lies 0.2 d behind the
  // visible surface's mean, so within a radius of its ball's centre.
  EXPECT_LT((regions[0].centre - balls[1].centre).norm(), 0.05);
  bool grey = false;
  for (const ObjectRegion& r : regions) {
    grey = grey || (r.centre - balls[0].centre).norm() < 0.05;
    bool on_a_ball = false;
    for (const Ball& b : balls) on_a_ball = on_a_ball || (r.centre - b.centre).norm() < b.radius + 0.5 * d;
    EXPECT_TRUE(on_a_ball) << r.centre.transpose();
    const Eigen::Vector2d uv = cam.project(r.centre);
    EXPECT_NEAR(r.u, uv.x(), 1e-9);
    EXPECT_NEAR(r.projected_diameter, 0.5 * (cam.fx() + cam.fy()) * d / r.centre.z(), 1e-9);
    EXPECT_GE(r.support, 8);
  }
  EXPECT_TRUE(grey);
  // Without a colour test, by size: the nearer grey ball has more points.
  const std::vector<ObjectRegion> by_size = findSurfaceRegions(cloud, cam, d, {});
  ASSERT_FALSE(by_size.empty());
  EXPECT_LT((by_size[0].centre - balls[0].centre).norm(), 0.05);
  // Deterministic: the same regions again.
  const std::vector<ObjectRegion> again = findSurfaceRegions(cloud, cam, d, reddish);
  ASSERT_EQ(again.size(), regions.size());
  for (size_t k = 0; k < again.size(); ++k) EXPECT_EQ(again[k].centre, regions[k].centre);
  // Nothing but the planes: no region.
  EXPECT_TRUE(findSurfaceRegions(castScene(cam, {}), cam, d, reddish).empty());
}

TEST(SurfaceRegions, BadInputIsRefused) {
  const CameraIntrinsics cam = CameraIntrinsics::linemod();
  const filters::SeedCloud cloud = castScene(cam, {});
  EXPECT_THROW(findSurfaceRegions(cloud, cam, 0.0, {}), InvalidInput);
  filters::SeedCloud unorganized;  // one row: not organized
  unorganized.push_back(cloud[0]);
  unorganized.push_back(cloud[1]);
  EXPECT_THROW(findSurfaceRegions(unorganized, cam, 0.1, {}), InvalidInput);
  EXPECT_THROW(findSurfaceRegions(cloud, CameraIntrinsics(), 0.1, {}), InvalidInput);
}
