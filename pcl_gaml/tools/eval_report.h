#pragma once
// The evaluation run and its files, shared by `gaml eval` and `gaml demo`.
#include <string>

#include "pcl_gaml/parallel/communicator.h"
#include "pcl_gaml/pipeline/dataset_evaluation.h"

namespace gaml_cli {

struct EvalRequest {
  pcl_gaml::DatasetEvaluationConfig config;
  std::string out_dir;
  /// What the context views are, for the report ("annotated views", ...).
  std::string context_description = "annotated views";
  int context_count = -1;  ///< how many (-1: config context_views)
};

struct EvalReport {
  pcl_gaml::DatasetEvaluation evaluation;
  std::string markdown;  ///< tables + timing, as printed
};

/// Runs the evaluation with a progress bar and writes out_dir/{results.md, results.csv,
/// frames.csv, results_bop.csv, results.png, overlays/}: staged, then moved into place with
/// results.md last: where results.md is, the files are complete and of one run (a killed run
/// leaves the earlier run's, or none). Under mpirun the objects are split over the ranks, each
/// writes its overlays into rank 0's staging folder, and rank 0 gets the whole report and
/// writes and moves the files; the others get an empty report.
EvalReport runEvaluation(const pcl_gaml::io::PoseDataset& dataset, pcl_gaml::GamlPoseEstimation& estimator,
                         EvalRequest request,
                         const pcl_gaml::parallel::Communicator& comm = pcl_gaml::parallel::Communicator::world());

}  // namespace gaml_cli
