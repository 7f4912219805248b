#pragma once
/// \file weighted_rigid_fit.h
/// Weighted Kabsch/Umeyama (no scale) with the reflection fix and a rank check.
#include <vector>

#include <Eigen/Core>

#include "pcl_gaml/pose.h"

namespace pcl_gaml {
namespace registration {

/// Result of fitWeightedRigid().
struct RigidFit {
  Pose pose;                 ///< maps source onto target: target ~ R source + t
  double rms = 0.0;          ///< weighted RMS residual (metres)
  /// Singular values of the weighted cross-covariance, descending; sigma[1] / sigma[0]
  /// tells how far the configuration is from collinear.
  Eigen::Vector3d singular_values = Eigen::Vector3d::Zero();
};

/// Least-squares rigid transform minimising sum_i w_i ||R src_i + t - tgt_i||^2
/// (SVD of the weighted cross-covariance, det fixed to +1 so a reflection is never
/// returned). Points with weight 0 are ignored.
///
/// Throws InvalidInput when sizes differ, a weight is negative or non-finite, a point is
/// NaN, fewer than 3 points have positive weight, or either point set (or their
/// covariance) is collinear/coincident: sigma[1] <= rank_tolerance x sigma[0].
///
///   RigidFit fit = fitWeightedRigid(canonical, voted, supports);
RigidFit fitWeightedRigid(const std::vector<Eigen::Vector3d>& src,
                          const std::vector<Eigen::Vector3d>& tgt,
                          const std::vector<double>& weights, double rank_tolerance = 1e-6);

}  // namespace registration
}  // namespace pcl_gaml
