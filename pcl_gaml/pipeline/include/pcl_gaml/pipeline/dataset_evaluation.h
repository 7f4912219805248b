#pragma once
/// \file dataset_evaluation.h
/// The paper's few-shot protocol on a dataset: for each object, register it from N of its
/// images (context), estimate its pose in the others (targets), score ADD / ADD-S.
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "pcl_gaml/eval/bop_results.h"
#include "pcl_gaml/eval/metrics.h"
#include "pcl_gaml/eval/summary.h"
#include "pcl_gaml/io/dataset.h"
#include "pcl_gaml/pipeline/gaml_pose_estimation.h"

namespace pcl_gaml {

struct DatasetEvaluationConfig {
  /// Context views per object, drawn by a seeded shuffle of its images; the rest are targets.
  int context_views = 8;
  /// At most this many targets per object (0 = all).
  int max_targets_per_object = 0;
  /// Categories never seen in training: their objects count as cross-category.
  std::set<std::string> novel_categories;
  /// Use the ground-truth visible mask as segmentation (the paper's LineMOD protocol).
  bool gt_segmentation = false;
  /// Give the estimator the ground-truth visible mask's bounding box as its region of
  /// interest (a perfect detector's box), but not the mask.
  bool gt_region = false;
  /// Objects to evaluate (empty = all with enough images).
  std::vector<int> object_ids;
  unsigned seed = 0;
  /// Write keypoint/outline overlays of the first `overlays_per_object` targets here.
  std::string overlay_dir;
  int overlays_per_object = 1;
  /// Also score the ground-truth pose (GamlPoseEstimation::scorePose) into each FrameRecord:
  /// tells a search failure from a scoring one. Costs one ICP per target.
  bool score_ground_truth = false;
  /// When set, each object's context views come from this instead of its images (e.g.
  /// synth::renderMeshViews of its mesh: registration from the CAD model alone). The targets
  /// stay the images the shuffle leaves after `context_views`, so that both protocols score
  /// the same targets; the registration time then includes making the views.
  std::function<std::vector<AnnotatedView>(const ObjectModel&)> context_from_model;
  /// With context_from_model: also the first this-many of the object's `context_views`
  /// images join its views (an object registered from its mesh and a few annotated images,
  /// as `gaml register --mesh --data` does). 0: the model's views alone.
  int annotated_with_model = 0;
  /// Look for up to this many instances of the object per target (estimateInstances) and
  /// score them against every ground-truth instance of the object in the image (data from
  /// `gaml synth --copies`): DatasetEvaluation's instance counts. The first instance is also
  /// the target's pose for ADD / ADD-S. In an image with several instances of the object, that
  /// pose is scored against the instance it is nearest (any copy is a right answer), and the
  /// segmentation against the union of the copies' visible masks; with one, as always.
  int max_instances = 1;
  /// Also estimate each object in this many images that do not show it (images of the other
  /// objects evaluated, drawn by a seeded shuffle): each pose reported there is a false
  /// positive (DatasetEvaluation::absent). What a user with several registered objects meets
  /// in every frame that holds only some of them. Not with gt_segmentation or gt_region (an
  /// absent object has no mask or box).
  int absent_targets_per_object = 0;
  /// With absent_targets_per_object: each of those images is estimated for the absent object
  /// and, together with it, for the image's own object (registered as the absent one is:
  /// from its context views, or context_from_model),
  /// as a user with both registered would (one call, MultiObjectPoseEstimation's rule:
  /// config taken_surface_share). DatasetEvaluation::joint gets the own object's answers.
  bool joint_absent = false;
  /// In a joint estimate, which object is estimated first: the absent one, the image's own, or
  /// the one of more presence (GamlPoseEstimation::presence, as MultiObjectPoseEstimation
  /// orders them). It matters only with config taken_seeds_share, where an earlier confident
  /// answer spares a later object's search.
  enum class JointOrder { kAbsentFirst, kOwnFirst, kPresence };
  JointOrder joint_order = JointOrder::kPresence;
};

/// One target frame's outcome, for per-frame analysis (`gaml eval` writes frames.csv).
struct FrameRecord {
  io::ImageKey key;
  int obj_id = 0;
  bool found = false;
  double add = 0, adds = 0;  ///< in object diameters (0 when not found)
  double segmentation_precision = 0, segmentation_recall = 0;
  double translation_error = 0;  ///< in object diameters (0 when not found)
  bool zoomed = false;           ///< estimated in a frame zoomed to the training scale
  double zoom = 1.0;             ///< its virtual pixels per input pixel
  int regions_found = 0, regions_tried = 0;  ///< the coarse pass's candidate regions
  /// Zoomed targets: a region was tried; one of those tried lay on the object (its centre
  /// within half a projected diameter of the truth's); the chosen one did.
  bool region_tried = false, region_on_object = false, chosen_region_on_object = false;
  bool refocused = false;  ///< the answer came from a window around the first (config refocus)
  /// The camera-frame model found nothing and the first model's search gave the answer
  /// (config frame_model_fallback).
  bool first_model_fallback = false;
  registration::DensePoseSearchResult search;  ///< search.starts == 0: no search ran
  /// With score_ground_truth, when found: the search's ICP from the ground truth and its
  /// score, and that pose's ADD in diameters (its distance from the truth after ICP).
  bool has_ground_truth_score = false;
  registration::DensePoseSearchResult ground_truth_search;
  double ground_truth_icp_add = 0;
  double ms = 0;
  double mssd = 0;  ///< BOP's MSSD over the object's symmetries, in diameters (0 when not found)
  /// Instances of the object in the image (ground truth), instances reported, reported
  /// instances matched one-to-one to a ground-truth one within 0.1 diameter (ADD, ADD-S for
  /// symmetric objects; in the order reported), and those matched one-to-one to one whose
  /// centre is within half a diameter (the copy was found, whatever the rotation).
  int gt_instances = 1, found_instances = 0, correct_instances = 0, located_instances = 0;
  /// GamlPoseResult::confidence (0 when not found, except a pose another object's answer took
  /// in a joint estimate, surface_taken: the confidence it had)
  double confidence = 0;
  /// The answer's segmentation: its seeds, their mean object probability, and the share with
  /// the object's colours (GamlPoseResult::colour_match; -1: not gated).
  int object_seeds = 0;
  double object_probability = 0, colour_match = -1;
  double visible_support = -1;  ///< GamlPoseResult::visible_support
  /// In a joint estimate (config joint_absent): the share of this answer's confirmed surface
  /// on the other object's answer's (shareOn; -1: not measured, e.g. either not found), and
  /// whether the other's more confident answer took it (then found is 0, and in
  /// DatasetEvaluation::joint add and adds still score the pose it had; with
  /// taken_surface_share 0 never).
  double surface_share = -1;
  bool surface_taken = false;
  /// In a joint estimate: the share of this answer's segmented seeds (before its search,
  /// GamlPoseResult::segmented_pixels) on the other object's confirmed surface (-1: not
  /// measured, e.g. the other not found), what config taken_seeds_share compares.
  double seeds_share = -1;
  /// GamlPoseResult::segmented_seeds, and GamlPoseResult::presence (-1: not measured; a joint
  /// estimate in presence order measures it).
  int segmented_seeds = 0;
  double presence = -1;
  bool deferred = false;  ///< GamlPoseResult::deferred
  /// Why the object was not found (GamlPoseResult::reason); empty when found.
  std::string reason;
};

struct DatasetEvaluation {
  eval::ResultSummary summary;
  std::vector<eval::BopResult> bop;  ///< found poses only
  std::vector<FrameRecord> frames;   ///< every target, in evaluation order
  std::vector<std::string> overlays;  ///< files written
  StageTimes mean_times;              ///< per target frame
  double mean_register_ms = 0;        ///< per object
  /// Segmentation against the ground-truth visible mask, means over targets: the fraction of
  /// segmented seeds inside the mask (precision) and of seeds inside it segmented (recall).
  double mean_segmentation_precision = 0, mean_segmentation_recall = 0;
  int targets = 0;
  int zoomed_targets = 0;  ///< estimated in a zoomed frame
  /// Found targets whose estimated centre is within one diameter of the truth (the object
  /// was found, whatever its rotation).
  int located_targets = 0;
  /// Zoomed targets of the coarse pass where one of the regions tried lay on the object (its
  /// centre pixel within half its projected diameter of the true centre's), and where the
  /// chosen region did: what the coarse pass found, and what the ranking picked.
  int region_on_object = 0, chosen_region_on_object = 0;
  int coarse_retried = 0;  ///< targets where a second coarse pass ran (config coarse_retry)
  int refocused = 0;  ///< targets whose answer came from its own window (config refocus)
  int first_model_fallback = 0;  ///< targets answered by the first model's search (config frame_model_fallback)
  int surface_regions_looked = 0;  ///< targets where the geometry proposed regions (config surface_regions)
  /// Sums of the FrameRecords' instance counts: precision = correct / found, recall =
  /// correct / ground truth (config.max_instances > 1 makes them interesting).
  int gt_instances = 0, found_instances = 0, correct_instances = 0, located_instances = 0;
  /// With config.absent_targets_per_object: each object estimated in an image without it
  /// (FrameRecord.found: a false positive; add, adds and the instance counts stay 0).
  std::vector<FrameRecord> absent;
  int absent_reported = 0;  ///< of `absent`, those reported found
  /// With config.joint_absent: the image's own object in each of `absent`'s images, estimated
  /// together with the absent object (add, adds against its ground truth), in that order.
  std::vector<FrameRecord> joint;
  int joint_right = 0;  ///< of `joint`, found with ADD < 0.1 d
  int joint_taken = 0;  ///< of `joint`, answers the absent object's took (surface_taken)
};

/// The model points ADD and ADD-S average over: the mesh vertices (BOP's definition),
/// thinned by a fixed stride to at most about 2000.
std::vector<Eigen::Vector3f> evaluationPoints(const TriangleMesh& mesh);

/// The ImageResult of one estimate against the ground truth (ADD, ADD-S and MSSD over
/// model.symmetry, eval::symmetryTransforms, when found).
eval::ImageResult scoreEstimate(const ObjectModel& model, const eval::AddsEvaluator& metric, const GamlPoseResult& result,
                                const Pose& ground_truth, const std::string& category, bool novel_category);

/// Precision and recall (see DatasetEvaluation) of one result's segmentation; both 0 when
/// nothing was segmented or no seed fell in the mask.
/// The mask has the organized cloud's size.
/// Writes `frames` as CSV (one row per target), atomically.
void writeFrameRecords(const std::string& path, const std::vector<FrameRecord>& frames);

/// What the failures of an evaluation run with score_ground_truth were. A failure is a found
/// target with ADD >= 0.1 diameter; among those with a ground-truth score:
struct FailureAnalysis {
  int failures = 0;       ///< found, ADD >= 0.1 d
  int scored = 0;         ///< of those, with a ground-truth score
  int search_misses = 0;  ///< the truth (after ICP) scored higher: the search never reached it
  int score_faults = 0;   ///< the truth scored lower or equal: the score preferred the answer
  int truth_drifts = 0;   ///< the ICP from the truth ended 0.1 d or more away from it
};
FailureAnalysis analyseFailures(const std::vector<FrameRecord>& frames);

/// The targets not found, counted by cause: each reason up to its first digit or colon (the
/// counts and thresholds in it dropped), most frequent first, ties in alphabetical order.
std::vector<std::pair<std::string, int>> notFoundCauses(const std::vector<FrameRecord>& frames);

void segmentationQuality(const GamlPoseResult& result, const cv::Mat& visible_mask, double& precision,
                         double& recall);

using EvaluationProgress = std::function<void(int done, int total)>;

/// Runs the protocol. Objects without context views + 1 images are skipped.
DatasetEvaluation evaluateDataset(const io::PoseDataset& dataset, GamlPoseEstimation& estimator,
                                  const DatasetEvaluationConfig& config, const EvaluationProgress& progress = {});

// ---- The protocol in parts (evaluateDataset = plan, evaluateObject each, combine) -------------
// Each object's part depends only on the dataset, the config and the object, never on which
// objects ran before it in the same process: parts may run in any process and any order, and
// combined in plan order they give evaluateDataset's result bit for bit (times apart).

/// One object of the plan: its images after the seeded shuffle; the first
/// config.context_views are its context, the rest (at most max_targets_per_object) targets.
struct EvaluationItem {
  int obj_id = 0;
  std::vector<io::ImageKey> keys;
  /// Images without the object (config absent_targets_per_object), estimated after the targets.
  std::vector<io::ImageKey> absent_keys;
  /// For each of absent_keys: the object of the plan it is an image of, and that object's
  /// context views (config joint_absent).
  std::vector<int> absent_owners;
  std::vector<std::vector<io::ImageKey>> absent_owner_context;
  /// Estimates to make: the targets, then the images without the object.
  int targets(const DatasetEvaluationConfig& c) const {
    return static_cast<int>(keys.size()) - c.context_views + static_cast<int>(absent_keys.size());
  }
};
/// The objects evaluated, ascending by id. Throws InvalidInput when there is none.
std::vector<EvaluationItem> planEvaluation(const io::PoseDataset& dataset, const DatasetEvaluationConfig& config);

/// What one target gave.
struct TargetOutcome {
  eval::ImageResult scored;
  FrameRecord record;
  StageTimes times;
  bool has_bop = false;  ///< found: `bop` is its results row
  eval::BopResult bop;
  bool coarse_retried = false;  ///< a second coarse pass ran
  bool surface_regions_looked = false;  ///< the geometry proposed regions (config surface_regions)
};
struct ObjectOutcome {
  int obj_id = 0;
  double register_ms = 0;
  std::vector<TargetOutcome> targets;
  std::vector<FrameRecord> absent;    ///< in the item's absent_keys
  std::vector<std::string> overlays;  ///< files written
  std::vector<FrameRecord> joint;     ///< config joint_absent: the own objects in absent_keys
  int joint_right = 0;                ///< of `joint`, right (ADD < 0.1 d)
};
/// Registers the item's object and estimates it in each of its targets; `target_done` runs
/// after each.
ObjectOutcome evaluateObject(const io::PoseDataset& dataset, GamlPoseEstimation& estimator,
                             const DatasetEvaluationConfig& config, const EvaluationItem& item,
                             const std::function<void()>& target_done = {});
/// The evaluation of these parts, in this order.
DatasetEvaluation combineOutcomes(const std::vector<ObjectOutcome>& objects);

}  // namespace pcl_gaml
