#include "kabsch_rotation.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace pcl_gaml::registration::detail {

bool kabschRotation(const Eigen::Matrix3d& h, Eigen::Matrix3d& rotation) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
  eigen.computeDirect(h.transpose() * h);  // eigenvalues ascending: the squared singular values
  const Eigen::Vector3d s2 = eigen.eigenvalues();
  if (s2[2] > 1e-36 && s2[1] > 1e-6 * s2[2]) {
    // h v_i = s_i u_i. The third pair is the cross product of the first two in each triad, so
    // the rotation has det +1: Kabsch's fix for a reflection, without a determinant.
    const Eigen::Vector3d v0 = eigen.eigenvectors().col(2), v1 = eigen.eigenvectors().col(1);
    const Eigen::Vector3d u0 = (h * v0).normalized();
    const Eigen::Vector3d hv1 = h * v1;
    const Eigen::Vector3d u1 = (hv1 - u0.dot(hv1) * u0).normalized();
    rotation = v0 * u0.transpose() + v1 * u1.transpose() + v0.cross(v1) * u0.cross(u1).transpose();
    // The closed-form eigenvectors can be up to 8e-6 off on thin flat data (tested). At the answer
    // R h = V diag(s) V^T is symmetric: Newton steps on its skew part (R <- exp([w]x) R with
    // (tr(S) I - S) w = -vex(S - S^T), S = sym(R h) positive semi-definite of rank >= 2, so the
    // system is positive definite) take the error to rounding; most rounds need none.
    for (int step = 0; step < 3; ++step) {
      const Eigen::Matrix3d a = rotation * h;
      const Eigen::Vector3d skew(a(2, 1) - a(1, 2), a(0, 2) - a(2, 0), a(1, 0) - a(0, 1));
      const Eigen::Matrix3d sym = 0.5 * (a + a.transpose());
      if (!(skew.norm() > 1e-14 * sym.trace())) break;
      const Eigen::Vector3d w = (sym.trace() * Eigen::Matrix3d::Identity() - sym).ldlt().solve(-skew);
      const double angle = w.norm();
      if (angle > 0.0) rotation = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() * rotation;
    }
    if (rotation.allFinite()) return true;
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d sv = svd.singularValues();
  if (!(sv[0] > 1e-18) || !(sv[1] > 1e-6 * sv[0])) return false;
  Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
  fix(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  rotation = svd.matrixV() * fix * svd.matrixU().transpose();
  return true;
}

}  // namespace pcl_gaml::registration::detail
