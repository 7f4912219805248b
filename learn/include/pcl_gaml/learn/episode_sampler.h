#pragma once
/// \file episode_sampler.h
/// Draws meta-learning episodes (objects x images, split into context and targets) from a
/// dataset on disk, as in the paper's training: each iteration samples objects, then images
/// of each; the number of context views is uniform in [min_context, max_context].
#include <map>
#include <random>
#include <vector>

#include "pcl_gaml/io/dataset.h"
#include "pcl_gaml/learn/frame_seeds.h"
#include "pcl_gaml/learn/trainer.h"

namespace pcl_gaml::learn {

struct EpisodeConfig {
  /// The paper samples 18 objects x 12 images; this default fits a 2-core CPU step.
  int objects_per_episode = 4;
  int images_per_object = 6;
  int min_context = 2;
  int max_context = 4;
  /// Views whose visible fraction is below this (when known) are never drawn.
  double min_visible_fraction = 0.3;
};

/// What one task of an episode will be, before any image is read: the object, its images
/// (the first num_context are its context) and the seed of each image's seed points.
struct TaskPlan {
  int obj_id = 0;
  int num_context = 0;
  int episode_index = -1;  ///< see ObjectTask::episode_index
  std::vector<io::ImageKey> keys;
  std::vector<unsigned> seeds;
};

class EpisodeSampler {
 public:
  /// `object_ids` empty means every object of the dataset that has enough images.
  EpisodeSampler(io::PoseDataset::Ptr dataset, const FrameSeeds& seeder, const EpisodeConfig& config,
                 std::vector<int> object_ids = {});

  /// A new episode; all randomness comes from `rng`, so a seeded run repeats exactly.
  /// = load() of every task of plan(rng).
  Episode sample(std::mt19937_64& rng) const;
  /// The episode's tasks, drawing from `rng` exactly what sample() does but reading nothing:
  /// each process of a data-parallel run plans the whole episode and loads its share.
  std::vector<TaskPlan> plan(std::mt19937_64& rng) const;
  ObjectTask load(const TaskPlan& plan) const;
  /// One object's task with a fixed split (for validation).
  ObjectTask task(int obj_id, int num_context, std::mt19937_64& rng) const;

  const std::vector<int>& objectIds() const { return object_ids_; }
  const ObjectModel& model(int obj_id) const { return models_.at(obj_id); }

 private:
  TaskPlan drawTask(int obj_id, int num_context, std::mt19937_64& rng) const;
  io::PoseDataset::Ptr dataset_;
  FrameSeeds seeder_;
  EpisodeConfig config_;
  std::vector<int> object_ids_;
  std::map<int, std::vector<io::ImageKey>> images_;
  std::map<int, ObjectModel> models_;
};

}  // namespace pcl_gaml::learn
