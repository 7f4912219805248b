#include "eval_report.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <vector>

#include "pcl_gaml/error.h"
#include "pcl_gaml/io/atomic_file.h"
#include "pcl_gaml/learn/runtime.h"
#include "pcl_gaml/pipeline/distributed_evaluation.h"
#include "plot.h"
#include "progress.h"

namespace gaml_cli {

EvalReport runEvaluation(const pcl_gaml::io::PoseDataset& dataset, pcl_gaml::GamlPoseEstimation& estimator,
                         EvalRequest req, const pcl_gaml::parallel::Communicator& world) {
  namespace fs = std::filesystem;
  const fs::path out(req.out_dir);
  // Everything goes to a staging folder first and is moved into place at the end, results.md
  // last: a killed run leaves no new results or complete ones (and its staging folder, a
  // stale temporary the next run removes).
  // Under mpirun the folder is rank 0's (its pid), made and cleaned by it alone, and the other
  // ranks write their overlays into it: they may run on other machines, where rank 0's pid
  // means nothing to the stale-temporary check.
  struct RemoveOnExit {
    fs::path path;
    ~RemoveOnExit() {
      std::error_code ec;
      if (!path.empty()) fs::remove_all(path, ec);
    }
  } staging_guard;
  fs::path staging;
  if (world.root()) {
    pcl_gaml::io::removeStaleTemporariesIn(out.string(), true);
    staging = out / (".tmp." + std::to_string(::getpid()) + ".0.staging");
    staging_guard.path = staging;
    fs::remove_all(staging);
    fs::create_directories(staging);
  }
  staging = world.broadcast(staging.string());
  req.config.overlay_dir = (staging / "overlays").string();
  ProgressPrinter progress("eval", "targets");
  EvalReport report;
  // Under mpirun the objects are split over the ranks; rank 0 gets the whole evaluation and
  // writes every file but the overlays (each written by its object's rank).
  report.evaluation = pcl_gaml::evaluateDatasetDistributed(dataset, estimator, req.config, world,
                                                           [&](int done, int total) { progress(done, total); });
  if (!world.root()) return report;
  const auto& e = report.evaluation;
  std::ostringstream md;
  md << e.summary.markdown() << "\n";
  char timing[512];
  std::snprintf(timing, sizeof(timing),
                "Per target frame: %.1f ms (cloud + seeds %.1f, network %.1f, voting + pose %.1f; network math %s); "
                "registration %.0f ms per object (%d %s).\n",
                e.mean_times.total, e.mean_times.cloud_and_seeds, e.mean_times.network, e.mean_times.voting_and_pose,
                pcl_gaml::learn::networkMathName(pcl_gaml::learn::networkMath()), e.mean_register_ms,
                req.context_count >= 0 ? req.context_count : req.config.context_views, req.context_description.c_str());
  md << timing;
  std::snprintf(timing, sizeof(timing),
                "Segmentation against the visible mask: precision %.1f %%, recall %.1f %% (seeds, mean per frame).\n",
                100.0 * e.mean_segmentation_precision, 100.0 * e.mean_segmentation_recall);
  md << timing;
  std::snprintf(timing, sizeof(timing),
                "Located (found, centre within one diameter of the truth): %d of %d targets; %d estimated in a frame "
                "zoomed to the training scale.\n",
                e.located_targets, e.targets, e.zoomed_targets);
  md << timing;
  const auto causes = pcl_gaml::notFoundCauses(e.frames);
  if (!causes.empty()) {
    int missed = 0;
    std::string list;
    for (const auto& [cause, n] : causes) {
      missed += n;
      // A cause of several looks ("...; second coarse pass") reads "..., then second coarse pass".
      std::string said = cause;
      for (size_t at = said.find("; "); at != std::string::npos; at = said.find("; ", at))
        said.replace(at, 2, ", then ");
      list += (list.empty() ? "" : "; ") + said + " " + std::to_string(n);
    }
    md << "Not found: " << missed << " of " << e.targets << " targets (" << list << "; frames.csv, reason).\n";
  }
  if (e.zoomed_targets > 0) {
    std::snprintf(timing, sizeof(timing),
                  "Regions: one of those tried lay on the object in %d targets, the chosen one in %d; a second "
                  "coarse pass ran in %d, surface regions in %d; the answer came from its own window in %d, "
                  "from the first model's search (the camera-frame model found nothing) in %d.\n",
                  e.region_on_object, e.chosen_region_on_object, e.coarse_retried, e.surface_regions_looked,
                  e.refocused, e.first_model_fallback);
    md << timing;
  }
  if (req.config.max_instances > 1) {
    const auto pct = [](int a, int b) { return b > 0 ? 100.0 * a / b : 0.0; };
    std::snprintf(timing, sizeof(timing),
                  "Instances (up to %d per target): %d reported, %d in the images; %d of them right (within 0.1 d, "
                  "one-to-one): precision %.1f %%, recall %.1f %%; %d located (centre within 0.5 d): precision "
                  "%.1f %%, recall %.1f %%.\n",
                  req.config.max_instances, e.found_instances, e.gt_instances, e.correct_instances,
                  pct(e.correct_instances, e.found_instances), pct(e.correct_instances, e.gt_instances),
                  e.located_instances, pct(e.located_instances, e.found_instances),
                  pct(e.located_instances, e.gt_instances));
    md << timing;
  }
  if (req.config.absent_targets_per_object > 0) {
    std::vector<double> wrong, right;  // confidences of the false positives and of the right answers
    for (const auto& f : e.absent)
      if (f.found) wrong.push_back(f.confidence);
    for (const auto& f : e.frames)
      if (f.found && f.add < 0.1) right.push_back(f.confidence);
    const auto median = [](std::vector<double> v) {
      if (v.empty()) return 0.0;
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      return v[v.size() / 2];
    };
    std::snprintf(timing, sizeof(timing),
                  "Absent objects: each object in up to %d images without it, %zu estimates; a pose reported in %d "
                  "(false positives, %.1f %%), median confidence %.3f, against %.3f for the targets' right answers "
                  "(ADD < 0.1 d) (absent.csv).\n",
                  req.config.absent_targets_per_object, e.absent.size(), e.absent_reported,
                  e.absent.empty() ? 0.0 : 100.0 * e.absent_reported / e.absent.size(), median(wrong), median(right));
    md << timing;
  }
  if (req.config.joint_absent) {
    int taken = 0;  // absent objects' poses the own object's answer took
    for (const auto& f : e.absent) taken += f.surface_taken;
    std::snprintf(timing, sizeof(timing),
                  "Jointly with the image's own object (one call, --taken-surface-share %.2f): its answer right "
                  "(ADD < 0.1 d) in %d of %zu, %d of its poses taken by the absent object's; %d absent objects' "
                  "poses taken by its (joint.csv).\n",
                  estimator.config().taken_surface_share, e.joint_right, e.joint.size(), e.joint_taken, taken);
    md << timing;
  }
  if (req.config.score_ground_truth) {
    const pcl_gaml::FailureAnalysis f = pcl_gaml::analyseFailures(e.frames);
    std::snprintf(timing, sizeof(timing),
                  "Failures (found, ADD >= 0.1 d): %d. Scoring the ground truth on each one's segmentation: it scored "
                  "higher in %d (the search never reached it), lower or equal in %d (the score preferred the "
                  "answer), and its ICP drifted off it in %d (frames.csv, gt_* columns).\n",
                  f.failures, f.search_misses, f.score_faults, f.truth_drifts);
    md << timing;
  }
  report.markdown = md.str();
  pcl_gaml::io::writeFileAtomically((staging / "results.md").string(), report.markdown);
  e.summary.writeCsv((staging / "results.csv").string());
  pcl_gaml::writeFrameRecords((staging / "frames.csv").string(), e.frames);
  if (req.config.absent_targets_per_object > 0) pcl_gaml::writeFrameRecords((staging / "absent.csv").string(), e.absent);
  if (req.config.joint_absent) pcl_gaml::writeFrameRecords((staging / "joint.csv").string(), e.joint);
  pcl_gaml::eval::writeBopResults((staging / "results_bop.csv").string(), e.bop);
  std::vector<std::string> labels;
  std::vector<double> values;
  for (const auto& g : e.summary.perCategory()) labels.push_back(g.name), values.push_back(g.add_s_01d);
  for (const auto& g : e.summary.perSplit()) labels.push_back("[" + g.name + "]"), values.push_back(g.add_s_01d);
  labels.push_back("[all]");
  values.push_back(e.summary.overall().add_s_01d);
  writeBarChart((staging / "results.png").string(), "ADD(-S)-0.1d % per category", labels, values);

  std::vector<std::string> moves;  // relative to staging, results.md last
  if (fs::is_directory(staging / "overlays")) {
    fs::create_directories(out / "overlays");
    for (const auto& entry : fs::directory_iterator(staging / "overlays"))
      moves.push_back("overlays/" + entry.path().filename().string());
    std::sort(moves.begin(), moves.end());
  }
  if (req.config.absent_targets_per_object > 0) moves.push_back("absent.csv");
  if (req.config.joint_absent) moves.push_back("joint.csv");
  for (const char* f : {"results.csv", "frames.csv", "results_bop.csv", "results.png", "results.md"}) moves.push_back(f);
  // From here until results.md is in place the files are of two runs: no results.md says so.
  std::error_code removed;
  fs::remove(out / "results.md", removed);
  for (const std::string& m : moves) {
    std::error_code ec;
    fs::rename(staging / m, out / m, ec);
    if (ec) throw pcl_gaml::IoError((out / m).string(), "cannot move into place: " + ec.message());
  }
  for (std::string& p : report.evaluation.overlays) p = (out / "overlays" / fs::path(p).filename()).string();
  return report;
}

}  // namespace gaml_cli
