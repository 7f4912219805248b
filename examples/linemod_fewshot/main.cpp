// linemod_fewshot: the GAML paper's few-shot LineMOD protocol on novel objects.
//
// usage: linemod_fewshot --data LM_ROOT [--objects 13,14,15] [--views 8] [--context-split train]
//                        [--target-split test] [--gt-seg] [--max-targets 0] [--model M] [--out table.md]
//
// LM_ROOT is a BOP "lm" folder or a Linemod_preprocessed folder. Each object is registered
// from --views annotated images of the context split (no fine-tuning), then estimated in every
// image of the target split; the table gives ADD-0.1d (ADD-S-0.1d for eggbox and glue).
#include <filesystem>
#include <iostream>

#include "example_common.h"
#include "linemod_fewshot.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/atomic_file.h"

int main(int argc, char** argv) {
  using namespace gaml_examples;
  return runMain("linemod_fewshot", [&] {
    Flags flags("linemod_fewshot",
                "usage: linemod_fewshot --data LM_ROOT [options]\n"
                "Few-shot LineMOD: register each object from N train views, score ADD(-S)-0.1d on test.");
    flags.option("data", "", "BOP lm root or Linemod_preprocessed root (required)")
        .option("objects", "13,14,15", "object ids (novel: iron, lamp, phone)")
        .option("views", "8", "context views per object")
        .option("context-split", "train", "split of the context views")
        .option("target-split", "test", "split of the targets")
        .option("max-targets", "0", "targets per object (0 = all)")
        .flag("gt-seg", "segment with the ground-truth masks (the paper's protocol)")
        .option("model", "", "model file (default: share/models/gaml_pbr_gnn.model)")
        .option("out", "", "also write the table to this file");
    if (!flags.parse(argc, argv)) return kExitOk;
    if (flags.str("data").empty()) throw UsageError("--data is required (see --help)");
    // Before loading the model, so a wrong path is reported as such.
    if (!std::filesystem::is_directory(flags.str("data")))
      throw pcl_gaml::IoError(flags.str("data"), "no such dataset folder");

    LinemodFewshotOptions options;
    options.data = flags.str("data");
    options.objects = flags.integers("objects");
    options.views = flags.integer("views");
    options.context_split = flags.str("context-split");
    options.target_split = flags.str("target-split");
    options.max_targets = flags.integer("max-targets");
    options.gt_segmentation = flags.on("gt-seg");
    if (options.views < 1) throw UsageError("--views must be at least 1");

    auto estimator = makeEstimator(flags.str("model"));
    const LinemodFewshotReport report = runLinemodFewshot(options, *estimator, &std::cerr);
    std::cout << report.table();
    if (!flags.str("out").empty()) pcl_gaml::io::writeFileAtomically(flags.str("out"), report.table());
    return kExitOk;
  });
}
