#pragma once
/// \file transformation_estimation_weighted_svd.h
/// PCL TransformationEstimation that weights each correspondence (weighted Kabsch).
#include <memory>
#include <vector>

#include <pcl/point_types.h>
#include <pcl/registration/transformation_estimation.h>

namespace pcl_gaml {
namespace registration {

/// Weighted SVD rigid estimation usable anywhere PCL takes a TransformationEstimation
/// (e.g. pcl::IterativeClosestPoint::setTransformationEstimation). Weights come from
/// setWeights(): one per source point, per index in the index overloads, per entry in the
/// Correspondences overload (pcl::Correspondence::weight aliases ::distance, so it is
/// not used). No weights set = all 1.
/// Degenerate input (< 3 weighted points, collinear) throws pcl_gaml::InvalidInput.
///
///   TransformationEstimationWeightedSVD est; est.setWeights(supports);
///   Eigen::Matrix4f T; est.estimateRigidTransformation(canonical, voted, T);
class TransformationEstimationWeightedSVD
    : public pcl::registration::TransformationEstimation<pcl::PointXYZ, pcl::PointXYZ, float> {
 public:
  using Ptr = std::shared_ptr<TransformationEstimationWeightedSVD>;
  using ConstPtr = std::shared_ptr<const TransformationEstimationWeightedSVD>;
  using Cloud = pcl::PointCloud<pcl::PointXYZ>;

  /// One non-negative weight per correspondence; empty = uniform.
  void setWeights(std::vector<double> weights) { weights_ = std::move(weights); }
  const std::vector<double>& weights() const { return weights_; }

  /// Weighted RMS residual of the last estimate (metres).
  double lastRms() const { return last_rms_; }

  void estimateRigidTransformation(const Cloud& cloud_src, const Cloud& cloud_tgt,
                                   Matrix4& transformation_matrix) const override;
  void estimateRigidTransformation(const Cloud& cloud_src, const pcl::Indices& indices_src,
                                   const Cloud& cloud_tgt,
                                   Matrix4& transformation_matrix) const override;
  void estimateRigidTransformation(const Cloud& cloud_src, const pcl::Indices& indices_src,
                                   const Cloud& cloud_tgt, const pcl::Indices& indices_tgt,
                                   Matrix4& transformation_matrix) const override;
  void estimateRigidTransformation(const Cloud& cloud_src, const Cloud& cloud_tgt,
                                   const pcl::Correspondences& correspondences,
                                   Matrix4& transformation_matrix) const override;

 private:
  void estimate(const Cloud& src, const pcl::Indices& is, const Cloud& tgt,
                const pcl::Indices& it, const std::vector<double>& w, Matrix4& out) const;

  std::vector<double> weights_;
  mutable double last_rms_ = 0.0;
};

}  // namespace registration
}  // namespace pcl_gaml
