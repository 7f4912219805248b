#pragma once
// Nearest-point lookups within a distance, the one query shape the pipeline's colour and
// re-segmentation steps need.
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <flann/flann.hpp>

namespace pcl_gaml::detail {

/// FLANN's exact kd-tree (single index, leaf size 15, as pcl::KdTreeFLANN builds it), asked in
/// batches: one query at a time through pcl::KdTreeFLANN cost about 3 us a query here.
class NearestPoint {
 public:
  explicit NearestPoint(const std::vector<Eigen::Vector3f>& points) {
    data_.reserve(3 * points.size());
    for (const Eigen::Vector3f& p : points) data_.insert(data_.end(), p.data(), p.data() + 3);
    if (points.empty()) return;
    tree_ = std::make_unique<flann::Index<flann::L2_Simple<float>>>(flann::Matrix<float>(data_.data(), points.size(), 3),
                                                                   flann::KDTreeSingleIndexParams(15));
    tree_->buildIndex();
  }
  /// For each query, the index of the point nearest it when that lies within `max_distance`,
  /// else -1.
  std::vector<int> within(const std::vector<Eigen::Vector3f>& queries, double max_distance) const {
    std::vector<int> out(queries.size(), -1);
    if (!tree_ || queries.empty()) return out;
    std::vector<float> q;
    q.reserve(3 * queries.size());
    for (const Eigen::Vector3f& p : queries) q.insert(q.end(), p.data(), p.data() + 3);
    std::vector<float> d2(queries.size());
    flann::Matrix<int> nn(out.data(), queries.size(), 1);
    flann::Matrix<float> d(d2.data(), queries.size(), 1);
    flann::SearchParams params(-1, 0.f, true);
    params.cores = 1;
    tree_->knnSearch(flann::Matrix<float>(q.data(), queries.size(), 3), nn, d, 1, params);
    const double limit = max_distance * max_distance;
    for (size_t i = 0; i < out.size(); ++i)
      if (!(d2[i] <= limit)) out[i] = -1;
    return out;
  }

 private:
  std::vector<float> data_;  ///< n x 3, row-major
  std::unique_ptr<flann::Index<flann::L2_Simple<float>>> tree_;
};

}  // namespace pcl_gaml::detail
