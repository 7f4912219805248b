// Episodic training: the loss falls on a fixed episode, checkpoints resume bit for bit.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "synthetic_frames.h"

using namespace gaml_test;
namespace fs = std::filesystem;

namespace {
Episode fixedEpisode() { return {makeTask(0, 11), makeTask(1, 12), makeTask(2, 13)}; }

std::string tempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("gaml_learn_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string bytesOf(const GamlModel& m, const std::string& name) {
  const std::string path = tempPath(name);
  m.save(path);
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
}  // namespace

TEST(Training, LossFallsOnATinyFixedEpisode) {
  GamlModel model(smallConfig(), 21);
  TrainerConfig tc;
  tc.lr_min = 2e-3;
  tc.lr_max = 2e-3;
  MetaTrainer trainer(model, tc);
  const Episode episode = fixedEpisode();
  const StepStats before = trainer.evaluate(episode);
  for (int i = 0; i < 150; ++i) trainer.step(episode);
  const StepStats after = trainer.evaluate(episode);
  EXPECT_EQ(trainer.iteration(), 150);
  EXPECT_LT(after.loss, 0.3 * before.loss) << "before " << before.loss << " after " << after.loss;
  EXPECT_LT(after.offset_l1_m, 0.5 * before.offset_l1_m);
  // The objects' radii are 5-11 cm: an L1 error under 3 cm means the offsets were learned.
  EXPECT_LT(after.offset_l1_m, 0.03) << "L1 offset error " << after.offset_l1_m << " m";
  EXPECT_LT(after.segmentation_loss, 0.5 * before.segmentation_loss);
}

TEST(Training, CyclicLearningRateStaysInItsBand) {
  GamlModel model(smallConfig(), 22);
  TrainerConfig tc;
  tc.lr_half_cycle = 2;
  MetaTrainer trainer(model, tc);
  const Episode episode = {makeTask(0, 14, 1, 1)};
  std::vector<double> lrs;
  for (int i = 0; i < 5; ++i) lrs.push_back(trainer.step(episode).learning_rate);
  EXPECT_DOUBLE_EQ(lrs[0], tc.lr_min);
  EXPECT_DOUBLE_EQ(lrs[2], tc.lr_max);
  EXPECT_DOUBLE_EQ(lrs[4], tc.lr_min);
  EXPECT_GT(lrs[1], lrs[0]);
  EXPECT_LT(lrs[3], lrs[2]);
}

TEST(Training, ResumeMatchesAnUninterruptedRun) {
  const Episode episode = fixedEpisode();
  TrainerConfig tc;
  tc.seed = 5;
  GamlModel straight(smallConfig(), 23);
  {
    MetaTrainer t(straight, tc);
    for (int i = 0; i < 6; ++i) t.step(episode);
  }
  GamlModel first_half(smallConfig(), 23);
  const std::string ckpt = tempPath("resume.ckpt");
  {
    MetaTrainer t(first_half, tc);
    for (int i = 0; i < 3; ++i) t.step(episode);
    t.saveCheckpoint(ckpt);
  }
  GamlModel resumed(smallConfig(), 99);  // different init: everything must come from the checkpoint
  MetaTrainer t(resumed, tc);
  t.loadCheckpoint(ckpt);
  EXPECT_EQ(t.iteration(), 3);
  for (int i = 0; i < 3; ++i) t.step(episode);
  EXPECT_EQ(bytesOf(straight, "a.model"), bytesOf(resumed, "b.model"));
}
