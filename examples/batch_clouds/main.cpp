// batch_clouds: GAML over a folder of organized PCD files -> BOP results CSV.
//
// usage: batch_clouds --input DIR --out results.csv
//                     (--embedding OBJ.emb | --data BOP_ROOT --object N [--views 8] [--context-split train])
//                     [--model M]
//        batch_clouds --make-demo-folder DIR --data BOP_ROOT [--split test] [--max-images 0]
//
// Each DIR/*.pcd is an organized cloud (PointXYZRGBNormal, or PointXYZRGB whose normals are
// estimated); SSSSSS_IIIIII.pcd names scene and image in the CSV. A bad file (unreadable,
// unorganized, empty, all NaN) is reported by name and skipped; the exit code is then 1.
#include <filesystem>
#include <iostream>

#include "batch_clouds.h"
#include "example_common.h"
#include "pcl_gaml/error.h"

namespace {
using namespace gaml_examples;

int run(int argc, char** argv) {
  Flags flags("batch_clouds",
              "usage: batch_clouds --input DIR --out results.csv (--embedding E | --data D --object N) [options]\n"
              "       batch_clouds --make-demo-folder DIR --data D [--split test]\n"
              "Estimates one object's pose in every organized PCD of a folder, writes a BOP results CSV.");
  flags.option("input", "", "folder of organized .pcd files")
      .option("out", "results_bop.csv", "BOP results CSV to write")
      .option("embedding", "", "object embedding file (from `gaml register`)")
      .option("data", "", "BOP root: context views (with --object), or the demo's source")
      .option("object", "", "object id, registered from --views images of --context-split")
      .option("views", "8", "context views")
      .option("context-split", "train", "split of the context views")
      .option("model", "", "model file (default: share/models/gaml_pbr_gnn.model)")
      .option("make-demo-folder", "", "write organized PCDs of --data/--split into this folder, then exit")
      .option("split", "test", "with --make-demo-folder: the split to convert")
      .option("max-images", "0", "with --make-demo-folder: at most this many images (0 = all)");
  if (!flags.parse(argc, argv)) return kExitOk;
  const std::string data = flags.str("data");
  if (!data.empty() && !std::filesystem::is_directory(data)) throw pcl_gaml::IoError(data, "no such dataset folder");

  if (!flags.str("make-demo-folder").empty()) {
    if (data.empty()) throw UsageError("--make-demo-folder needs --data");
    const auto dataset = pcl_gaml::io::openDataset(data, flags.str("split"));
    const auto files = makeDemoFolder(*dataset, flags.str("make-demo-folder"), flags.integer("max-images"));
    std::cout << "wrote " << files.size() << " organized PCD files to " << flags.str("make-demo-folder") << "\n";
    return kExitOk;
  }

  if (flags.str("input").empty()) throw UsageError("--input (or --make-demo-folder) is required (see --help)");
  const bool by_embedding = !flags.str("embedding").empty();
  if (by_embedding == !flags.str("object").empty())
    throw UsageError("give the object either as --embedding or as --data with --object");
  if (!by_embedding && data.empty()) throw UsageError("--object needs --data (the context views)");

  auto estimator = makeEstimator(flags.str("model"));
  int obj_id = 0;
  if (by_embedding) {
    estimator->setObjectEmbedding(flags.str("embedding"));
    obj_id = estimator->objectEmbedding().object_id;
  } else {
    obj_id = flags.integer("object");
    const auto context = pcl_gaml::io::openDataset(data, flags.str("context-split"));
    requireObject(*context, obj_id, data + " split '" + flags.str("context-split") + "'");
    estimator->setContext(contextViews(*context, obj_id, flags.integer("views")), context->loadModel(obj_id));
  }

  const BatchReport report = runBatch(flags.str("input"), *estimator, obj_id, &std::cerr);
  pcl_gaml::eval::writeBopResults(flags.str("out"), report.results);
  std::cout << report.files << " files: " << report.results.size() << " found, " << report.not_found
            << " not found, " << report.failures.size() << " failed; wrote " << flags.str("out") << "\n";
  for (const auto& f : report.failures) std::cout << "  failed: " << f << "\n";
  return report.failures.empty() ? kExitOk : kExitError;
}
}  // namespace

int main(int argc, char** argv) {
  return runMain("batch_clouds", [&] { return run(argc, argv); });
}
