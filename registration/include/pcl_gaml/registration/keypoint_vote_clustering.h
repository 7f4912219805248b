#pragma once
/// \file keypoint_vote_clustering.h
/// MeanShift over the votes of each of the 9 keypoints, FFB6D style (centre first).
#include <array>
#include <memory>
#include <vector>

#include "pcl_gaml/registration/gaussian_mean_shift.h"
#include "pcl_gaml/registration/keypoint_votes.h"

namespace pcl_gaml {
namespace registration {

/// Settings of the voting stage.
struct VoteClusteringConfig {
  /// Kernel bandwidth in metres; <= 0 means relative_bandwidth x diameter, clamped.
  double bandwidth = 0.0;
  /// 0.2 x diameter is GAML's setting (0.08 m on ShapeNet objects scaled to ~0.4 m);
  /// FFB6D's 0.04 m on LineMOD (diameters 0.1-0.3 m) is 0.13-0.4 x diameter.
  double relative_bandwidth = 0.2;
  /// Clamp of the relative bandwidth (metres): below 5 mm depth noise alone splits
  /// the modes; above 8 cm (GAML's largest) outliers start to merge into the mode.
  double min_bandwidth = 0.005;
  double max_bandwidth = 0.08;
  /// MeanShift kernel support, tolerance and iteration cap (bandwidth is overwritten).
  MeanShiftConfig mean_shift;
  /// FFB6D: cluster the centre votes first and keep only points whose centre vote lies
  /// within one bandwidth of the centre mode; the other keypoints use those points only.
  bool filter_by_center = true;
};

/// One voted keypoint.
struct KeypointCluster {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  ///< mode (camera coords, metres)
  int votes = 0;               ///< votes clustered (after the centre filter)
  int inliers = 0;             ///< votes within one bandwidth of the mode
  double support = 0.0;        ///< inliers / votes, in [0, 1]
  double spread = 0.0;         ///< RMS distance of the inliers to the mode (metres)
};

/// Output of KeypointVoteClustering::compute().
struct VoteClusteringResult {
  std::array<KeypointCluster, kNumKeypoints> keypoints{};
  /// Point indices that voted for the non-centre keypoints (all when the filter is off).
  std::vector<int> kept_points;
  double bandwidth = 0.0;  ///< the bandwidth actually used (metres)
};

/// Clusters per-point keypoint votes into 9 keypoint positions.
///
///   KeypointVoteClustering c; c.setDiameter(0.15); c.setVotes(votes);
///   VoteClusteringResult r = c.compute();
class KeypointVoteClustering {
 public:
  using Ptr = std::shared_ptr<KeypointVoteClustering>;

  void setConfig(const VoteClusteringConfig& config) { config_ = config; }
  const VoteClusteringConfig& config() const { return config_; }
  /// Object diameter (metres), used for the relative bandwidth.
  void setDiameter(double diameter) { diameter_ = diameter; }
  void setVotes(const KeypointVotes& votes) { votes_ = votes; }

  /// The bandwidth compute() will use; throws InvalidInput when it is relative and the
  /// diameter is not a positive number.
  double bandwidth() const;

  /// Runs the clustering; throws InvalidInput on empty/NaN/mis-shaped votes.
  VoteClusteringResult compute() const;

 private:
  VoteClusteringConfig config_;
  double diameter_ = 0.0;
  KeypointVotes votes_;
};

}  // namespace registration
}  // namespace pcl_gaml
