#include "pcl_gaml/filters/seed_sampler.h"

#include <algorithm>
#include <random>


#include "pcl_gaml/error.h"
#include "pcl_gaml/keypoints.h"

namespace pcl_gaml::filters {

void SeedSampler::applyFilter(pcl::Indices& indices) {
  indices.clear();
  if (num_seeds_ <= 0)
    throw InvalidInput("SeedSampler: field 'num_seeds': must be > 0, got " +
                       std::to_string(num_seeds_));
  pcl::Indices candidates;
  candidates.reserve(indices_->size());
  for (const auto i : *indices_)
    if (pcl::isFinite((*input_)[i])) candidates.push_back(i);
  if (candidates.empty())
    throw InvalidInput("SeedSampler: the input cloud has no finite point to sample");

  const pcl::Indices picked = sample(candidates);
  if (!negative_ && !extract_removed_indices_) {
    indices = picked;
    return;
  }
  std::vector<bool> is_picked(input_->size(), false);
  for (const auto i : picked) is_picked[i] = true;
  pcl::Indices not_picked;
  for (const auto i : *indices_)
    if (!is_picked[i]) not_picked.push_back(i);
  if (negative_) {
    indices.clear();
    for (const auto i : not_picked)
      if (pcl::isFinite((*input_)[i])) indices.push_back(i);
    std::sort(indices.begin(), indices.end());
    if (extract_removed_indices_) *removed_indices_ = picked;
  } else {
    indices = picked;
    *removed_indices_ = not_picked;
  }
}

pcl::Indices SeedSampler::sample(const pcl::Indices& candidates) const {
  const std::size_t n = static_cast<std::size_t>(num_seeds_);
  std::mt19937 rng(seed_);
  pcl::Indices picked;
  picked.reserve(n);

  if (method_ == Method::kFarthestPoint) {
    std::vector<Eigen::Vector3f> points;
    points.reserve(candidates.size());
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    for (const auto i : candidates) {
      points.push_back((*input_)[i].getVector3fMap());
      centroid += points.back();
    }
    centroid /= static_cast<float>(points.size());
    const int count = static_cast<int>(std::min(n, points.size()));
    for (const int k : farthestPointSampling(points, count, centroid))
      picked.push_back(candidates[k]);
  } else {
    pcl::Indices pool = candidates;
    // Partial Fisher-Yates: the first min(n, pool) entries become a uniform sample.
    const std::size_t take = std::min(n, pool.size());
    for (std::size_t k = 0; k < take; ++k) {
      std::uniform_int_distribution<std::size_t> pick(k, pool.size() - 1);
      std::swap(pool[k], pool[pick(rng)]);
    }
    picked.assign(pool.begin(), pool.begin() + static_cast<std::ptrdiff_t>(take));
  }
  // Too few finite points: pad with uniform draws with replacement to the fixed size.
  std::uniform_int_distribution<std::size_t> any(0, candidates.size() - 1);
  while (picked.size() < n) picked.push_back(candidates[any(rng)]);
  return picked;
}

}  // namespace pcl_gaml::filters
