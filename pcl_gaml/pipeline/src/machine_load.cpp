#include "pcl_gaml/pipeline/machine_load.h"

#include <sys/times.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

namespace pcl_gaml {

bool parseCpuTicks(const std::string& line, CpuTicks& out) {
  std::istringstream in(line);
  std::string name;
  if (!(in >> name) || name != "cpu") return false;
  uint64_t v[8] = {};  // user nice system idle iowait irq softirq steal (guest is inside user)
  int n = 0;
  while (n < 8 && in >> v[n]) ++n;
  if (n < 4) return false;
  out.busy = v[0] + v[1] + v[2] + v[5] + v[6] + v[7];
  out.total = out.busy + v[3] + v[4];
  return true;
}

double OtherProcessesLoad::sample(double min_interval_s) {
  const double now =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  if (started_ && now - wall_s_ < min_interval_s) return last_;
  std::ifstream stat("/proc/stat");
  std::string line;
  CpuTicks ticks;
  if (!std::getline(stat, line) || !parseCpuTicks(line, ticks)) return last_;
  struct tms self {};
  if (times(&self) == static_cast<clock_t>(-1)) return last_;
  const uint64_t own = static_cast<uint64_t>(self.tms_utime) + static_cast<uint64_t>(self.tms_stime);
  const double hz = static_cast<double>(sysconf(_SC_CLK_TCK));
  if (started_ && hz > 0 && ticks.busy >= busy_) {
    const double others = static_cast<double>(ticks.busy - busy_) - (static_cast<double>(own) - static_cast<double>(self_));
    last_ = std::max(0.0, others / hz / (now - wall_s_));
  }
  started_ = true;
  busy_ = ticks.busy;
  self_ = own;
  wall_s_ = now;
  return last_;
}

int threadsForLoad(double others_busy, int cores, int max_threads) {
  if (!(others_busy >= 0.0) || cores < 1) return 1;
  const int free_cores = static_cast<int>(std::floor(static_cast<double>(cores) - others_busy + 0.5));
  return std::max(1, std::min(max_threads, free_cores));
}

int threadsForCurrentLoad(int max_threads) {
  if (max_threads <= 1) return 1;  // nothing to decide: no /proc/stat read
  static std::mutex mutex;
  static OtherProcessesLoad load;
  double others;
  {
    std::lock_guard<std::mutex> lock(mutex);
    others = load.sample();
  }
  return threadsForLoad(others, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())), max_threads);
}

}  // namespace pcl_gaml
