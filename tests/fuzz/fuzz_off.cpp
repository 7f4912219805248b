// OFF (ASCII; keyword variants, vertex and face colours): io::readOff.
#include "fuzz_util.h"
#include "pcl_gaml/io/off.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return gaml_fuzz::fuzzMeshReader(data, size, "mesh.off", pcl_gaml::io::readOff);
}
