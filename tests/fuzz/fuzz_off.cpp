// OFF (ASCII; keyword variants, vertex and face colours): io::readOff.
#include "fuzz_util.h"
#include "pcl_gaml/io/off.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = gaml_fuzz::pathOf("mesh.off");
  gaml_fuzz::writeFile(path, data, size);
  return gaml_fuzz::run([] {
    const pcl_gaml::TriangleMesh mesh = pcl_gaml::io::readOff(path);
    mesh.validate("fuzz_off");  // what readOff returns is a valid mesh
  });
}
