#pragma once
// Nearest-point lookups within a distance, the one query shape the pipeline's colour and
// re-segmentation steps need.
#include <vector>

#include <Eigen/Core>
#include <pcl/kdtree/kdtree_flann.h>

namespace pcl_gaml::detail {

class NearestPoint {
 public:
  explicit NearestPoint(const std::vector<Eigen::Vector3f>& points) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    for (const Eigen::Vector3f& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    if (!cloud->empty()) tree_.setInputCloud(cloud);
    empty_ = cloud->empty();
  }
  /// Index of the point nearest `q` when it lies within `max_distance`, else -1.
  int within(const Eigen::Vector3f& q, double max_distance) const {
    if (empty_) return -1;
    pcl::Indices nn(1);
    std::vector<float> d2(1);
    if (tree_.nearestKSearch(pcl::PointXYZ(q.x(), q.y(), q.z()), 1, nn, d2) != 1) return -1;
    return d2[0] <= max_distance * max_distance ? nn[0] : -1;
  }

 private:
  pcl::KdTreeFLANN<pcl::PointXYZ> tree_;
  bool empty_ = true;
};

}  // namespace pcl_gaml::detail
