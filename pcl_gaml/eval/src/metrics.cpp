#include "pcl_gaml/eval/metrics.h"

#include <cmath>
#include <limits>
#include <string>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include "pcl_gaml/error.h"

namespace pcl_gaml::eval {

namespace {

void requireModel(const std::vector<Eigen::Vector3f>& model_points, const char* who) {
  if (model_points.empty()) throw InvalidInput(std::string(who) + ": field 'model_points': empty");
  for (std::size_t i = 0; i < model_points.size(); ++i)
    if (!model_points[i].allFinite())
      throw InvalidInput(std::string(who) + ": field 'model_points': point " + std::to_string(i) +
                         " is not finite");
}

}  // namespace

double add(const std::vector<Eigen::Vector3f>& model_points, const Pose& pose_est,
           const Pose& pose_gt) {
  requireModel(model_points, "add");
  // (R_e x + t_e) - (R_g x + t_g) = (R_e - R_g) x + (t_e - t_g): one product per point.
  const Eigen::Matrix3d dR = pose_est.R - pose_gt.R;
  const Eigen::Vector3d dt = pose_est.t - pose_gt.t;
  double sum = 0.0;
  for (const auto& x : model_points) sum += (dR * x.cast<double>() + dt).norm();
  return sum / static_cast<double>(model_points.size());
}

struct AddsEvaluator::Impl {
  std::vector<Eigen::Vector3f> points;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
};

AddsEvaluator::AddsEvaluator(const std::vector<Eigen::Vector3f>& model_points)
    : impl_(std::make_unique<Impl>()) {
  requireModel(model_points, "AddsEvaluator");
  impl_->points = model_points;
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(model_points.size());
  for (const auto& p : model_points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  // Exact nearest neighbours (eps = 0): ADD-S must not depend on the search's accuracy.
  impl_->tree.setEpsilon(0.0f);
  impl_->tree.setInputCloud(cloud);
}

AddsEvaluator::~AddsEvaluator() = default;
AddsEvaluator::AddsEvaluator(AddsEvaluator&&) noexcept = default;
AddsEvaluator& AddsEvaluator::operator=(AddsEvaluator&&) noexcept = default;

std::size_t AddsEvaluator::size() const { return impl_->points.size(); }
const std::vector<Eigen::Vector3f>& AddsEvaluator::points() const { return impl_->points; }

double AddsEvaluator::compute(const Pose& pose_est, const Pose& pose_gt) const {
  const Pose gt_in_est = pose_est.inverse() * pose_gt;
  const Eigen::Matrix3f R = gt_in_est.R.cast<float>();
  const Eigen::Vector3f t = gt_in_est.t.cast<float>();
  pcl::Indices nn(1);
  std::vector<float> sq(1);
  double sum = 0.0;
  for (const auto& x : impl_->points) {
    const Eigen::Vector3f q = R * x + t;
    impl_->tree.nearestKSearch(pcl::PointXYZ(q.x(), q.y(), q.z()), 1, nn, sq);
    // Recompute the distance in double from the neighbour (FLANN returns a float square).
    sum += (q.cast<double>() - impl_->points[nn[0]].cast<double>()).norm();
  }
  return sum / static_cast<double>(impl_->points.size());
}

double AddsEvaluator::computeAdd(const Pose& pose_est, const Pose& pose_gt) const {
  return add(impl_->points, pose_est, pose_gt);
}

double adds(const std::vector<Eigen::Vector3f>& model_points, const Pose& pose_est,
            const Pose& pose_gt) {
  return AddsEvaluator(model_points).compute(pose_est, pose_gt);
}

std::vector<Eigen::Isometry3d> symmetryTransforms(const ObjectSymmetry& symmetry, double max_step) {
  if (!(max_step > 0.0)) throw InvalidInput("symmetryTransforms: field 'max_step': must be > 0");
  constexpr double kPi = 3.14159265358979323846;
  const int steps = static_cast<int>(std::ceil(kPi / max_step));
  return symmetry.expand(steps, /*with_identity=*/true);
}

namespace {
/// The ground truth composed with each symmetry, the identity first.
std::vector<Pose> symmetricTruths(const Pose& pose_gt, const std::vector<Eigen::Isometry3d>& symmetries) {
  std::vector<Pose> out = {pose_gt};
  for (const Eigen::Isometry3d& s : symmetries) out.push_back(pose_gt * Pose(s));
  return out;
}
}  // namespace

double mssd(const std::vector<Eigen::Vector3f>& model_points, const Pose& pose_est, const Pose& pose_gt,
            const std::vector<Eigen::Isometry3d>& symmetries) {
  requireModel(model_points, "mssd");
  double best = std::numeric_limits<double>::infinity();
  for (const Pose& gt : symmetricTruths(pose_gt, symmetries)) {
    const Eigen::Matrix3d dR = pose_est.R - gt.R;
    const Eigen::Vector3d dt = pose_est.t - gt.t;
    double worst = 0.0;
    for (const auto& x : model_points) {
      worst = std::max(worst, (dR * x.cast<double>() + dt).squaredNorm());
      if (worst >= best * best) break;  // this S cannot win any more
    }
    best = std::min(best, std::sqrt(worst));
  }
  return best;
}

double addSymmetric(const std::vector<Eigen::Vector3f>& model_points, const Pose& pose_est, const Pose& pose_gt,
                    const std::vector<Eigen::Isometry3d>& symmetries) {
  requireModel(model_points, "addSymmetric");
  double best = std::numeric_limits<double>::infinity();
  for (const Pose& gt : symmetricTruths(pose_gt, symmetries)) best = std::min(best, add(model_points, pose_est, gt));
  return best;
}

double l1OffsetError(const Eigen::Ref<const Eigen::MatrixXf>& pred,
                     const Eigen::Ref<const Eigen::MatrixXf>& gt,
                     const std::vector<std::uint8_t>& row_mask) {
  if (pred.rows() != gt.rows() || pred.cols() != gt.cols())
    throw InvalidInput("l1OffsetError: field 'pred': is " + std::to_string(pred.rows()) + "x" +
                       std::to_string(pred.cols()) + ", gt is " + std::to_string(gt.rows()) +
                       "x" + std::to_string(gt.cols()));
  if (pred.cols() == 0 || pred.cols() % 3 != 0)
    throw InvalidInput("l1OffsetError: field 'pred': column count " +
                       std::to_string(pred.cols()) + " is not a positive multiple of 3");
  if (!row_mask.empty() && row_mask.size() != static_cast<std::size_t>(pred.rows()))
    throw InvalidInput("l1OffsetError: field 'row_mask': has " + std::to_string(row_mask.size()) +
                       " entries, pred has " + std::to_string(pred.rows()) + " rows");
  double sum = 0.0;
  Eigen::Index kept = 0;
  for (Eigen::Index r = 0; r < pred.rows(); ++r) {
    if (!row_mask.empty() && row_mask[static_cast<std::size_t>(r)] == 0) continue;
    sum += (pred.row(r) - gt.row(r)).cwiseAbs().cast<double>().sum();
    ++kept;
  }
  if (kept == 0) return 0.0;
  const double keypoints = static_cast<double>(pred.cols() / 3);
  return sum / (static_cast<double>(kept) * keypoints);
}

double accuracyAuc(const std::vector<double>& errors, double max_threshold) {
  if (!(max_threshold > 0.0))
    throw InvalidInput("accuracyAuc: field 'max_threshold': must be > 0");
  if (errors.empty()) return 0.0;
  double sum = 0.0;
  for (const double e : errors)
    if (std::isfinite(e) && e < max_threshold) sum += 1.0 - std::max(e, 0.0) / max_threshold;
  return sum / static_cast<double>(errors.size());
}

}  // namespace pcl_gaml::eval
