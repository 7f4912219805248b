#pragma once
/// \file ceres_pose_refinement.h
/// Robust Ceres refinement of a pose on quaternion + translation: keypoints, then dense.
#include <memory>
#include <vector>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_gaml/pose.h"

namespace pcl_gaml {
namespace registration {

enum class RobustLoss { None, Huber, Cauchy };
enum class DenseResidual { PointToPoint, PointToPlane };

/// Settings of the refinement. Scales are fractions of the object diameter so one
/// configuration serves a 5 cm ape and a 40 cm airplane.
struct PoseRefinementConfig {
  RobustLoss loss = RobustLoss::Huber;
  /// Keypoint residuals above 5% of the diameter (a wrong mode, not vote noise) grow
  /// linearly instead of quadratically.
  double relative_keypoint_loss_scale = 0.05;
  /// Ceres iterations per solve.
  int max_solver_iterations = 50;
  /// Dense stage runs when true and both model points and a scene are set.
  bool dense = true;
  /// Max correspondence re-computations (each followed by one solve). Point-to-point
  /// ICP converges linearly: from 5 deg / 1 cm it needed ~29 rounds (bench_registration).
  int dense_outer_iterations = 30;
  /// Model points whose nearest scene point is farther than this x diameter are ignored.
  double relative_max_correspondence_distance = 0.1;
  /// Dense robust loss scale x diameter (2% ~ 2-4 mm: depth noise of a Kinect-class sensor).
  double relative_dense_loss_scale = 0.02;
  /// PointToPlane needs scene normals (setScene). On noisy (2 mm) curved scenes with
  /// PCA normals it drifted tangentially in bench_registration, hence not the default.
  DenseResidual dense_residual = DenseResidual::PointToPoint;
  /// Scene points within this x diameter of the posed model count as inliers.
  double relative_inlier_distance = 0.03;
  /// ... or within this x the mean model-point spacing, if larger (sparse model samples).
  double model_spacing_factor = 2.0;
  /// The dense loop stops once a solve moves the pose by less than this (rad and metres).
  double dense_convergence = 1e-6;
};

/// What one stage did. Dense costs are measured on that stage's own correspondences.
struct StageSummary {
  bool ran = false;
  int iterations = 0;        ///< Ceres iterations summed over the stage's solves
  int rounds = 0;            ///< solves run (dense: correspondence re-computations)
  double initial_cost = 0.0; ///< Ceres cost at the stage's first evaluation
  double final_cost = 0.0;   ///< Ceres cost after the stage's last solve
  bool converged = false;    ///< Ceres (keypoints) / outer loop (dense) converged
  double time_ms = 0.0;
};

/// Output of CeresPoseRefinement::refine().
struct RefinementResult {
  Pose pose;
  StageSummary keypoints;
  StageSummary dense;
  /// Fraction of scene points within the inlier distance of the posed model points (scene
  /// side, so a partial view of the right pose still scores ~1); 1 without dense.
  double dense_inlier_ratio = 1.0;
};

/// Refines an object->camera pose: (a) support-weighted keypoint point-to-point residuals
/// under a robust loss, then (b) optionally ICP-like dense residuals of model points against
/// the segmented scene, nearest neighbours recomputed (kd-tree on the scene) each outer
/// iteration. Rotation is an Eigen quaternion on ceres::EigenQuaternionManifold.
///
///   CeresPoseRefinement r; r.setDiameter(d); r.setKeypoints(canon, voted, supports);
///   RefinementResult out = r.refine(svd_pose);
class CeresPoseRefinement {
 public:
  using Ptr = std::shared_ptr<CeresPoseRefinement>;
  using Cloud = pcl::PointCloud<pcl::PointXYZ>;
  using Normals = pcl::PointCloud<pcl::Normal>;

  void setConfig(const PoseRefinementConfig& config) { config_ = config; }
  const PoseRefinementConfig& config() const { return config_; }
  /// Object diameter (metres): every relative scale is multiplied by it.
  void setDiameter(double diameter) { diameter_ = diameter; }
  /// Canonical keypoints (object coords), their voted positions (camera coords) and
  /// non-negative weights (e.g. vote supports). Zero weights drop the keypoint.
  void setKeypoints(std::vector<Eigen::Vector3d> canonical, std::vector<Eigen::Vector3d> voted,
                    std::vector<double> weights);
  /// Model points in object coordinates (e.g. sampleSurface of the mesh).
  void setModelPoints(std::vector<Eigen::Vector3f> model_points) {
    model_points_ = std::move(model_points);
  }
  /// Segmented scene points (camera coords); normals are needed for PointToPlane only.
  /// Builds the scene kd-tree once.
  void setScene(Cloud::ConstPtr scene, Normals::ConstPtr normals = nullptr);

  /// Runs the enabled stages from `initial`. Throws InvalidInput on a non-positive
  /// diameter, mismatched keypoint sizes, NaN input, or PointToPlane without normals.
  RefinementResult refine(const Pose& initial) const;

 private:
  StageSummary refineKeypoints(double* q, double* t) const;
  StageSummary refineDense(double* q, double* t) const;
  double sceneInlierRatio(const Pose& pose) const;

  PoseRefinementConfig config_;
  double diameter_ = 0.0;
  std::vector<Eigen::Vector3d> canonical_, voted_;
  std::vector<double> weights_;
  std::vector<Eigen::Vector3f> model_points_;
  Cloud::ConstPtr scene_;
  Normals::ConstPtr normals_;
  std::shared_ptr<pcl::KdTreeFLANN<pcl::PointXYZ>> scene_tree_;
};

}  // namespace registration
}  // namespace pcl_gaml
