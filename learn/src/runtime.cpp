#include "pcl_gaml/learn/runtime.h"

#include <torch/torch.h>

#include <atomic>

#include "heap_reserve.h"
#include "pcl_gaml/error.h"

namespace pcl_gaml::learn {

namespace {
int configured_threads = 1;
std::atomic<NetworkMath> network_math{NetworkMath::kOneDnn};  // session 29's default

thread_local int thread_math = -1;  // a ScopedNetworkMath's, or -1
}  // namespace

void setNetworkMath(NetworkMath math) { network_math.store(math); }
NetworkMath networkMath() { return thread_math >= 0 ? static_cast<NetworkMath>(thread_math) : network_math.load(); }

ScopedNetworkMath::ScopedNetworkMath(NetworkMath math) : previous_(thread_math) { thread_math = static_cast<int>(math); }
ScopedNetworkMath::~ScopedNetworkMath() { thread_math = previous_; }

NetworkMath networkMathFromName(const std::string& name) {
  if (name == "float32") return NetworkMath::kFloat32;
  if (name == "onednn") return NetworkMath::kOneDnn;
  if (name == "mixed") return NetworkMath::kMixed;
  if (name == "bfloat16") return NetworkMath::kBFloat16;
  throw InvalidInput("network math must be float32, onednn, mixed or bfloat16, got '" + name + "'");
}

const char* networkMathName(NetworkMath math) {
  switch (math) {
    case NetworkMath::kOneDnn: return "onednn";
    case NetworkMath::kMixed: return "mixed";
    case NetworkMath::kBFloat16: return "bfloat16";
    default: return "float32";
  }
}

bool hasNativeBFloat16() {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  return __builtin_cpu_supports("avx512bf16");
#else
  return false;
#endif
}

int runtimeThreads() { return configured_threads; }

void configureRuntime(int threads) {
  if (threads > 0) {
    torch::set_num_threads(threads);
    configured_threads = threads;
  }
  detail::keepFreedMemory();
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
