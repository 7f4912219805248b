#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <vector>

#include "heap_reserve.h"
#include "pcl_gaml/learn/runtime.h"

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#endif

namespace pcl_gaml::learn {

void detail::keepFreedMemory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

void reserveHeap(std::size_t bytes) {
#if defined(__GLIBC__)
  static std::once_flag once;
  std::call_once(once, [bytes] {
    detail::keepFreedMemory();
    // Blocks under the 32 MB above come from the heap (a larger one would be mapped on its
    // own and unmapped when freed); freed, they join the heap's top, which stays mapped
    // below the 1 GB trim threshold.
    constexpr std::size_t kBlock = std::size_t{16} << 20, kPage = 4096;
    std::vector<void*> blocks;
    for (std::size_t done = 0; done < bytes; done += kBlock) {
      void* block = std::malloc(kBlock);
      if (block == nullptr) break;
      const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(block) + kPage - 1) & ~(kPage - 1);
      const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(block) + kBlock) & ~(kPage - 1);
      madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // a hint: may be refused
      // One write per page faults it in (volatile: not dropped as a store to memory freed below).
      volatile char* bytes_of = static_cast<volatile char*>(block);
      for (std::size_t i = 0; i < kBlock; i += kPage) bytes_of[i] = 0;
      blocks.push_back(block);
    }
    for (auto it = blocks.rbegin(); it != blocks.rend(); ++it) std::free(*it);
  });
#else
  (void)bytes;
#endif
}

}  // namespace pcl_gaml::learn
