#include "pcl_gaml/io/atomic_file.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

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

namespace {

// ".tmp." digits "." digits "." name: the offset of name (0 when `filename` is not one).
size_t temporaryNameOffset(const std::string& filename, long* pid) {
  if (filename.rfind(".tmp.", 0) != 0) return 0;
  size_t at = 5;
  for (int k = 0; k < 2; ++k) {
    const size_t begin = at;
    while (at < filename.size() && filename[at] >= '0' && filename[at] <= '9') ++at;
    if (at == begin || at - begin > 18 || at >= filename.size() || filename[at] != '.') return 0;
    if (k == 0 && pid) *pid = std::strtol(filename.c_str() + begin, nullptr, 10);
    ++at;
  }
  return at < filename.size() ? at : 0;
}

// Gone: no process has that id (EPERM: one does, of another user).
bool writerGone(long pid) {
  if (pid <= 0) return false;
  if (pid == static_cast<long>(::getpid())) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

bool removeIfStale(const fs::path& p) {
  long pid = 0;
  if (temporaryNameOffset(p.filename().string(), &pid) == 0 || !writerGone(pid)) return false;
  std::error_code ec;
  fs::remove_all(p, ec);
  return !ec;
}

}  // namespace

bool isAtomicTemporary(const std::string& filename, long* pid) { return temporaryNameOffset(filename, pid) != 0; }

int removeStaleTemporaries(const std::string& path) {
  const fs::path target(path);
  const std::string name = target.filename().string();
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  int removed = 0;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string f = it->path().filename().string();
    // ".tmp.<pid>.<n>." + name: what writeAtomically makes for this target.
    const size_t offset = temporaryNameOffset(f, nullptr);
    if (offset != 0 && f.compare(offset, std::string::npos, name) == 0)
      removed += removeIfStale(it->path());
  }
  return removed;
}

int removeStaleTemporariesIn(const std::string& dir, bool recursive) {
  std::error_code ec;
  int removed = 0;
  std::vector<fs::path> below;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (removeIfStale(it->path())) {
      ++removed;
      continue;
    }
    std::error_code type_ec;
    if (recursive && it->is_directory(type_ec) && !it->is_symlink(type_ec)) below.push_back(it->path());
  }
  for (const fs::path& p : below) removed += removeStaleTemporariesIn(p.string(), true);
  return removed;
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
