// BOP train/000000/scene_gt.json, read by io::BopDataset (and everything it then loads).
#include "fuzz_dataset_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return gaml_fuzz::fuzzBop("train/000000/scene_gt.json", data, size);
}
