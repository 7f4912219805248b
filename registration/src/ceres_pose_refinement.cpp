#include "pcl_gaml/registration/ceres_pose_refinement.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "pcl_gaml/error.h"
#include "pose_residuals.h"

namespace pcl_gaml {
namespace registration {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

ceres::LossFunction* makeLoss(RobustLoss type, double scale, double weight) {
  ceres::LossFunction* loss = nullptr;
  if (type == RobustLoss::Huber) loss = new ceres::HuberLoss(scale);
  if (type == RobustLoss::Cauchy) loss = new ceres::CauchyLoss(scale);
  if (weight == 1.0) return loss;
  return new ceres::ScaledLoss(loss, weight, ceres::TAKE_OWNERSHIP);
}

void addPoseBlocks(ceres::Problem& problem, double* q, double* t) {
  problem.AddParameterBlock(q, 4, new ceres::EigenQuaternionManifold);
  problem.AddParameterBlock(t, 3);
}

ceres::Solver::Summary solve(ceres::Problem& problem, int max_iterations) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = max_iterations;
  options.logging_type = ceres::SILENT;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return summary;
}

Pose toPose(const double* q, const double* t) {
  return {Eigen::Quaterniond(q[3], q[0], q[1], q[2]).toRotationMatrix(),
          Eigen::Vector3d(t[0], t[1], t[2])};
}

}  // namespace

void CeresPoseRefinement::setKeypoints(std::vector<Eigen::Vector3d> canonical,
                                       std::vector<Eigen::Vector3d> voted,
                                       std::vector<double> weights) {
  if (canonical.size() != voted.size() || canonical.size() != weights.size())
    throw InvalidInput("CeresPoseRefinement: field 'keypoints': canonical, voted and weights "
                       "sizes differ");
  canonical_ = std::move(canonical);
  voted_ = std::move(voted);
  weights_ = std::move(weights);
}

void CeresPoseRefinement::setScene(Cloud::ConstPtr scene, Normals::ConstPtr normals) {
  if (!scene || scene->empty())
    throw InvalidInput("CeresPoseRefinement: field 'scene': empty cloud");
  if (normals && normals->size() != scene->size())
    throw InvalidInput("CeresPoseRefinement: field 'normals': size differs from the scene");
  scene_ = scene;
  normals_ = normals;
  scene_tree_ = std::make_shared<pcl::KdTreeFLANN<pcl::PointXYZ>>();
  scene_tree_->setInputCloud(scene_);
}

RefinementResult CeresPoseRefinement::refine(const Pose& initial) const {
  if (!(diameter_ > 0.0) || !std::isfinite(diameter_))
    throw InvalidInput("CeresPoseRefinement: field 'diameter': must be > 0");
  if (!initial.R.allFinite() || !initial.t.allFinite())
    throw InvalidInput("CeresPoseRefinement: field 'initial': NaN pose");
  const bool dense = config_.dense && scene_ && !model_points_.empty();
  if (dense && config_.dense_residual == DenseResidual::PointToPlane && !normals_)
    throw InvalidInput("CeresPoseRefinement: field 'normals': PointToPlane needs scene normals");

  const Eigen::Quaterniond q0(initial.R);
  double q[4] = {q0.x(), q0.y(), q0.z(), q0.w()};
  double t[3] = {initial.t.x(), initial.t.y(), initial.t.z()};
  RefinementResult result;
  result.keypoints = refineKeypoints(q, t);
  if (dense) result.dense = refineDense(q, t);
  result.pose = toPose(q, t);
  if (dense) result.dense_inlier_ratio = sceneInlierRatio(result.pose);
  return result;
}

StageSummary CeresPoseRefinement::refineKeypoints(double* q, double* t) const {
  StageSummary stage;
  const auto start = Clock::now();
  ceres::Problem problem;
  addPoseBlocks(problem, q, t);
  const double scale = config_.relative_keypoint_loss_scale * diameter_;
  for (std::size_t i = 0; i < canonical_.size(); ++i) {
    if (!(weights_[i] > 0.0)) continue;
    if (!canonical_[i].allFinite() || !voted_[i].allFinite())
      throw InvalidInput("CeresPoseRefinement: field 'keypoints': entry " + std::to_string(i) +
                         " is NaN");
    problem.AddResidualBlock(detail::PointToPointResidual::create(canonical_[i], voted_[i]),
                             makeLoss(config_.loss, scale, weights_[i]), q, t);
  }
  if (problem.NumResidualBlocks() == 0) return stage;
  const ceres::Solver::Summary summary = solve(problem, config_.max_solver_iterations);
  stage.ran = true;
  stage.rounds = 1;
  stage.iterations = static_cast<int>(summary.iterations.size());
  stage.initial_cost = summary.initial_cost;
  stage.final_cost = summary.final_cost;
  stage.converged = summary.termination_type == ceres::CONVERGENCE;
  stage.time_ms = msSince(start);
  return stage;
}

StageSummary CeresPoseRefinement::refineDense(double* q, double* t) const {
  StageSummary stage;
  stage.ran = true;
  const auto start = Clock::now();
  const double max_d2 = std::pow(config_.relative_max_correspondence_distance * diameter_, 2);
  const double scale = config_.relative_dense_loss_scale * diameter_;
  const bool to_plane = config_.dense_residual == DenseResidual::PointToPlane;
  pcl::Indices nn(1);
  std::vector<float> d2(1);
  for (int outer = 0; outer < config_.dense_outer_iterations; ++outer) {
    const Pose before = toPose(q, t);
    ceres::Problem problem;
    addPoseBlocks(problem, q, t);
    for (const Eigen::Vector3f& m : model_points_) {
      const Eigen::Vector3d x = before * m.cast<double>();
      const pcl::PointXYZ query(static_cast<float>(x.x()), static_cast<float>(x.y()),
                                static_cast<float>(x.z()));
      if (scene_tree_->nearestKSearch(query, 1, nn, d2) != 1 || d2[0] > max_d2) continue;
      const Eigen::Vector3d s = (*scene_)[nn[0]].getVector3fMap().cast<double>();
      ceres::CostFunction* cost = nullptr;
      if (to_plane) {
        const Eigen::Vector3d n = (*normals_)[nn[0]].getNormalVector3fMap().cast<double>();
        if (!n.allFinite()) continue;
        cost = detail::PointToPlaneResidual::create(m.cast<double>(), s, n);
      } else {
        cost = detail::PointToPointResidual::create(m.cast<double>(), s);
      }
      problem.AddResidualBlock(cost, makeLoss(config_.loss, scale, 1.0), q, t);
    }
    if (problem.NumResidualBlocks() < 3) break;
    const ceres::Solver::Summary summary = solve(problem, config_.max_solver_iterations);
    if (outer == 0) stage.initial_cost = summary.initial_cost;
    stage.final_cost = summary.final_cost;
    stage.iterations += static_cast<int>(summary.iterations.size());
    ++stage.rounds;
    const Pose after = toPose(q, t);
    if (Pose::rotationError(before, after) < config_.dense_convergence &&
        Pose::translationError(before, after) < config_.dense_convergence) {
      stage.converged = true;
      break;
    }
  }
  stage.time_ms = msSince(start);
  return stage;
}

double CeresPoseRefinement::sceneInlierRatio(const Pose& pose) const {
  Cloud::Ptr posed(new Cloud);
  posed->reserve(model_points_.size());
  for (const Eigen::Vector3f& m : model_points_) {
    const Eigen::Vector3f x = (pose * m.cast<double>()).cast<float>();
    posed->push_back(pcl::PointXYZ(x.x(), x.y(), x.z()));
  }
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(posed);
  // Sparse model samples leave gaps wider than a tight inlier distance; widen it to
  // model_spacing_factor x the mean model nearest-neighbour spacing.
  pcl::Indices nn(2);
  std::vector<float> d2(2);
  double spacing = 0.0;
  for (const pcl::PointXYZ& m : *posed)
    if (tree.nearestKSearch(m, 2, nn, d2) == 2) spacing += std::sqrt(d2[1]) / posed->size();
  const double radius = std::max(config_.relative_inlier_distance * diameter_,
                                 config_.model_spacing_factor * spacing);
  const float max_d2 = static_cast<float>(radius * radius);
  int inliers = 0;
  for (const pcl::PointXYZ& s : *scene_)
    if (tree.nearestKSearch(s, 1, nn, d2) == 1 && d2[0] <= max_d2) ++inliers;
  return static_cast<double>(inliers) / static_cast<double>(scene_->size());
}

}  // namespace registration
}  // namespace pcl_gaml
