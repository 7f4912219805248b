// The binary container of model, checkpoint and embedding files (learn/src/container.cpp), the
// model configuration JSON inside a model file, and ObjectEmbedding::load.
#include "../../learn/src/container.h"
#include "fuzz_util.h"
#include "pcl_gaml/learn/config.h"
#include "pcl_gaml/learn/types.h"

using namespace pcl_gaml::learn;

namespace {

void readAll(const std::string& path) {
  gaml_fuzz::run([&] {
    const detail::Container c = detail::readContainer(path, detail::FileKind::kModel);
    modelConfigFromJson(c.json, path);  // what GamlModel::load does before the weights
  });
  gaml_fuzz::run([&] { detail::readContainer(path, detail::FileKind::kCheckpoint); });
  gaml_fuzz::run([&] { ObjectEmbedding::load(path); });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = gaml_fuzz::pathOf("file.emb");
  gaml_fuzz::writeFile(path, data, size);
  readAll(path);
  // Again with the last 4 bytes replaced by the right CRC, so that mutations get past the
  // checksum to the sizes and the JSON.
  if (size >= 4) {
    std::string fixed(reinterpret_cast<const char*>(data), size - 4);
    const uint32_t crc = detail::crc32(fixed.data(), fixed.size());
    fixed.append(reinterpret_cast<const char*>(&crc), 4);  // little-endian hosts, as the format
    gaml_fuzz::writeFile(path, fixed);
    readAll(path);
  }
  return 0;
}
