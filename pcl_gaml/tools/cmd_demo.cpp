// gaml demo: the README's main job. Generates a small set of objects never used in training
// (new objects of training categories and of novel categories), registers each from a few
// views with the shipped model, estimates its pose in the others, prints the table and
// writes overlays.
#include <iostream>

#include "cli.h"
#include "commands.h"
#include "eval_report.h"
#include "pcl_gaml/io/dataset.h"
#include "pcl_gaml/synth/categories.h"
#include "pcl_gaml/synth/dataset_generator.h"
#include "pipeline_args.h"
#include "progress.h"

namespace gaml_cli {

int runDemo(const std::vector<std::string>& argv) {
  Args args("demo",
            "Few-shot 6D pose on objects the shipped model never saw: 3 training categories and 3 novel\n"
            "ones, 2 new objects each, 4 context views and 4 targets per object.");
  args.option("out", "out/demo", "output folder (dataset, tables, overlays)")
      .option("categories", "mug,chair,table,laptop,sofa,car", "categories to generate")
      .option("objects", "2", "objects per category")
      .option("context-views", "4", "context views per object")
      .option("targets", "4", "targets per object");
  declarePipelineArgs(args);
  if (!args.parse(argv)) return kExitOk;

  auto estimator = makeEstimator(args);  // first: a missing model fails before any work
  pcl_gaml::synth::DatasetConfig dc;
  dc.out = args.str("out") + "/data";
  dc.scene.preset = pcl_gaml::synth::Preset::Pbr;
  dc.categories = args.list("categories");
  for (const auto& c : dc.categories)
    if (!pcl_gaml::synth::isProceduralCategory(c)) throw UsageError("gaml demo: --categories: unknown '" + c + "'");
  dc.objects_per_category = args.integer("objects");
  dc.images_per_object = args.integer("context-views") + args.integer("targets");
  dc.split = "test";  // test objects are generated from other seeds than any training object
  dc.seed = 2026;
  pcl_gaml::synth::DatasetGenerator generator(dc);
  ProgressPrinter synth_progress("demo: synth", "scenes");
  generator.setProgressCallback([&](int done, int total) { synth_progress(done, total); });
  generator.run();

  EvalRequest req;
  req.config.context_views = args.integer("context-views");
  const auto novel = pcl_gaml::synth::categorySplit("pbr", true);
  req.config.novel_categories = {novel.begin(), novel.end()};
  req.config.seed = static_cast<unsigned>(args.integer("seed"));
  req.out_dir = args.str("out");
  const auto dataset = pcl_gaml::io::openDataset(dc.out, dc.split);
  // Under mpirun the demo runs on rank 0 alone (gaml's main), so its evaluation is not split.
  const EvalReport report = runEvaluation(*dataset, *estimator, req, pcl_gaml::parallel::Communicator::self());
  std::cout << report.markdown << "\nTables, bar chart and " << report.evaluation.overlays.size()
            << " overlays (truth: red outline and triangles; estimate: green outline, yellow circles) in "
            << args.str("out") << "/\n"
            << "Model: " << (args.str("model").empty() ? defaultModelPath() : args.str("model"))
            << " (share/doc/RESULTS.md says what it achieves and how it was trained)\n";
  return kExitOk;
}

}  // namespace gaml_cli
