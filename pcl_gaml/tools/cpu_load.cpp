#include "cpu_load.h"

#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "pcl_gaml/error.h"

extern char** environ;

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

CpuLoad::CpuLoad(int processes, Competitor kind) {
  // The fresh loop: shell arithmetic, and every 20 000 steps a check that this process is
  // still there ($PPID; kill -0 sends nothing).
  static const char* const kLoop =
      "p=$PPID; while kill -0 $p 2>/dev/null; do i=0; while [ $i -lt 20000 ]; do i=$((i+1)); done; done";
  for (int i = 0; i < processes; ++i) {
    pid_t pid = -1;
    int error = 0;
    if (kind == Competitor::kFresh) {
      char* const child_argv[] = {const_cast<char*>("sh"), const_cast<char*>("-c"), const_cast<char*>(kLoop), nullptr};
      error = posix_spawn(&pid, "/bin/sh", nullptr, nullptr, child_argv, environ);
    } else {
      pid = fork();
      if (pid == 0) spin();
      if (pid < 0) error = errno;
    }
    if (error != 0) {
      const std::string why = std::strerror(error);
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
