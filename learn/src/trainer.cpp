#include "pcl_gaml/learn/trainer.h"

#include <nlohmann/json.hpp>
#include <chrono>
#include <cstring>
#include <random>
#include <sstream>

#include "container.h"
#include "model_impl.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/learn/runtime.h"
#include "pcl_gaml/parallel/communicator.h"

namespace pcl_gaml::learn {

struct MetaTrainer::Impl {
  Impl(GamlModel& m, const TrainerConfig& c)
      : model(m.impl()), config(c), rng(c.seed),
        adam(model.root->parameters(), torch::optim::AdamOptions(c.lr_min)) {}

  GamlModel::Impl& model;
  TrainerConfig config;
  std::mt19937_64 rng;  // ours, not torch's: its state is easy to checkpoint
  torch::optim::Adam adam;
  int iteration = 0;

  double learningRate(int it) const {
    const int half = std::max(1, config.lr_half_cycle);
    const int pos = it % (2 * half);
    const double frac = pos < half ? double(pos) / half : double(2 * half - pos) / half;
    return config.lr_min + (config.lr_max - config.lr_min) * frac;
  }

  torch::Tensor taskLoss(const ObjectTask& task, std::mt19937_64& gen, StepStats& stats) {
    const LossConfig& lc = model.config.loss;
    const float scale = model.config.meta.geometry_scale;
    if (task.targets.empty()) throw InvalidInput("training episode: an object has no target view");
    const torch::Tensor z_kp = model.encodeContext(task.context);
    const torch::Tensor z_seg = z_kp.amax(0);

    std::vector<const SeedInput*> inputs;
    std::vector<int64_t> labels, chosen;
    std::vector<float> gt, relative;
    int64_t offset = 0;
    for (const LabeledFrame& t : task.targets) {
      inputs.push_back(&t.input);
      std::vector<int64_t> object;
      for (int i = 0; i < t.input.size(); ++i) {
        labels.push_back(t.targets.is_object.at(i));
        if (t.targets.is_object[i]) object.push_back(i);
      }
      std::shuffle(object.begin(), object.end(), gen);
      if (static_cast<int>(object.size()) > lc.max_object_points) object.resize(lc.max_object_points);
      Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
      for (int64_t i : object) centroid += t.input.xyz.row(i).transpose();
      if (!object.empty()) centroid /= static_cast<float>(object.size());
      for (int64_t i : object) {
        chosen.push_back(offset + i);
        for (int k = 0; k < 27; ++k) gt.push_back(t.targets.offsets(i, k) * scale);
        for (int c = 0; c < 3; ++c) relative.push_back((t.input.xyz(i, c) - centroid[c]) * scale);
      }
      offset += t.input.size();
    }
    const torch::Tensor x = model.features(inputs);
    const torch::Tensor logp = torch::log_softmax(model.meta->segment(x, z_seg), 1);
    const torch::Tensor logpt = logp.gather(1, torch::tensor(labels).unsqueeze(1)).squeeze(1);
    const torch::Tensor focal = (-(1 - logpt.exp()).pow(lc.focal_gamma) * logpt).mean();

    torch::Tensor offset_loss = torch::zeros({});
    if (!chosen.empty()) {
      const auto m = static_cast<int64_t>(chosen.size());
      const torch::Tensor pred = model.meta->decode(x.index_select(0, torch::tensor(chosen)), z_kp,
                                                    model.keypointTensor(task.keypoints),
                                                    torch::tensor(relative).reshape({m, 3}));
      const torch::Tensor err = (pred - torch::tensor(gt).reshape({m, 9, 3})).abs().sum(2);  // m x 9
      const torch::Tensor w = torch::tensor(std::vector<float>(lc.keypoint_weights.begin(), lc.keypoint_weights.end()));
      offset_loss = (err * w).sum() / (m * 9.0);
      stats.offset_l1_m += err.mean().item<double>() / scale;
    }
    stats.segmentation_loss += focal.item<double>();
    stats.offset_loss += offset_loss.item<double>();
    return lc.segmentation_weight * focal + lc.offset_weight * offset_loss;
  }

  // Task k's randomness (which object points the offsets are learned on) comes from its own
  // generator, seeded from the iteration's draw and k: the same whichever process has it.
  static std::mt19937_64 taskRng(uint64_t base, int k) {
    return std::mt19937_64(base ^ (0x9E3779B97F4A7C15ull * static_cast<uint64_t>(k + 1)));
  }

  // Sum over the tasks of their losses / `episode_tasks`; stats get the same sums.
  torch::Tensor shareLoss(const Episode& share, int episode_tasks, uint64_t base, StepStats& stats) {
    torch::Tensor total = torch::zeros({});
    for (size_t i = 0; i < share.size(); ++i) {
      const int k = share[i].episode_index >= 0 ? share[i].episode_index : static_cast<int>(i);
      std::mt19937_64 gen = taskRng(base, k);
      total = total + taskLoss(share[i], gen, stats);
    }
    const double n = static_cast<double>(episode_tasks);
    stats.segmentation_loss /= n;
    stats.offset_loss /= n;
    stats.offset_l1_m /= n;
    total = total / n;
    stats.loss = total.item<double>();
    return total;
  }

  torch::Tensor episodeLoss(const Episode& episode, std::mt19937_64& gen, StepStats& stats) {
    if (episode.empty()) throw InvalidInput("training episode has no object");
    return shareLoss(episode, static_cast<int>(episode.size()), gen(), stats);
  }

  // Sums the gradients (and the share's stats) over the processes, identically on each.
  void reduce(StepStats& stats) {
    const parallel::Communicator& comm = *config.communicator;
    std::vector<torch::Tensor> params = model.root->parameters();
    size_t n = 0;
    for (const torch::Tensor& p : params) n += static_cast<size_t>(p.numel());
    // Gradients, then per parameter whether any process has one (Adam skips those without),
    // then the stats.
    std::vector<float> flat(n + params.size() + 4, 0.f);
    size_t at = 0;
    for (size_t i = 0; i < params.size(); ++i) {
      const torch::Tensor& g = params[i].grad();
      const auto m = static_cast<size_t>(params[i].numel());
      if (g.defined()) {
        const torch::Tensor c = g.contiguous();
        std::memcpy(flat.data() + at, c.data_ptr<float>(), m * sizeof(float));
        flat[n + i] = 1.f;
      }
      at += m;
    }
    std::vector<double> sums = {stats.loss, stats.segmentation_loss, stats.offset_loss, stats.offset_l1_m};
    // The barrier first, so that the time of the sums is what moving the bytes costs and the
    // time waiting for the slowest process is told apart.
    const auto t0 = std::chrono::steady_clock::now();
    comm.barrier();
    const auto t1 = std::chrono::steady_clock::now();
    comm.sum(flat);
    comm.sum(sums);
    stats.wait_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    stats.reduce_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
    stats.reduce_bytes = 2.0 * (flat.size() * sizeof(float) + sums.size() * sizeof(double));  // reduce + broadcast
    at = 0;
    for (size_t i = 0; i < params.size(); ++i) {
      const auto m = static_cast<size_t>(params[i].numel());
      if (flat[n + i] > 0.f) {
        torch::Tensor g = torch::from_blob(flat.data() + at, params[i].sizes(), torch::kFloat32).clone();
        params[i].mutable_grad() = g;
      } else {
        params[i].mutable_grad() = torch::Tensor();
      }
      at += m;
    }
    stats.loss = sums[0];
    stats.segmentation_loss = sums[1];
    stats.offset_loss = sums[2];
    stats.offset_l1_m = sums[3];
  }
};

MetaTrainer::MetaTrainer(GamlModel& model, const TrainerConfig& config)
    : impl_(std::make_unique<Impl>(model, config)) {}
MetaTrainer::~MetaTrainer() = default;

StepStats MetaTrainer::step(const Episode& episode) {
  if (episode.empty()) throw InvalidInput("training episode has no object");
  return step(episode, static_cast<int>(episode.size()));
}

StepStats MetaTrainer::step(const Episode& share, int episode_tasks) {
  if (episode_tasks < 1) throw InvalidInput("training episode has no object");
  const bool distributed = impl_->config.communicator && impl_->config.communicator->distributed();
  if (share.empty() && !distributed) throw InvalidInput("training episode has no object");
  StepStats stats;
  stats.iteration = impl_->iteration;
  stats.learning_rate = impl_->learningRate(impl_->iteration);
  for (auto& group : impl_->adam.param_groups())
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(stats.learning_rate);
  impl_->adam.zero_grad();
  const uint64_t base = impl_->rng();  // one draw per iteration on every process
  if (!share.empty()) impl_->shareLoss(share, episode_tasks, base, stats).backward();
  if (distributed) impl_->reduce(stats);
  torch::nn::utils::clip_grad_norm_(impl_->model.root->parameters(), impl_->config.grad_clip);
  impl_->adam.step();
  impl_->model.model_id.clear();
  ++impl_->iteration;
  return stats;
}

StepStats MetaTrainer::evaluate(const Episode& episode) const {
  torch::NoGradGuard no_grad;
  const ScopedNetworkMath float32(NetworkMath::kFloat32);  // training's own math, whatever the process's
  std::mt19937_64 gen(impl_->config.seed + 7919);  // fixed, so validation is comparable over time
  StepStats stats;
  stats.iteration = impl_->iteration;
  impl_->episodeLoss(episode, gen, stats);
  return stats;
}

int MetaTrainer::iteration() const { return impl_->iteration; }

void MetaTrainer::saveCheckpoint(const std::string& path) const {
  torch::serialize::OutputArchive optimizer;
  impl_->adam.save(optimizer);
  std::ostringstream opt;
  optimizer.save_to(opt);
  const std::string weights = impl_->model.weights();
  std::ostringstream rng;
  rng << impl_->rng;
  nlohmann::json j = {{"iteration", impl_->iteration}, {"rng", rng.str()}, {"model", toJson(impl_->model.config)},
                      {"weights_size", weights.size()}};
  detail::writeContainer(path, detail::FileKind::kCheckpoint, {j.dump(), weights + opt.str()});
}

void MetaTrainer::loadCheckpoint(const std::string& path) {
  const detail::Container c = detail::readContainer(path, detail::FileKind::kCheckpoint);
  std::string field = "json";
  try {
    const nlohmann::json j = nlohmann::json::parse(c.json);
    field = "model";
    // Everything but the free-form name must match: it is the architecture and the loss.
    // The stored text goes through the parser first, so keys added since (at their
    // defaults: the old architecture) compare equal.
    nlohmann::json stored =
        nlohmann::json::parse(toJson(modelConfigFromJson(j.at(field).get<std::string>(), path)));
    nlohmann::json ours = nlohmann::json::parse(toJson(impl_->model.config));
    stored.erase("name");
    ours.erase("name");
    if (stored != ours) throw FormatError(path, field, "the checkpoint was made with another model config");
    field = "weights_size";
    const auto wsize = j.at(field).get<size_t>();
    if (wsize > c.blob.size()) throw FormatError(path, field, "larger than the data");
    impl_->model.loadWeights(c.blob.substr(0, wsize), path);
    torch::serialize::InputArchive optimizer;
    std::istringstream opt(c.blob.substr(wsize));
    optimizer.load_from(opt);
    impl_->adam.load(optimizer);
    field = "iteration";
    impl_->iteration = j.at(field).get<int>();
    field = "rng";
    std::istringstream rng(j.at(field).get<std::string>());
    rng >> impl_->rng;
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(path, field, e.what());
  } catch (const c10::Error& e) {
    throw FormatError(path, "optimizer", e.what_without_backtrace());
  }
}

}  // namespace pcl_gaml::learn
