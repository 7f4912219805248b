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

ObjectTask EpisodeSampler::task(int obj_id, int num_context, std::mt19937_64& rng) const {
  std::vector<io::ImageKey> keys = images_.at(obj_id);
  shuffle(keys, rng);
  keys.resize(config_.images_per_object);
  const ObjectModel& model = models_.at(obj_id);
  ObjectTask t;
  t.keypoints = model.keypoints;
  for (int i = 0; i < config_.images_per_object; ++i) {
    const AnnotatedView view = dataset_->loadView(keys[i], obj_id);
    LabeledFrame f = seeder_.computeLabeled(view, model.keypoints, static_cast<unsigned>(rng()));
    (i < num_context ? t.context : t.targets).push_back(std::move(f));
  }
  return t;
}

Episode EpisodeSampler::sample(std::mt19937_64& rng) const {
  std::vector<int> ids = object_ids_;
  shuffle(ids, rng);
  ids.resize(std::min<size_t>(ids.size(), config_.objects_per_episode));
  Episode episode;
  for (int id : ids) episode.push_back(task(id, uniform(rng, config_.min_context, config_.max_context), rng));
  return episode;
}

}  // namespace pcl_gaml::learn
