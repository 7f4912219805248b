#pragma once
/// \file keypoint_pose_estimator.h
/// Votes -> 9 keypoints (MeanShift) -> pose (weighted SVD) -> refined pose (Ceres).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pcl_gaml/object_model.h"
#include "pcl_gaml/pose.h"
#include "pcl_gaml/registration/ceres_pose_refinement.h"
#include "pcl_gaml/registration/dense_pose_search.h"
#include "pcl_gaml/registration/keypoint_vote_clustering.h"
#include "pcl_gaml/registration/keypoint_votes.h"

namespace pcl_gaml {
namespace registration {

/// Settings of the whole pose stage, including when to answer "not found".
struct KeypointPoseEstimatorConfig {
  VoteClusteringConfig clustering;
  PoseRefinementConfig refinement;
  /// Run the Ceres refinement after the SVD fit (the SVD pose is always reported too).
  bool refine = true;
  /// Then a multi-start ICP search of the model against the scene (DensePoseSearch), when
  /// model points and a scene are set. It fixes rotations the keypoints got wrong.
  bool dense_search = true;
  DensePoseSearchConfig search;
  /// Fewer voting points than this (before or after the centre filter): not found.
  int min_points = 20;
  /// Centre-vote support fraction below this: the votes do not agree on an object.
  double min_center_support = 0.2;
  /// Mean keypoint spread above this x bandwidth: votes too diffuse to trust. A vote
  /// cloud uniform over the inlier ball has spread ~0.77 bandwidth; a real mode is tighter.
  double max_relative_spread = 0.6;
};

/// Answer of KeypointPoseEstimator::estimate(). "Not found" is an answer, not an error:
/// found == false and `reason` says which threshold failed; pose is then meaningless.
struct KeypointPoseResult {
  bool found = false;
  std::string reason;
  Pose pose;          ///< final pose (refined when enabled), object -> camera
  Pose svd_pose;      ///< weighted SVD fit on the voted keypoints
  double svd_rms = 0.0;
  /// mean keypoint support fraction x dense inlier ratio (1 without dense), in [0, 1].
  double confidence = 0.0;
  VoteClusteringResult clustering;
  RefinementResult refinement;
  DensePoseSearchResult search;  ///< search.starts == 0 when the search did not run
};

/// Ties the stages together.
///
///   KeypointPoseEstimator est; est.setCanonicalKeypoints(model.keypoints);
///   est.setDiameter(model.diameter); est.setVotes(votes);
///   KeypointPoseResult r = est.estimate();  if (r.found) use(r.pose);
class KeypointPoseEstimator {
 public:
  using Ptr = std::shared_ptr<KeypointPoseEstimator>;

  void setConfig(const KeypointPoseEstimatorConfig& config) { config_ = config; }
  const KeypointPoseEstimatorConfig& config() const { return config_; }
  /// The 9 keypoints in object coordinates (ObjectModel::keypoints).
  void setCanonicalKeypoints(const Keypoints& keypoints) { canonical_ = keypoints; }
  void setDiameter(double diameter) { diameter_ = diameter; }
  void setVotes(const KeypointVotes& votes) { votes_ = votes; }
  /// The votes' clusters from an earlier estimate() on the same votes, diameter and
  /// clustering config (its KeypointPoseResult::clustering): estimate() takes them instead of
  /// clustering again, and gives what it gave then: for a second search on the same votes (a
  /// quick search of a candidate region, then the full search of the same region). The caller vouches that they belong to these votes.
  ///
  ///   KeypointPoseResult quick = est.estimate();       // clusters the votes
  ///   est.setConfig(full_config);                       // a wider search, same clustering
  ///   est.setClustering(quick.clustering);
  ///   KeypointPoseResult full = est.estimate();        // clusters nothing
  void setClustering(const VoteClusteringResult& clustering) { clustering_ = clustering; }
  void clearClustering() { clustering_.reset(); }
  /// Optional dense refinement input: model points (object coords) and segmented scene.
  void setModelPoints(std::vector<Eigen::Vector3f> points) { model_points_ = std::move(points); }
  void setScene(CeresPoseRefinement::Cloud::ConstPtr scene,
                CeresPoseRefinement::Normals::ConstPtr normals = nullptr) {
    scene_ = scene;
    normals_ = normals;
  }
  /// The dense search's optional evidence (DensePoseSearch::setColours, setDepthImage,
  /// setSymmetries) is set here; model points, scene, centre, diameter and config are the
  /// estimator's.
  ///
  ///   est.denseSearch().setDepthImage(frame.camera, depth);
  ///   est.denseSearch().setSymmetries(object.symmetry.expand(36));
  DensePoseSearch& denseSearch() { return search_; }

  /// Runs the stage. Throws InvalidInput on empty/NaN votes, a non-positive diameter,
  /// or degenerate keypoints (collapsed or collinear votes, collinear canonical set).
  KeypointPoseResult estimate() const;

 private:
  KeypointPoseEstimatorConfig config_;
  Keypoints canonical_{};
  double diameter_ = 0.0;
  KeypointVotes votes_;
  std::optional<VoteClusteringResult> clustering_;
  std::vector<Eigen::Vector3f> model_points_;
  CeresPoseRefinement::Cloud::ConstPtr scene_;
  CeresPoseRefinement::Normals::ConstPtr normals_;
  DensePoseSearch search_;
};

}  // namespace registration
}  // namespace pcl_gaml
