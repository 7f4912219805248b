#pragma once
/// \file summary.h
/// Aggregates per-image pose results into the tables of the GAML paper.
#include <limits>
#include <string>
#include <vector>

namespace pcl_gaml::eval {

/// The outcome of one test image for one object.
struct ImageResult {
  int obj_id = 0;
  std::string category;
  /// True when the category was never seen in training (cross-category), else intra.
  bool novel_category = false;
  double add = 0.0;   ///< metres; ignored when !found
  double adds = 0.0;  ///< metres; ignored when !found
  double diameter = 0.0;  ///< metres, largest vertex distance
  bool symmetric = false;
  /// False when the pipeline gave no pose; the image then counts as a failure everywhere.
  bool found = true;
  /// BOP's MSSD in metres (eval::mssd over the object's symmetries); NaN when not measured,
  /// which leaves its group's mssd_01d NaN ("n/a") rather than counting it a failure.
  double mssd = std::numeric_limits<double>::quiet_NaN();
};

/// Statistics of one group of images. Percentages are in [0, 100].
struct GroupStats {
  std::string name;  ///< "obj_5", "mug", "intra", "cross" or "all"
  int images = 0;
  int found = 0;
  double add_01d = 0.0;   ///< % of images with ADD < 0.1 diameter
  double adds_01d = 0.0;  ///< % of images with ADD-S < 0.1 diameter
  /// % with ADD-S < 0.1 d for symmetric objects and ADD < 0.1 d otherwise (LineMOD rule).
  double add_s_01d = 0.0;
  double auc_add = 0.0;   ///< AUC of ADD up to 0.1 m, in %
  double auc_adds = 0.0;  ///< AUC of ADD-S up to 0.1 m, in %
  /// % with MSSD < 0.1 diameter (BOP's symmetry-aware maximum distance, at one threshold);
  /// NaN when a found result of the group has no MSSD.
  double mssd_01d = 0.0;
};

/// Collects ImageResults and reports them per object, per category, intra vs cross and
/// overall, as Markdown or CSV.
///
///   ResultSummary summary;
///   summary.add({5, "mug", false, add_m, adds_m, diameter_m, false, true, mssd_m});
///   std::cout << summary.markdown();
class ResultSummary {
 public:
  /// Throws InvalidInput when a found result has a negative/NaN error or diameter <= 0.
  void add(const ImageResult& result);
  const std::vector<ImageResult>& results() const { return results_; }

  /// One row per object id (ascending), named "obj_<id>".
  std::vector<GroupStats> perObject() const;
  /// One row per category (alphabetical); results with an empty category are "unknown".
  std::vector<GroupStats> perCategory() const;
  /// "intra" then "cross"; a split without images is left out.
  std::vector<GroupStats> perSplit() const;
  /// All images.
  GroupStats overall() const;

  /// Sections "Per object", "Per category", "Intra vs cross" and "All" as Markdown tables
  /// (columns: ADD, ADD-S, ADD(-S) the LineMOD way, the two AUCs, MSSD; "n/a" where NaN),
  /// after a line saying what the columns are.
  std::string markdown() const;
  /// One CSV table: group_kind,name,images,found,add_01d,adds_01d,add_s_01d,auc_add,auc_adds,
  /// mssd_01d ("nan" where not measured).
  std::string csv() const;
  /// Atomic writes (pcl_gaml::io::writeFileAtomically) of markdown() / csv().
  void writeMarkdown(const std::string& path) const;
  void writeCsv(const std::string& path) const;

  /// Statistics of any subset of results (used by the groupings above).
  static GroupStats statsOf(const std::string& name, const std::vector<ImageResult>& results);

 private:
  std::vector<ImageResult> results_;
};

}  // namespace pcl_gaml::eval
