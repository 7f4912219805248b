// gaml bench --load's competitor: its processes run and burn CPU while it lives, and are gone
// (killed and reaped, no zombie) once it is destroyed.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cpu_load.h"

namespace {

/// User + system CPU ticks of a process from /proc/<pid>/stat; -1 when it is not there.
long cpuTicks(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line)) return -1;
  // Fields after the command name "(...)": state is field 3, utime 14, stime 15.
  std::istringstream rest(line.substr(line.rfind(')') + 2));
  std::vector<std::string> f;
  for (std::string w; rest >> w;) f.push_back(w);
  return f.size() > 12 ? std::stol(f[11]) + std::stol(f[12]) : -1;
}

}  // namespace

class CpuLoadKinds : public ::testing::TestWithParam<gaml_cli::Competitor> {};

TEST_P(CpuLoadKinds, ProcessesBurnCpuUntilDestroyed) {
  std::vector<pid_t> pids;
  {
    const gaml_cli::CpuLoad load(2, GetParam());
    pids = load.pids();
    ASSERT_EQ(pids.size(), 2u);
    for (pid_t pid : pids) {
      // Busy: CPU time grows (waited for up to 20 s on a loaded machine; a tick is 10 ms).
      long ticks = 0;
      for (int i = 0; i < 200 && ticks < 2; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        ticks = cpuTicks(pid);
      }
      EXPECT_GE(ticks, 2) << "competitor " << pid << " is not running";
    }
  }
  for (pid_t pid : pids) {
    errno = 0;
    EXPECT_EQ(kill(pid, 0), -1) << "competitor " << pid << " still exists";
    EXPECT_EQ(errno, ESRCH);
  }
}

INSTANTIATE_TEST_SUITE_P(FreshAndForked, CpuLoadKinds,
                         ::testing::Values(gaml_cli::Competitor::kFresh, gaml_cli::Competitor::kForked));

namespace {
long minorFaults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}
// Minor faults while writing once to each page of `buffer`.
long faultsWriting(std::vector<char>& buffer) {
  const long before = minorFaults();
  for (size_t i = 0; i < buffer.size(); i += 4096) buffer[i] += 1;
  return minorFaults() - before;
}
}  // namespace

// A fresh competitor shares no memory with this process: writing to pages it already had
// costs no faults, where copies of it (fork) make every first write fault.
TEST(CpuLoad, FreshCompetitorsCostThisProcessNoFaults) {
  std::vector<char> buffer(32 << 20, 1);  // 8192 pages, touched now
  ASSERT_LT(faultsWriting(buffer), 100) << "pages already written fault no more";
  long fresh = 0, forked = 0;
  {
    const gaml_cli::CpuLoad load(2, gaml_cli::Competitor::kFresh);
    fresh = faultsWriting(buffer);
  }
  {
    const gaml_cli::CpuLoad load(2, gaml_cli::Competitor::kForked);
    forked = faultsWriting(buffer);
  }
  EXPECT_LT(fresh, 100);
  EXPECT_GT(forked, 8192 * 9 / 10) << "copy-on-write after fork: the counter sees the faults";
}

// The warning a long job prints on a busy machine: only with more than one thread and the
// cores already full, naming the load and the way out.
TEST(CpuLoad, BusyMachineWarningOnlyWhenTheCoresAreFullAndThreadsShareThem) {
  EXPECT_EQ(gaml_cli::busyMachineWarning("gaml train", 0.3, 2, 2), "");
  EXPECT_EQ(gaml_cli::busyMachineWarning("gaml train", 1.2, 2, 2), "");
  EXPECT_EQ(gaml_cli::busyMachineWarning("gaml train", 2.3, 2, 1), "") << "one thread does not stall";
  EXPECT_EQ(gaml_cli::busyMachineWarning("gaml train", -1.0, 2, 2), "") << "no /proc/loadavg: nothing to say";
  const std::string w = gaml_cli::busyMachineWarning("gaml train", 2.31, 2, 2);
  EXPECT_NE(w.find("gaml train: warning: the machine is busy (load average 2.31 on 2 cores)"), std::string::npos) << w;
  EXPECT_NE(w.find("--threads 1"), std::string::npos) << w;
  EXPECT_NE(gaml_cli::busyMachineWarning("gaml train", 1.5, 2, 2), "") << "cores - 0.5 counts as full";
  const double load = gaml_cli::loadAverage();
  EXPECT_GE(load, 0.0) << "/proc/loadavg is readable on Linux";
}
