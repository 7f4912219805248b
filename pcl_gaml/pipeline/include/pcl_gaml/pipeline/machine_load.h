#pragma once
/// \file machine_load.h
/// How busy the other processes keep the machine's cores (Linux /proc/stat), for stages that
/// can use a second thread when a core is free and should not when it is not (the dense
/// search and the network: GamlPoseEstimationConfig::search_threads, network_threads = 0).
///
///   const int threads = pcl_gaml::threadsForCurrentLoad(2);  // 2 when a core is free, else 1
#include <cstdint>
#include <string>

namespace pcl_gaml {

/// The machine's CPU time in clock ticks, from /proc/stat's "cpu" line: busy (user, nice,
/// system, irq, softirq, steal) and all of it (busy, idle and iowait).
struct CpuTicks {
  uint64_t busy = 0, total = 0;
};
/// Parses /proc/stat's first line ("cpu  user nice system idle iowait irq softirq steal ...");
/// false when `line` is not one.
bool parseCpuTicks(const std::string& line, CpuTicks& out);

/// Cores' worth of CPU time the machine spent outside this process, measured between calls.
class OtherProcessesLoad {
 public:
  /// Since the last measurement at least `min_interval_s` ago: the busy ticks of the machine
  /// minus this process's (all its threads), over the wall time. Between, the last value;
  /// negative until a first interval is measured, or without /proc/stat.
  double sample(double min_interval_s = 0.1);

 private:
  bool started_ = false;
  uint64_t busy_ = 0, self_ = 0;
  double wall_s_ = 0.0;
  double last_ = -1.0;
};

/// Threads for a stage that may use up to `max_threads`, on `cores` cores of which other
/// processes keep `others_busy` busy: the free cores, rounded, at least 1 (unknown load,
/// negative: 1).
int threadsForLoad(double others_busy, int cores, int max_threads);

/// threadsForLoad() with the hardware's cores and the load measured by one process-wide
/// OtherProcessesLoad (safe to call from several threads).
int threadsForCurrentLoad(int max_threads);

}  // namespace pcl_gaml
