#pragma once
/// \file metrics.h
/// Pose metrics: ADD, ADD-S (kd-tree), the symmetry-aware ADD and BOP's MSSD, L1 offset
/// error and the AUC of accuracy curves.
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pcl_gaml/pose.h"
#include "pcl_gaml/symmetry.h"

namespace pcl_gaml::eval {

/// Threshold range of the AUC in PoseCNN / PVN3D / FFB6D: 0 to 0.1 m.
constexpr double kAucMaxThreshold = 0.1;

/// ADD: mean over model points x of ||(R_est x + t_est) - (R_gt x + t_gt)|| (metres).
/// Throws InvalidInput on an empty model.
///
///   double e = add(model_points, estimate, ground_truth);
double add(const std::vector<Eigen::Vector3f>& model_points, const Pose& pose_est,
           const Pose& pose_gt);

/// ADD-S with a kd-tree built once per model: mean over x of
/// min over y ||(R_gt x + t_gt) - (R_est y + t_est)||.
/// The tree holds the model points in object coordinates; each query point is mapped by
/// pose_est^-1 * pose_gt instead of re-posing the tree, which is exact because the
/// distance is invariant under the rigid transform pose_est^-1.
///
///   AddsEvaluator adds(model_points);   // once per object
///   double e = adds.compute(estimate, ground_truth);
class AddsEvaluator {
 public:
  using Ptr = std::shared_ptr<AddsEvaluator>;

  /// Builds the kd-tree. Throws InvalidInput on an empty model or non-finite point.
  explicit AddsEvaluator(const std::vector<Eigen::Vector3f>& model_points);
  ~AddsEvaluator();
  AddsEvaluator(AddsEvaluator&&) noexcept;
  AddsEvaluator& operator=(AddsEvaluator&&) noexcept;

  /// ADD-S of one estimate (metres).
  double compute(const Pose& pose_est, const Pose& pose_gt) const;
  /// ADD of one estimate over the same points (metres).
  double computeAdd(const Pose& pose_est, const Pose& pose_gt) const;
  std::size_t size() const;
  /// The model points it was built on.
  const std::vector<Eigen::Vector3f>& points() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-off ADD-S (builds a tree; use AddsEvaluator for many poses of one model).
double adds(const std::vector<Eigen::Vector3f>& model_points, const Pose& pose_est,
            const Pose& pose_gt);

/// The finite set of symmetries BOP's toolkit scores with (misc.get_symmetry_transformations):
/// the identity first, then the discrete ones, every continuous one sampled at
/// ceil(pi / max_step) angles, so that no surface point moves more than about max_step x
/// diameter between samples (BOP's max_sym_disc_step, 0.01: 315 steps).
///
///   const auto syms = eval::symmetryTransforms(model.symmetry);   // once per object
///   double e = eval::mssd(points, estimate, ground_truth, syms);
std::vector<Eigen::Isometry3d> symmetryTransforms(const ObjectSymmetry& symmetry, double max_step = 0.01);

/// MSSD (BOP 2019, Hodan et al. 2020): min over symmetries S of the max over model points x
/// of ||P_est x - P_gt S x|| (metres). The identity is always among the S, whether or not
/// `symmetries` holds it; symmetries are transforms of object coordinates (metres). With no
/// symmetry it is the largest point error. Throws InvalidInput on an empty model.
double mssd(const std::vector<Eigen::Vector3f>& model_points, const Pose& pose_est, const Pose& pose_gt,
            const std::vector<Eigen::Isometry3d>& symmetries);

/// ADD up to symmetry: min over S (the identity included) of ADD(P_est, P_gt S), the mean
/// error against the nearest symmetric equivalent of the ground truth. Unlike ADD-S it does
/// not let every point pick its own nearest neighbour, so a wrong pose of a symmetric object
/// is not forgiven. Throws InvalidInput on an empty model.
double addSymmetric(const std::vector<Eigen::Vector3f>& model_points, const Pose& pose_est, const Pose& pose_gt,
                    const std::vector<Eigen::Isometry3d>& symmetries);

/// L1 offset error (metres), as the offset loss of PVN3D/FFB6D/GAML: the matrices hold one
/// row per point and 3 columns per keypoint; the result is the mean over (point, keypoint)
/// of |dx| + |dy| + |dz|. Rows whose `row_mask` entry is 0 are skipped (pass the object
/// labels to score object points only); an empty mask keeps every row. Returns 0 when no
/// row is kept. Throws InvalidInput on mismatched shapes or a column count not divisible by 3.
double l1OffsetError(const Eigen::Ref<const Eigen::MatrixXf>& pred,
                     const Eigen::Ref<const Eigen::MatrixXf>& gt,
                     const std::vector<std::uint8_t>& row_mask = {});

/// Area under accuracy(threshold) = fraction of errors < threshold, for threshold in
/// [0, max_threshold], divided by max_threshold (so in [0, 1]). Computed in closed form,
/// mean over errors of max(0, 1 - e / max_threshold), which is the exact area that
/// PoseCNN's VOCap approximates with discrete steps. Infinite / NaN errors (pose not found)
/// count as 0. Empty input -> 0. Throws InvalidInput when max_threshold <= 0.
///
///   double auc = accuracyAuc(adds_errors);   // up to 0.1 m
double accuracyAuc(const std::vector<double>& errors, double max_threshold = kAucMaxThreshold);

}  // namespace pcl_gaml::eval
