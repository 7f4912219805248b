#pragma once
// A CPU-bound competitor for benchmarks (gaml bench --load): one busy process per core,
// started and stopped around the part to be timed, as another program on the machine would
// be (a renderer, a build). Processes, not threads, so the pipeline's own thread pools see a
// machine that is busy, not a process that is.
#include <sys/types.h>

#include <string>
#include <vector>

namespace gaml_cli {

/// The machine's 1-minute load average (/proc/loadavg); negative when it cannot be read.
double loadAverage();

/// What a long job (train, eval) tells the user before it starts: with more than one LibTorch
/// thread on a machine whose other processes already fill the cores (`load`, the 1-minute
/// load average, at least cores - 0.5), the team stalls at every barrier
/// (scripts/train_under_load measured 7x per training iteration with 2 threads, 1.6x with
/// one). Empty when there is nothing to say.
std::string busyMachineWarning(const std::string& program, double load, int cores, int threads);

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
