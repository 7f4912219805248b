// Images (PNG, JPEG, ... whatever OpenCV decodes): io::readColor, readDepth (16-bit), readMask.
#include "fuzz_util.h"
#include "pcl_gaml/io/image.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = gaml_fuzz::pathOf("image.png");
  gaml_fuzz::writeFile(path, data, size);
  gaml_fuzz::run([] { pcl_gaml::io::readColor(path); });
  gaml_fuzz::run([] { pcl_gaml::io::readDepth(path, 0.1); });
  gaml_fuzz::run([] { pcl_gaml::io::readMask(path); });
  return 0;
}
