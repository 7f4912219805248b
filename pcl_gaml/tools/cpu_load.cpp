#include "cpu_load.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "pcl_gaml/error.h"

namespace gaml_cli {

namespace {

// The child of a multi-threaded process may only do async-signal-safe work: plain arithmetic
// and system calls, no allocation, no locks.
[[noreturn]] void spin() {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  volatile double x = 1.0;
  for (;;) {
    for (int i = 0; i < 1000000; ++i) x = x * 1.0000001 + 1e-9;
    if (getppid() == 1) _exit(0);  // the parent died before PR_SET_PDEATHSIG was set
  }
}

}  // namespace

CpuLoad::CpuLoad(int processes) {
  for (int i = 0; i < processes; ++i) {
    const pid_t pid = fork();
    if (pid == 0) spin();
    if (pid < 0) {
      const std::string why = std::strerror(errno);
      stop();
      throw pcl_gaml::Error("gaml bench --load: could not start a competitor process: " + why);
    }
    pids_.push_back(pid);
  }
}

CpuLoad::~CpuLoad() { stop(); }

void CpuLoad::stop() {
  for (pid_t pid : pids_) kill(pid, SIGKILL);
  for (pid_t pid : pids_) waitpid(pid, nullptr, 0);
  pids_.clear();
}

double loadAverage() {
  std::ifstream in("/proc/loadavg");
  double load = -1.0;
  if (!(in >> load)) return -1.0;
  return load;
}

std::string busyMachineWarning(const std::string& program, double load, int cores, int threads) {
  if (threads <= 1 || cores < 1 || !(load >= cores - 0.5)) return "";
  std::ostringstream os;
  os.precision(2);
  os << std::fixed << program << ": warning: the machine is busy (load average " << load << " on " << cores
     << " cores): " << threads
     << " LibTorch threads stall beside other processes (7x slower per training iteration in "
        "scripts/train_under_load, against 1.6x with one thread); --threads 1 is faster here";
  return os.str();
}

}  // namespace gaml_cli
