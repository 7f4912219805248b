// The networks' math without gradients (learn::NetworkMath): oneDNN's float32 and bfloat16
// predict what LibTorch's float32 predicts, within their rounding; training stays float32.
#include <gtest/gtest.h>

#include "pcl_gaml/error.h"
#include "pcl_gaml/learn/runtime.h"
#include "synthetic_frames.h"

using namespace gaml_test;

namespace {

struct Outputs {
  ObjectEmbedding embedding;
  Prediction prediction;
};

Outputs run(const GamlModel& model, const ObjectTask& task, NetworkMath math) {
  const ScopedNetworkMath scope(math);
  Outputs o;
  o.embedding = model.encode(task.context, task.keypoints);
  PredictOptions opt;
  opt.object_threshold = 0.f;  // untrained: every seed is an object point, so each one is decoded
  opt.max_object_points = 64;
  opt.max_decoded_points = 0;
  opt.given_object_indices.resize(64);
  for (int i = 0; i < 64; ++i) opt.given_object_indices[i] = 3 * i;  // the same points in every math
  o.prediction = model.predict(task.targets[0].input, o.embedding, opt);
  return o;
}

float maxAbs(const Eigen::MatrixXf& m) { return m.cwiseAbs().maxCoeff(); }

// Largest difference over the embedding, the object probabilities and the offsets, each relative
// to the float32 values' largest magnitude.
struct Differences {
  float latent = 0, probability = 0, offsets = 0;
};
Differences differences(const Outputs& a, const Outputs& b) {
  Differences d;
  d.latent = maxAbs(a.embedding.z_kp - b.embedding.z_kp) / maxAbs(a.embedding.z_kp);
  for (size_t i = 0; i < a.prediction.object_probability.size(); ++i)
    d.probability = std::max(d.probability,
                             std::abs(a.prediction.object_probability[i] - b.prediction.object_probability[i]));
  d.offsets = maxAbs(a.prediction.offsets - b.prediction.offsets) / maxAbs(a.prediction.offsets);
  return d;
}

void expectCloseInEveryMath(const ModelConfig& config, unsigned seed) {
  const GamlModel model(config, seed);
  const ObjectTask task = makeTask(2, 3, 2, 1);
  const Outputs f32 = run(model, task, NetworkMath::kFloat32);
  ASSERT_EQ(f32.prediction.offsets.rows(), 64);
  // float32 again, through the same path: bit for bit.
  const Differences again = differences(f32, run(model, task, NetworkMath::kFloat32));
  EXPECT_EQ(again.latent, 0.f);
  EXPECT_EQ(again.offsets, 0.f);

  const Differences onednn = differences(f32, run(model, task, NetworkMath::kOneDnn));
  EXPECT_LT(onednn.latent, 1e-5f);
  EXPECT_LT(onednn.probability, 1e-5f);
  EXPECT_LT(onednn.offsets, 1e-5f);

  // mixed: the decoder in bfloat16 (the offsets a little off), the encoder and the segmentation
  // as oneDNN's float32.
  const Differences mixed = differences(f32, run(model, task, NetworkMath::kMixed));
  EXPECT_LT(mixed.latent, 1e-5f);
  EXPECT_LT(mixed.probability, 1e-5f);
  EXPECT_LT(mixed.offsets, 0.03f);
  EXPECT_GT(mixed.offsets, 1e-5f);

  // bfloat16 keeps 8 bits of mantissa: within a few per cent, and not the same numbers (the
  // path really ran in bfloat16).
  const Differences bf16 = differences(f32, run(model, task, NetworkMath::kBFloat16));
  EXPECT_LT(bf16.latent, 0.03f);
  EXPECT_LT(bf16.probability, 0.03f);
  EXPECT_LT(bf16.offsets, 0.03f);
  EXPECT_GT(bf16.offsets, 1e-5f);
  EXPECT_GT(bf16.latent, 1e-5f);
}

}  // namespace

TEST(NetworkMath, NamesRoundTripAndAnUnknownNameIsRefused) {
  for (NetworkMath m : {NetworkMath::kFloat32, NetworkMath::kOneDnn, NetworkMath::kMixed, NetworkMath::kBFloat16})
    EXPECT_EQ(networkMathFromName(networkMathName(m)), m);
  try {
    networkMathFromName("fp16");
    FAIL() << "fp16 accepted";
  } catch (const pcl_gaml::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("'fp16'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(networkMath(), NetworkMath::kOneDnn);  // the default
}

TEST(NetworkMath, GnnDecoderWithObjectAndViewContextPredictsTheSameInEveryMath) {
  ModelConfig c = smallConfig(KeypointDecoderType::kGnn);
  c.meta.object_context = true;
  c.meta.global_context = true;
  expectCloseInEveryMath(c, 5);
}

TEST(NetworkMath, MlpDecoderPredictsTheSameInEveryMath) {
  expectCloseInEveryMath(smallConfig(KeypointDecoderType::kMlp), 6);
}

TEST(NetworkMath, AScopeSetsItsThreadsMathAndRestoresIt) {
  const NetworkMath process = networkMath();
  {
    const ScopedNetworkMath outer(NetworkMath::kBFloat16);
    EXPECT_EQ(networkMath(), NetworkMath::kBFloat16);
    {
      const ScopedNetworkMath inner(NetworkMath::kOneDnn);
      EXPECT_EQ(networkMath(), NetworkMath::kOneDnn);
    }
    EXPECT_EQ(networkMath(), NetworkMath::kBFloat16);
  }
  EXPECT_EQ(networkMath(), process);
}

TEST(NetworkMath, TrainingStepsAndValidationStayFloat32) {
  const Episode episode = {makeTask(0, 11), makeTask(1, 12)};
  auto twoSteps = [&](NetworkMath math) {
    const ScopedNetworkMath scope(math);
    GamlModel model(smallConfig(), 21);
    MetaTrainer trainer(model, TrainerConfig{});
    trainer.step(episode);
    const StepStats trained = trainer.step(episode);
    return std::make_pair(trained, trainer.evaluate(episode));
  };
  const auto f32 = twoSteps(NetworkMath::kFloat32);
  // The process's setting too, as `gaml train` would see it where estimation runs beside it.
  const NetworkMath process = networkMath();
  setNetworkMath(NetworkMath::kBFloat16);
  const auto bf16 = twoSteps(NetworkMath::kBFloat16);
  setNetworkMath(process);
  EXPECT_EQ(f32.first.loss, bf16.first.loss);
  EXPECT_EQ(f32.first.offset_l1_m, bf16.first.offset_l1_m);
  EXPECT_EQ(f32.second.loss, bf16.second.loss);  // evaluate() without gradients, still float32
  EXPECT_EQ(f32.second.offset_l1_m, bf16.second.offset_l1_m);
  EXPECT_GT(f32.second.loss, 0.0);
}
