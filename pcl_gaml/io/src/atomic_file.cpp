#include "pcl_gaml/io/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pcl_gaml/error.h"

namespace fs = std::filesystem;

namespace pcl_gaml::io {

void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw IoError(target.parent_path().string(), "cannot create directory: " + ec.message());
  }
  // Unique per process and call, so parallel writers of different files never collide.
  // The temporary keeps the target's extension: some writers (OpenCV) pick the format by it.
  static std::atomic<unsigned> counter{0};
  const fs::path tmp = target.parent_path() /
      (".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++) + "." +
       target.filename().string());
  try {
    write(tmp.string());
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  if (!fs::exists(tmp)) throw IoError(path, "writer produced no file");
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw IoError(path, "cannot rename temporary file into place");
  }
}

void writeFileAtomically(const std::string& path, const std::string& content) {
  writeAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw IoError(tmp, "cannot open for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) throw IoError(tmp, "write failed (disk full?)");
  });
}

std::string readFile(const std::string& path) {
  if (!fs::exists(path)) throw IoError(path, "file not found");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace pcl_gaml::io
