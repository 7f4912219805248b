#include <unistd.h>

#include <filesystem>

#include "pipeline_args.h"

namespace gaml_cli {

std::string defaultModelPath() {
  namespace fs = std::filesystem;
  const std::string name = "models/gaml_pbr_gnn.model";
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  // Build tree: <src>/build/pcl_gaml/tools/gaml -> <src>/share; install: <prefix>/bin/gaml.
  for (fs::path dir = exe.parent_path(); !dir.empty() && dir != dir.root_path(); dir = dir.parent_path()) {
    if (fs::exists(dir / "share" / name)) return (dir / "share" / name).string();
    if (fs::exists(dir / "share/pcl_gaml" / name)) return (dir / "share/pcl_gaml" / name).string();
  }
#ifdef GAML_SOURCE_DIR
  if (fs::exists(fs::path(GAML_SOURCE_DIR) / "share" / name)) return (fs::path(GAML_SOURCE_DIR) / "share" / name).string();
#endif
  return "share/" + name;  // relative: the error message will name it
}

}  // namespace gaml_cli
