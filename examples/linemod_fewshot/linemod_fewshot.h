#pragma once
/// \file linemod_fewshot.h
/// The GAML paper's LineMOD protocol as a function, so tests can run it on a generated
/// dataset of the same layout: each novel object is registered from N context views of the
/// train split (no fine-tuning) and its pose estimated in the test split; the score is
/// ADD-0.1d, or ADD-S-0.1d for symmetric objects (eggbox, glue).
#include <ostream>
#include <string>
#include <vector>

#include "pcl_gaml/eval/summary.h"
#include "pcl_gaml/pipeline/gaml_pose_estimation.h"

namespace gaml_examples {

struct LinemodFewshotOptions {
  /// BOP "lm" root or Linemod_preprocessed root (pcl_gaml::io::openDataset decides).
  std::string data;
  /// The paper's novel LineMOD objects: iron (13), lamp (14), phone (15).
  std::vector<int> objects = {13, 14, 15};
  std::string context_split = "train";
  std::string target_split = "test";
  int views = 8;
  /// Targets per object, 0 = every test image of the object.
  int max_targets = 0;
  /// Ground-truth visible masks as segmentation (the paper's protocol).
  bool gt_segmentation = false;
};

/// One row of the result table.
struct LinemodObjectScore {
  int obj_id = 0;
  std::string name;
  bool symmetric = false;  ///< scored with ADD-S
  int targets = 0;
  int found = 0;
  double accuracy = 0.0;  ///< % of targets with ADD(-S) < 0.1 diameter
};

struct LinemodFewshotReport {
  std::vector<LinemodObjectScore> objects;
  pcl_gaml::eval::ResultSummary summary;  ///< every target, for other groupings
  /// Mean of the per-object accuracies (the paper's "Mean" column).
  double mean() const;
  /// Markdown table: object, name, metric, targets, found, ADD(-S)-0.1d, then the mean.
  std::string table() const;
};

/// Runs the protocol. Throws IoError/FormatError for a missing or broken dataset and
/// InvalidInput (naming the split) for an object the dataset does not have or that has
/// fewer than `views` context images. Progress lines go to `log` when given.
LinemodFewshotReport runLinemodFewshot(const LinemodFewshotOptions& options, pcl_gaml::GamlPoseEstimation& estimator,
                                       std::ostream* log = nullptr);

}  // namespace gaml_examples
