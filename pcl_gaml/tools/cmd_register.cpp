// gaml register: context views of an object -> a reusable object embedding file. The views
// come from a dataset's annotated images, from the object's mesh rendered by the synth
// renderer, or both.
#include <chrono>
#include <iostream>
#include <random>

#include "cli.h"
#include "commands.h"
#include "mesh_view_args.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/dataset.h"
#include "pipeline_args.h"

namespace gaml_cli {

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
}  // namespace

int runRegister(const std::vector<std::string>& argv) {
  Args args("register",
            "Register a new object (no fine-tuning): writes its embedding, which `gaml estimate --embedding`\n"
            "reuses. The context views are the object's annotated images in a dataset (--data --object),\n"
            "views rendered from its mesh alone (--mesh: a CAD model or a scan), or both. The embedding\n"
            "carries the object's surface points, so it alone gives the whole pipeline, and where its views\n"
            "came from (context: views, mesh or mesh+views): an object from its mesh alone is searched with\n"
            "`--mesh-switch-margin`.");
  args.option("data", "", "BOP dataset root (or Linemod_preprocessed root) holding annotated context views")
      .option("split", "train", "split folder")
      .option("object", "", "object id (with --data: required; with --mesh alone: default 1)")
      .option("views", "8", "annotated views from --data; with --mesh alone, the rendered views")
      .option("mesh", "", "the object's mesh (PLY, OBJ, STL, glTF, ... any format Assimp reads), in its own frame")
      .option("unit", "m", "unit of --mesh: m | cm | mm | in (BOP and LineMOD models are in mm)")
      .option("mesh-views", "", "views rendered from --mesh (default: --views alone, 8 - --views with --data)")
      .required("out", "embedding file to write");
  declareMeshViewArgs(args, "");
  declarePipelineArgs(args);
  if (!args.parse(argv)) return kExitOk;
  const bool with_data = !args.str("data").empty(), with_mesh = !args.str("mesh").empty();
  if (!with_data && !with_mesh) throw UsageError("gaml register: give --data and --object, or --mesh, or both");
  if (with_data && args.str("object").empty()) throw UsageError("gaml register: --data needs --object");
  const int obj = args.str("object").empty() ? 1 : args.integer("object");
  const int n = args.integer("views");
  if (n < (with_data ? 1 : 0)) throw UsageError("gaml register: --views must be at least 1");
  int rendered = 0;
  if (with_mesh) {
    rendered = args.str("mesh-views").empty() ? (with_data ? std::max(0, 8 - n) : n) : args.integer("mesh-views");
    if (rendered < 0 || (!with_data && rendered < 1)) throw UsageError("gaml register: --mesh-views must be at least 1");
  }
  auto estimator = makeEstimator(args, /*frames_follow=*/false);

  std::vector<pcl_gaml::AnnotatedView> views;
  pcl_gaml::ObjectModel object;
  if (with_data) {
    const auto dataset = pcl_gaml::io::openDataset(args.str("data"), args.str("split"));
    std::vector<pcl_gaml::io::ImageKey> keys = dataset->imagesOf(obj);
    if (keys.empty())
      throw pcl_gaml::InvalidInput(args.str("data") + ": object " + std::to_string(obj) + " is in no image of split '" +
                                   args.str("split") + "'");
    if (static_cast<int>(keys.size()) < n)
      std::cerr << "register: only " << keys.size() << " views of object " << obj << " (asked for " << n << ")\n";
    std::mt19937_64 rng(static_cast<uint64_t>(args.integer("seed")));
    std::shuffle(keys.begin(), keys.end(), rng);
    keys.resize(std::min<size_t>(keys.size(), n));
    std::cout << "annotated views (scene/image):";
    for (const auto& k : keys) {
      views.push_back(dataset->loadView(k, obj));
      std::cout << " " << k.scene_id << "/" << k.im_id;
    }
    std::cout << "\n";
    // The dataset's model (its keypoints are those of its models_info) unless a mesh is given.
    if (!with_mesh) object = dataset->loadModel(obj);
  }
  const auto t0 = Clock::now();
  double render_ms = 0;
  if (with_mesh) {
    object = loadMeshObject(args.str("mesh"), args.str("unit"), obj);
    const auto t_render = Clock::now();
    pcl_gaml::synth::MeshViewsConfig config = meshViewsConfig(args, "");
    config.views = rendered;
    config.seed = static_cast<std::uint64_t>(args.integer("seed"));
    if (rendered > 0) {
      std::vector<pcl_gaml::AnnotatedView> made = pcl_gaml::synth::renderMeshViews(object, config);
      views.insert(views.end(), made.begin(), made.end());
    }
    render_ms = msSince(t_render);
  }
  const auto t_encode = Clock::now();
  estimator->setContext(views, object);
  const double encode_ms = msSince(t_encode), total_ms = msSince(t0);
  const pcl_gaml::learn::ObjectEmbedding embedding = estimator->objectEmbedding();
  embedding.save(args.str("out"));
  std::cout << "registered object " << obj << " from " << views.size() << " views";
  if (with_mesh) std::cout << " (" << rendered << " rendered from " << args.str("mesh") << ")";
  std::cout << " in " << total_ms << " ms";
  if (with_mesh) std::cout << " (mesh and keypoints " << (total_ms - render_ms - encode_ms) << ", rendering " << render_ms
                           << ", encoding " << encode_ms << ")";
  std::cout << " -> " << args.str("out") << " (context: " << pcl_gaml::learn::contextSourceName(embedding.context_source)
            << ")\n";
  return kExitOk;
}

}  // namespace gaml_cli
