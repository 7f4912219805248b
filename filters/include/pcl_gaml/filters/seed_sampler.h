#pragma once
/// \file seed_sampler.h
/// Picks the fixed-size set of seed points (GAML: 3600) the networks run on.
#include <memory>

#include <pcl/filters/filter_indices.h>

#include "pcl_gaml/filters/rgbd_to_cloud.h"

namespace pcl_gaml::filters {

/// Selects exactly `num_seeds` indices of finite points of an (organized) cloud.
///
/// A pcl::FilterIndices so it composes with PCL (setIndices() restricts the candidates,
/// filter(Indices&) returns indices into the input, so pixels stay recoverable with
/// indexToPixel). Methods:
///  - kRandom: a uniform sample without replacement, deterministic for a given seed.
///    When the cloud has fewer finite points than asked, every finite point is taken once
///    and the rest are drawn uniformly with replacement (the networks need a fixed size;
///    GAML's reference code pads the same way). The order is random.
///  - kFarthestPoint: farthest point sampling in 3D, starting from the point farthest from
///    the centroid (deterministic; the seed is unused). Padded like kRandom when short.
///    O(points x seeds): 3600 seeds cost ~0.25 s at 240x240 and ~1.5 s at 640x480 on one
///    core, against ~0.3 ms for kRandom (bench_filters).
/// setNegative(true) returns the finite candidates that were not picked (sorted).
/// Removed indices (setExtractRemovedIndices) are the candidates not returned.
/// No finite candidate -> InvalidInput.
///
///   SeedSampler sampler;
///   sampler.setInputCloud(cloud);
///   sampler.setNumSeeds(3600);
///   pcl::Indices seeds;
///   sampler.filter(seeds);
class SeedSampler : public pcl::FilterIndices<SeedPoint> {
 public:
  using Ptr = std::shared_ptr<SeedSampler>;
  using ConstPtr = std::shared_ptr<const SeedSampler>;

  enum class Method { kRandom, kFarthestPoint };

  /// GAML's number of seeds per 240x240 image.
  static constexpr int kDefaultNumSeeds = 3600;

  explicit SeedSampler(bool extract_removed_indices = false)
      : pcl::FilterIndices<SeedPoint>(extract_removed_indices) {
    filter_name_ = "SeedSampler";
  }

  /// Number of indices returned (default 3600). Must be > 0.
  void setNumSeeds(int num_seeds) { num_seeds_ = num_seeds; }
  int getNumSeeds() const { return num_seeds_; }
  /// Sampling method (default kRandom, as GAML).
  void setMethod(Method method) { method_ = method; }
  Method getMethod() const { return method_; }
  /// Random seed of kRandom (default 0). Same seed + same cloud -> same indices.
  void setSeed(unsigned seed) { seed_ = seed; }
  unsigned getSeed() const { return seed_; }

 protected:
  using pcl::FilterIndices<SeedPoint>::applyFilter;
  /// Throws InvalidInput when num_seeds <= 0 or no candidate is finite.
  void applyFilter(pcl::Indices& indices) override;

 private:
  pcl::Indices sample(const pcl::Indices& candidates) const;

  int num_seeds_ = kDefaultNumSeeds;
  Method method_ = Method::kRandom;
  unsigned seed_ = 0;
};

}  // namespace pcl_gaml::filters
