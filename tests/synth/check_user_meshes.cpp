// check_user_meshes: loads mesh files through pcl_gaml's user-mesh loader and prints one
// tab-separated line per file, for scripts that build mesh collections (scripts/real_meshes):
//   ok <TAB> file <TAB> triangles <TAB> vertices <TAB> size_m <TAB> has_colours <TAB> load_ms
//   skip <TAB> file <TAB> reason
// Usage: check_user_meshes [--scale S] [--max-triangles N] [--max-size M] < list-of-files
// A mesh over N triangles (default 200000) or with a bounding-box diagonal above M metres
// (default: no bound besides loadUserMesh's) is skipped; so is one loadUserMesh refuses.
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <string>

#include "pcl_gaml/error.h"
#include "pcl_gaml/synth/user_meshes.h"

int main(int argc, char** argv) {
  float scale = 1.f;
  long max_triangles = 200000;
  double max_size = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--scale" && i + 1 < argc) {
      scale = std::strtof(argv[++i], nullptr);
    } else if (a == "--max-triangles" && i + 1 < argc) {
      max_triangles = std::atol(argv[++i]);
    } else if (a == "--max-size" && i + 1 < argc) {
      max_size = std::strtod(argv[++i], nullptr);
    } else {
      std::cerr << "usage: check_user_meshes [--scale S] [--max-triangles N] [--max-size M] < files\n";
      return 2;
    }
  }
  std::string file;
  while (std::getline(std::cin, file)) {
    if (file.empty()) continue;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      const pcl_gaml::TriangleMesh m = pcl_gaml::synth::loadUserMesh(file, scale);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (static_cast<long>(m.faces.size()) > max_triangles) {
        std::cout << "skip\t" << file << "\t" << m.faces.size() << " triangles, above " << max_triangles << "\n";
        continue;
      }
      const double size = m.boundingBox().diagonal().norm();
      if (max_size > 0 && size > max_size) {
        std::cout << "skip\t" << file << "\tsize (bounding-box diagonal) " << size << " m, above " << max_size << " m\n";
        continue;
      }
      std::cout << "ok\t" << file << "\t" << m.faces.size() << "\t" << m.vertices.size() << "\t" << size << "\t" << (m.colors.empty() ? 0 : 1) << "\t" << ms << "\n";
    } catch (const pcl_gaml::Error& e) {
      std::string why = e.what();
      for (char& c : why)
        if (c == '\t' || c == '\n') c = ' ';
      std::cout << "skip\t" << file << "\t" << why << "\n";
    }
  }
  return 0;
}
