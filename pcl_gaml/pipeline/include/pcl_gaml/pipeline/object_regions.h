#pragma once
/// \file object_regions.h
/// Where in a frame the registered object may be, and at what scale the network should see
/// it: the pipeline's "find the object in the whole frame, then look closely". A coarse pass
/// segments seeds over the whole frame (conditioned on the context, gated by its colours);
/// findObjectRegions groups the object seeds into candidate regions of the object's size;
/// each region then gets the full seed budget in a frame zoomed to the training scale
/// (frame_zoom.h).
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "pcl_gaml/camera.h"

namespace pcl_gaml {

/// The scale the network was trained at, and when a frame is already at it.
struct ViewScaleConfig {
  /// Off: every frame is used as it is (the pipeline before real-camera frames).
  bool enabled = true;
  /// Side of the training frames, pixels (the MCMS crops: 240 x 240, fx = fy = 375).
  int size = 240;
  /// The object's projected diameter (f x diameter / z) over that side in a zoomed frame. The
  /// training crops put the object 1.5-2.8 diameters away: 0.56-1.04, geometric mean 0.76.
  double fill = 0.76;
  /// A frame at most max_frame x size on its longer side is used as it is: it is a crop like
  /// the training data (a larger one is a camera frame: VGA and up). Deciding by the frame
  /// alone keeps crop results independent of how well a coarse pass segments.
  double max_frame = 1.5;
};

/// One candidate place of the object.
struct ObjectRegion {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< estimated object centre, camera frame
  double u = 0, v = 0;                               ///< its pixel
  double projected_diameter = 0;                     ///< f x diameter / centre depth, pixels
  int support = 0;                                   ///< object seeds in the region
  /// Where the object's pixels are, when known (pixel edges; empty: anywhere in the window).
  /// A region from the geometry (surface_regions.h) has its cluster's box.
  cv::Rect2d box;
};

struct ObjectRegionConfig {
  /// Seeds within this x diameter of a region's densest seed belong to it.
  double radius = 0.5;
  /// The centre lies this x diameter behind the mean of its (visible-surface) seeds.
  double centre_depth_offset = 0.2;
  /// Regions with fewer object seeds are dropped.
  int min_support = 3;
  int max_regions = 3;
};

/// The region of an object whose visible surface has `surface_mean` (camera frame): its centre
/// centre_depth_offset x diameter behind it along the line of sight, that centre's pixel and
/// projected diameter.
ObjectRegion regionBehindSurface(const Eigen::Vector3d& surface_mean, const CameraIntrinsics& camera,
                                 double diameter, const ObjectRegionConfig& config = {});

/// Candidate regions from the coarse pass's object seeds (camera frame), best first: the
/// seed (of at most ~256, taken at a fixed stride) with the most object seeds within
/// `radius` x diameter, its neighbours' mean as the
/// region, those within one diameter removed, again. Deterministic; empty when no region has
/// min_support seeds. Throws InvalidInput on a non-positive diameter or an invalid camera.
///
///   auto regions = findObjectRegions(object_xyz, frame.camera, embedding.diameter);
///   if (!regions.empty()) zoom on regions[0].u, regions[0].v
std::vector<ObjectRegion> findObjectRegions(const std::vector<Eigen::Vector3f>& object_points,
                                            const CameraIntrinsics& camera, double diameter,
                                            const ObjectRegionConfig& config = {});

/// The region of a given box (a detector's, LineMOD's ROI) in a depth image (CV_32FC1 metres):
/// its centre pixel, the depth the median valid depth of the box's central half (plus
/// centre_depth_offset x diameter). Throws InvalidInput when the box is empty, not inside the
/// frame, or holds no depth.
ObjectRegion regionOfBox(const cv::Rect& box, const cv::Mat& depth, const CameraIntrinsics& camera, double diameter,
                         const ObjectRegionConfig& config = {});

/// The region of an object whose centre (camera frame) is known, as from an annotated pose:
/// that centre, its pixel and its projected diameter (the mean focal length x diameter /
/// depth). Throws InvalidInput when the centre is not in front of the camera.
///
///   const ObjectRegion r = regionOfCentre(view.object_to_camera * centre_keypoint, camera, diameter);
///   const ZoomedFrame z = zoomFrame(frame, r.u, r.v, zoomWindow(r, scale), scale.size);
ObjectRegion regionOfCentre(const Eigen::Vector3d& centre, const CameraIntrinsics& camera, double diameter);

/// What a look's regions are ranked by (GamlPoseEstimationConfig::region_support_weight): the
/// dense-search score of the region's answer plus `support_weight` x the region's support over
/// the largest support among the look's regions. Throws InvalidInput when `most_support` is
/// below `support` or below 1.
///
///   // a region of 100 seeds scoring 0.50 outranks one of 40 scoring 0.55 at weight 0.1
///   regionRank(0.50, 100, 100, 0.1) > regionRank(0.55, 40, 100, 0.1)  // 0.60 > 0.59
double regionRank(double score, int support, int most_support, double support_weight);

/// The window (source pixels, square side) that shows `region` at the training scale.
double zoomWindow(const ObjectRegion& region, const ViewScaleConfig& scale);

/// Whether a frame of `width` x `height` is used as it is (see ViewScaleConfig::max_frame).
bool atTrainingScale(int width, int height, const ViewScaleConfig& scale);

}  // namespace pcl_gaml
