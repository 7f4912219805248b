// PLY (ASCII, binary little and big endian): io::readPly.
#include "fuzz_util.h"
#include "pcl_gaml/io/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = gaml_fuzz::pathOf("mesh.ply");
  gaml_fuzz::writeFile(path, data, size);
  return gaml_fuzz::run([] {
    const pcl_gaml::TriangleMesh mesh = pcl_gaml::io::readPly(path);
    mesh.validate("fuzz_ply");  // what readPly returns is a valid mesh
  });
}
