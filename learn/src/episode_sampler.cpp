#include "pcl_gaml/learn/episode_sampler.h"

#include <algorithm>

#include "pcl_gaml/error.h"

namespace pcl_gaml::learn {

namespace {
// Uniform integer in [lo, hi] from our own mapping: std::uniform_int_distribution is not
// bit-exact across standard libraries, and a seeded run must repeat anywhere.
int uniform(std::mt19937_64& rng, int lo, int hi) {
  return lo + static_cast<int>(rng() % static_cast<uint64_t>(hi - lo + 1));
}
template <typename T>
void shuffle(std::vector<T>& v, std::mt19937_64& rng) {
  for (size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[static_cast<size_t>(rng() % i)]);
}
}  // namespace

EpisodeSampler::EpisodeSampler(io::PoseDataset::Ptr dataset, const FrameSeeds& seeder, const EpisodeConfig& config,
                               std::vector<int> object_ids)
    : dataset_(std::move(dataset)), seeder_(seeder), config_(config) {
  if (config.min_context < 1 || config.max_context < config.min_context || config.images_per_object <= config.max_context)
    throw InvalidInput("episode config: need 1 <= min_context <= max_context < images_per_object");
  if (object_ids.empty()) object_ids = dataset_->objectIds();
  for (const io::ImageKey& key : dataset_->images())
    for (const io::GtInstance& gt : dataset_->groundTruth(key))
      if (gt.visible_fraction < 0 || gt.visible_fraction >= config.min_visible_fraction) images_[gt.obj_id].push_back(key);
  for (int id : object_ids) {
    if (static_cast<int>(images_[id].size()) < config.images_per_object) continue;
    object_ids_.push_back(id);
    models_.emplace(id, dataset_->loadModel(id));
  }
  if (object_ids_.empty())
    throw InvalidInput("episode sampler: no object has " + std::to_string(config.images_per_object) +
                       " usable images in the dataset");
}

TaskPlan EpisodeSampler::drawTask(int obj_id, int num_context, std::mt19937_64& rng) const {
  TaskPlan p;
  p.obj_id = obj_id;
  p.num_context = num_context;
  p.keys = images_.at(obj_id);
  shuffle(p.keys, rng);
  p.keys.resize(config_.images_per_object);
  for (int i = 0; i < config_.images_per_object; ++i) p.seeds.push_back(static_cast<unsigned>(rng()));
  return p;
}

ObjectTask EpisodeSampler::task(int obj_id, int num_context, std::mt19937_64& rng) const {
  return load(drawTask(obj_id, num_context, rng));
}

ObjectTask EpisodeSampler::load(const TaskPlan& p) const {
  const ObjectModel& model = models_.at(p.obj_id);
  ObjectTask t;
  t.keypoints = model.keypoints;
  t.episode_index = p.episode_index;
  for (size_t i = 0; i < p.keys.size(); ++i) {
    const AnnotatedView view = dataset_->loadView(p.keys[i], p.obj_id);
    LabeledFrame f = seeder_.computeLabeled(view, model.keypoints, p.seeds.at(i));
    (static_cast<int>(i) < p.num_context ? t.context : t.targets).push_back(std::move(f));
  }
  return t;
}

std::vector<TaskPlan> EpisodeSampler::plan(std::mt19937_64& rng) const {
  std::vector<int> ids = object_ids_;
  shuffle(ids, rng);
  ids.resize(std::min<size_t>(ids.size(), config_.objects_per_episode));
  std::vector<TaskPlan> plans;
  for (int id : ids) {
    const int num_context = uniform(rng, config_.min_context, config_.max_context);
    plans.push_back(drawTask(id, num_context, rng));
    plans.back().episode_index = static_cast<int>(plans.size()) - 1;
  }
  return plans;
}

Episode EpisodeSampler::sample(std::mt19937_64& rng) const {
  Episode episode;
  for (const TaskPlan& p : plan(rng)) episode.push_back(load(p));
  return episode;
}

}  // namespace pcl_gaml::learn
