#pragma once
// Shared helpers of the libFuzzer harnesses (tests/fuzz/fuzz_*.cpp, built with -DGAML_FUZZ=ON).
// Each harness writes the fuzz input to a file in a per-process folder and calls a loader.
// A pcl_gaml::Error (the loader refusing the file) is the expected outcome of a bad input; any
// other exception escapes and aborts, which libFuzzer reports as a crash, as it does a
// sanitizer report, a leak, a timeout or an allocation above -rss_limit_mb.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "pcl_gaml/error.h"

namespace gaml_fuzz {

namespace fs = std::filesystem;

/// A folder of this process's own: $GAML_FUZZ_TMP (default /dev/shm, else the temp dir) /
/// gaml_fuzz_<pid>, removed at exit.
inline const fs::path& workDir() {
  static const fs::path dir = [] {
    const char* env = std::getenv("GAML_FUZZ_TMP");
    fs::path base = env && *env ? fs::path(env) : fs::path("/dev/shm");
    std::error_code ec;
    if (!fs::is_directory(base, ec)) base = fs::temp_directory_path();
    fs::path d = base / ("gaml_fuzz_" + std::to_string(::getpid()));
    fs::remove_all(d, ec);
    fs::create_directories(d);
    std::atexit([] {
      std::error_code ec2;
      fs::remove_all(workDir(), ec2);
    });
    return d;
  }();
  return dir;
}

/// workDir()/rel, with its parent folders created.
inline std::string pathOf(const std::string& rel) {
  const fs::path p = workDir() / rel;
  fs::create_directories(p.parent_path());
  return p.string();
}

inline void writeFile(const std::string& path, const void* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out.good()) std::abort();  // the harness's own folder must be writable
}
inline void writeFile(const std::string& path, const std::string& text) {
  writeFile(path, text.data(), text.size());
}

/// Runs f; the project's own errors are a refusal, everything else escapes.
template <typename F>
int run(F&& f) {
  try {
    f();
  } catch (const pcl_gaml::Error&) {
  }
  return 0;
}

/// One input through a mesh reader of ours (io::readPly, io::readOff) as the file `name`:
/// what the reader returns must be a valid mesh.
template <typename Reader>
int fuzzMeshReader(const uint8_t* data, size_t size, const char* name, Reader&& read) {
  static const std::string path = pathOf(name);
  writeFile(path, data, size);
  return run([&] { read(path).validate(name); });
}

}  // namespace gaml_fuzz
