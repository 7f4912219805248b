#include "networks.h"

#include "onednn_linear.h"

#include "pcl_gaml/error.h"
#include "pcl_gaml/learn/runtime.h"

namespace pcl_gaml::learn::detail {

namespace F = torch::nn::functional;

torch::nn::Sequential makeMlp(int in, const std::vector<int>& widths, bool relu_last) {
  torch::nn::Sequential seq;
  for (size_t i = 0; i < widths.size(); ++i) {
    seq->push_back(torch::nn::Linear(in, widths[i]));
    if (i + 1 < widths.size() || relu_last) seq->push_back(torch::nn::ReLU());
    in = widths[i];
  }
  return seq;
}

namespace {
// The math of a pass: training's is always LibTorch's float32.
NetworkMath passMath() { return torch::GradMode::is_enabled() ? NetworkMath::kFloat32 : networkMath(); }

// A stack of Linear and ReLU layers (makeMlp's) on x (... x C), in the pass's math. An empty
// stack is the identity. bfloat16: a float32 x comes back float32, a bfloat16 x (the decoder's
// edges, made in bfloat16) stays bfloat16. oneDNN's float32 runs on the rows as a 2-D matrix, each
// layer's weights converted to oneDNN's layout once and kept while they do not change
// (onednn_linear.cpp).
torch::Tensor forwardMlp(torch::nn::Sequential& seq, const torch::Tensor& x, bool decoder_rows = false) {
  if (seq->size() == 0) return x;
  NetworkMath math = passMath();
  if (math == NetworkMath::kMixed) math = decoder_rows ? NetworkMath::kBFloat16 : NetworkMath::kOneDnn;
  if (math == NetworkMath::kFloat32) return seq->forward(x);
  std::vector<int64_t> dims = x.sizes().vec();
  const bool bf16 = math == NetworkMath::kBFloat16;
  if (!bf16 && x.scalar_type() == torch::kFloat) {
    // Each Linear and the ReLU after it as one oneDNN inner product on LibTorch's memory:
    // torch::mkldnn_linear's values bit for bit (onednn_linear.h), without its copies into and
    // out of oneDNN's tensors and the ReLUs' own passes (a crop's keypoint decoder about 2 ms
    // faster).
    const auto layers = seq->children();
    torch::Tensor h = x.reshape({-1, dims.back()}).contiguous();
    for (size_t i = 0; i < layers.size(); ++i) {
      if (auto* lin = layers[i]->as<torch::nn::LinearImpl>()) {
        const bool relu = i + 1 < layers.size() && layers[i + 1]->as<torch::nn::ReLUImpl>() != nullptr;
        h = oneDnnLinear(h, lin->weight, lin->bias, relu);
        i += relu ? 1 : 0;
      } else if (layers[i]->as<torch::nn::ReLUImpl>()) {
        h = torch::relu(h);
      } else {
        throw InvalidInput("forwardMlp: a layer other than Linear or ReLU");
      }
    }
    dims.back() = h.size(1);
    return h.reshape(dims);
  }
  // bfloat16 through LibTorch's oneDNN products.
  torch::Tensor h = x.to(torch::kBFloat16);
  for (const auto& layer : seq->children()) {
    if (auto* lin = layer->as<torch::nn::LinearImpl>())
      h = torch::linear(h, lin->weight.to(torch::kBFloat16),
                        lin->bias.defined() ? lin->bias.to(torch::kBFloat16) : torch::Tensor());
    else if (layer->as<torch::nn::ReLUImpl>())
      h = torch::relu(h);
    else
      throw InvalidInput("forwardMlp: a layer other than Linear or ReLU");
  }
  return h.to(x.scalar_type());
}
std::vector<int> tail(const std::vector<int>& v) { return {v.begin() + 1, v.end()}; }
std::vector<int> plus(std::vector<int> v, int last) {
  v.push_back(last);
  return v;
}
torch::nn::Linear linear(int in, int out, bool bias = true) {
  return torch::nn::Linear(torch::nn::LinearOptions(in, out).bias(bias));
}
// rows of `t` (P x C) at `index` (P x K) -> P x K x C
torch::Tensor gather(const torch::Tensor& t, const torch::Tensor& index) {
  return t.index_select(0, index.reshape(-1)).reshape({index.size(0), index.size(1), t.size(1)});
}
}  // namespace

BackboneNetImpl::BackboneNetImpl(const BackboneConfig& cfg) : config(cfg) {
  const int d = cfg.feature_dim;
  if (cfg.type == BackboneType::kPrecomputed) {
    projection = register_module("projection", linear(cfg.precomputed_dim, d));
    return;
  }
  if (cfg.image_channels.empty() || cfg.point_channels.size() != 2)
    throw InvalidInput("backbone config: needs >= 1 image channel and exactly 2 point channels");
  image_net = torch::nn::Sequential();
  int in = 3;
  for (int c : cfg.image_channels) {
    image_net->push_back(torch::nn::Conv2d(torch::nn::Conv2dOptions(in, c, 3).stride(2).padding(1)));
    image_net->push_back(torch::nn::ReLU());
    in = c;
  }
  register_module("image_net", image_net);
  int image_out = in;
  if (!cfg.image_context_channels.empty()) {
    image_context_net = torch::nn::Sequential();
    for (int c : cfg.image_context_channels) {
      image_context_net->push_back(torch::nn::Conv2d(torch::nn::Conv2dOptions(in, c, 3).stride(2).padding(1)));
      image_context_net->push_back(torch::nn::ReLU());
      in = c;
    }
    register_module("image_context_net", image_context_net);
    image_out += in;
  }
  const int c1 = cfg.point_channels[0], c2 = cfg.point_channels[1];
  edge1_point = register_module("edge1_point", linear(6, c1));
  edge1_rel = register_module("edge1_rel", linear(3, c1, false));
  post1 = register_module("post1", makeMlp(c1, {c1}, true));
  edge2_point = register_module("edge2_point", linear(c1, c2));
  edge2_rel = register_module("edge2_rel", linear(3, c2, false));
  post2 = register_module("post2", makeMlp(c2, {c2}, true));
  fusion = register_module("fusion", makeMlp(image_out + c2, {d, d}, true));
}

torch::Tensor BackboneNetImpl::forward(const SeedTensors& s) {
  if (config.type == BackboneType::kPrecomputed) return torch::relu(projection(s.precomputed));
  std::vector<torch::Tensor> appearance;
  for (size_t f = 0; f < s.images.size(); ++f) {
    const torch::Tensor map = image_net->forward(s.images[f]);
    const auto opts = F::GridSampleFuncOptions().mode(torch::kBilinear).padding_mode(torch::kBorder).align_corners(false);
    // 1 x C x 1 x N -> N x C
    auto sample = [&](const torch::Tensor& m) {
      return F::grid_sample(m, s.grids[f], opts).squeeze(0).squeeze(1).transpose(0, 1);
    };
    if (image_context_net)
      appearance.push_back(torch::cat({sample(map), sample(image_context_net->forward(map))}, 1));
    else
      appearance.push_back(sample(map));
  }
  // Each edge convolution is max_j relu(P a_j + R (x_j - x_i)) over the neighbours j of i.
  // Without gradients it is computed as relu(max_j (P a_j + R x_j) - R x_i) (relu is monotone
  // and R linear): the per-point terms once per point, and only a gather and a max per edge.
  // Training keeps the direct form: there R's gradient sums the small x_j - x_i, where the
  // fast form's would be the difference of two large sums over x_j and x_i (camera
  // coordinates), whose rounding Adam's normalised steps amplify (Training tests: the tiny
  // episode's offset error after 150 steps 0.024 m direct, 0.038 m fast).
  const torch::Tensor attributes = torch::cat({s.normals, s.rgb}, 1);
  const bool training = torch::GradMode::is_enabled();
  const torch::Tensor rel = training ? gather(s.xyz, s.neighbours) - s.xyz.unsqueeze(1) : torch::Tensor();
  auto edgeConv = [&](torch::nn::Linear& point, torch::nn::Linear& relative, const torch::Tensor& a) {
    if (training) return torch::relu(gather(point(a), s.neighbours) + relative(rel)).amax(1);
    const torch::Tensor r = relative(s.xyz);
    return torch::relu(gather(point(a) + r, s.neighbours).amax(1) - r);
  };
  const torch::Tensor f1 = forwardMlp(post1, edgeConv(edge1_point, edge1_rel, attributes));
  const torch::Tensor f2 = forwardMlp(post2, edgeConv(edge2_point, edge2_rel, f1));
  return forwardMlp(fusion, torch::cat({torch::cat(appearance, 0), f2}, 1));
}

MetaNetImpl::MetaNetImpl(const MetaLearnerConfig& cfg, int d) : config(cfg) {
  if (cfg.encoder_layers.empty() || cfg.encoder_layers.back() != cfg.latent_dim)
    throw InvalidInput("meta-learner config: the last encoder layer must equal latent_dim");
  if (cfg.segmentation_layers.empty() || cfg.local_layers.empty())
    throw InvalidInput("meta-learner config: segmentation and local layers must not be empty");
  const int L = cfg.latent_dim;
  enc_x = register_module("enc_x", linear(d, cfg.encoder_layers[0]));
  enc_label = register_module("enc_label", linear(4, cfg.encoder_layers[0], false));
  enc_rest = register_module("enc_rest", makeMlp(cfg.encoder_layers[0], tail(cfg.encoder_layers), true));
  seg_x = register_module("seg_x", linear(d, cfg.segmentation_layers[0]));
  seg_z = register_module("seg_z", linear(L, cfg.segmentation_layers[0], false));
  seg_rest = register_module("seg_rest",
                             makeMlp(cfg.segmentation_layers[0], plus(tail(cfg.segmentation_layers), 2), false));
  const int l0 = cfg.local_layers[0];
  dec_x = register_module("dec_x", linear(d, l0));
  dec_z = register_module("dec_z", linear(L, l0, false));
  if (cfg.object_context) dec_rel = register_module("dec_rel", linear(3, l0, false));
  if (cfg.global_context) {
    if (!cfg.object_context) throw InvalidInput("meta-learner config: global_context needs object_context");
    view_net = register_module("view_net", makeMlp(d + 3, {l0, l0}, true));
    dec_view = register_module("dec_view", linear(l0, l0, false));
  }
  if (cfg.decoder == KeypointDecoderType::kMlp) {
    dec_rest = register_module("dec_rest", makeMlp(l0, plus(tail(cfg.local_layers), 3), false));
  } else {
    dec_edge = register_module("dec_edge", linear(3, l0, false));
    dec_rest = register_module("dec_rest", makeMlp(l0, tail(cfg.local_layers), true));
    dec_global = register_module("dec_global", makeMlp(cfg.local_layers.back(), plus(cfg.global_layers, 3), false));
  }
}

torch::Tensor MetaNetImpl::encode(const torch::Tensor& x, const torch::Tensor& offsets, const torch::Tensor& seg) {
  const int64_t P = x.size(0);
  if (P == 0) throw InvalidInput("encode: a context view without seeds");
  // First layer split: W [x ⊕ o_u ⊕ s] = W_x x + W_l [o_u ⊕ s], so the 128-d feature is
  // multiplied once per point, not once per point and keypoint.
  const torch::Tensor labels = torch::cat({offsets, seg.reshape({P, 1, 1}).expand({P, 9, 1})}, 2);
  const torch::Tensor hx = enc_x(x);
  // A point without labels (the background: zero offsets, seg 0) has the same first layer for
  // every keypoint, since enc_label has no bias: its MLP runs once, not 9 times, and the max
  // over points is the same. A context view is mostly background, so this halves the work.
  const torch::Tensor labelled = labels.ne(0).flatten(1).any(1);
  const torch::Tensor on = labelled.nonzero().squeeze(1), off = labelled.logical_not().nonzero().squeeze(1);
  torch::Tensor z;
  if (on.numel() > 0) {
    torch::Tensor r = torch::relu(hx.index_select(0, on).unsqueeze(1) + enc_label(labels.index_select(0, on)));
    z = forwardMlp(enc_rest, r).amax(0);  // 9 x L
  }
  if (off.numel() > 0) {
    const torch::Tensor b = forwardMlp(enc_rest, torch::relu(hx.index_select(0, off))).amax(0);
    z = z.defined() ? torch::maximum(z, b.unsqueeze(0)) : b.unsqueeze(0).expand({9, b.size(0)}).contiguous();
  }
  return config.context_free ? torch::zeros_like(z) : z;
}

torch::Tensor MetaNetImpl::segment(const torch::Tensor& x, const torch::Tensor& z_seg) {
  return forwardMlp(seg_rest, torch::relu(seg_x(x) + seg_z(z_seg).unsqueeze(0)));
}

torch::Tensor MetaNetImpl::graph(const torch::Tensor& keypoints) const {
  const int k = std::clamp(config.graph_neighbours, 0, 8);
  const torch::Tensor dist = torch::cdist(keypoints, keypoints);
  // Self first: subtract a margin on the diagonal so that coincident keypoints keep self.
  const torch::Tensor biased = dist - torch::eye(9, dist.options()) * 1e3;
  return std::get<1>(biased.sort(1)).narrow(1, 0, k + 1);
}

torch::Tensor MetaNetImpl::decode(const torch::Tensor& x, const torch::Tensor& z_kp, const torch::Tensor& keypoints,
                                  const torch::Tensor& relative) {
  torch::Tensor hx = dec_x(x);  // M x l0
  if (config.object_context) {
    if (!relative.defined() || relative.size(0) != x.size(0)) throw InvalidInput("decode: object context missing");
    hx = hx + dec_rel(relative);
  }
  if (config.global_context) {
    const torch::Tensor view = forwardMlp(view_net, torch::cat({x, relative}, 1)).amax(0, true);  // 1 x l0
    hx = hx + dec_view(view);
  }
  if (config.decoder == KeypointDecoderType::kMlp)
    return forwardMlp(dec_rest, torch::relu(hx.unsqueeze(1) + dec_z(z_kp).unsqueeze(0)), true);
  const torch::Tensor g = graph(keypoints);                   // 9 x E
  const torch::Tensor zv = dec_z(z_kp).index_select(0, g.reshape(-1)).reshape({9, g.size(1), -1});
  const torch::Tensor pv = keypoints.index_select(0, g.reshape(-1)).reshape({9, g.size(1), 3});
  const torch::Tensor edge = zv + dec_edge(pv - keypoints.unsqueeze(1));  // 9 x E x l0
  // The M x 9 x E rows are most of the network's work: in bfloat16 they are made, passed and
  // reduced in bfloat16 (half the memory), and only the maximum comes back to float32.
  const NetworkMath math = passMath();
  const auto type = math == NetworkMath::kBFloat16 || math == NetworkMath::kMixed ? torch::kBFloat16 : torch::kFloat;
  torch::Tensor h = torch::relu(hx.to(type).reshape({hx.size(0), 1, 1, hx.size(1)}) + edge.to(type).unsqueeze(0));
  h = forwardMlp(dec_rest, h, true).amax(2).to(torch::kFloat);  // M x 9 x l_last
  return forwardMlp(dec_global, h);
}

}  // namespace pcl_gaml::learn::detail
