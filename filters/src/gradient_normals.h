#pragma once
/// \file gradient_normals.h
/// PCL's integral-image normals (AVERAGE_3D_GRADIENT, BORDER_POLICY_MIRROR) at given points
/// only: internal to pcl_gaml_filters, used by RgbdToCloud::normalsAt.
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/types.h>

#include "pcl_gaml/filters/rgbd_to_cloud.h"

namespace pcl_gaml::filters::detail {

/// The normals pcl::IntegralImageNormalEstimation gives points `indices` of an organized
/// cloud with AVERAGE_3D_GRADIENT, BORDER_POLICY_MIRROR, a constant smoothing size and the
/// viewpoint at the origin, without its whole-frame integral images.
///
/// PCL sums each point's window of neighbour differences as a difference of four entries
/// of whole-frame prefix sums (in double). Here the window's differences are summed
/// directly, in the same rectangles (the mirror policy's included), so a normal can differ
/// from PCL's only by the prefix sums' rounding: in the last bit of a float component, and
/// rarely (RgbdToCloud.LocalNormalsAtPointsMatchPcl: none of its 517 746 components). Which points get a normal, and
/// each one's window size, come from PCL's depth-change and distance maps, made here by the
/// same steps over the whole frame (they are cheap; the integral images were not), so they
/// are PCL's exactly.
///
///   GradientNormalsAt local;
///   if (GradientNormalsAt::handles(config, cloud)) local.compute(cloud, seeds, config, normals);
///
/// Output: one pcl::Normal per index (NaN where PCL gives none; curvature NaN, as PCL's
/// gradient method gives). Reuses the buffers of `scratch` between calls.
class GradientNormalsAt {
 public:
  /// Whether this estimator reproduces PCL's for `config` on `cloud` (otherwise use PCL):
  /// the gradient method at the constant smoothing size 5 (the default; the distance map is
  /// kept in tenths up to 5, see distanceMap) on a frame of at least 16 x 16, so that every
  /// window and its mirrors lie inside the frame.
  static bool handles(const RgbdToCloud::Config& config, const SeedCloud& cloud);

  void compute(const SeedCloud& cloud, const pcl::Indices& indices, const RgbdToCloud::Config& config,
               pcl::PointCloud<pcl::Normal>& out);

 private:
  /// PCL's distance map (chamfer distance in pixels to the nearest depth change), in tenths
  /// of a pixel and capped at 5 pixels (50).
  void distanceMap(const SeedCloud& cloud, float max_depth_change_factor);
  /// The distance map's step along a row (see the .cpp), in place.
  void alongRow(unsigned char* row, std::size_t width, bool rightwards);

  std::vector<float> depth_;
  std::vector<unsigned char> right_, down_;  ///< a depth change to the right / below
  std::vector<unsigned char> distance_, row_;
};

}  // namespace pcl_gaml::filters::detail
