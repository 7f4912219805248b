#include "pcl_gaml/learn/learned_feature.h"

#include <pcl/features/fpfh.h>
#include <pcl/features/impl/feature.hpp>
#include <pcl/search/kdtree.h>

#include "pcl_gaml/error.h"

template class pcl::Feature<pcl::PointXYZRGBNormal, pcl_gaml::GamlSignature128>;

namespace pcl_gaml::learn {

namespace {
void copyRows(const FeatureMatrix& f, pcl::PointCloud<GamlSignature128>& out) {
  out.resize(static_cast<size_t>(f.rows()));
  out.width = static_cast<std::uint32_t>(f.rows());
  out.height = 1;
  for (Eigen::Index i = 0; i < f.rows(); ++i) {
    std::fill(std::begin(out[i].descriptor), std::end(out[i].descriptor), 0.f);
    for (Eigen::Index c = 0; c < std::min<Eigen::Index>(128, f.cols()); ++c) out[i].descriptor[c] = f(i, c);
  }
}
}  // namespace

LearnedFeature::LearnedFeature(std::shared_ptr<const GamlModel> model, const FrameSeedsConfig& seeds)
    : model_(std::move(model)), seeder_(seeds) {
  if (!model_) throw InvalidInput("LearnedFeature: no model");
  feature_name_ = "LearnedFeature";
  // pcl::Feature insists on a neighbourhood size; ours is the seed kNN of FrameSeeds.
  k_ = seeds.neighbours;
}

void LearnedFeature::computeFeature(PointCloudOut& output) {
  if (!input_->isOrganized()) throw InvalidInput("LearnedFeature: the input cloud must be organized");
  const SeedInput in = seeder_.fromCloud(*input_, *indices_, FrameSeeds::imageOf(*input_));
  copyRows(model_->features(in), output);
}

FeatureMatrix fpfhColorFeatures(const pcl::PointCloud<pcl::PointXYZRGBNormal>& cloud, const pcl::Indices& indices,
                                double radius) {
  pcl::PointCloud<pcl::PointXYZRGBNormal>::Ptr seeds(new pcl::PointCloud<pcl::PointXYZRGBNormal>);
  for (const auto i : indices) {
    if (i < 0 || static_cast<size_t>(i) >= cloud.size() || !std::isfinite(cloud[i].x))
      throw InvalidInput("fpfhColorFeatures: index " + std::to_string(i) + " is not a valid point");
    seeds->push_back(cloud[i]);
  }
  // FPFH over the seeds only: the full 240x240 surface would cost seconds per frame.
  pcl::FPFHEstimation<pcl::PointXYZRGBNormal, pcl::PointXYZRGBNormal, pcl::FPFHSignature33> fpfh;
  fpfh.setInputCloud(seeds);
  fpfh.setInputNormals(seeds);
  fpfh.setSearchMethod(pcl::search::KdTree<pcl::PointXYZRGBNormal>::Ptr(new pcl::search::KdTree<pcl::PointXYZRGBNormal>));
  fpfh.setRadiusSearch(radius);
  pcl::PointCloud<pcl::FPFHSignature33> hist;
  fpfh.compute(hist);
  FeatureMatrix f = FeatureMatrix::Zero(static_cast<Eigen::Index>(seeds->size()), 39);
  for (size_t i = 0; i < seeds->size(); ++i) {
    for (int c = 0; c < 33; ++c) f(i, c) = std::isfinite(hist[i].histogram[c]) ? hist[i].histogram[c] / 100.f : 0.f;
    const auto& p = (*seeds)[i];
    f(i, 33) = p.r / 255.f, f(i, 34) = p.g / 255.f, f(i, 35) = p.b / 255.f;
    if (std::isfinite(p.normal_x)) f(i, 36) = p.normal_x, f(i, 37) = p.normal_y, f(i, 38) = p.normal_z;
  }
  return f;
}

FpfhColorFeature::FpfhColorFeature() {
  feature_name_ = "FpfhColorFeature";
  k_ = 16;  // unused by computeFeature; pcl::Feature requires a neighbourhood setting
}

void FpfhColorFeature::computeFeature(PointCloudOut& output) {
  copyRows(fpfhColorFeatures(*input_, *indices_, fpfh_radius_), output);
}

}  // namespace pcl_gaml::learn
