// machine_load.h: /proc/stat read right, the thread choice, and another process's work seen.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "pcl_gaml/pipeline/machine_load.h"

using namespace pcl_gaml;

TEST(MachineLoad, ProcStatsCpuLineIsBusyAndTotalTicks) {
  CpuTicks t;
  // user nice system idle iowait irq softirq steal guest guest_nice
  ASSERT_TRUE(parseCpuTicks("cpu  100 2 30 500 7 1 4 3 50 0", t));
  EXPECT_EQ(t.busy, 100u + 2 + 30 + 1 + 4 + 3);  // guest time is already inside user
  EXPECT_EQ(t.total, t.busy + 500 + 7);
  ASSERT_TRUE(parseCpuTicks("cpu 10 0 5 85", t));  // old kernels: four fields
  EXPECT_EQ(t.busy, 15u);
  EXPECT_EQ(t.total, 100u);
  EXPECT_FALSE(parseCpuTicks("cpu0 100 2 30 500 7 1 4 3", t));
  EXPECT_FALSE(parseCpuTicks("intr 12345", t));
  EXPECT_FALSE(parseCpuTicks("cpu 1 2", t));
  EXPECT_FALSE(parseCpuTicks("", t));
}

TEST(MachineLoad, ThreadsAreTheFreeCoresRounded) {
  EXPECT_EQ(threadsForLoad(0.1, 2, 2), 2);
  EXPECT_EQ(threadsForLoad(0.4, 2, 2), 2);
  EXPECT_EQ(threadsForLoad(0.6, 2, 2), 1);
  EXPECT_EQ(threadsForLoad(1.9, 2, 2), 1);
  EXPECT_EQ(threadsForLoad(5.0, 2, 2), 1);  // never fewer than one
  EXPECT_EQ(threadsForLoad(0.0, 8, 4), 4);  // never more than asked for
  EXPECT_EQ(threadsForLoad(3.2, 8, 8), 5);
  EXPECT_EQ(threadsForLoad(-1.0, 2, 2), 1);  // unknown: one
  EXPECT_EQ(threadsForLoad(0.0, 2, 1), 1);
  EXPECT_EQ(threadsForCurrentLoad(1), 1);
  const int now = threadsForCurrentLoad(2);
  EXPECT_TRUE(now == 1 || now == 2) << now;
}

// A child process spinning on a core for 0.6 s is at least half a core of others' work.
// (Nothing is asserted of an idle machine: ctest runs other tests beside this one.)
TEST(MachineLoad, AnotherProcessKeepingACoreBusyIsSeen) {
  OtherProcessesLoad load;
  EXPECT_LT(load.sample(), 0.0);  // no interval yet
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(600);
    volatile double x = 1.0;
    while (std::chrono::steady_clock::now() < end)
      for (int i = 0; i < 100000; ++i) x = x * 1.0000001 + 1e-9;
    _exit(0);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  load.sample(0.0);  // the interval starts with the child running
  std::this_thread::sleep_for(std::chrono::milliseconds(450));
  const double others = load.sample(0.1);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_GE(others, 0.5);
  EXPECT_EQ(load.sample(10.0), others);  // within the interval: the last value
}
