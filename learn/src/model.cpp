#include <algorithm>
#include <random>
#include <sstream>

#include "container.h"
#include "model_impl.h"
#include "pcl_gaml/error.h"

namespace pcl_gaml::learn {

torch::Tensor toTensor(const FeatureMatrix& m) {
  return torch::from_blob(const_cast<float*>(m.data()), {m.rows(), m.cols()}, torch::kFloat32).clone();
}
FeatureMatrix toMatrix(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kCPU).to(torch::kFloat32).contiguous().reshape({t.size(0), -1});
  FeatureMatrix m(c.size(0), c.size(1));
  std::copy(c.data_ptr<float>(), c.data_ptr<float>() + c.numel(), m.data());
  return m;
}

GamlModel::Impl::Impl(const ModelConfig& c, unsigned seed) : config(c) {
  torch::manual_seed(seed);
  root = std::make_shared<torch::nn::Module>("GamlModel");
  backbone = root->register_module("backbone", detail::BackboneNet(c.backbone));
  meta = root->register_module("meta", detail::MetaNet(c.meta, c.backbone.feature_dim));
}

torch::Tensor GamlModel::Impl::features(const std::vector<const SeedInput*>& frames) {
  return backbone->forward(detail::toTensors(frames, config.backbone.point_neighbours, config.meta.geometry_scale));
}

torch::Tensor GamlModel::Impl::encodeContext(const std::vector<LabeledFrame>& context) {
  if (context.empty()) throw InvalidInput("encode: no context view");
  // One view at a time, then the max over views: max aggregation makes this exact, and it
  // keeps the P x 9 x 128 encoder activations of many views out of fresh (page-faulting)
  // mmap'd memory: 8 views at once took 3.7 s, one by one 0.3 s.
  std::vector<torch::Tensor> latents;
  int object_points = 0;
  for (size_t i = 0; i < context.size(); ++i) {
    const LabeledFrame& f = context[i];
    const auto n = f.input.size();
    if (f.targets.offsets.rows() != n || f.targets.offsets.cols() != 27 || static_cast<int>(f.targets.is_object.size()) != n)
      throw InvalidInput("encode: context view " + std::to_string(i) + ": labels must be N x 27 offsets and N flags");
    const torch::Tensor offsets = toTensor(f.targets.offsets).reshape({n, 9, 3}) * config.meta.geometry_scale;
    const torch::Tensor seg = torch::tensor(std::vector<float>(f.targets.is_object.begin(), f.targets.is_object.end()));
    object_points += static_cast<int>(std::count(f.targets.is_object.begin(), f.targets.is_object.end(), 1));
    latents.push_back(meta->encode(features({&f.input}), offsets, seg));
  }
  if (object_points == 0) throw InvalidInput("encode: no context view has a seed on the object");
  return torch::stack(latents, 0).amax(0);
}

torch::Tensor GamlModel::Impl::keypointTensor(const Keypoints& kp) const {
  torch::Tensor t = torch::empty({9, 3});
  for (int u = 0; u < 9; ++u)
    for (int c = 0; c < 3; ++c) t[u][c] = kp[u][c] * config.meta.geometry_scale;
  return t;
}

std::string GamlModel::Impl::weights() const {
  torch::serialize::OutputArchive archive;
  root->save(archive);
  std::ostringstream out;
  archive.save_to(out);
  return out.str();
}

void GamlModel::Impl::loadWeights(const std::string& blob, const std::string& path) {
  // Module::load replaces each tensor by the stored one whatever its shape, so the shapes
  // the config implies are recorded first and compared after.
  std::vector<std::pair<std::string, std::vector<int64_t>>> expected;
  for (const auto& p : root->named_parameters(true)) expected.emplace_back(p.key(), p.value().sizes().vec());
  try {
    torch::serialize::InputArchive archive;
    std::istringstream in(blob);
    archive.load_from(in);
    root->load(archive);
  } catch (const c10::Error& e) {
    const std::string msg = e.what_without_backtrace();
    throw FormatError(path, "weights", "do not match the model's config: " + msg.substr(0, 300));
  }
  const auto loaded = root->named_parameters(true);
  for (const auto& [name, sizes] : expected) {
    const torch::Tensor* t = loaded.find(name);
    if (t == nullptr || t->sizes().vec() != sizes)
      throw FormatError(path, "weights", "tensor '" + name + "' does not have the shape the model's config implies");
  }
  model_id.clear();
}

GamlModel::GamlModel(const ModelConfig& config, unsigned seed) : impl_(std::make_unique<Impl>(config, seed)) {}
GamlModel::GamlModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GamlModel::~GamlModel() = default;
GamlModel::GamlModel(GamlModel&&) noexcept = default;
GamlModel& GamlModel::operator=(GamlModel&&) noexcept = default;

GamlModel GamlModel::load(const std::string& path) {
  const detail::Container c = detail::readContainer(path, detail::FileKind::kModel);
  auto impl = std::make_unique<Impl>(modelConfigFromJson(c.json, path), 0);
  impl->loadWeights(c.blob, path);
  return GamlModel(std::move(impl));
}

void GamlModel::save(const std::string& path) const {
  detail::writeContainer(path, detail::FileKind::kModel, {toJson(impl_->config), impl_->weights()});
}

const ModelConfig& GamlModel::config() const { return impl_->config; }

std::string GamlModel::modelId() const {
  // Weights only: k of the graph is an inference setting and does not change the encoder.
  if (impl_->model_id.empty()) {
    const std::string w = impl_->weights();
    char hex[9];
    std::snprintf(hex, sizeof(hex), "%08x", detail::crc32(w.data(), w.size()));
    impl_->model_id = hex;
  }
  return impl_->model_id;
}

FeatureMatrix GamlModel::features(const SeedInput& frame) const {
  torch::NoGradGuard no_grad;
  return toMatrix(impl_->features({&frame}));
}

ObjectEmbedding GamlModel::encode(const std::vector<LabeledFrame>& context, const Keypoints& keypoints) const {
  torch::NoGradGuard no_grad;
  const torch::Tensor z_kp = impl_->encodeContext(context);
  ObjectEmbedding e;
  e.z_kp = toMatrix(z_kp);
  e.z_seg = e.z_kp.colwise().maxCoeff().transpose();
  e.keypoints = keypoints;
  e.model_id = modelId();
  return e;
}

Prediction GamlModel::predict(const SeedInput& target, const ObjectEmbedding& object, const PredictOptions& options,
                              const ObjectIndicesRefiner& refine_object_indices) const {
  torch::NoGradGuard no_grad;
  checkEmbedding(object);
  return impl_->predictFrom(impl_->features({&target}), target, object, options, refine_object_indices);
}

Prediction GamlModel::predict(const SeedInput& target, const FeatureMatrix& features, const ObjectEmbedding& object,
                              const PredictOptions& options, const ObjectIndicesRefiner& refine_object_indices) const {
  if (features.rows() != target.size() || features.cols() != impl_->config.backbone.feature_dim)
    throw InvalidInput("predict: " + std::to_string(features.rows()) + " x " + std::to_string(features.cols()) +
                       " features for " + std::to_string(target.size()) + " seeds (expected " +
                       std::to_string(impl_->config.backbone.feature_dim) + " per seed: features() of this target)");
  torch::NoGradGuard no_grad;
  checkEmbedding(object);
  return impl_->predictFrom(toTensor(features), target, object, options, refine_object_indices);
}

void GamlModel::checkEmbedding(const ObjectEmbedding& object) const {
  if (object.model_id != modelId())
    throw InvalidInput("predict: the object embedding was made by model " + object.model_id + ", this is model " +
                       modelId() + "; register the object again with this model");
  const int L = impl_->config.meta.latent_dim;
  if (object.z_kp.rows() != 9 || object.z_kp.cols() != L || object.z_seg.size() != L)
    throw InvalidInput("predict: embedding latents have the wrong size for this model");
}

Prediction GamlModel::Impl::predictFrom(const torch::Tensor& x, const SeedInput& target, const ObjectEmbedding& object,
                                        const PredictOptions& options,
                                        const ObjectIndicesRefiner& refine_object_indices) {
  const torch::Tensor z_kp = toTensor(object.z_kp);
  const torch::Tensor z_seg = z_kp.amax(0);
  const torch::Tensor prob = torch::softmax(meta->segment(x, z_seg), 1).select(1, 1).contiguous();

  Prediction p;
  p.object_probability.assign(prob.data_ptr<float>(), prob.data_ptr<float>() + prob.numel());
  if (!options.given_object_indices.empty()) {
    for (int i : options.given_object_indices)
      if (i < 0 || i >= target.size()) throw InvalidInput("predict: given object index out of range");
    p.object_indices = options.given_object_indices;
  } else {
    for (int i = 0; i < static_cast<int>(p.object_probability.size()); ++i)
      if (p.object_probability[i] > options.object_threshold) p.object_indices.push_back(i);
    if (refine_object_indices) {
      refine_object_indices(p.object_indices);
      for (int i : p.object_indices)
        if (i < 0 || i >= target.size()) throw InvalidInput("predict: refined object index out of range");
    }
  }
  if (static_cast<int>(p.object_indices.size()) > options.max_object_points) {
    std::mt19937 rng(options.seed);
    std::shuffle(p.object_indices.begin(), p.object_indices.end(), rng);
    p.object_indices.resize(options.max_object_points);
    std::sort(p.object_indices.begin(), p.object_indices.end());
  }
  if (p.object_indices.empty() || !options.decode) return p;
  p.decoded_indices = p.object_indices;
  if (options.max_decoded_points > 0 && static_cast<int>(p.decoded_indices.size()) > options.max_decoded_points) {
    std::mt19937 rng(options.seed + 1);  // (not the object points' draw)
    std::shuffle(p.decoded_indices.begin(), p.decoded_indices.end(), rng);
    p.decoded_indices.resize(options.max_decoded_points);
    std::sort(p.decoded_indices.begin(), p.decoded_indices.end());
  }
  const torch::Tensor index = torch::tensor(std::vector<int64_t>(p.decoded_indices.begin(), p.decoded_indices.end()));
  const torch::Tensor xyz = toTensor(target.xyz).index_select(0, index) * config.meta.geometry_scale;
  const torch::Tensor relative = xyz - xyz.mean(0, true);
  const torch::Tensor offsets =
      meta->decode(x.index_select(0, index), z_kp, keypointTensor(object.keypoints), relative);
  p.offsets = toMatrix(offsets.reshape({offsets.size(0), 27}) / config.meta.geometry_scale);
  return p;
}

void GamlModel::warmUp(int seeds, int decoded_points) const {
  std::call_once(impl_->warmed_up, [&] {
    torch::NoGradGuard no_grad;
    // A grid of seeds on a fronto-parallel plane 0.6 m away, 7 px apart, each with its next
    // K seeds as neighbours: any valid input has the shapes of a real frame's.
    const int n = std::max(1, seeds), width = 240, height = 240;
    const int k = impl_->config.backbone.point_neighbours;
    SeedInput in;
    in.xyz.resize(n, 3);
    in.normals.resize(n, 3);
    in.rgb.resize(n, 3);
    in.pixels.resize(n, 2);
    in.neighbours.resize(n, std::max(1, k));
    for (int i = 0; i < n; ++i) {
      const int u = (i % 34) * 7, v = (i / 34 * 7) % height;  // 34 columns of 7 px fit 240
      in.pixels(i, 0) = u;
      in.pixels(i, 1) = v;
      in.xyz.row(i) << (u - 120) * 0.6f / 300.f, (v - 120) * 0.6f / 300.f, 0.6f;
      in.normals.row(i) << 0.f, 0.f, -1.f;
      in.rgb.row(i) << 0.5f, 0.5f, 0.5f;
      for (int j = 0; j < in.neighbours.cols(); ++j) in.neighbours(i, j) = (i + j) % n;
    }
    in.image = cv::Mat(height, width, CV_8UC3, cv::Scalar(128, 128, 128));
    if (impl_->config.backbone.type == BackboneType::kPrecomputed)
      in.precomputed = FeatureMatrix::Zero(n, impl_->config.backbone.precomputed_dim);
    ObjectEmbedding object;
    object.z_kp = FeatureMatrix::Zero(9, impl_->config.meta.latent_dim);
    for (int u = 0; u < 9; ++u)
      object.keypoints[u] = u < 8 ? Eigen::Vector3f((u & 1 ? 0.05f : -0.05f), (u & 2 ? 0.05f : -0.05f), (u & 4 ? 0.05f : -0.05f))
                                  : Eigen::Vector3f::Zero();
    PredictOptions opt;
    const int decoded = std::clamp(decoded_points, 1, n);
    opt.max_decoded_points = decoded;
    opt.max_object_points = std::max(opt.max_object_points, decoded);
    for (int i = 0; i < decoded; ++i) opt.given_object_indices.push_back(i);
    impl_->predictFrom(impl_->features({&in}), in, object, opt, nullptr);
  });
}

void GamlModel::setGraphNeighbours(int k) {
  if (k < 0 || k > 8) throw InvalidInput("graph neighbours must be in [0, 8], got " + std::to_string(k));
  impl_->config.meta.graph_neighbours = k;
  impl_->meta->config.graph_neighbours = k;
}

}  // namespace pcl_gaml::learn
