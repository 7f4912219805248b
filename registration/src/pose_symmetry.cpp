#include "pcl_gaml/registration/pose_symmetry.h"

#include <algorithm>
#include <cmath>

#include "pcl_gaml/error.h"
#include "pcl_gaml/registration/dense_pose_search.h"

namespace pcl_gaml {
namespace registration {

namespace {
constexpr double kPi = 3.14159265358979323846;

bool isIdentity(const Eigen::Isometry3d& t) {
  return (t.linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-9 && t.translation().norm() < 1e-9;
}
}  // namespace

bool allRigid(const std::vector<Eigen::Isometry3d>& transforms, size_t* first_bad) {
  for (size_t i = 0; i < transforms.size(); ++i) {
    const Eigen::Matrix3d r = transforms[i].linear();
    if (!transforms[i].matrix().allFinite() || (r * r.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-4 ||
        std::abs(r.determinant() - 1.0) > 1e-4) {
      if (first_bad) *first_bad = i;
      return false;
    }
  }
  return true;
}

std::vector<size_t> distinctUpToSymmetry(const std::vector<Pose>& poses, const std::vector<Eigen::Isometry3d>& symmetries,
                                         const Eigen::Vector3d& centre, double max_angle_deg, double max_distance) {
  std::vector<size_t> keep;
  if (poses.empty()) return keep;
  keep.push_back(0);
  if (symmetries.empty()) {
    for (size_t j = 1; j < poses.size(); ++j) keep.push_back(j);
    return keep;
  }
  // |q_a . q_b| = cos(angle / 2) for unit quaternions: one dot product per comparison.
  const double min_dot = std::cos(0.5 * max_angle_deg * kPi / 180.0);
  std::vector<Eigen::Quaterniond> sym_q;
  std::vector<Eigen::Vector3d> sym_centre;  // S centre, in object coordinates
  for (const Eigen::Isometry3d& s : symmetries) {
    sym_q.emplace_back(Eigen::Quaterniond(s.linear()).normalized());
    sym_centre.push_back(s * centre);
  }
  // The kept poses composed with every symmetry: rotations (as quaternions) and where each
  // puts the object centre.
  std::vector<Eigen::Vector4d> kept_q;
  std::vector<Eigen::Vector3d> kept_c;
  auto add = [&](const Pose& p) {
    const Eigen::Quaterniond q(p.R);
    for (size_t k = 0; k < symmetries.size(); ++k) {
      kept_q.push_back((q * sym_q[k]).normalized().coeffs());
      kept_c.push_back(p * sym_centre[k]);
    }
  };
  add(poses[0]);
  for (size_t j = 1; j < poses.size(); ++j) {
    const Eigen::Vector4d qj = Eigen::Quaterniond(poses[j].R).normalized().coeffs();
    const Eigen::Vector3d cj = poses[j] * centre;
    bool duplicate = false;
    for (size_t m = 0; m < kept_q.size() && !duplicate; ++m)
      duplicate = std::abs(qj.dot(kept_q[m])) >= min_dot && (max_distance <= 0.0 || (kept_c[m] - cj).norm() <= max_distance);
    if (duplicate) continue;
    keep.push_back(j);
    add(poses[j]);
  }
  return keep;
}

Eigen::Matrix3d symmetryAlignedAxes(const Eigen::Matrix3d& axes, const std::vector<Eigen::Isometry3d>& symmetries,
                                    double max_angle_deg) {
  std::vector<Eigen::Vector3d> sym_axes;
  for (const Eigen::Isometry3d& s : symmetries) {
    const Eigen::AngleAxisd aa(s.linear());
    if (aa.angle() > 0.1) sym_axes.push_back(aa.axis());
  }
  Eigen::Matrix3d out = axes;
  std::vector<std::pair<double, int>> order;  // (alignment, column): best-aligned first
  for (int k = 0; k < 3; ++k) {
    double best = std::cos(max_angle_deg * kPi / 180.0), found = -1.0;
    for (const Eigen::Vector3d& u : sym_axes) {
      const double d = u.dot(axes.col(k));
      if (std::abs(d) > best) best = std::abs(d), found = best, out.col(k) = d < 0 ? Eigen::Vector3d(-u) : u;
    }
    order.emplace_back(found, k);
  }
  if (order[0].first < 0.0 && order[1].first < 0.0 && order[2].first < 0.0) return axes;  // nothing to snap
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  const int a = order[0].second, b = order[1].second, c = order[2].second;
  out.col(a).normalize();
  out.col(b) = (out.col(b) - out.col(b).dot(out.col(a)) * out.col(a)).normalized();
  out.col(c) = out.col(a).cross(out.col(b));
  if (out.determinant() < 0.0) out.col(c) = -out.col(c);
  return out;
}

int nearestEquivalent(const Pose& pose, const Pose& target, const std::vector<Eigen::Isometry3d>& symmetries) {
  int best = -1;
  double best_angle = Pose::rotationError(pose, target) - 1e-12;  // ties go to the identity
  for (size_t k = 0; k < symmetries.size(); ++k) {
    const double a = Pose::rotationError(pose * Pose(symmetries[k]), target);
    if (a < best_angle) best_angle = a, best = static_cast<int>(k);
  }
  return best;
}

// ---------------------------------------------------------------- DensePoseSearch's parts

void DensePoseSearch::setSymmetries(std::vector<Eigen::Isometry3d> symmetries) {
  size_t bad = 0;
  if (!allRigid(symmetries, &bad))
    throw InvalidInput("DensePoseSearch: field 'symmetries': transform " + std::to_string(bad) +
                       " is not a rigid motion (rotation with det +1)");
  symmetries.erase(std::remove_if(symmetries.begin(), symmetries.end(), isIdentity), symmetries.end());
  symmetries_ = std::move(symmetries);
}

void DensePoseSearch::setKeypointPrior(std::vector<Eigen::Vector3d> canonical, std::vector<Eigen::Vector3d> voted,
                                       std::vector<double> weights) {
  if (canonical.size() != voted.size() || canonical.size() != weights.size())
    throw InvalidInput("DensePoseSearch: field 'keypoint prior': " + std::to_string(canonical.size()) +
                       " canonical, " + std::to_string(voted.size()) + " voted keypoints and " +
                       std::to_string(weights.size()) + " weights");
  for (size_t k = 0; k < weights.size(); ++k)
    if (!(weights[k] >= 0.0) || !std::isfinite(weights[k]) || !canonical[k].allFinite() || !voted[k].allFinite())
      throw InvalidInput("DensePoseSearch: field 'keypoint prior': keypoint " + std::to_string(k) +
                         " has a NaN position or a negative weight");
  prior_canonical_ = std::move(canonical);
  prior_voted_ = std::move(voted);
  prior_weights_ = std::move(weights);
}

double DensePoseSearch::keypointError(const Pose& pose, int* symmetry) const {
  if (symmetry) *symmetry = -1;
  auto error = [&](const Pose& p) {
    double sum = 0.0, weight = 0.0;
    for (size_t k = 0; k < prior_canonical_.size(); ++k) {
      const double d = (p * prior_canonical_[k] - prior_voted_[k]).norm() / std::max(diameter_, 1e-9);
      sum += prior_weights_[k] * std::min(d, config_.relative_keypoint_cap);
      weight += prior_weights_[k];
    }
    return weight > 0.0 ? sum / weight : 0.0;
  };
  double best = error(pose);
  // The keypoints of pose * S are the posed images of S's keypoints: a pose that is a
  // symmetric equivalent of the votes' is not charged for it.
  for (size_t s = 0; s < symmetries_.size() && best > 0.0 && !prior_canonical_.empty(); ++s) {
    const double e = error(pose * Pose(symmetries_[s]));
    if (e < best) {
      best = e;
      if (symmetry) *symmetry = static_cast<int>(s);
    }
  }
  return best;
}

void DensePoseSearch::describeSymmetry(const Pose& start, DensePoseSearchResult& result) const {
  result.start_symmetry = nearestEquivalent(result.pose, start, symmetries_);
  result.keypoint_symmetry = -1;
  if (!prior_canonical_.empty()) keypointError(result.pose, &result.keypoint_symmetry);
}

}  // namespace registration
}  // namespace pcl_gaml
