#pragma once
/// \file learned_feature.h
/// The backbones as pcl::Feature: an organized PointXYZRGBNormal cloud in (the seeds given
/// with setIndices), one 128-d descriptor per seed out.
#include <memory>

#include <pcl/features/feature.h>

#include "pcl_gaml/learn/frame_seeds.h"
#include "pcl_gaml/learn/model.h"
#include "pcl_gaml/learn/point_types.h"

// pcl::Feature's members for our descriptor type are compiled once, in pcl_gaml_learn.
extern template class pcl::Feature<pcl::PointXYZRGBNormal, pcl_gaml::GamlSignature128>;

namespace pcl_gaml::learn {

using FeatureCloud = pcl::PointCloud<GamlSignature128>;

/// The learned backbone of a GamlModel (image CNN sampled at the seed pixels + edge
/// convolutions over the seed neighbourhoods). The cloud must be organized: its colours are
/// the image branch's input and pixel = point index.
///
///   LearnedFeature f(model);
///   f.setInputCloud(cloud);  f.setIndices(seeds);
///   FeatureCloud out;  f.compute(out);   // out.size() == seeds.size()
class LearnedFeature : public pcl::Feature<pcl::PointXYZRGBNormal, GamlSignature128> {
 public:
  using Ptr = std::shared_ptr<LearnedFeature>;
  using ConstPtr = std::shared_ptr<const LearnedFeature>;
  explicit LearnedFeature(std::shared_ptr<const GamlModel> model, const FrameSeedsConfig& seeds = {});

 protected:
  void computeFeature(PointCloudOut& output) override;

 private:
  std::shared_ptr<const GamlModel> model_;
  FrameSeeds seeder_;
};

/// The non-learned baseline behind the same interface: FPFH over the seed cloud (33 values,
/// scaled to [0, 1]), RGB (3) and normal (3); the remaining 89 values are zero. A GamlModel
/// with BackboneType::kPrecomputed and precomputed_dim = 39 learns a projection of it.
class FpfhColorFeature : public pcl::Feature<pcl::PointXYZRGBNormal, GamlSignature128> {
 public:
  using Ptr = std::shared_ptr<FpfhColorFeature>;
  using ConstPtr = std::shared_ptr<const FpfhColorFeature>;
  FpfhColorFeature();
  /// FPFH support radius over the seeds, metres (default 0.03).
  void setFpfhRadius(double radius) { fpfh_radius_ = radius; }

 protected:
  void computeFeature(PointCloudOut& output) override;

 private:
  double fpfh_radius_ = 0.03;
};

/// The 39 FpfhColorFeature values of the given points of `cloud`, one row each.
FeatureMatrix fpfhColorFeatures(const pcl::PointCloud<pcl::PointXYZRGBNormal>& cloud, const pcl::Indices& indices,
                                double radius = 0.03);

}  // namespace pcl_gaml::learn
