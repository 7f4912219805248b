#pragma once
/// \file frame_seeds.h
/// RGB-D frame -> backbone input: organized cloud (RgbdToCloud), seeds (SeedSampler),
/// seed neighbourhoods (PCL kd-tree) and, for annotated views, labels (SeedLabeler).
#include <memory>

#include "pcl_gaml/annotated_view.h"
#include "pcl_gaml/filters/rgbd_to_cloud.h"
#include "pcl_gaml/filters/seed_sampler.h"
#include "pcl_gaml/learn/types.h"

namespace pcl_gaml::learn {

struct FrameSeedsConfig {
  /// Seeds per frame. GAML uses 3600 on 240x240; 1024 keeps training within the CPU budget.
  int num_seeds = 1024;
  /// Neighbours per seed stored in SeedInput::neighbours (itself first).
  int neighbours = 16;
  filters::SeedSampler::Method method = filters::SeedSampler::Method::kRandom;
  /// Also fill SeedInput::precomputed with the 39 FPFH + colour + normal values (for a model
  /// whose backbone is BackboneType::kPrecomputed).
  bool fpfh_features = false;
  /// The seeds' normals by RgbdToCloud's `local_normals_at_points` (the pipeline's default;
  /// false: PCL's integral images, as the shipped models were trained).
  bool local_normals = false;
};

/// Turns frames into SeedInput / LabeledFrame. Deterministic for a given `seed` argument.
///
///   FrameSeeds seeder;
///   pcl::Indices seeds;
///   SeedInput in = seeder.compute(frame, /*seed=*/0, &seeds, &cloud);
class FrameSeeds {
 public:
  using Ptr = std::shared_ptr<FrameSeeds>;
  explicit FrameSeeds(const FrameSeedsConfig& config = {}) : config_(config) {}
  const FrameSeedsConfig& config() const { return config_; }

  /// Backbone input of a frame. Optionally returns the seed indices (into the organized
  /// cloud, so idx = v * width + u) and the cloud, whose normals are estimated at the seeds
  /// alone (NaN elsewhere; all of them with fpfh_features). Throws InvalidInput on a bad frame.
  SeedInput compute(const RgbdFrame& frame, unsigned seed, pcl::Indices* seeds = nullptr,
                    filters::SeedCloud::Ptr* cloud = nullptr) const;
  /// The seed indices of an organized cloud (SeedSampler with this config's count and method),
  /// drawn among `candidates` when given (indices into the cloud).
  pcl::Indices sampleSeeds(const filters::SeedCloud::ConstPtr& cloud, unsigned seed,
                           const pcl::IndicesConstPtr& candidates = nullptr) const;
  /// Backbone input plus labels of an annotated view.
  LabeledFrame computeLabeled(const AnnotatedView& view, const Keypoints& keypoints, unsigned seed) const;
  /// Backbone input from an organized cloud and its seeds (the PCL-pipeline entry point).
  /// The seeds' normals are the cloud's, or `seed_normals` (one per seed, in their order:
  /// RgbdToCloud::normalsAt) when given.
  SeedInput fromCloud(const filters::SeedCloud& organized, const pcl::Indices& seeds, const cv::Mat& image,
                      const pcl::PointCloud<pcl::Normal>* seed_normals = nullptr) const;
  /// Whether this config's seeds may take their normals from RgbdToCloud::normalsAt rather
  /// than the whole cloud's (all but the FPFH backbone, whose features read the cloud).
  bool normalsAtSeeds() const { return !config_.fpfh_features; }
  /// RgbdToCloud::normalsAt at `seeds` of `cloud`, as this config estimates them.
  pcl::PointCloud<pcl::Normal> normalsAt(const filters::SeedCloud& cloud, const pcl::Indices& seeds) const;
  /// The colours of an organized cloud as a BGR image (NaN points keep their colour).
  static cv::Mat imageOf(const filters::SeedCloud& organized);

 private:
  FrameSeedsConfig config_;
};

}  // namespace pcl_gaml::learn
