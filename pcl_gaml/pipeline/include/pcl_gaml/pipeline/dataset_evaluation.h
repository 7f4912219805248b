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
  /// Objects to evaluate (empty = all with enough images).
  std::vector<int> object_ids;
  unsigned seed = 0;
  /// Write keypoint/outline overlays of the first `overlays_per_object` targets here.
  std::string overlay_dir;
  int overlays_per_object = 1;
};

struct DatasetEvaluation {
  eval::ResultSummary summary;
  std::vector<eval::BopResult> bop;  ///< found poses only
  std::vector<std::string> overlays;  ///< files written
  StageTimes mean_times;              ///< per target frame
  double mean_register_ms = 0;        ///< per object
  int targets = 0;
};

/// The model points ADD and ADD-S average over: the mesh vertices (BOP's definition),
/// thinned by a fixed stride to at most about 2000.
std::vector<Eigen::Vector3f> evaluationPoints(const TriangleMesh& mesh);

/// The ImageResult of one estimate against the ground truth (ADD and ADD-S when found).
eval::ImageResult scoreEstimate(const ObjectModel& model, const eval::AddsEvaluator& metric, const GamlPoseResult& result,
                                const Pose& ground_truth, const std::string& category, bool novel_category);

using EvaluationProgress = std::function<void(int done, int total)>;

/// Runs the protocol. Objects without context views + 1 images are skipped.
DatasetEvaluation evaluateDataset(const io::PoseDataset& dataset, GamlPoseEstimation& estimator,
                                  const DatasetEvaluationConfig& config, const EvaluationProgress& progress = {});

}  // namespace pcl_gaml
