#pragma once
/// \file surface_regions.h
/// Where the object may be in a camera frame, from the geometry alone: the frame's dominant
/// planes (a floor, a table, walls) are taken out and what stands on them is grouped into
/// clusters; the clusters of the object's size are candidate regions. Unlike the coarse
/// network pass it does not depend on the object's scale in the image, so it finds small,
/// far objects the coarse pass misses (object_regions.h for the rest of "find the object,
/// then look closely").
#include <functional>
#include <vector>

#include "pcl_gaml/camera.h"
#include "pcl_gaml/filters/rgbd_to_cloud.h"
#include "pcl_gaml/pipeline/object_regions.h"

namespace pcl_gaml {

struct SurfaceRegionConfig {
  /// Every pixel_stride-th pixel of the organized cloud, in both directions, is used. 6 on a
  /// VGA frame: about 8 500 points, 9 samples across an object of 60 px. Chosen on the VGA
  /// validation objects in session 18 (with the second coarse pass's regions snapped too):
  /// 4 took 6.6 ms more per frame and found no more (DESIGN.md, "Real camera frames").
  int pixel_stride = 6;
  /// Planes taken out, largest first, while one holds min_plane_share of all the points.
  int max_planes = 3;
  double min_plane_share = 0.1;
  /// RANSAC's inlier distance when fitting a plane, metres.
  double plane_fit_distance = 0.02;
  /// A point belongs to a fitted plane within off_plane x diameter plus noise_per_z2 x z^2
  /// (metres) of it: an object's lowest part goes with its plane, the rest stays, and the
  /// sensor's noise, growing with depth squared, does not leave a far floor behind.
  double off_plane = 0.1;
  double noise_per_z2 = 0.002;
  /// Points closer than cluster_tolerance x diameter (at least 2.5 sample spacings at the
  /// frame's median depth) are one cluster.
  double cluster_tolerance = 0.1;
  /// A cluster's radius (its farthest point from its mean) in diameters, and its size.
  double min_extent = 0.1, max_extent = 1.0;
  int min_points = 8;
  /// RANSAC iterations per plane.
  int ransac_iterations = 200;
  /// Regions returned at most, ranked by the share of their points with the object's colours
  /// (without a colour test: by their points).
  int max_regions = 3;
  /// The region's centre lies this x diameter behind the cluster's mean (as in
  /// ObjectRegionConfig::centre_depth_offset).
  double centre_depth_offset = 0.2;
};

/// Candidate regions of an object of `diameter` in an organized cloud (RgbdToCloud's, NaN
/// where there is no depth), best first; `has_object_colour` (may be empty) says whether a
/// point shows one of the object's colours. Deterministic (RANSAC is seeded). Empty when no
/// cluster of the object's size stands off the planes. Throws InvalidInput on an unorganized
/// cloud, a non-positive diameter or an invalid camera.
///
///   auto regions = findSurfaceRegions(*cloud, frame.camera, embedding.diameter,
///                                     [&](const filters::SeedPoint& p) { return table.matches(p.r, p.g,
///                                     p.b); });
std::vector<ObjectRegion> findSurfaceRegions(
    const filters::SeedCloud& cloud, const CameraIntrinsics& camera, double diameter,
    const std::function<bool(const filters::SeedPoint&)>& has_object_colour,
    const SurfaceRegionConfig& config = {});

}  // namespace pcl_gaml
