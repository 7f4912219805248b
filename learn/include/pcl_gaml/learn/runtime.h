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

}  // namespace pcl_gaml::learn
