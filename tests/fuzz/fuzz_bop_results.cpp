// BOP results CSV: eval::readBopResults.
#include "fuzz_util.h"
#include "pcl_gaml/eval/bop_results.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = gaml_fuzz::pathOf("results.csv");
  gaml_fuzz::writeFile(path, data, size);
  return gaml_fuzz::run([] { pcl_gaml::eval::readBopResults(path); });
}
