#include "onednn_linear.h"

#include <oneapi/dnnl/dnnl.hpp>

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
  // The weights in the primitive's own layout (64 KB for 128 x 128: converted at each call, as
  // torch::mkldnn_linear does, since a model's weights may change between calls).
  memory user_weights({{n, k}, Type::f32, Tag::ab}, engine, w.data_ptr<float>());
  memory weights = user_weights;
  if (pd.weights_desc() != user_weights.get_desc()) {
    weights = memory(pd.weights_desc(), engine);
    dnnl::reorder(user_weights, weights).execute(stream, user_weights, weights);
  }
  memory src(src_md, engine, x.data_ptr<float>()), dst(dst_md, engine, y.data_ptr<float>());
  std::unordered_map<int, memory> args{{DNNL_ARG_SRC, src}, {DNNL_ARG_WEIGHTS, weights}, {DNNL_ARG_DST, dst}};
  if (b.defined()) args.emplace(DNNL_ARG_BIAS, memory(bias_md, engine, b.data_ptr<float>()));
  dnnl::inner_product_forward(pd).execute(stream, args);
  stream.wait();
  return y;
}

}  // namespace pcl_gaml::learn::detail
