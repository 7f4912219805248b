#pragma once
// The rotation of a weighted rigid fit from its cross-covariance (kabsch_rotation.cpp).
#include <Eigen/Core>

namespace pcl_gaml::registration::detail {

/// The rotation R (det +1) that minimises sum_i w_i |R (s_i - cs) - (t_i - ct)|^2, given
/// h = sum_i w_i (s_i - cs) (t_i - ct)^T (Kabsch: R = V diag(1, 1, d) U^T for h = U S V^T).
/// False when h has rank < 2 (collinear or coincident points: singular values s0 <= 1e-18 or
/// s1 <= 1e-6 s0), as Eigen's JacobiSVD decides it. Where the two largest singular values are
/// well apart from zero (s1 > 1e-3 s0, every ICP round of a real scene), V comes from the
/// closed-form eigenvectors of h^T h and U from h V, about 4x faster than JacobiSVD and within
/// about 1e-15 of it; nearer to a line, JacobiSVD itself.
bool kabschRotation(const Eigen::Matrix3d& h, Eigen::Matrix3d& rotation);

}  // namespace pcl_gaml::registration::detail
