#pragma once
/// \file pose_tracker.h
/// Tracking a registered object through a sequence of frames: after a full estimate, each
/// frame starts from the last pose (and from it moved by the last frame's motion) with a
/// local search only: the frame's depth pixels near the posed model, robust ICP, the dense
/// search's score. No network, no rotation starts. When that score says the object is lost,
/// the frame gets a full estimate (GamlPoseEstimation::estimate) and tracking resumes from it.
#include <limits>
#include <memory>

#include "pcl_gaml/pipeline/gaml_pose_estimation.h"

namespace pcl_gaml {

class ColourPalette;

/// Scales are fractions of the object diameter.
struct PoseTrackerConfig {
  /// A tracked pose counts as lost when its score (DensePoseScore::value: inliers minus
  /// free-space violations, colour mismatches and see-through points; no keypoint term) is
  /// below `lost_below`, or more than `lost_drop` below the reference: the local search's
  /// score of the last full estimate's pose on its own frame. Objects differ in what a right
  /// pose scores (thin parts, unseen colours), so the reference says what this one can.
  double lost_below = 0.3;
  double lost_drop = 0.15;
  /// The frame's pixels looked at: the model's projection at the start poses, grown on each
  /// side by this x its size.
  double relative_window_margin = 0.25;
  /// At most about this many pixels of that window are back-projected (an even stride).
  int max_window_points = 3000;
  /// First selection: pixels within this of the predicted model surface; ICP on them; then
  /// those within `relative_final_gate` of the refined pose, ICP again and the score.
  double relative_gate = 0.15;
  double relative_final_gate = 0.05;
  /// ICP rounds of each refinement, and the scene points it uses at most.
  int icp_iterations = 15;
  int max_scene_points = 256;
  /// Fewer selected points than this: lost.
  int min_points = 20;
  /// Also start from the last pose moved by the motion between the two last frames.
  bool constant_velocity = true;
};

/// One frame's answer.
struct TrackResult {
  bool found = false;
  bool tracked = false;   ///< true: the local search; false: a full estimate (first frame, or lost)
  Pose pose;              ///< object -> camera
  double score = 0.0;     ///< the local search's score, or the full estimate's dense-search score
  double ms = 0.0;        ///< this frame, full estimate included
  /// The local search's score on a frame that then got a full estimate (NaN: none tried).
  double lost_score = std::numeric_limits<double>::quiet_NaN();
  int scene_points = 0;   ///< selected depth pixels of the local search (0 after a full estimate)
  /// The track looked lost, the frame got a full estimate, and the local score still
  /// preferred the tracked pose: it is the answer (tracked stays true, `estimate` is set).
  bool kept_over_estimate = false;
  GamlPoseResult estimate;  ///< the full estimate's result (when !tracked or kept_over_estimate)
};

/// Usage:
///
///   auto estimator = std::make_shared<GamlPoseEstimation>(model);
///   estimator->setObjectEmbedding("mug.emb");
///   PoseTracker tracker(estimator);
///   for (const RgbdFrame& frame : sequence) {
///     TrackResult r = tracker.track(frame);
///     if (r.found) use(r.pose);
///   }
class PoseTracker {
 public:
  using Ptr = std::shared_ptr<PoseTracker>;
  /// `estimator` must have its object registered with an object model (the dense stage);
  /// track() throws InvalidInput otherwise.
  explicit PoseTracker(GamlPoseEstimation::Ptr estimator, const PoseTrackerConfig& config = {});
  void setConfig(const PoseTrackerConfig& config) { config_ = config; }
  const PoseTrackerConfig& config() const { return config_; }
  /// The next frame of the sequence (throws InvalidInput on a bad frame, naming its source).
  TrackResult track(const RgbdFrame& frame);
  /// Forget the last poses: the next frame gets a full estimate.
  void reset() { poses_ = 0; }
  /// The local search alone from `start` (and `previous`'s motion, when given), as track()
  /// runs it: found when its score reaches lost_below (the reference is track()'s).
  TrackResult localSearch(const RgbdFrame& frame, const Pose& start, const Pose* previous = nullptr) const;

 private:
  GamlPoseEstimation::Ptr estimator_;
  PoseTrackerConfig config_;
  /// The colour gate's palette: the estimator's model colours, indexed once (rebuilt when
  /// the estimator's object changes).
  const ColourPalette& palette() const;
  mutable std::shared_ptr<const ColourPalette> palette_;
  mutable std::vector<Eigen::Vector3f> palette_of_;
  int poses_ = 0;   ///< how many of last_, before_ hold a tracked pose (0-2)
  double reference_ = 0.0;
  Pose last_, before_;
};

}  // namespace pcl_gaml
