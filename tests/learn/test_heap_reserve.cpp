// learn::reserveHeap: the reserve is touched now, kept in the heap when freed, and a later
// buffer that fits in it faults (almost) no page in; a buffer outside the heap still does.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "pcl_gaml/learn/runtime.h"

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/resource.h>
#include <unistd.h>
#endif

namespace {

#if defined(__GLIBC__)
long residentPages() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return resident;
}

long minorFaults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

// Pages of a fresh `bytes` buffer from malloc that faulted in when each was written once.
long faultsToTouch(std::size_t bytes, long page) {
  const long before = minorFaults();
  auto* buffer = static_cast<volatile char*>(std::malloc(bytes));
  if (buffer == nullptr) return -1;
  for (std::size_t i = 0; i < bytes; i += static_cast<std::size_t>(page)) buffer[i] = 1;
  const long faults = minorFaults() - before;
  std::free(const_cast<char*>(buffer));
  return faults;
}
#endif

}  // namespace

TEST(HeapReserve, LaterBuffersTakePagesAlreadyInTheProcess) {
#if !defined(__GLIBC__)
  GTEST_SKIP() << "the reserve is glibc's heap";
#else
  const long page = sysconf(_SC_PAGESIZE);
  const std::size_t reserve = std::size_t{64} << 20, buffer = std::size_t{24} << 20;
  const long pages = static_cast<long>(buffer) / page;
  // The counter sees faults: a 40 MB buffer is mapped on its own (above the heap's 32 MB),
  // fresh, so nearly every page faults in.
  pcl_gaml::learn::configureRuntime(1);
  EXPECT_GT(faultsToTouch(std::size_t{40} << 20, page), 9 * (std::size_t{40} << 20) / page / 10);

  const long resident_before = residentPages();
  pcl_gaml::learn::reserveHeap(reserve);
  const long resident_after = residentPages();
  EXPECT_GE(static_cast<double>(resident_after - resident_before) * page, 0.9 * reserve) << "not touched";
  EXPECT_GE(static_cast<double>(mallinfo2().fordblks), 0.9 * reserve) << "not kept free in the heap";
  EXPECT_LT(faultsToTouch(buffer, page), pages / 20);
  EXPECT_LT(faultsToTouch(buffer, page), pages / 20);  // and again: freed, it stays

  // Once per process: a second call adds nothing.
  const long resident_again = residentPages();
  pcl_gaml::learn::reserveHeap(reserve);
  EXPECT_LT(static_cast<double>(residentPages() - resident_again) * page, 0.1 * reserve);
#endif
}
