// The mesh files `gaml synth --mesh-dir` and `gaml register --mesh` read through Assimp:
// synth::loadUserMesh. The first byte picks the extension (Assimp chooses its importer by it).
#include "fuzz_util.h"
#include "pcl_gaml/synth/user_meshes.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const char* const kExt[] = {"obj", "ply", "stl", "off", "dae", "3ds", "glb", "gltf", "ac"};
  if (size < 1) return 0;
  const std::string path = gaml_fuzz::pathOf(std::string("mesh.") + kExt[data[0] % 9]);
  gaml_fuzz::writeFile(path, data + 1, size - 1);
  return gaml_fuzz::run([&] { pcl_gaml::synth::loadUserMesh(path, 0.001f); });
}
