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
  /// At most this many votes are shifted to a mode, evenly strided over the input (every
  /// kernel sum still runs over all the votes, and the inliers are counted among all); 0:
  /// every vote. Starting from every vote costs O(n^2) kernel terms per iteration; the mode is
  /// the same fixed point from any start in its basin, found to the tolerance. On the
  /// validation sets (session 21: PBR, occlusion and VGA val, 864 targets) 32 gave every
  /// pose as every vote did, to the last digit written, for a fifth of the time per run at 200
  /// votes (bench_registration BM_VoteClustering/200/0 against /200/32: 10.4 -> 2.3 ms).
  int max_starts = 32;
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
  /// How many shifted votes (starts) converged before max_iterations.
  int converged = 0;
  /// Shift iterations summed over all votes (a cost diagnostic).
  long iterations = 0;
};

/// Each of up to max_starts votes (every vote with 0) is shifted to the Gaussian-weighted
/// mean of its neighbours among all the votes (kd-tree radius search, never an O(N^2) scan)
/// until it converges; the mode is the converged start with the most converged starts within
/// one bandwidth, and its inliers are the votes within one bandwidth of it.
///
///   GaussianMeanShift ms; ms.setConfig(cfg); ms.setInput(votes); auto r = ms.compute();
class GaussianMeanShift {
 public:
  using Ptr = std::shared_ptr<GaussianMeanShift>;

  /// Replaces the settings; throws InvalidInput on a non-positive bandwidth or a negative
  /// max_starts.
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
