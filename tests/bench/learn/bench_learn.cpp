// Speed of the learned stages at the default sizes (1024 seeds on 240x240 frames), and the
// machine's sgemm rate in the same run as the baseline for GFLOP/s figures.
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include "../../learn/synthetic_frames.h"
#include "pcl_gaml/learn/runtime.h"

using namespace gaml_test;

namespace {

LabeledFrame frame(int object, unsigned seed) { return makeFrame(makeObject(object), seed, 1024); }

// The network math of a benchmark from its argument (0 float32, 1 oneDNN, 2 bfloat16); its name
// joins the label.
NetworkMath mathOf(int64_t arg) {
  return arg == 1 ? NetworkMath::kOneDnn : arg == 2 ? NetworkMath::kBFloat16 : NetworkMath::kFloat32;
}
struct MathScope : ScopedNetworkMath {
  MathScope(benchmark::State& state, int64_t arg, const std::string& label = "") : ScopedNetworkMath(mathOf(arg)) {
    state.SetLabel((label.empty() ? "" : label + ", ") + networkMathName(mathOf(arg)));
  }
};

void BM_SgemmBaseline(benchmark::State& state) {
  torch::set_num_threads(2);
  const int64_t n = state.range(0);
  const torch::Tensor a = torch::randn({n, 128}), b = torch::randn({128, 128});
  for (auto _ : state) benchmark::DoNotOptimize(torch::mm(a, b));
  state.counters["GFLOP/s"] = benchmark::Counter(2.0 * n * 128 * 128, benchmark::Counter::kIsIterationInvariantRate,
                                                 benchmark::Counter::OneK::kIs1000) ;
}
BENCHMARK(BM_SgemmBaseline)->Arg(1024)->Arg(32768)->Unit(benchmark::kMillisecond);

void BM_BackbonePerFrame(benchmark::State& state) {
  configureRuntime(2);
  const GamlModel model(ModelConfig{}, 0);
  const LabeledFrame f = frame(0, 1);
  const MathScope math(state, state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(model.features(f.input));
}
BENCHMARK(BM_BackbonePerFrame)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_EncodeContext(benchmark::State& state) {
  configureRuntime(2);
  const GamlModel model(ModelConfig{}, 0);
  std::vector<LabeledFrame> views;
  for (int i = 0; i < state.range(0); ++i) views.push_back(frame(1, 10 + i));
  const Keypoints kp = makeObject(1).keypoints;
  const MathScope math(state, state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(model.encode(views, kp));
  state.counters["ms/view"] = benchmark::Counter(1e-3 * state.range(0), benchmark::Counter::kIsIterationInvariantRate |
                                                                           benchmark::Counter::kInvert);
}
BENCHMARK(BM_EncodeContext)->ArgsProduct({{1, 8}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

void BM_PredictPerTarget(benchmark::State& state) {
  configureRuntime(2);
  ModelConfig c;
  c.meta.decoder = state.range(0) ? KeypointDecoderType::kGnn : KeypointDecoderType::kMlp;
  const GamlModel model(c, 0);
  const ObjectTask task = makeTask(2, 3, 2, 1);
  const ObjectEmbedding e = model.encode(task.context, task.keypoints);
  const LabeledFrame target = frame(2, 99);
  PredictOptions opt;
  opt.object_threshold = 0.f;  // untrained model: decode max_object_points points, the worst case
  opt.max_decoded_points = 0;
  for (auto _ : state) benchmark::DoNotOptimize(model.predict(target.input, e, opt));
  state.SetLabel(state.range(0) ? "gnn" : "mlp");
}
BENCHMARK(BM_PredictPerTarget)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// One further object in a frame whose backbone features are shared (MultiObjectPoseEstimation):
// its segmentation head only (PredictOptions::decode false, what presence() runs), and with the
// GNN decoder on 400 object points, or on the default 256 of them (max_decoded_points).
void BM_SegmentSharedFeatures(benchmark::State& state) {
  configureRuntime(2);
  ModelConfig c;
  c.meta.decoder = KeypointDecoderType::kGnn;
  const GamlModel model(c, 0);
  const ObjectTask task = makeTask(2, 3, 2, 1);
  const ObjectEmbedding e = model.encode(task.context, task.keypoints);
  const LabeledFrame target = frame(2, 99);
  const FeatureMatrix features = model.features(target.input);
  PredictOptions opt;
  opt.object_threshold = 0.f;
  opt.decode = state.range(0) != 0;
  opt.max_decoded_points = static_cast<int>(state.range(1));
  const MathScope math(state, state.range(2),
                       opt.decode ? "segment + decode " + std::to_string(opt.max_decoded_points > 0 ? opt.max_decoded_points : 400)
                                  : "segment only");
  for (auto _ : state) benchmark::DoNotOptimize(model.predict(target.input, features, e, opt));
}
BENCHMARK(BM_SegmentSharedFeatures)
    ->ArgsProduct({{0}, {0}, {0, 1, 2}})
    ->ArgsProduct({{1}, {0, 256}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond);

void BM_TrainStep(benchmark::State& state) {
  configureRuntime(2);
  GamlModel model(ModelConfig{}, 0);
  MetaTrainer trainer(model, TrainerConfig{});
  Episode episode;
  for (int o = 0; o < 4; ++o) {
    ObjectTask t;
    t.keypoints = makeObject(o).keypoints;
    for (int i = 0; i < 3; ++i) t.context.push_back(frame(o, 100 * o + i));
    for (int i = 0; i < 3; ++i) t.targets.push_back(frame(o, 100 * o + 50 + i));
    episode.push_back(std::move(t));
  }
  for (auto _ : state) benchmark::DoNotOptimize(trainer.step(episode));
  state.SetLabel("4 objects x (3 context + 3 targets) x 1024 seeds");
}
BENCHMARK(BM_TrainStep)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
