// gaml register: context views of an object -> a reusable object embedding file.
#include <chrono>
#include <iostream>
#include <random>

#include "cli.h"
#include "commands.h"
#include "pcl_gaml/io/dataset.h"
#include "pcl_gaml/error.h"
#include "pipeline_args.h"

namespace gaml_cli {

int runRegister(const std::vector<std::string>& argv) {
  Args args("register",
            "Register a new object from annotated views (no fine-tuning): writes its embedding, which\n"
            "`gaml estimate --embedding` reuses. Views are drawn from the object's images in a dataset.");
  args.required("data", "BOP dataset root (or Linemod_preprocessed root) holding the context views")
      .option("split", "train", "split folder")
      .required("object", "object id")
      .option("views", "8", "number of context views")
      .required("out", "embedding file to write");
  declarePipelineArgs(args);
  if (!args.parse(argv)) return kExitOk;
  const int obj = args.integer("object"), n = args.integer("views");
  if (n < 1) throw UsageError("gaml register: --views must be at least 1");
  auto estimator = makeEstimator(args);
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
  std::vector<pcl_gaml::AnnotatedView> views;
  for (const auto& k : keys) views.push_back(dataset->loadView(k, obj));
  const auto t0 = std::chrono::steady_clock::now();
  estimator->setContext(views, dataset->loadModel(obj));
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  estimator->objectEmbedding().save(args.str("out"));
  std::cout << "registered object " << obj << " from " << views.size() << " views in " << ms << " ms -> "
            << args.str("out") << "\n";
  return kExitOk;
}

}  // namespace gaml_cli
