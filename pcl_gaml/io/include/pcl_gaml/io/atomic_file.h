#pragma once
/// \file atomic_file.h
/// Atomic writes: write to a temporary file beside the target, then rename, so that an
/// interrupted run never leaves a half-written model, checkpoint or dataset file.
#include <functional>
#include <string>

namespace pcl_gaml::io {

/// Calls `write(tmp_path)`, which must create tmp_path, then renames it onto `path`.
/// Creates missing parent directories. On any exception the temporary is removed and
/// the exception propagates; `path` is then untouched.
///
///   writeAtomically("model.gaml", [&](const std::string& tmp) { save(tmp); });
void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write);

/// Writes `content` to `path` atomically (text or binary bytes).
void writeFileAtomically(const std::string& path, const std::string& content);

/// True for the name of a temporary writeAtomically makes (".tmp.<pid>.<n>.<name>"); `pid`
/// then holds the writer's process id.
bool isAtomicTemporary(const std::string& filename, long* pid = nullptr);

/// A process killed mid-write leaves its temporary beside the target. Nothing reads those
/// (the target is untouched), but a re-run removes them: the temporaries beside `path`
/// (".tmp.<pid>.<n>.<filename of path>") whose writer is gone. A live writer's (this
/// process's, a parallel run's) are kept. Returns how many were removed.
int removeStaleTemporaries(const std::string& path);

/// The same for every stale temporary (file or folder) in the folder `dir`, and with
/// `recursive` in its sub-folders. A missing `dir` has none.
int removeStaleTemporariesIn(const std::string& dir, bool recursive);

/// Reads a whole file; throws IoError naming the path when it is missing or unreadable.
std::string readFile(const std::string& path);

}  // namespace pcl_gaml::io
