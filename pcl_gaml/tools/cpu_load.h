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

/// How the busy processes are made.
enum class Competitor {
  /// Fresh processes (posix_spawn of /bin/sh running an arithmetic loop that ends when this
  /// process is gone): they share none of this process's memory, as another program on the
  /// machine would not. The default since session 35.
  kFresh,
  /// Copies of this process (fork, then an arithmetic loop), as before session 35: every page
  /// this process had then is shared copy-on-write, so its first write to each afterwards
  /// faults and copies it (gaml bench --load measured about 48 000 more page faults over its
  /// 20 loaded frames), which a real competitor would not cost it.
  kForked,
};

class CpuLoad {
 public:
  /// Starts `processes` busy processes (each burns CPU until stopped, and ends with this
  /// process). Throws pcl_gaml::Error when they cannot be started.
  explicit CpuLoad(int processes, Competitor kind = Competitor::kFresh);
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
