#include "cpu_load.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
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

}  // namespace gaml_cli
