#include "pcl_gaml/registration/transformation_estimation_weighted_svd.h"

#include <numeric>
#include <string>

#include "pcl_gaml/error.h"
#include "pcl_gaml/registration/weighted_rigid_fit.h"

namespace pcl_gaml {
namespace registration {
namespace {

pcl::Indices iota(std::size_t n) {
  pcl::Indices idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  return idx;
}

}  // namespace

void TransformationEstimationWeightedSVD::estimate(const Cloud& src, const pcl::Indices& is,
                                                   const Cloud& tgt, const pcl::Indices& it,
                                                   const std::vector<double>& w,
                                                   Matrix4& out) const {
  if (is.size() != it.size())
    throw InvalidInput("TransformationEstimationWeightedSVD: field 'indices': source has " +
                       std::to_string(is.size()) + " entries, target " +
                       std::to_string(it.size()));
  std::vector<Eigen::Vector3d> s, t;
  s.reserve(is.size());
  t.reserve(is.size());
  for (std::size_t i = 0; i < is.size(); ++i) {
    s.push_back(src.at(is[i]).getVector3fMap().cast<double>());
    t.push_back(tgt.at(it[i]).getVector3fMap().cast<double>());
  }
  std::vector<double> weights = w.empty() ? std::vector<double>(is.size(), 1.0) : w;
  const RigidFit fit = fitWeightedRigid(s, t, weights);
  last_rms_ = fit.rms;
  out = fit.pose.matrix4f();
}

void TransformationEstimationWeightedSVD::estimateRigidTransformation(
    const Cloud& cloud_src, const Cloud& cloud_tgt, Matrix4& transformation_matrix) const {
  if (cloud_src.size() != cloud_tgt.size())
    throw InvalidInput("TransformationEstimationWeightedSVD: field 'cloud_tgt': " +
                       std::to_string(cloud_tgt.size()) + " points, source has " +
                       std::to_string(cloud_src.size()));
  const pcl::Indices idx = iota(cloud_src.size());
  estimate(cloud_src, idx, cloud_tgt, idx, weights_, transformation_matrix);
}

void TransformationEstimationWeightedSVD::estimateRigidTransformation(
    const Cloud& cloud_src, const pcl::Indices& indices_src, const Cloud& cloud_tgt,
    Matrix4& transformation_matrix) const {
  estimate(cloud_src, indices_src, cloud_tgt, iota(cloud_tgt.size()), weights_,
           transformation_matrix);
}

void TransformationEstimationWeightedSVD::estimateRigidTransformation(
    const Cloud& cloud_src, const pcl::Indices& indices_src, const Cloud& cloud_tgt,
    const pcl::Indices& indices_tgt, Matrix4& transformation_matrix) const {
  estimate(cloud_src, indices_src, cloud_tgt, indices_tgt, weights_, transformation_matrix);
}

void TransformationEstimationWeightedSVD::estimateRigidTransformation(
    const Cloud& cloud_src, const Cloud& cloud_tgt, const pcl::Correspondences& correspondences,
    Matrix4& transformation_matrix) const {
  // Correspondence::weight shares storage with ::distance, so it cannot be trusted as a
  // weight; weights_ is indexed by correspondence instead.
  pcl::Indices is, it;
  for (const pcl::Correspondence& c : correspondences) {
    is.push_back(c.index_query);
    it.push_back(c.index_match);
  }
  estimate(cloud_src, is, cloud_tgt, it, weights_, transformation_matrix);
}

}  // namespace registration
}  // namespace pcl_gaml
