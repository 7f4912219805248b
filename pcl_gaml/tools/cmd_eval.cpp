// gaml eval: the few-shot protocol on a BOP split -> ADD / ADD-S tables, CSV, bar chart.
#include <filesystem>
#include <random>
#include <iostream>

#include "cli.h"
#include "commands.h"
#include "eval_report.h"
#include "mesh_view_args.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/dataset.h"
#include "pcl_gaml/synth/categories.h"
#include "pipeline_args.h"
#include "progress.h"

namespace gaml_cli {

int runEval(const std::vector<std::string>& argv) {
  Args args("eval",
            "Few-shot evaluation: for each object of the split, register it from --context-views of its\n"
            "images and estimate its pose in the others. Writes results.md, results.csv, results_bop.csv,\n"
            "results.png and overlays/ under --out.");
  args.required("data", "BOP dataset root (or Linemod_preprocessed root)")
      .option("split", "test", "split folder")
      .required("out", "output folder")
      .option("objects", "", "comma list of object ids (default: all)")
      .option("context-views", "8", "context views per object")
      .option("max-targets", "0", "targets per object (0 = all the others)")
      .option("novel-categories", "", "categories unseen in training (default: the pbr novel split)")
      .option("overlays", "1", "overlay PNGs per object")
      .option("instances", "1", "look for up to N instances per target and score them against every copy of the "
                                "object in the image (data of gaml synth --copies): instance precision and recall")
      .option("absent-targets", "0", "also estimate each object in N images that do not show it (images of the other "
                                     "objects): absent.csv, and the false positives in results.md")
      .flag("joint", "with --absent-targets: estimate each of those images for its own object too, in one call with "
                     "the absent object (--taken-surface-share resolves them): joint.csv, and both in results.md")
      .option("joint-order", "presence", "with --joint: which object is estimated first, absent-first | own-first | "
                                             "presence (as one call orders them; it matters with --taken-seeds-share)")
      .flag("gt-seg", "use the ground-truth mask as segmentation (LineMOD protocol)")
      .flag("gt-roi", "give the estimator the ground-truth mask's bounding box as its region (a perfect detector)")
      .flag("score-truth", "also score the ground-truth pose on each segmentation (frames.csv gt_* columns)")
      .flag("context-from-mesh", "register each object from --context-views views rendered from its mesh alone "
                                 "(gaml register --mesh) instead of its images; the targets stay the same")
      .option("mesh-views", "", "with --context-from-mesh: render this many views instead (default: --context-views; "
                                "the targets stay those after --context-views images)")
      .option("with-views", "0", "with --context-from-mesh: the first N of the object's --context-views images join "
                                 "the rendered views (registration from the mesh and a few annotated images)")
      .option("context-split", "", "register each object from --context-views of its images in this split of the "
                                   "same dataset (e.g. train, train_pbr) instead; the targets stay the same");
  declareMeshViewArgs(args, "mesh-");
  declarePipelineArgs(args);
  if (!args.parse(argv)) return kExitOk;

  EvalRequest req;
  req.config.context_views = args.integer("context-views");
  req.config.max_targets_per_object = args.integer("max-targets");
  req.config.gt_segmentation = args.on("gt-seg");
  req.config.gt_region = args.on("gt-roi");
  req.config.seed = static_cast<unsigned>(args.integer("seed"));
  req.config.overlays_per_object = args.integer("overlays");
  req.config.score_ground_truth = args.on("score-truth");
  req.config.max_instances = args.integer("instances");
  if (req.config.max_instances < 1) throw UsageError("gaml eval: --instances must be at least 1");
  req.config.absent_targets_per_object = args.integer("absent-targets");
  if (req.config.absent_targets_per_object < 0) throw UsageError("gaml eval: --absent-targets must be 0 or more");
  if (req.config.absent_targets_per_object > 0 && (req.config.gt_segmentation || req.config.gt_region))
    throw UsageError("gaml eval: --absent-targets: an absent object has no ground-truth mask or box (not with --gt-seg "
                     "or --gt-roi)");
  req.config.joint_absent = args.on("joint");
  if (req.config.joint_absent && req.config.absent_targets_per_object == 0)
    throw UsageError("gaml eval: --joint needs --absent-targets (the images it estimates jointly)");
  const std::string order = args.str("joint-order");
  using Order = pcl_gaml::DatasetEvaluationConfig::JointOrder;
  if (order == "absent-first") req.config.joint_order = Order::kAbsentFirst;
  else if (order == "own-first") req.config.joint_order = Order::kOwnFirst;
  else if (order == "presence") req.config.joint_order = Order::kPresence;
  else throw UsageError("gaml eval: --joint-order must be absent-first, own-first or presence, got '" + order + "'");
  for (const auto& id : args.list("objects")) {
    try {
      req.config.object_ids.push_back(std::stoi(id));
    } catch (const std::exception&) {
      throw UsageError("gaml eval: --objects: '" + id + "' is not an object id");
    }
  }
  std::vector<std::string> novel = args.list("novel-categories");
  if (novel.empty()) novel = pcl_gaml::synth::categorySplit("pbr", true);
  req.config.novel_categories = {novel.begin(), novel.end()};
  req.out_dir = args.str("out");
  if (args.on("context-from-mesh")) {
    pcl_gaml::synth::MeshViewsConfig views = meshViewsConfig(args, "mesh-");
    views.views = req.config.context_views;
    if (!args.str("mesh-views").empty()) {
      views.views = args.integer("mesh-views");
      if (views.views < 1) throw UsageError("gaml eval: --mesh-views must be at least 1");
      req.context_count = views.views;
    }
    req.context_description = "views rendered from its mesh";
    req.config.annotated_with_model = args.integer("with-views");
    if (req.config.annotated_with_model < 0 || req.config.annotated_with_model > req.config.context_views)
      throw UsageError("gaml eval: --with-views must be between 0 and --context-views (" +
                       std::to_string(req.config.context_views) + ")");
    if (req.config.annotated_with_model > 0) {
      req.context_description = "views: " + std::to_string(views.views) + " rendered from its mesh, " +
                                std::to_string(req.config.annotated_with_model) + " of its images";
      req.context_count = views.views + req.config.annotated_with_model;
    }
    req.config.context_from_model = [views, seed = req.config.seed](const pcl_gaml::ObjectModel& model) {
      pcl_gaml::synth::MeshViewsConfig c = views;
      c.seed = seed * 1000003ull + static_cast<std::uint64_t>(model.id);
      return pcl_gaml::synth::renderMeshViews(model, c);
    };
  }

  if (!args.on("context-from-mesh") && !args.str("mesh-views").empty())
    throw UsageError("gaml eval: --mesh-views needs --context-from-mesh");
  if (!args.on("context-from-mesh") && args.integer("with-views") != 0)
    throw UsageError("gaml eval: --with-views needs --context-from-mesh");
  if (args.on("context-from-mesh") && !args.str("context-split").empty())
    throw UsageError("gaml eval: --context-from-mesh and --context-split are two sources of context: give one");
  std::shared_ptr<pcl_gaml::io::PoseDataset> context_data;
  if (!args.str("context-split").empty()) {
    context_data = pcl_gaml::io::openDataset(args.str("data"), args.str("context-split"));
    req.context_description = "annotated views of split '" + args.str("context-split") + "'";
    req.config.context_from_model = [context_data, n = req.config.context_views,
                                     seed = req.config.seed](const pcl_gaml::ObjectModel& model) {
      std::vector<pcl_gaml::io::ImageKey> keys = context_data->imagesOf(model.id);
      if (static_cast<int>(keys.size()) < n)
        throw pcl_gaml::InvalidInput("--context-split: object " + std::to_string(model.id) + " has " +
                                     std::to_string(keys.size()) + " images there, " + std::to_string(n) +
                                     " context views asked for");
      std::mt19937_64 rng(seed * 1000003ull + static_cast<std::uint64_t>(model.id));
      for (size_t i = keys.size(); i > 1; --i) std::swap(keys[i - 1], keys[rng() % i]);
      std::vector<pcl_gaml::AnnotatedView> views;
      for (int i = 0; i < n; ++i) views.push_back(context_data->loadView(keys[static_cast<size_t>(i)], model.id));
      return views;
    };
  }
  auto estimator = makeEstimator(args);
  const auto dataset = pcl_gaml::io::openDataset(args.str("data"), args.str("split"));
  const EvalReport report = runEvaluation(*dataset, *estimator, req);
  std::cout << report.markdown;
  return kExitOk;
}

}  // namespace gaml_cli
