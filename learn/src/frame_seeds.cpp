#include "pcl_gaml/learn/frame_seeds.h"

#include <algorithm>

#include <flann/flann.hpp>

#include "pcl_gaml/error.h"
#include "pcl_gaml/filters/seed_labeler.h"
#include "pcl_gaml/learn/learned_feature.h"

namespace pcl_gaml::learn {

namespace {
/// The k nearest seeds of every seed (n x k, row-major, nearest first), as
/// pcl::KdTreeFLANN::nearestKSearch gives them one seed at a time: the same FLANN tree (single
/// index, 15 points a leaf) and search parameters, asked for all seeds in one batch instead of
/// entering FLANN's OpenMP region once per seed (gaml bench: about 0.1 ms of a crop's cloud
/// stage, 0.4 of a camera frame's; the search itself is the rest).
std::vector<int> nearestSeeds(std::vector<float>& data, int k) {  // data: n x 3, row-major
  const size_t n = data.size() / 3;
  const flann::Matrix<float> points(data.data(), n, 3);
  flann::Index<flann::L2_Simple<float>> index(points, flann::KDTreeSingleIndexParams(15));
  index.buildIndex();
  std::vector<int> found(n * static_cast<size_t>(k));
  std::vector<float> d2(found.size());
  flann::Matrix<int> nn(found.data(), n, static_cast<size_t>(k));
  flann::Matrix<float> dist(d2.data(), n, static_cast<size_t>(k));
  flann::SearchParams params(-1, 0.0f);  // pcl::KdTreeFLANN's (exact, sorted)
  params.cores = 1;
  index.knnSearch(points, nn, dist, static_cast<size_t>(k), params);
  return found;
}
}  // namespace

SeedInput FrameSeeds::fromCloud(const filters::SeedCloud& organized, const pcl::Indices& seeds,
                                const cv::Mat& image, const pcl::PointCloud<pcl::Normal>* seed_normals) const {
  if (seeds.empty()) throw InvalidInput("FrameSeeds: no seed indices");
  if (seed_normals != nullptr && seed_normals->size() != seeds.size())
    throw InvalidInput("FrameSeeds: " + std::to_string(seed_normals->size()) + " seed normals for " +
                       std::to_string(seeds.size()) + " seeds");
  if (organized.height <= 1) throw InvalidInput("FrameSeeds: the cloud must be organized (one point per pixel)");
  const int n = static_cast<int>(seeds.size());
  SeedInput in;
  in.xyz.resize(n, 3);
  in.normals.resize(n, 3);
  in.rgb.resize(n, 3);
  in.pixels.resize(n, 2);
  in.image = image;
  std::vector<float> seed_xyz(3 * static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto idx = seeds[i];
    if (idx < 0 || static_cast<size_t>(idx) >= organized.size()) throw InvalidInput("FrameSeeds: seed index out of range");
    const filters::SeedPoint& p = organized[idx];
    if (!std::isfinite(p.x)) throw InvalidInput("FrameSeeds: seed " + std::to_string(i) + " is not a valid point");
    in.xyz.row(i) << p.x, p.y, p.z;
    // A normal PCL could not estimate (NaN) becomes the viewing direction's opposite.
    const float* n = seed_normals != nullptr ? (*seed_normals)[i].normal : p.normal;
    if (std::isfinite(n[0])) in.normals.row(i) << n[0], n[1], n[2];
    else in.normals.row(i) << 0.f, 0.f, -1.f;
    in.rgb.row(i) << p.r / 255.f, p.g / 255.f, p.b / 255.f;
    in.pixels.row(i) << static_cast<int>(idx % organized.width), static_cast<int>(idx / organized.width);
    std::copy(p.data, p.data + 3, &seed_xyz[3 * static_cast<size_t>(i)]);
  }
  const int k = std::min(config_.neighbours, n);
  const std::vector<int> found = nearestSeeds(seed_xyz, k);
  in.neighbours.resize(n, config_.neighbours);
  for (int i = 0; i < n; ++i) {
    // Itself first (duplicates of a point may come back in any order), then by distance;
    // with fewer seeds than neighbours the last one is repeated.
    in.neighbours(i, 0) = i;
    int col = 1;
    for (int j = 0; j < k && col < config_.neighbours; ++j)
      if (found[static_cast<size_t>(i) * k + j] != i) in.neighbours(i, col++) = found[static_cast<size_t>(i) * k + j];
    for (; col < config_.neighbours; ++col) in.neighbours(i, col) = in.neighbours(i, col - 1);
  }
  if (config_.fpfh_features) in.precomputed = fpfhColorFeatures(organized, seeds);
  return in;
}

cv::Mat FrameSeeds::imageOf(const filters::SeedCloud& cloud) {
  cv::Mat img(static_cast<int>(cloud.height), static_cast<int>(cloud.width), CV_8UC3);
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const auto& p = cloud.at(u, v);
      img.at<cv::Vec3b>(v, u) = cv::Vec3b(p.b, p.g, p.r);
    }
  return img;
}

pcl::Indices FrameSeeds::sampleSeeds(const filters::SeedCloud::ConstPtr& cloud, unsigned seed,
                                     const pcl::IndicesConstPtr& candidates) const {
  filters::SeedSampler sampler;
  sampler.setInputCloud(cloud);
  if (candidates) sampler.setIndices(candidates);
  sampler.setNumSeeds(config_.num_seeds);
  sampler.setMethod(config_.method);
  sampler.setSeed(seed);
  pcl::Indices seeds;
  sampler.filter(seeds);
  return seeds;
}

pcl::PointCloud<pcl::Normal> FrameSeeds::normalsAt(const filters::SeedCloud& cloud, const pcl::Indices& seeds) const {
  filters::RgbdToCloud::Config cloud_config;
  cloud_config.local_normals_at_points = config_.local_normals;
  return filters::RgbdToCloud(cloud_config).normalsAt(cloud, seeds);
}

SeedInput FrameSeeds::compute(const RgbdFrame& frame, unsigned seed, pcl::Indices* seeds_out,
                              filters::SeedCloud::Ptr* cloud_out) const {
  filters::SeedCloud::Ptr cloud(new filters::SeedCloud);
  filters::RgbdToCloud::Config cloud_config;
  cloud_config.estimate_normals = !normalsAtSeeds();  // the seeds are drawn by xyz alone
  cloud_config.local_normals_at_points = config_.local_normals;
  filters::RgbdToCloud to_cloud(cloud_config);
  to_cloud.setInputFrame(frame);
  to_cloud.compute(*cloud);
  const pcl::Indices seeds = sampleSeeds(cloud, seed);
  pcl::PointCloud<pcl::Normal> normals;
  if (normalsAtSeeds()) normals = to_cloud.normalsAt(*cloud, seeds);
  SeedInput in = fromCloud(*cloud, seeds, frame.rgb, normalsAtSeeds() ? &normals : nullptr);
  if (seeds_out) *seeds_out = seeds;
  if (cloud_out) *cloud_out = cloud;
  return in;
}

LabeledFrame FrameSeeds::computeLabeled(const AnnotatedView& view, const Keypoints& keypoints, unsigned seed) const {
  pcl::Indices seeds;
  filters::SeedCloud::Ptr cloud;
  LabeledFrame f;
  f.input = compute(view.frame, seed, &seeds, &cloud);
  filters::SeedLabeler labeler;
  labeler.setInputCloud(cloud);
  labeler.setSeedIndices(seeds);
  labeler.setObject(view.object_to_camera, view.visible_mask, keypoints);
  filters::SeedLabels labels;
  labeler.compute(labels);
  f.targets.is_object = labels.is_object;
  f.targets.offsets = labels.offsets;
  return f;
}

}  // namespace pcl_gaml::learn
