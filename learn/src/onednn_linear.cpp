#include "onednn_linear.h"

#include <mutex>
#include <oneapi/dnnl/dnnl.hpp>
#include <vector>

#include "pcl_gaml/error.h"

namespace pcl_gaml::learn::detail {

namespace {
using dnnl::memory;
using Tag = memory::format_tag;
using Type = memory::data_type;

const dnnl::engine& cpuEngine() {
  static const dnnl::engine engine(dnnl::engine::kind::cpu, 0);
  return engine;
}

// A model's weights in the primitives' own layouts, converted once, not at every call (the
// reorder of a 128 x 128 layer's weights took 34 us in session 34, most of it the OpenMP
// region; 3292 of them in a gaml bench run, 1436 oneDNN reorders left). An entry holds the weight
// tensor itself, so its memory is not reused while the entry lives, and is taken only while the
// tensor still has the same storage, sizes and version: every in-place change (an optimiser
// step, loading a model into it) bumps LibTorch's version counter, and the weights are then
// converted again. Entries are few (one per layer of the loaded models); past kMaxEntries the
// cache starts over, so a process that makes model after model keeps at most that many.
class WeightCache {
 public:
  /// `weight` (contiguous, N x K float32) in `layout`, converted on `stream` when not cached.
  memory get(const torch::Tensor& weight, const memory::desc& layout, const dnnl::engine& engine,
             dnnl::stream& stream) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const Entry& e : entries_)
      if (e.weight.unsafeGetTensorImpl() == weight.unsafeGetTensorImpl() && e.data == weight.data_ptr() &&
          e.version == weight._version() && e.weight.sizes() == weight.sizes() && e.layout == layout)
        return e.converted;
    if (entries_.size() >= kMaxEntries) entries_.clear();
    memory user({{weight.size(0), weight.size(1)}, Type::f32, Tag::ab}, engine, weight.data_ptr<float>());
    memory converted(layout, engine);
    dnnl::reorder(user, converted).execute(stream, user, converted);
    stream.wait();
    entries_.push_back({weight, weight.data_ptr(), weight._version(), layout, converted});
    return converted;
  }

 private:
  struct Entry {
    torch::Tensor weight;
    const void* data;
    int64_t version;
    memory::desc layout;
    memory converted;
  };
  static constexpr size_t kMaxEntries = 256;
  std::mutex mutex_;
  std::vector<Entry> entries_;
};

WeightCache& weightCache() {
  static WeightCache cache;
  return cache;
}
}  // namespace

torch::Tensor oneDnnLinear(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& bias, bool relu) {
  if (x.dim() != 2 || weight.dim() != 2 || x.size(1) != weight.size(1) || x.scalar_type() != torch::kFloat ||
      weight.scalar_type() != torch::kFloat || !x.is_contiguous())
    throw InvalidInput("oneDnnLinear: needs a contiguous float32 M x K input and an N x K float32 weight");
  const memory::dim m = x.size(0), k = x.size(1), n = weight.size(0);
  torch::Tensor y = torch::empty({m, n}, x.options());
  if (m == 0) return y;
  const torch::Tensor w = weight.contiguous();
  const torch::Tensor b = bias.defined() ? bias.contiguous() : bias;
  if (b.defined() && (b.dim() != 1 || b.size(0) != n || b.scalar_type() != torch::kFloat))
    throw InvalidInput("oneDnnLinear: the bias must be N float32 values");

  const dnnl::engine& engine = cpuEngine();
  dnnl::stream stream(engine);
  const memory::desc src_md({m, k}, Type::f32, Tag::ab), dst_md({m, n}, Type::f32, Tag::ab);
  const memory::desc any_weights({n, k}, Type::f32, Tag::any), bias_md({n}, Type::f32, Tag::a);
  // ideep's prop kind for torch::mkldnn_linear, so the primitive picks the same kernel.
  const auto desc = b.defined()
                        ? dnnl::inner_product_forward::desc(dnnl::prop_kind::forward_training, src_md, any_weights,
                                                            bias_md, dst_md)
                        : dnnl::inner_product_forward::desc(dnnl::prop_kind::forward_training, src_md, any_weights,
                                                            dst_md);
  dnnl::primitive_attr attr;
  if (relu) {
    dnnl::post_ops ops;
    ops.append_eltwise(1.f, dnnl::algorithm::eltwise_relu, 0.f, 0.f);
    attr.set_post_ops(ops);
  }
  const dnnl::inner_product_forward::primitive_desc pd(desc, attr, engine);
  // The weights in the primitive's own layout (64 KB for 128 x 128): torch::mkldnn_linear
  // converts them at each call; a layer's own weight tensor is converted once (WeightCache).
  memory user_weights({{n, k}, Type::f32, Tag::ab}, engine, w.data_ptr<float>());
  memory weights = user_weights;
  if (pd.weights_desc() != user_weights.get_desc()) {
    if (weight.is_contiguous()) {
      weights = weightCache().get(weight, pd.weights_desc(), engine, stream);
    } else {
      weights = memory(pd.weights_desc(), engine);
      dnnl::reorder(user_weights, weights).execute(stream, user_weights, weights);
    }
  }
  memory src(src_md, engine, x.data_ptr<float>()), dst(dst_md, engine, y.data_ptr<float>());
  std::unordered_map<int, memory> args{{DNNL_ARG_SRC, src}, {DNNL_ARG_WEIGHTS, weights}, {DNNL_ARG_DST, dst}};
  if (b.defined()) args.emplace(DNNL_ARG_BIAS, memory(bias_md, engine, b.data_ptr<float>()));
  dnnl::inner_product_forward(pd).execute(stream, args);
  stream.wait();
  return y;
}

}  // namespace pcl_gaml::learn::detail
