#pragma once
// Test helpers: random object-sized shapes, random poses and synthetic keypoint votes.
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "pcl_gaml/keypoints.h"
#include "pcl_gaml/pose.h"
#include "pcl_gaml/registration/keypoint_votes.h"

namespace pcl_gaml {
namespace test {

/// An ellipsoid-surface object with semi-axes 3-10 cm, its 9 keypoints and diameter.
struct SyntheticObject {
  std::vector<Eigen::Vector3f> points;  // object coords
  Keypoints keypoints{};
  double diameter = 0.0;
};

inline SyntheticObject makeObject(std::mt19937& rng, int n_points = 600) {
  std::uniform_real_distribution<float> axis(0.03f, 0.10f);
  std::normal_distribution<float> g(0.f, 1.f);
  const Eigen::Vector3f axes(axis(rng), axis(rng), axis(rng));
  SyntheticObject obj;
  for (int i = 0; i < n_points; ++i) {
    const Eigen::Vector3f dir = Eigen::Vector3f(g(rng), g(rng), g(rng)).normalized();
    obj.points.push_back(dir.cwiseProduct(axes));
  }
  for (const auto& a : obj.points)
    for (const auto& b : obj.points) obj.diameter = std::max<double>(obj.diameter, (a - b).norm());
  const std::vector<int> fps = farthestPointSampling(obj.points, 8, Eigen::Vector3f::Zero());
  for (int k = 0; k < 8; ++k) obj.keypoints[k] = obj.points[fps[k]];
  obj.keypoints[kCenterKeypoint] = Eigen::Vector3f::Zero();
  return obj;
}

/// Uniformly random rotation, translation 0.3-1.0 m in front of the camera.
inline Pose randomPose(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(-0.15, 0.15), z(0.3, 1.0);
  const Eigen::Quaterniond q = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
  return {q.toRotationMatrix(), Eigen::Vector3d(u(rng), u(rng), z(rng))};
}

/// Rotates by `angle_rad` about a random axis and shifts by `shift_m` in a random direction.
inline Pose perturb(const Pose& pose, double angle_rad, double shift_m, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
  const Eigen::Vector3d dir = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
  return {Eigen::AngleAxisd(angle_rad, axis).toRotationMatrix() * pose.R, pose.t + shift_m * dir};
}

/// `n` votes per keypoint from object points seen under `pose`: offset = k - p plus
/// isotropic Gaussian noise `sigma`; a fraction `outliers` of the votes (independently per
/// point and keypoint) lands uniformly in a cube of half-size diameter around the object.
/// `outlier_mask(i, k)` (if given) records which votes are outliers.
inline registration::KeypointVotes makeVotes(const SyntheticObject& obj, const Pose& pose, int n,
                                             double sigma, double outliers, std::mt19937& rng,
                                             Eigen::MatrixXi* outlier_mask = nullptr) {
  std::uniform_int_distribution<int> pick(0, static_cast<int>(obj.points.size()) - 1);
  std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0), cube(-obj.diameter, obj.diameter);
  registration::KeypointVotes votes;
  votes.resize(n);
  if (outlier_mask) outlier_mask->setZero(n, kNumKeypoints);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = pose * obj.points[pick(rng)].cast<double>();
    votes.points.row(i) = p.cast<float>().transpose();
    for (int k = 0; k < kNumKeypoints; ++k) {
      Eigen::Vector3d vote = pose * obj.keypoints[k].cast<double>();
      if (sigma > 0) vote += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      if (unit(rng) < outliers) {
        vote = pose.t + Eigen::Vector3d(cube(rng), cube(rng), cube(rng));
        if (outlier_mask) (*outlier_mask)(i, k) = 1;
      }
      votes.offsets.block<1, 3>(i, 3 * k) = (vote - p).cast<float>().transpose();
    }
  }
  return votes;
}

/// ADD: mean distance between model points under the two poses.
inline double add(const std::vector<Eigen::Vector3f>& pts, const Pose& a, const Pose& b) {
  double sum = 0.0;
  for (const auto& p : pts) sum += (a * p.cast<double>() - b * p.cast<double>()).norm();
  return sum / static_cast<double>(pts.size());
}

}  // namespace test
}  // namespace pcl_gaml
