#pragma once
/// \file runtime.h
/// Process-wide settings for the learned stages.

#include <cstddef>
#include <string>

namespace pcl_gaml::learn {

/// How the networks' MLPs are computed without gradients (estimation and registration).
/// Training always computes in float32 through LibTorch's own products.
enum class NetworkMath {
  kFloat32,   ///< float32 products through LibTorch's BLAS (OpenBLAS): every answer up to session 28
  kOneDnn,    ///< the default: float32 products through oneDNN, the same maths summed in another
              ///< order (about 1e-7 apart); the keypoint decoder about 1.8x faster
  kMixed,     ///< the keypoint decoder's MLP (its point x keypoint x edge rows, most of the work) in
              ///< bfloat16, everything else as kOneDnn
  kBFloat16,  ///< every MLP's products in bfloat16 through oneDNN (8-bit mantissas, sums in float32)
};             // (kMixed and kBFloat16 are fast only on a CPU with AVX-512 BF16: hasNativeBFloat16())

/// Sets the math of every network pass that follows, process-wide (default: kOneDnn), except
/// in a thread holding a ScopedNetworkMath.
///
///   pcl_gaml::learn::setNetworkMath(pcl_gaml::learn::NetworkMath::kOneDnn);
void setNetworkMath(NetworkMath math);
NetworkMath networkMath();
/// The math of this thread's network passes for the life of this object (the process-wide
/// setting elsewhere and after it). MetaTrainer::evaluate holds one for float32, so that a
/// training run's validation losses do not depend on the setting.
///
///   {
///     pcl_gaml::learn::ScopedNetworkMath exact(pcl_gaml::learn::NetworkMath::kFloat32);
///     prediction = model.predict(seeds, embedding);
///   }
class ScopedNetworkMath {
 public:
  explicit ScopedNetworkMath(NetworkMath math);
  ~ScopedNetworkMath();
  ScopedNetworkMath(const ScopedNetworkMath&) = delete;
  ScopedNetworkMath& operator=(const ScopedNetworkMath&) = delete;

 private:
  int previous_;
};
/// "float32" | "onednn" | "mixed" | "bfloat16"; anything else throws InvalidInput naming the value.
NetworkMath networkMathFromName(const std::string& name);
const char* networkMathName(NetworkMath math);
/// True when this CPU multiplies bfloat16 natively (AVX-512 BF16).
bool hasNativeBFloat16();

/// Sets LibTorch's intra-op threads (it starts with 1) and keeps freed tensor memory in the
/// process: glibc returns large blocks to the kernel on free by default, and re-faulting
/// those pages made the backbone 5x slower on the VMs we measured (52 ms -> 10 ms per
/// frame; `bench_learn`). Call once at start-up, before the first model.
///
///   pcl_gaml::learn::configureRuntime(2);
void configureRuntime(int threads);
/// Grows the calling thread's heap by `bytes` of memory touched now (in 16 MB blocks, with
/// transparent huge pages asked for where the kernel gives them on request) and frees it
/// again, keeping it mapped (it also makes the settings of configureRuntime() that keep freed
/// memory). Later allocations that fit nowhere in the freed heap, as a frame's 10 MB network
/// buffers after a registration or after small long-lived allocations split the free space,
/// are then carved from pages already in the process instead of faulting fresh ones in: in
/// gaml bench, 500-6000 faults of 4 KB (1-25 ms) in a few crop frames of each 20. Once per
/// process: a later call does nothing. The process keeps `bytes` more resident.
///
///   pcl_gaml::learn::reserveHeap(std::size_t{128} << 20);
void reserveHeap(std::size_t bytes);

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
