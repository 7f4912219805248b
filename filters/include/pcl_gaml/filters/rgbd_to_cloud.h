#pragma once
/// \file rgbd_to_cloud.h
/// RGB-D frame -> organized pcl::PointXYZRGBNormal cloud (xyz, colour and normals).
#include <memory>

#include <opencv2/core.hpp>
#include <pcl/common/point_tests.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_gaml/rgbd_frame.h"

namespace pcl_gaml::filters {

/// The point type of every seed cloud in pcl_gaml (camera coordinates, metres).
using SeedPoint = pcl::PointXYZRGBNormal;
using SeedCloud = pcl::PointCloud<SeedPoint>;

/// Index of pixel (u = column, v = row) in an organized cloud of the given width.
inline int pixelToIndex(int u, int v, int width) { return v * width + u; }
/// Pixel (x = column u, y = row v) of point `index` in an organized cloud of that width.
inline cv::Point indexToPixel(int index, int width) { return {index % width, index / width}; }

/// Back-projects an RGB-D frame into an organized cloud (width x height of the frame).
///
/// Pixels with no depth, outside the depth range or outside the mask get NaN xyz and
/// NaN normals (is_dense = false), so that point index == pixel index everywhere.
/// Normals come from pcl::IntegralImageNormalEstimation and face the camera
/// (n . p <= 0). Valid points whose normal PCL cannot estimate (image border, depth
/// discontinuities) get the viewing direction -p/|p| when `fill_missing_normals`, so that
/// every finite point has a finite normal. `curvature` is what PCL gives: surface
/// variation for kCovarianceMatrix, NaN for the gradient methods.
///
///   RgbdToCloud to_cloud;
///   to_cloud.setInputFrame(frame);
///   SeedCloud cloud;
///   to_cloud.compute(cloud);
class RgbdToCloud {
 public:
  using Ptr = std::shared_ptr<RgbdToCloud>;
  using ConstPtr = std::shared_ptr<const RgbdToCloud>;

  /// How the normals are estimated (mirrors pcl::IntegralImageNormalEstimation's methods).
  enum class NormalMethod { kAverage3DGradient, kCovarianceMatrix, kAverageDepthChange };

  struct Config {
    /// Pixels with depth outside [min_depth, max_depth] metres are dropped.
    float min_depth = 0.0f;
    float max_depth = 100.0f;
    /// AVERAGE_3D_GRADIENT: exact on planes, worst 0.37 deg (mean 0.1 deg) on a rendered
    /// sphere at 240x240 with smoothing 5. COVARIANCE_MATRIX is not the default: PCL sums
    /// it in float integral images and we measured up to 1.1 deg (240x240) and 3.5 deg
    /// (640x480) of error on a plane at 0.8 m.
    NormalMethod normal_method = NormalMethod::kAverage3DGradient;
    /// Half-size (pixels) of the integral-image smoothing window.
    float normal_smoothing_size = 5.0f;
    /// Neighbours whose depth differs by more than this factor x depth are not smoothed
    /// across (keeps normals from blending object and background).
    float max_depth_change_factor = 0.02f;
    /// Grow the smoothing window with depth, as the sensor noise grows.
    bool depth_dependent_smoothing = false;
    /// Give valid points without an estimated normal the viewing direction (see above).
    bool fill_missing_normals = true;
    /// false: compute() gives points and colours only (NaN normals), for a pipeline that
    /// needs normals at a few points: normalsAt() then gives them there.
    bool estimate_normals = true;
    /// normalsAt() sums each point's window of neighbour differences directly instead of
    /// through PCL's whole-frame integral images (for the default gradient method at a
    /// constant smoothing size; otherwise PCL's way): which points get a normal, and over
    /// which window, are PCL's exactly, and a component can differ from PCL's in its last
    /// bit where the integral images' rounding moved it (none of 517 746 components in the
    /// tests' frames did). bench_filters' BM_CloudThenNormalsAtSeeds (the cloud, 1024 seeds
    /// and their normals): 0.81 against 1.63 ms at 240x240, 2.45 against 10.5 at 640x480
    /// (session 33). compute() always uses PCL.
    bool local_normals_at_points = false;
  };

  RgbdToCloud() = default;
  explicit RgbdToCloud(const Config& config) : config_(config) {}

  void setConfig(const Config& config) { config_ = config; }
  const Config& getConfig() const { return config_; }

  /// The frame to convert (not copied: it must outlive compute()); validated in compute().
  void setInputFrame(const RgbdFrame& frame) { frame_ = &frame; }
  /// Optional CV_8UC1 mask of the frame's size; zero pixels are dropped. Empty = no mask.
  void setMask(const cv::Mat& mask) { mask_ = mask; }
  /// Keeps pixels with depth in [min_depth, max_depth] metres.
  void setDepthRange(float min_depth, float max_depth) {
    config_.min_depth = min_depth;
    config_.max_depth = max_depth;
  }

  /// Fills `out` (resized to the frame). Throws InvalidInput when no frame was set, the
  /// frame is invalid (RgbdFrame::validate), the mask has the wrong size/type or the depth
  /// range is empty. Not const: the normal estimator and its integral images are kept
  /// between calls, which halves the cost per frame at 640x480.
  void compute(SeedCloud& out);

  /// The normals of points `indices` of a cloud compute() made from a frame of this config
  /// (with or without its normals), in that order: the values compute() with its normals
  /// gives those points, bit for bit (curvature included; NaN where the point is not
  /// finite; with `local_normals_at_points`, to the last bit, see there), at a fraction of
  /// the cost: bench_filters' BM_CloudThenNormalsAtSeeds (the cloud
  /// without normals, 1024 seeds and their normals) 1.65 ms on a 240x240 frame and 10.8 on a
  /// 640x480 one, against BM_RgbdToCloud's 4.85 and 33.2 (session 28). PCL's integral images,
  /// depth-change and distance maps still cover the whole frame, so the cost grows with the
  /// frame, not with the points. Throws InvalidInput on an index outside the cloud or a
  /// cloud that is not organized.
  ///
  ///   config.estimate_normals = false;
  ///   RgbdToCloud to_cloud(config);
  ///   to_cloud.setInputFrame(frame);
  ///   to_cloud.compute(cloud);
  ///   pcl::PointCloud<pcl::Normal> at_seeds = to_cloud.normalsAt(cloud, seeds);
  pcl::PointCloud<pcl::Normal> normalsAt(const SeedCloud& cloud, const pcl::Indices& indices);

 private:
  struct NormalCache;

  void backProject(SeedCloud& out) const;
  void estimateNormals(SeedCloud& cloud);

  Config config_;
  std::shared_ptr<NormalCache> cache_;
  const RgbdFrame* frame_ = nullptr;
  cv::Mat mask_;
};

/// Number of points with finite xyz in a cloud.
int countFinitePoints(const SeedCloud& cloud);

}  // namespace pcl_gaml::filters
