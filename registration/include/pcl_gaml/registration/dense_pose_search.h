#pragma once
/// \file dense_pose_search.h
/// Multi-start robust ICP of the object model against the segmented scene: the keypoint pose
/// plus rotated copies of it are each refined, and the one that explains the most scene
/// points wins. Keypoint votes get the translation right far more often than the rotation
/// (ADD-S passes where ADD fails), so the search spends its effort on rotation.
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Geometry>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pcl_gaml/camera.h"
#include "pcl_gaml/pose.h"

namespace pcl_gaml {
namespace registration {

/// Which rotations about the object centre are tried besides the start pose. Axes are the
/// principal axes of the model points, so the flips swap the ends of an elongated object.
enum class RotationHypotheses {
  kNone,   ///< refine the start pose only
  kFlips,  ///< + the three 180-degree turns about the principal axes (4 starts)
  kCube,   ///< + all 23 other rotations mapping the principal frame onto itself (24 starts)
};

/// Scales are fractions of the object diameter.
struct DensePoseSearchConfig {
  RotationHypotheses hypotheses = RotationHypotheses::kCube;
  /// Besides `hypotheses` (unless kNone): this many more starts, turned by rotations spread
  /// evenly over all of SO(3) (a super-Fibonacci spiral, deterministic). The turns of the
  /// principal frame only help when the start's rotation is close to one of them. With the
  /// cube turns alone, the ground truth (after the same ICP) outscored the search's answer
  /// in 94 of the 120 PBR validation failures. 0 / 24 / 48 / 96 / 144 (all refined) gave
  /// ADD-0.1d 57.5 / 57.9 / 60.1 / 62.3 / 65.8 % intra there (DESIGN.md).
  int uniform_rotations = 144;
  /// The uniform rotations also at the cluster positions (see relative_cluster_tolerance),
  /// not only at the start's own: each position then costs as much as the first.
  bool uniform_rotations_at_clusters = false;
  /// A rotated start whose inlier ratio (on the ICP's scene points) after
  /// `abandon_check_round` rounds is more than `abandon_margin` below the best start's so
  /// far is abandoned: it halves the cost of 168 starts, within noise of refining them all
  /// (0.2 lost accuracy). 0 turns this off.
  double abandon_margin = 0.35;
  int abandon_check_round = 10;
  /// Stop the starts of the start's own position once the best scores this much (its
  /// turned starts would have to beat it by switch_margin). Infinity: every start runs.
  double accept_score = std::numeric_limits<double>::infinity();
  /// ICP rounds of a full refinement (each: correspondences, Huber weights, weighted SVD).
  int iterations = 30;
  /// ICP correspondences from a voxel grid around the model (ModelPointIndex: a few
  /// candidates per cell, off by at most a cell's diagonal, 1/32 of the model's box) instead
  /// of the kd-tree with FLANN eps `icp_search_eps` (up to 1 + eps x farther than the
  /// nearest). The tree's search was most of the search's cost. Scores use exact search.
  bool fast_correspondences = true;
  double icp_search_eps = 0.5;
  /// Optional coarse pass over the rotated starts: this many rounds on this many scene
  /// points, then only the `refined_starts` best are refined fully (the first start of each
  /// position always is). The default refines all (no coarse pass; abandon_margin stops the
  /// hopeless ones instead): with 48 uniform rotations, refining the best 23 gave ADD-0.1d
  /// 61.0 / 56.7 % (intra / cross) on the PBR validation objects, against 61.0 / 61.7 for all.
  int coarse_iterations = 20;
  /// Full refinements use at most this many scene points (an even subsample); the final
  /// score uses them all.
  int max_scene_points = 256;
  /// The rounds before the abandon check (the first abandon_check_round of every ICP run)
  /// use at most this many of those points (an even subsample of them); the check itself
  /// and the later rounds use them all. Most of the search's time is those first rounds of
  /// all 168 starts: 64 (at least 3 are used) made the search 26% faster in `gaml bench`,
  /// but cost 13 right answers of 864 on validation (DESIGN.md). 0: the same points
  /// throughout.
  int early_scene_points = 0;
  int coarse_scene_points = 48;
  int refined_starts = 1 << 30;
  /// Correspondence gate: scene points farther than this from the model are ignored. It
  /// shrinks geometrically from `initial` to `final` so a rotated start can still move.
  double relative_initial_gate = 0.3;
  double relative_final_gate = 0.05;
  /// Huber threshold of the residual weights.
  double relative_huber = 0.02;
  /// Scene points within this of the posed model are inliers (the score).
  double relative_inlier_distance = 0.03;
  /// A scene point is seen, so nothing of the object may lie in front of it: model points
  /// on its line of sight closer to the camera by more than this count as a violation.
  double relative_free_space_tolerance = 0.1;
  /// Line-of-sight bins are this x diameter wide at the scene's mean depth. Fine bins keep
  /// the false violations at depth edges (a near and a far surface in one bin) rare: under
  /// 2% of the scene at the true pose of the unit test's box with a block.
  double relative_ray_bin = 0.01;
  /// The scene may hold more than the object (an occluder or a neighbour the segmentation
  /// also took). Each Euclidean cluster of the scene (tolerance: this x diameter, at least
  /// 2 cm) with at least `min_cluster_fraction` of its points adds the rotation starts moved
  /// by the offset from the scene's centroid to the cluster's, and by the offset from the
  /// cluster the start sits on to it (moves under 0.1 diameter from one already taken are
  /// dropped). All are scored on the whole scene. 0 turns this off.
  double relative_cluster_tolerance = 0.1;
  double min_cluster_fraction = 0.15;
  /// ...searched (and the scene clustered) only while the best score is below this.
  double cluster_search_below = 0.8;
  /// Another start must beat the refined start pose by this much score to replace it:
  /// geometry alone cannot tell the two ends of a symmetric shape apart, the keypoints can.
  double switch_margin = 0.03;
  /// Appearance check (when colours are set): a scene inlier whose chromaticity differs from
  /// its model point's by more than this (L1, channels summing to 1) is a colour mismatch,
  /// and the score loses `colour_weight` x the mismatch ratio. Geometry cannot tell the
  /// turns of a symmetric shape, nor an occluder of the same size, from the object; the
  /// context views' colours can.
  double colour_tolerance = 0.12;
  double colour_weight = 1.0;
  /// See-through check (when the frame's depth is set): a posed model point whose pixel
  /// shows a surface farther than it by more than relative_free_space_tolerance should have
  /// been seen. A partial view that slid along the model, or an object turned so that it
  /// overhangs the segment, leaves such points over the background. The score loses
  /// `see_through_weight` x their fraction of the model points projecting onto depth.
  double see_through_weight = 1.0;
  /// Keypoint agreement (when a keypoint prior is set): the score loses `keypoint_weight` x
  /// the support-weighted mean distance between the posed canonical keypoints and the voted
  /// ones, in diameters, each capped at `relative_keypoint_cap`. The turns of a near-symmetric
  /// shape explain the scene almost equally well; the network's votes still say which end is
  /// which more often than not. 0 turns it off (the term is still reported). On the PBR
  /// validation objects (shipped model, 1000 iterations) 0 / 0.3 / 0.5 / 0.8 / 1.2 / 2 gave
  /// ADD-0.1d 70.2 / 72.8 / 73.7 / 76.3 / 74.6 / 72.8 % intra; occlusion 48.2 ... 52.2 at 0.8.
  double keypoint_weight = 0.8;
  double relative_keypoint_cap = 0.5;
  /// With symmetries set (setSymmetries): a start whose pose equals an earlier start's
  /// composed with a symmetry, to this rotation (degrees) and this x diameter in the object
  /// centre's position, is dropped before any ICP runs (pose_symmetry.h).
  double symmetry_merge_angle_deg = 5.0;
  double relative_symmetry_merge_distance = 0.05;
  /// Threads refining the starts of a position. The answer is the same for any count, bit
  /// for bit: every start's first abandon_check_round rounds run side by side; then the
  /// starts are taken in their order, each kept or abandoned against the best so far as
  /// with one thread, while another thread finishes ahead of it the refinements of starts
  /// that look likely to be kept (search_threads.cpp). 1: all on the calling thread.
  int threads = 1;
};

/// The terms of a pose's score; value() combines them with the config's weights.
struct DensePoseScore {
  double inlier_ratio = 0.0;           ///< of scene points
  double violation_ratio = 0.0;        ///< scene points with the posed model in front of them
  double colour_mismatch_ratio = 0.0;  ///< scene inliers whose colour disagrees (0 without colours)
  double see_through_ratio = 0.0;      ///< model points over farther depth (0 without depth)
  double keypoint_error = 0.0;         ///< posed vs voted keypoints, in diameters (0 without a prior)
  double value(const DensePoseSearchConfig& c) const {
    return inlier_ratio - violation_ratio - c.colour_weight * colour_mismatch_ratio -
           c.see_through_weight * see_through_ratio - c.keypoint_weight * keypoint_error;
  }
};

struct DensePoseSearchResult {
  Pose pose;
  /// Score = DensePoseScore::value() of `terms`: inliers minus free-space violations, colour
  /// mismatches and see-through points (the last two when colours and depth are set).
  double score = 0.0;
  DensePoseScore terms;
  double start_score = 0.0;   ///< of the refined start pose
  int chosen = 0;   ///< index of the winning start (0 = the given pose)
  int clusters = 1; ///< scene positions found (1: the given one only, or clusters not needed)
  int starts = 0;   ///< starts of the positions searched (coarse pass included)
  int abandoned = 0;  ///< starts stopped early (abandon_margin)
  /// With setSymmetries(): starts dropped at the start's own position as equal to an
  /// earlier one up to a symmetry (the cluster positions drop the same turns);
  int merged = 0;
  /// the symmetry (index into setSymmetries(); -1 = the identity) for which `pose * S` is
  /// the answer's equivalent nearest the start pose in rotation: the turn of the object that
  /// cannot be told from the answer and agrees best with where the search began;
  int start_symmetry = -1;
  /// and the one the keypoint term matched at the answer (-1: the identity, or no prior).
  int keypoint_symmetry = -1;
};

/// Usage:
///
///   DensePoseSearch search;
///   search.setModelPoints(model_points);  // object coordinates
///   search.setScene(segmented_scene);     // camera coordinates
///   search.setDiameter(object.diameter);
///   DensePoseSearchResult r = search.search(keypoint_pose);
class DensePoseSearch {
 public:
  using Ptr = std::shared_ptr<DensePoseSearch>;
  using Cloud = pcl::PointCloud<pcl::PointXYZ>;

  void setConfig(const DensePoseSearchConfig& config) { config_ = config; }
  const DensePoseSearchConfig& config() const { return config_; }
  /// Model surface samples in object coordinates; throws InvalidInput when fewer than 3.
  void setModelPoints(const std::vector<Eigen::Vector3f>& points);
  /// Rotation centre in object coordinates (default: the model points' centroid).
  void setCenter(const Eigen::Vector3d& center) { center_ = center; }
  /// Segmented object points in camera coordinates; throws InvalidInput when empty.
  void setScene(Cloud::ConstPtr scene);
  void setDiameter(double diameter) { diameter_ = diameter; }
  /// Optional appearance: the chromaticity (see chromaticity()) of each model point (NaN:
  /// never seen) and of each scene point, in the order of setModelPoints() and setScene().
  /// Empty vectors turn the colour check off. search() throws InvalidInput on a size mismatch.
  void setColours(std::vector<Eigen::Vector3f> model_chroma, std::vector<Eigen::Vector3f> scene_chroma) {
    model_chroma_ = std::move(model_chroma);
    scene_chroma_ = std::move(scene_chroma);
  }
  /// Optional: the whole frame's depth (row-major camera.width x camera.height, metres; 0 or
  /// NaN where there is none) for the see-through check. An empty vector turns it off;
  /// search() throws InvalidInput when its size does not match the camera.
  void setDepthImage(const CameraIntrinsics& camera, std::vector<float> depth) {
    camera_ = camera;
    depth_ = std::move(depth);
  }
  /// Optional: the object's keypoints (object coordinates), where the votes put them (camera
  /// coordinates) and a weight each (the votes' support), for the keypoint agreement term.
  /// Empty vectors turn it off; throws InvalidInput when the sizes differ or a weight is
  /// negative or not finite.
  ///
  ///   search.setKeypointPrior(canonical_keypoints, voted_keypoints, supports);
  void setKeypointPrior(std::vector<Eigen::Vector3d> canonical, std::vector<Eigen::Vector3d> voted,
                        std::vector<double> weights);
  /// The keypoint agreement term of `pose` (0 without a prior): with symmetries, the least
  /// over `pose * S` (S the identity or one of them), so a symmetric equivalent of the votes
  /// is not charged; `symmetry` (optional) gets the S used (-1 = the identity).
  double keypointError(const Pose& pose, int* symmetry = nullptr) const;
  /// Optional: the object's symmetries as transforms of object coordinates (metres), e.g.
  /// ObjectModel::symmetry.expand(36) (continuous ones at 10 degree steps). The identity may
  /// be included or not. Poses equal up to them count as one: equal starts are merged, the
  /// keypoint term takes the best equivalent, and the result names the symmetry relating the
  /// answer to the start. Empty turns this off; throws InvalidInput on a transform that is
  /// not rigid.
  ///
  ///   search.setSymmetries(object.symmetry.expand(36));
  void setSymmetries(std::vector<Eigen::Isometry3d> symmetries);
  const std::vector<Eigen::Isometry3d>& symmetries() const { return symmetries_; }
  /// rgb / (r + g + b), which removes the shading's brightness; NaN when r + g + b is under
  /// 0.1 (in [0, 1] units per channel): too dark for the hue to mean anything.
  static Eigen::Vector3f chromaticity(float r, float g, float b);

  /// Throws InvalidInput when the model, scene or diameter is missing or `start` is NaN.
  DensePoseSearchResult search(const Pose& start) const;

  /// A partial view can slide along the model and sit too near or too far: robust ICP (no
  /// turns, no cluster positions) from `result.pose` moved by each of `relative_shifts` x
  /// diameter along the line of sight to the object centre. Returns `result`, or the best
  /// of those when it scores switch_margin higher.
  ///
  ///   DensePoseSearchResult r = search.search(start);
  ///   r = search.searchAlongLineOfSight(r, {-0.2, -0.1, 0.1, 0.2});
  DensePoseSearchResult searchAlongLineOfSight(const DensePoseSearchResult& result,
                                               const std::vector<double>& relative_shifts) const;

  /// Indices of `points` (camera coordinates) within `max_distance` of the model posed by
  /// `pose`, found as the ICP finds its correspondences (fast_correspondences: the voxel
  /// grid, whose answer is the nearest model point almost always near the surface).
  ///
  ///   std::vector<int> near = search.pointsNear(last_pose, window_points, 0.05 * diameter);
  std::vector<int> pointsNear(const Pose& pose, const std::vector<Eigen::Vector3f>& points, double max_distance) const;

  /// With a depth image (setDepthImage): of the posed model's points that face the camera
  /// (the nearest ones of their cell in a grid of about 0.05 diameter on the image) and land
  /// on depth, the share the depth confirms (within relative_free_space_tolerance x diameter);
  /// the others are hidden behind a nearer surface or see-through. -1 without depth or
  /// without such points. Not a term of the score: a measure of how much of the object the
  /// frame shows where the pose puts it.
  ///
  ///   const double seen = search.visibleSupport(result.pose);
  double visibleSupport(const Pose& pose) const;
  /// With a depth image: the pixels (v x width + u) of the points visibleSupport() counts
  /// as confirmed, sorted, each once: where the frame shows this posed model's surface.
  /// Empty without depth.
  ///
  ///   const std::vector<int> mine = search.confirmedPixels(result.pose);
  std::vector<int> confirmedPixels(const Pose& pose) const;
  /// The start poses search() refines, the given one first.
  std::vector<Pose> starts(const Pose& start) const;
  /// Robust ICP of the whole scene from `start` (config().iterations rounds).
  Pose icp(const Pose& start) const { return icp(start, *scene_, config_.iterations); }
  /// The score's terms for the model posed by `pose` against the whole scene (camera at the origin).
  DensePoseScore score(const Pose& pose) const { return score(pose, *scene_, true, true); }

 private:
  /// starts() with or without the uniform rotations; `merged` (optional) gets the number
  /// dropped as symmetric duplicates.
  std::vector<Pose> starts(const Pose& start, bool with_uniform, int* merged = nullptr) const;
  /// Fills result.start_symmetry and keypoint_symmetry (pose_symmetry.cpp).
  void describeSymmetry(const Pose& start, DensePoseSearchResult& result) const;
  /// With `abandoned`: stops at round config().abandon_check_round when fewer than
  /// `abandon_below` of the scene points are inliers, and says so.
  Pose icp(const Pose& start, const Cloud& scene, int iterations, double abandon_below = -1.0,
           bool* abandoned = nullptr) const;
  /// An ICP run that can stop and resume: icpRounds() from round `next_round` up to
  /// `iterations`, or (stop_at_check) up to the abandon check, stopping before that round's
  /// fit with its inlier count. Resumed, it continues as if it had never stopped.
  struct IcpRun {
    Pose pose;
    int next_round = 0;
    bool finished = false;   ///< all rounds done, or a fit failed (the pose is final)
    int check_inliers = -1;  ///< inliers at the check round (-1: not reached)
  };
  void icpRounds(IcpRun& run, const Cloud& scene, int iterations, bool stop_at_check) const;
  /// A run stopped at the check is abandoned when it explains fewer than `abandon_below` of
  /// the scene's `points` (negative: never; a run that already finished: never).
  static bool abandonedAtCheck(const IcpRun& run, double abandon_below, size_t points) {
    return abandon_below >= 0.0 && !run.finished && run.check_inliers < abandon_below * static_cast<double>(points);
  }
  /// searchPosition's refinements on config().threads threads (search_threads.cpp).
  void refineInParallel(const std::vector<Pose>& poses, const std::vector<size_t>& refine, size_t first,
                        const Cloud& fine, double stop_at, DensePoseSearchResult& best) const;
  /// The inlier ratio below which start `i` is abandoned at the check, given the best so far
  /// (negative: never).
  double abandonBelow(size_t i, const DensePoseSearchResult& best) const {
    return i == 0 || config_.abandon_margin <= 0.0 ? -1.0 : best.terms.inlier_ratio - config_.abandon_margin;
  }
  /// What searchPosition does with start `i`'s finished refinement: score it against the best.
  void consider(const Pose& refined, size_t i, DensePoseSearchResult& best) const;
  /// Refines the turned starts moved by `shift` (start indices from `first`) into `best`,
  /// stopping once best.score reaches `stop_at`.
  void searchPosition(const std::vector<Pose>& turned, const Eigen::Vector3d& shift, size_t first, const Cloud& fine,
                      const Cloud& coarse, double stop_at, DensePoseSearchResult& best) const;
  /// Translations of the start: 0, then the moves onto the large clusters (see config).
  std::vector<Eigen::Vector3d> clusterShifts(const Pose& start) const;
  /// `full`: also the colour term (scene must be scene_: colours index it), and with
  /// `see_through` the see-through term. With `below`: when the value cannot exceed
  /// `need_above` whatever the free-space violations, stops before counting them and sets
  /// *below (the terms are then incomplete).
  DensePoseScore score(const Pose& pose, const Cloud& scene, bool full, bool see_through,
                       double need_above = -std::numeric_limits<double>::infinity(), bool* below = nullptr) const;
  double seeThrough(const Pose& pose) const;
  /// visibleSupport()'s count: the posed model's camera-facing points on depth (returned),
  /// and in `confirmed` the pixels of those the depth confirms, unsorted. -1 without depth.
  int facingPoints(const Pose& pose, std::vector<int>& confirmed) const;
  bool hasColours() const { return !model_chroma_.empty() && !scene_chroma_.empty(); }

  DensePoseSearchConfig config_;
  /// Nearest model point queries (object coordinates): a kd-tree and a voxel grid, shared
  /// by copies of this search.
  class ModelIndex;
  std::shared_ptr<const ModelIndex> model_index_;
  Cloud::Ptr model_;  ///< object coordinates
  Eigen::Matrix3d axes_ = Eigen::Matrix3d::Identity();  ///< principal axes (columns)
  Eigen::Vector3d center_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d model_centroid_ = Eigen::Vector3d::Zero();
  Cloud::ConstPtr scene_;
  double diameter_ = 0.0;
  std::vector<Eigen::Vector3f> model_chroma_, scene_chroma_;
  std::vector<Eigen::Vector3d> prior_canonical_, prior_voted_;
  std::vector<double> prior_weights_;
  std::vector<Eigen::Isometry3d> symmetries_;  ///< object coordinates, identity excluded
  CameraIntrinsics camera_;
  std::vector<float> depth_;
};

}  // namespace registration
}  // namespace pcl_gaml
