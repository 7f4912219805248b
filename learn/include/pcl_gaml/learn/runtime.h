#pragma once
/// \file runtime.h
/// Process-wide settings for the learned stages.

namespace pcl_gaml::learn {

/// Sets LibTorch's intra-op threads (it starts with 1) and keeps freed tensor memory in the
/// process: glibc returns large blocks to the kernel on free by default, and re-faulting
/// those pages made the backbone 5x slower on the VMs we measured (52 ms -> 10 ms per
/// frame; `bench_learn`). Call once at start-up, before the first model.
///
///   pcl_gaml::learn::configureRuntime(2);
void configureRuntime(int threads);
/// The threads configureRuntime() set (1 before it is called): what the pipeline's own
/// per-view work may use too.
int runtimeThreads();

/// LibTorch's intra-op threads now (configureRuntime's, or an IntraOpThreads scope's).
int intraOpThreads();

/// LibTorch's intra-op threads set to `threads` for the life of this object (a network pass
/// that should not wait for a core another process holds), then back to what they were.
/// Nothing changes when they already are `threads`, or when `threads` < 1. The outputs of a
/// network round differently on 1 and 2 threads (OpenBLAS sums in another order): a count
/// that follows the machine's load changes answers in their last bits only
/// (tests/pipeline: NetworkThreads).
///
///   {
///     pcl_gaml::learn::IntraOpThreads one(1);
///     prediction = model.predict(seeds, embedding);
///   }  // LibTorch's threads as before
class IntraOpThreads {
 public:
  explicit IntraOpThreads(int threads);
  ~IntraOpThreads();
  IntraOpThreads(const IntraOpThreads&) = delete;
  IntraOpThreads& operator=(const IntraOpThreads&) = delete;

 private:
  int previous_ = 0;  ///< 0: nothing to restore
};

}  // namespace pcl_gaml::learn
