#pragma once
// Private: Ceres cost functors on (quaternion x,y,z,w ; translation). Not installed.
#include <ceres/ceres.h>
#include <Eigen/Geometry>

namespace pcl_gaml {
namespace registration {
namespace detail {

/// r = R m + t - target (3 residuals): keypoints and dense point-to-point.
struct PointToPointResidual {
  PointToPointResidual(const Eigen::Vector3d& model, const Eigen::Vector3d& target)
      : model_(model), target_(target) {}

  template <typename T>
  bool operator()(const T* q, const T* t, T* r) const {
    const Eigen::Map<const Eigen::Quaternion<T>> rot(q);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> trans(t);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> res(r);
    res = rot * model_.cast<T>() + trans - target_.cast<T>();
    return true;
  }

  static ceres::CostFunction* create(const Eigen::Vector3d& model, const Eigen::Vector3d& target) {
    return new ceres::AutoDiffCostFunction<PointToPointResidual, 3, 4, 3>(
        new PointToPointResidual(model, target));
  }

  Eigen::Vector3d model_, target_;
};

/// r = n . (R m + t - target) (1 residual): dense point-to-plane on scene normals.
struct PointToPlaneResidual {
  PointToPlaneResidual(const Eigen::Vector3d& model, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& normal)
      : model_(model), target_(target), normal_(normal) {}

  template <typename T>
  bool operator()(const T* q, const T* t, T* r) const {
    const Eigen::Map<const Eigen::Quaternion<T>> rot(q);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> trans(t);
    r[0] = normal_.cast<T>().dot(rot * model_.cast<T>() + trans - target_.cast<T>());
    return true;
  }

  static ceres::CostFunction* create(const Eigen::Vector3d& model, const Eigen::Vector3d& target,
                                     const Eigen::Vector3d& normal) {
    return new ceres::AutoDiffCostFunction<PointToPlaneResidual, 1, 4, 3>(
        new PointToPlaneResidual(model, target, normal));
  }

  Eigen::Vector3d model_, target_, normal_;
};

}  // namespace detail
}  // namespace registration
}  // namespace pcl_gaml
