#pragma once
/// \file gaussian_mean_shift.h
/// Gaussian-kernel MeanShift over one keypoint's votes, returning the densest mode.
#include <memory>
#include <vector>

#include <Eigen/Core>

namespace pcl_gaml {
namespace registration {

/// Settings of one MeanShift run. Defaults follow FFB6D's voting.
struct MeanShiftConfig {
  /// Gaussian kernel sigma and the inlier radius around the mode (metres). Must be > 0.
  double bandwidth = 0.02;
  /// Kernel support radius in bandwidths: farther votes weigh < exp(-4.5) ~ 1%, so
  /// they are skipped (the kd-tree query radius).
  double support_radius = 3.0;
  /// A shifted vote has converged once a step is shorter than bandwidth x tolerance.
  double tolerance = 1e-3;
  /// Iteration cap per vote; votes that hit it are not candidates for the mode.
  int max_iterations = 300;
};

/// Outcome of one MeanShift run.
struct MeanShiftResult {
  Eigen::Vector3f mode = Eigen::Vector3f::Zero();
  /// Indices of the input votes within one bandwidth of the mode.
  std::vector<int> inliers;
  /// inliers.size() / number of votes.
  double inlier_fraction = 0.0;
  /// RMS distance (metres) of the inlier votes to the mode.
  double spread = 0.0;
  /// How many shifted votes converged before max_iterations.
  int converged = 0;
  /// Shift iterations summed over all votes (a cost diagnostic).
  long iterations = 0;
};

/// Every vote is shifted to the Gaussian-weighted mean of its neighbours (kd-tree radius
/// search, never an O(N^2) scan) until it converges; the mode is the converged vote with
/// the most converged neighbours within one bandwidth.
///
///   GaussianMeanShift ms; ms.setConfig(cfg); ms.setInput(votes); auto r = ms.compute();
class GaussianMeanShift {
 public:
  using Ptr = std::shared_ptr<GaussianMeanShift>;

  /// Replaces the settings; throws InvalidInput on a non-positive bandwidth.
  void setConfig(const MeanShiftConfig& config);
  const MeanShiftConfig& config() const { return config_; }
  /// The votes to cluster (metres). Must be non-empty and finite at compute().
  void setInput(std::vector<Eigen::Vector3f> votes) { votes_ = std::move(votes); }

  /// Runs MeanShift; throws InvalidInput on empty or non-finite votes.
  MeanShiftResult compute() const;

 private:
  MeanShiftConfig config_;
  std::vector<Eigen::Vector3f> votes_;
};

}  // namespace registration
}  // namespace pcl_gaml
