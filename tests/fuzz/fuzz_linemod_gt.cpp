// Linemod_preprocessed data/01/gt.yml, read by io::LinemodPreprocessedDataset.
#include "fuzz_dataset_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return gaml_fuzz::fuzzLinemod("data/01/gt.yml", data, size);
}
