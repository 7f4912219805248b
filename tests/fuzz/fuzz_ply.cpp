// PLY (ASCII, binary little and big endian): io::readPly.
#include "fuzz_util.h"
#include "pcl_gaml/io/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return gaml_fuzz::fuzzMeshReader(data, size, "mesh.ply", pcl_gaml::io::readPly);
}
