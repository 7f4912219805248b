#pragma once
// A CPU-bound competitor for benchmarks (gaml bench --load): one busy process per core,
// started and stopped around the part to be timed, as another program on the machine would
// be (a renderer, a build). Processes, not threads, so the pipeline's own thread pools see a
// machine that is busy, not a process that is.
#include <sys/types.h>

#include <vector>

namespace gaml_cli {

class CpuLoad {
 public:
  /// Starts `processes` busy processes (each spins on arithmetic until stopped, and dies with
  /// this process). Throws pcl_gaml::Error when fork fails.
  explicit CpuLoad(int processes);
  /// Stops them (SIGKILL, reaped).
  ~CpuLoad();
  CpuLoad(const CpuLoad&) = delete;
  CpuLoad& operator=(const CpuLoad&) = delete;

  const std::vector<pid_t>& pids() const { return pids_; }

 private:
  void stop();
  std::vector<pid_t> pids_;
};

}  // namespace gaml_cli
