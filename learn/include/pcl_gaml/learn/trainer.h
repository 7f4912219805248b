#pragma once
/// \file trainer.h
/// Episodic meta-training of a GamlModel.
#include <memory>
#include <string>
#include <vector>

#include "pcl_gaml/learn/model.h"

namespace pcl_gaml::parallel {
class Communicator;
}

namespace pcl_gaml::learn {

/// One meta-learning task: an object's context views and target views.
struct ObjectTask {
  std::vector<LabeledFrame> context;
  std::vector<LabeledFrame> targets;
  Keypoints keypoints{};
  /// Its place in the whole episode (its randomness follows it); -1: its place in the
  /// episode given to step(). Data-parallel training hands each process a share of the tasks.
  int episode_index = -1;
};
/// One training iteration: several objects.
using Episode = std::vector<ObjectTask>;

struct TrainerConfig {
  /// Triangular cyclic learning rate between these (the paper: 1e-5 .. 5e-4).
  double lr_min = 1e-5;
  double lr_max = 5e-4;
  /// Iterations per half cycle (min -> max).
  int lr_half_cycle = 500;
  /// Gradient norm clip.
  double grad_clip = 5.0;
  unsigned seed = 0;
  /// Data-parallel training (gaml train under mpirun): each process steps on its share of
  /// each episode, and the gradients are summed over the processes before the step, so every
  /// process holds the same weights. nullptr or one process: alone.
  const parallel::Communicator* communicator = nullptr;
};

struct StepStats {
  double loss = 0, segmentation_loss = 0, offset_loss = 0;
  /// Mean L1 offset error over object points and keypoints, metres.
  double offset_l1_m = 0;
  double learning_rate = 0;
  int iteration = 0;
  /// Data-parallel steps: the bytes each process moved to sum the gradients (reduce to rank 0,
  /// then broadcast), the time that took, and the time spent before it waiting for the
  /// slowest process (a barrier).
  double reduce_bytes = 0, reduce_ms = 0, wait_ms = 0;
};

class MetaTrainer {
 public:
  MetaTrainer(GamlModel& model, const TrainerConfig& config);
  ~MetaTrainer();

  /// One Adam step on the episode's loss; returns the losses before the step.
  StepStats step(const Episode& episode);
  /// Data-parallel: this process's share of an episode of `episode_tasks` tasks (each with its
  /// episode_index). The loss is the mean over the whole episode, the gradient summed over the
  /// processes; returns the whole episode's losses on every process.
  StepStats step(const Episode& share, int episode_tasks);
  /// Losses without a step (validation).
  StepStats evaluate(const Episode& episode) const;

  int iteration() const;
  /// Model, optimiser state, iteration and RNG state, written atomically. A run resumed from
  /// it continues bit for bit.
  void saveCheckpoint(const std::string& path) const;
  void loadCheckpoint(const std::string& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pcl_gaml::learn
