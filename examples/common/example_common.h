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

#include "pcl_gaml/io/dataset.h"
#include "pcl_gaml/pipeline/gaml_pose_estimation.h"

namespace gaml_examples {

/// The exit codes of the `gaml` tool (pcl_gaml/tools/cli.h).
constexpr int kExitOk = 0;        ///< success
constexpr int kExitError = 1;     ///< bad input or a runtime failure
constexpr int kExitUsage = 2;     ///< unknown flag, missing value
constexpr int kExitNotFound = 3;  ///< the object was not found

/// A usage error; runMain() turns it into exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// `--name value`, `--name=value` and `--flag`. Declare, parse(), read.
///
///   Flags f("linemod_fewshot", "usage: ...");
///   f.option("views", "8", "context views").flag("gt-seg", "ground-truth masks");
///   if (!f.parse(argc, argv)) return kExitOk;   // --help printed
class Flags {
 public:
  Flags(std::string program, std::string usage);
  Flags& option(const std::string& name, const std::string& default_value, const std::string& help);
  Flags& flag(const std::string& name, const std::string& help);
  /// Throws UsageError on an unknown flag or a missing value; false when --help was given.
  bool parse(int argc, char** argv);

  std::string str(const std::string& name) const;
  /// Throws UsageError when the value is not an integer.
  int integer(const std::string& name) const;
  bool on(const std::string& name) const;
  /// Comma-separated integers ("13,14,15"); empty value -> empty list.
  std::vector<int> integers(const std::string& name) const;
  std::string help() const;

 private:
  struct Spec {
    std::string value, help;
    bool is_flag = false, given = false;
  };
  const Spec& spec(const std::string& name) const;
  std::string program_, usage_;
  std::vector<std::pair<std::string, Spec>> specs_;
};

/// Runs `body` and maps exceptions to exit codes: UsageError -> 2, pcl_gaml::NotFound -> 3,
/// any other exception -> 1, each with its message on stderr prefixed by `program`.
int runMain(const std::string& program, const std::function<int()>& body);

/// The shipped model (share/models/gaml_pbr_gnn.model in the source tree).
std::string defaultModelPath();

/// Loads `model_path` (empty = defaultModelPath()) and builds the estimator. Throws IoError
/// naming the file when it does not exist (a clearer message than the loader's).
std::shared_ptr<pcl_gaml::GamlPoseEstimation> makeEstimator(const std::string& model_path,
                                                            const pcl_gaml::GamlPoseEstimationConfig& config = {});

/// Throws InvalidInput (naming `what` and the ids it has) unless `obj_id` has a model.
void requireObject(const pcl_gaml::io::PoseDataset& dataset, int obj_id, const std::string& what);

/// `count` views of `obj_id`, spread evenly over its images (so they cover the viewing
/// sphere of a turntable sequence), skipping `exclude`. Throws InvalidInput when fewer exist.
std::vector<pcl_gaml::AnnotatedView> contextViews(const pcl_gaml::io::PoseDataset& dataset, int obj_id, int count,
                                                  const std::set<pcl_gaml::io::ImageKey>& exclude = {},
                                                  std::vector<pcl_gaml::io::ImageKey>* keys = nullptr);

/// Model vertices for ADD (BOP's definition), thinned to about 2000 by a fixed stride.
std::vector<Eigen::Vector3f> metricPoints(const pcl_gaml::TriangleMesh& mesh);

}  // namespace gaml_examples
