#pragma once
/// \file example_common.h
/// What every example program shares: a tiny flag parser, the exit codes of the `gaml` tool,
/// model loading and context-view selection. Examples are meant to be read, so this stays small.
#include <functional>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli.h"
#include "pcl_gaml/io/dataset.h"
#include "pcl_gaml/pipeline/dataset_evaluation.h"  // evaluationPoints, scoreEstimate
#include "pcl_gaml/pipeline/gaml_pose_estimation.h"

namespace gaml_examples {

/// The exit codes of the `gaml` tool (pcl_gaml/tools/cli.h).
// gaml's parser, exit codes and error mapping, so the examples behave like the tool.
using gaml_cli::kExitError;
using gaml_cli::kExitNotFound;
using gaml_cli::kExitOk;
using gaml_cli::kExitUsage;
using gaml_cli::UsageError;

/// gaml_cli::Args for a whole program: Flags("linemod_fewshot", summary) parses argc/argv.
class Flags : public gaml_cli::Args {
 public:
  Flags(std::string program, std::string summary) : Args("", std::move(summary), std::move(program)) {}
  bool parse(int argc, char** argv) { return Args::parse({argv + 1, argv + argc}); }
};

/// Runs a main body, mapping exceptions to exit codes (gaml_cli::runGuarded).
inline int runMain(const std::string& program, const std::function<int()>& body) {
  return gaml_cli::runGuarded(program, body);
}

/// The shipped model (share/models/gaml_pbr_gnn.model in the source tree).
std::string defaultModelPath();

/// Loads `model_path` (empty = defaultModelPath(), with the shipped camera-frame model
/// share/models/gaml_pbr_gnn_frames.model for frames larger than the training crops) and
/// builds the estimator. Throws IoError naming the file when it does not exist (a clearer
/// message than the loader's).
std::shared_ptr<pcl_gaml::GamlPoseEstimation> makeEstimator(const std::string& model_path,
                                                            const pcl_gaml::GamlPoseEstimationConfig& config = {});

/// Throws InvalidInput (naming `what` and the ids it has) unless `obj_id` has a model.
void requireObject(const pcl_gaml::io::PoseDataset& dataset, int obj_id, const std::string& what);

/// `count` views of `obj_id`, spread evenly over its images (so they cover the viewing
/// sphere of a turntable sequence), skipping `exclude`. Throws InvalidInput when fewer exist.
std::vector<pcl_gaml::AnnotatedView> contextViews(const pcl_gaml::io::PoseDataset& dataset, int obj_id, int count,
                                                  const std::set<pcl_gaml::io::ImageKey>& exclude = {},
                                                  std::vector<pcl_gaml::io::ImageKey>* keys = nullptr);


}  // namespace gaml_examples
