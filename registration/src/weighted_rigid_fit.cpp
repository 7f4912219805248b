#include "pcl_gaml/registration/weighted_rigid_fit.h"

#include <cmath>
#include <string>

#include <Eigen/SVD>

#include "pcl_gaml/error.h"

namespace pcl_gaml {
namespace registration {
namespace {

// Singular values of the weighted scatter of one point set: a set lying on a line
// (or collapsed to a point) has a vanishing second value.
Eigen::Vector3d scatterSingularValues(const std::vector<Eigen::Vector3d>& pts,
                                      const std::vector<double>& w,
                                      const Eigen::Vector3d& centroid) {
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d d = pts[i] - centroid;
    s += w[i] * d * d.transpose();
  }
  return Eigen::JacobiSVD<Eigen::Matrix3d>(s).singularValues();
}

void requireNonCollinear(const Eigen::Vector3d& sv, double tol, const char* field) {
  // sv[0] == 0 means every point coincides; the absolute floor (1e-18 m^2, i.e. nm
  // spreads) catches that case, where the relative test is 0 <= 0.
  if (!(sv[0] > 1e-18) || !(sv[1] > tol * sv[0]))
    throw InvalidInput(std::string("fitWeightedRigid: field '") + field +
                       "': points are coincident or collinear (singular values " +
                       std::to_string(sv[0]) + ", " + std::to_string(sv[1]) +
                       "); need >= 3 non-collinear points");
}

}  // namespace

RigidFit fitWeightedRigid(const std::vector<Eigen::Vector3d>& src,
                          const std::vector<Eigen::Vector3d>& tgt,
                          const std::vector<double>& weights, double rank_tolerance) {
  if (src.size() != tgt.size() || src.size() != weights.size())
    throw InvalidInput("fitWeightedRigid: field 'src/tgt/weights': sizes differ (" +
                       std::to_string(src.size()) + ", " + std::to_string(tgt.size()) + ", " +
                       std::to_string(weights.size()) + ")");
  double wsum = 0.0;
  int positive = 0;
  Eigen::Vector3d cs = Eigen::Vector3d::Zero(), ct = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < src.size(); ++i) {
    if (!std::isfinite(weights[i]) || weights[i] < 0.0)
      throw InvalidInput("fitWeightedRigid: field 'weights': entry " + std::to_string(i) +
                         " is negative or not finite");
    if (!src[i].allFinite() || !tgt[i].allFinite())
      throw InvalidInput("fitWeightedRigid: field 'src/tgt': point " + std::to_string(i) +
                         " is NaN or infinite");
    if (weights[i] == 0.0) continue;
    ++positive;
    wsum += weights[i];
    cs += weights[i] * src[i];
    ct += weights[i] * tgt[i];
  }
  if (positive < 3)
    throw InvalidInput("fitWeightedRigid: field 'weights': " + std::to_string(positive) +
                       " point(s) with positive weight; need >= 3 non-collinear points");
  cs /= wsum;
  ct /= wsum;
  requireNonCollinear(scatterSingularValues(src, weights, cs), rank_tolerance, "src");
  requireNonCollinear(scatterSingularValues(tgt, weights, ct), rank_tolerance, "tgt");

  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < src.size(); ++i)
    h += weights[i] * (src[i] - cs) * (tgt[i] - ct).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  RigidFit fit;
  fit.singular_values = svd.singularValues();
  requireNonCollinear(fit.singular_values, rank_tolerance, "src x tgt covariance");

  Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
  fix(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  fit.pose.R = svd.matrixV() * fix * svd.matrixU().transpose();
  fit.pose.t = ct - fit.pose.R * cs;

  double sq = 0.0;
  for (std::size_t i = 0; i < src.size(); ++i)
    sq += weights[i] * (fit.pose * src[i] - tgt[i]).squaredNorm();
  fit.rms = std::sqrt(sq / wsum);
  return fit;
}

}  // namespace registration
}  // namespace pcl_gaml
