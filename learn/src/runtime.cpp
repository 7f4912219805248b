#include "pcl_gaml/learn/runtime.h"

#include <torch/torch.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace pcl_gaml::learn {

namespace {
int configured_threads = 1;
}  // namespace

int runtimeThreads() { return configured_threads; }

void configureRuntime(int threads) {
  if (threads > 0) {
    torch::set_num_threads(threads);
    configured_threads = threads;
  }
#if defined(__GLIBC__)
  // Serve tensors up to 32 MB from the heap, and keep up to 1 GB of freed heap mapped.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

int intraOpThreads() { return torch::get_num_threads(); }

IntraOpThreads::IntraOpThreads(int threads) {
  if (threads < 1) return;
  const int current = torch::get_num_threads();
  if (current == threads) return;
  torch::set_num_threads(threads);
  previous_ = current;
}

IntraOpThreads::~IntraOpThreads() {
  if (previous_ > 0) torch::set_num_threads(previous_);
}

}  // namespace pcl_gaml::learn
