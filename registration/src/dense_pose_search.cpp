#include "pcl_gaml/registration/dense_pose_search.h"

#include <algorithm>
#include <unordered_map>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Eigenvalues>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include "pcl_gaml/error.h"
#include "kabsch_rotation.h"
#include "model_point_index.h"
#include "squared_bound.h"
#include "pcl_gaml/registration/pose_symmetry.h"

namespace pcl_gaml {
namespace registration {

class DensePoseSearch::ModelIndex : public ModelPointIndex {
 public:
  using ModelPointIndex::ModelPointIndex;
};

namespace {

// Scene points mapped into object coordinates by `to_object`, row-major n x 3.
void toObject(const pcl::PointCloud<pcl::PointXYZ>& scene, const Pose& to_object, std::vector<float>& out) {
  out.resize(3 * scene.size());
  const Eigen::Matrix3f r = to_object.R.cast<float>();
  const Eigen::Vector3f t = to_object.t.cast<float>();
  for (size_t i = 0; i < scene.size(); ++i) {
    Eigen::Map<Eigen::Vector3f> row(&out[3 * i]);
    row = r * scene[i].getVector3fMap() + t;
  }
}

// The 24 rotations that map the coordinate axes onto themselves: signed permutation
// matrices with determinant +1. The identity comes first.
std::vector<Eigen::Matrix3d> cubeRotations() {
  std::vector<Eigen::Matrix3d> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms)
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
      for (int r = 0; r < 3; ++r) m(r, p[r]) = (signs >> r & 1) ? -1.0 : 1.0;
      if (m.determinant() > 0) out.push_back(m);
    }
  return out;
}

// `count` rotations spread evenly over SO(3): the super-Fibonacci spiral of Alexa (CVPR
// 2022), whose i-th unit quaternion is
// (r sin a, r cos a, R sin b, R cos b), r = sqrt(s / n), R = sqrt(1 - s / n), s = i + 1/2,
// a = 2 pi s / sqrt(2), b = 2 pi s / psi, with psi the real root of psi^4 = psi + 4.
std::vector<Eigen::Matrix3d> uniformRotations(int count) {
  constexpr double kPi = 3.14159265358979323846, kPhi = 1.41421356237309504880, kPsi = 1.53375116875520428812;
  std::vector<Eigen::Matrix3d> out;
  for (int i = 0; i < count; ++i) {
    const double s = i + 0.5, r = std::sqrt(s / count), rr = std::sqrt(1.0 - s / count);
    const double a = 2.0 * kPi * s / kPhi, b = 2.0 * kPi * s / kPsi;
    out.push_back(Eigen::Quaterniond(rr * std::cos(b), r * std::sin(a), r * std::cos(a), rr * std::sin(b))
                      .normalized()
                      .toRotationMatrix());
  }
  return out;
}

// Weighted correspondence sums, for the rigid fit of one ICP round in a single pass (the
// general fitWeightedRigid() validates its input and checks each set's scatter: 3 SVDs and
// 4 passes, which were a third of the search's time).
struct PairSums {
  double w = 0.0;
  int count = 0;
  Eigen::Vector3d s = Eigen::Vector3d::Zero(), t = Eigen::Vector3d::Zero();
  Eigen::Matrix3d st = Eigen::Matrix3d::Zero();  ///< sum of w src tgt^T
  // Element by element, the same products and sums as `s += weight * src; t += weight * tgt;
  // st += weight * src * tgt.transpose()`: written so, Eigen built the outer product in a
  // temporary on the stack with stores that the next load could not forward (about a sixth
  // of the search's time went to those stalls).
  void add(const Eigen::Vector3d& src, const Eigen::Vector3d& tgt, double weight) {
    w += weight;
    ++count;
    const double a[3] = {weight * src[0], weight * src[1], weight * src[2]};
    for (int r = 0; r < 3; ++r) {
      s[r] += a[r];
      t[r] += weight * tgt[r];
      for (int c = 0; c < 3; ++c) st(r, c) += a[r] * tgt[c];
    }
  }
  /// The weighted least-squares rotation and translation (Kabsch); false when fewer than 3
  /// correspondences or their cross-covariance is of rank < 2 (collinear or coincident).
  bool fit(Pose& pose) const {
    if (count < 3 || !(w > 0.0)) return false;
    const Eigen::Vector3d cs = s / w, ct = t / w;
    const Eigen::Matrix3d h = st - w * cs * ct.transpose();
    Eigen::Matrix3d rotation;
    if (!detail::kabschRotation(h, rotation)) return false;
    pose.R = rotation;
    pose.t = ct - pose.R * cs;
    return true;
  }
};

// At most `count` points of `cloud`, evenly strided.
pcl::PointCloud<pcl::PointXYZ> subsample(const pcl::PointCloud<pcl::PointXYZ>& cloud, int count) {
  pcl::PointCloud<pcl::PointXYZ> out;
  const size_t stride = (cloud.size() + std::max(1, count) - 1) / std::max(1, count);
  for (size_t i = 0; i < cloud.size(); i += std::max<size_t>(1, stride)) out.push_back(cloud[i]);
  return out;
}

// The nearest depth per line-of-sight bin: an open-addressing table sized for `n` bins
// (std::unordered_map allocated a node per model point and rehashed on every score).
class NearestDepthPerBin {
 public:
  explicit NearestDepthPerBin(size_t n) {
    size_t capacity = 16;
    while (capacity < 2 * n) capacity <<= 1;
    mask_ = capacity - 1;
    keys_.resize(capacity);
    depth_.assign(capacity, std::numeric_limits<double>::quiet_NaN());  // NaN: empty slot
  }
  void add(int64_t key, double z) {
    size_t i = slot(key);
    while (!std::isnan(depth_[i]) && keys_[i] != key) i = (i + 1) & mask_;
    if (std::isnan(depth_[i]) || z < depth_[i]) {
      keys_[i] = key;
      depth_[i] = z;
    }
  }
  /// The nearest depth in the bin, or NaN when nothing of the model falls in it.
  double find(int64_t key) const {
    for (size_t i = slot(key);; i = (i + 1) & mask_) {
      if (std::isnan(depth_[i])) return depth_[i];
      if (keys_[i] == key) return depth_[i];
    }
  }

 private:
  size_t slot(int64_t key) const {
    return static_cast<size_t>((static_cast<uint64_t>(key) * 0x9E3779B97F4A7C15ull) >> 32) & mask_;
  }
  size_t mask_ = 0;
  std::vector<int64_t> keys_;
  std::vector<double> depth_;
};

Eigen::Vector3d centroidOf(const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<int>& indices) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i : indices) c += cloud[i].getVector3fMap().cast<double>() / static_cast<double>(indices.size());
  return c;
}

}  // namespace

std::vector<Eigen::Vector3d> DensePoseSearch::clusterShifts(const Pose& start) const {
  std::vector<Eigen::Vector3d> shifts = {Eigen::Vector3d::Zero()};
  if (!(config_.relative_cluster_tolerance > 0.0) || scene_->size() < 10) return shifts;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
  extraction.setClusterTolerance(std::max(0.02, config_.relative_cluster_tolerance * diameter_));
  extraction.setMinClusterSize(std::max(1, static_cast<int>(config_.min_cluster_fraction * scene_->size())));
  extraction.setSearchMethod(tree);
  extraction.setInputCloud(scene_);
  std::vector<pcl::PointIndices> clusters;
  extraction.extract(clusters);
  if (clusters.empty()) return shifts;
  std::vector<Eigen::Vector3d> centroids;
  for (const pcl::PointIndices& c : clusters) centroids.push_back(centroidOf(*scene_, c.indices));
  // Two kinds of move: from the scene's centroid to each cluster's (re-centres a start that
  // small stray blobs pulled aside), and from the cluster the start sits on (centroid nearest
  // its object centre) to each other (a start voted onto an occluder).
  Eigen::Vector3d everything = Eigen::Vector3d::Zero();
  for (const pcl::PointXYZ& q : *scene_) everything += q.getVector3fMap().cast<double>() / static_cast<double>(scene_->size());
  const Eigen::Vector3d at = start * center_;
  size_t home = 0;
  for (size_t i = 1; i < centroids.size(); ++i)
    if ((centroids[i] - at).norm() < (centroids[home] - at).norm()) home = i;
  auto add = [&](const Eigen::Vector3d& shift) {
    for (const Eigen::Vector3d& s : shifts)
      if ((s - shift).norm() <= 0.1 * diameter_) return;
    shifts.push_back(shift);
  };
  for (const Eigen::Vector3d& c : centroids) add(c - everything);
  for (const Eigen::Vector3d& c : centroids) add(c - centroids[home]);
  return shifts;
}

void DensePoseSearch::setModelPoints(const std::vector<Eigen::Vector3f>& points) {
  if (points.size() < 3) throw InvalidInput("DensePoseSearch: field 'model points': fewer than 3");
  // The same points again (a copy of a prepared search, given its object's points each
  // frame): keep the index, whose voxel grid is worth building once per object.
  if (model_ && model_->size() == points.size() &&
      std::equal(points.begin(), points.end(), model_->begin(),
                 [](const Eigen::Vector3f& p, const pcl::PointXYZ& q) { return p == q.getVector3fMap(); })) {
    center_ = model_centroid_;
    return;
  }
  model_.reset(new Cloud);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) throw InvalidInput("DensePoseSearch: field 'model points': NaN point");
    model_->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    mean += p.cast<double>() / static_cast<double>(points.size());
  }
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3f& p : points) {
    const Eigen::Vector3d d = p.cast<double>() - mean;
    cov += d * d.transpose();
  }
  axes_ = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors();
  if (axes_.determinant() < 0) axes_.col(0) = -axes_.col(0);
  center_ = model_centroid_ = mean;
  std::vector<float> xyz;
  for (const Eigen::Vector3f& p : points) xyz.insert(xyz.end(), p.data(), p.data() + 3);
  model_index_ = std::make_shared<const ModelIndex>(std::move(xyz));
}

void DensePoseSearch::setScene(Cloud::ConstPtr scene) {
  if (!scene || scene->empty()) throw InvalidInput("DensePoseSearch: field 'scene': empty cloud");
  scene_ = scene;
}

std::vector<int> DensePoseSearch::pointsNear(const Pose& pose, const std::vector<Eigen::Vector3f>& points,
                                             double max_distance) const {
  if (!model_) throw InvalidInput("DensePoseSearch: field 'model points': not set");
  const Pose to_object = pose.inverse();
  const Eigen::Matrix3f r = to_object.R.cast<float>();
  const Eigen::Vector3f t = to_object.t.cast<float>();
  std::vector<float> queries(3 * points.size()), d2;
  for (size_t i = 0; i < points.size(); ++i) {
    Eigen::Map<Eigen::Vector3f> q(&queries[3 * i]);
    q = r * points[i] + t;
  }
  std::vector<int> nn, out;
  const float limit = static_cast<float>(max_distance);
  if (config_.fast_correspondences)
    model_index_->nearestFast(queries, nn, d2, limit);
  else
    model_index_->nearest(queries, nn, d2);
  for (size_t i = 0; i < points.size(); ++i)
    if (d2[i] <= limit * limit) out.push_back(static_cast<int>(i));
  return out;
}

std::vector<Pose> DensePoseSearch::starts(const Pose& start) const { return starts(start, true); }

std::vector<Pose> DensePoseSearch::starts(const Pose& start, bool with_uniform, int* merged) const {
  std::vector<Eigen::Matrix3d> turns;
  if (config_.hypotheses == RotationHypotheses::kNone) {
    turns.push_back(Eigen::Matrix3d::Identity());
  } else if (config_.hypotheses == RotationHypotheses::kFlips) {
    turns.push_back(Eigen::Matrix3d::Identity());
    for (int a = 0; a < 3; ++a) turns.push_back(2.0 * Eigen::Vector3d::Unit(a) * Eigen::Vector3d::Unit(a).transpose() -
                                                Eigen::Matrix3d::Identity());
  } else {
    turns = cubeRotations();
  }
  if (with_uniform && config_.hypotheses != RotationHypotheses::kNone && config_.uniform_rotations > 0) {
    const std::vector<Eigen::Matrix3d> more = uniformRotations(config_.uniform_rotations);
    turns.insert(turns.end(), more.begin(), more.end());
  }
  std::vector<Pose> out;
  const Eigen::Matrix3d axes = symmetryAlignedAxes(axes_, symmetries_);  // axes_ without symmetries
  for (const Eigen::Matrix3d& turn : turns) {
    // Turn about the object centre, in the principal frame: x -> c + Q (x - c).
    const Eigen::Matrix3d q = axes * turn * axes.transpose();
    out.push_back({start.R * q, start.R * (center_ - q * center_) + start.t});
  }
  const std::vector<size_t> keep = distinctUpToSymmetry(out, symmetries_, center_, config_.symmetry_merge_angle_deg,
                                                        config_.relative_symmetry_merge_distance * diameter_);
  if (merged) *merged = static_cast<int>(out.size() - keep.size());
  std::vector<Pose> distinct;
  for (size_t i : keep) distinct.push_back(out[i]);
  return distinct;
}

Pose DensePoseSearch::icp(const Pose& start, const Cloud& scene, int iterations, double abandon_below,
                          bool* abandoned) const {
  if (abandoned) *abandoned = false;
  IcpRun run;
  run.pose = start;
  // A start that explains far less of the scene than the best so far, this far into its
  // rounds, will not catch up: most turned starts are hopeless, and this stops them.
  if (abandoned && abandon_below >= 0.0) {
    icpRounds(run, scene, iterations, true);
    if (abandonedAtCheck(run, abandon_below, scene.size())) {
      *abandoned = true;
      return run.pose;
    }
  }
  icpRounds(run, scene, iterations, false);
  return run.pose;
}

void DensePoseSearch::icpRounds(IcpRun& run, const Cloud& scene, int iterations, bool stop_at_check) const {
  if (run.finished) return;
  const double inlier_distance = config_.relative_inlier_distance * diameter_;
  const int check_round = config_.abandon_check_round;
  const int n = std::max(1, iterations);
  const double huber = config_.relative_huber * diameter_;
  // Scene points farther from the model than the widest gate and the inlier distance are
  // neither a correspondence nor an inlier: how far they are does not matter.
  const float beyond = static_cast<float>(
      diameter_ * std::max({config_.relative_initial_gate, config_.relative_final_gate, config_.relative_inlier_distance}));
  // The distances' bounds, squared (squaredBound: the same decisions as on the distances).
  const float inlier_d2 = detail::squaredBound(inlier_distance), huber_d2 = detail::squaredBound(huber);
  std::vector<float> queries, d2, nearest_xyz;
  std::vector<int> nn;
  // The early rounds' subsample, as subsample() strides it.
  const int early_count = config_.early_scene_points > 0 ? std::max(3, config_.early_scene_points) : 0;
  const bool early_subsample = early_count > 0 && scene.size() > static_cast<size_t>(early_count);
  Cloud early;
  if (early_subsample && run.next_round < check_round) early = subsample(scene, early_count);
  // The gate shrinks over all the rounds: shrinking it over the first 2/3 and stopping once
  // converged lost the turned start of the unit test.
  for (int it = run.next_round; it < n; ++it) {
    const double f = n == 1 ? 1.0 : static_cast<double>(it) / (n - 1);
    const double gate = diameter_ * config_.relative_initial_gate *
                        std::pow(config_.relative_final_gate / config_.relative_initial_gate, f);
    const Cloud& points = early_subsample && it < check_round ? early : scene;
    toObject(points, run.pose.inverse(), queries);
    const bool fast = config_.fast_correspondences;
    if (fast)
      model_index_->nearestFast(queries, nn, d2, beyond, &nearest_xyz);
    else
      model_index_->nearest(queries, nn, d2, static_cast<float>(config_.icp_search_eps));
    PairSums sums;
    int inliers = 0;
    const float gate_d2 = detail::squaredBound(gate);
    for (size_t j = 0; j < points.size(); ++j) {
      // d = std::sqrt(d2[j]) against the inlier distance, the gate and the Huber width, each
      // as its squared bound (a NaN, as before: no inlier, and not beyond the gate).
      const float e = d2[j];
      inliers += e <= inlier_d2;
      if (e > gate_d2) continue;
      // The same values as (*model_)[nn[j]].
      const float* m = fast ? &nearest_xyz[3 * j] : model_index_->point(nn[j]);
      sums.add(Eigen::Vector3d(m[0], m[1], m[2]), points[j].getVector3fMap().cast<double>(),
               e <= huber_d2 ? 1.0 : huber / static_cast<double>(std::sqrt(e)));
    }
    if (stop_at_check && it == check_round) {
      // Resumed, this round's correspondences are found again (the same ones) and fitted.
      run.next_round = it;
      run.check_inliers = inliers;
      return;
    }
    run.next_round = it + 1;
    if (!sums.fit(run.pose)) break;  // too few or collinear correspondences: keep the last pose
  }
  run.finished = true;
}

Eigen::Vector3f DensePoseSearch::chromaticity(float r, float g, float b) {
  const float sum = r + g + b;
  if (!(sum >= 0.1f)) return Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  return Eigen::Vector3f(r, g, b) / sum;
}

double DensePoseSearch::seeThrough(const Pose& pose) const {
  const double tolerance = config_.relative_free_space_tolerance * diameter_;
  int on_depth = 0, through = 0;
  for (const pcl::PointXYZ& m : *model_) {
    const Eigen::Vector3d x = pose * m.getVector3fMap().cast<double>();
    if (!(x.z() > 1e-6)) continue;
    const long u = std::lround(camera_.fx() * x.x() / x.z() + camera_.cx());
    const long v = std::lround(camera_.fy() * x.y() / x.z() + camera_.cy());
    if (u < 0 || v < 0 || u >= camera_.width || v >= camera_.height) continue;
    const float d = depth_[static_cast<size_t>(v) * camera_.width + u];
    if (!(d > 0.f)) continue;  // no depth (or NaN): no evidence
    ++on_depth;
    through += d > x.z() + tolerance;
  }
  return on_depth == 0 ? 0.0 : static_cast<double>(through) / on_depth;
}

int DensePoseSearch::facingPoints(const Pose& pose, std::vector<int>& confirmed) const {
  if (depth_.empty() || !model_ || model_->empty() || !(diameter_ > 0)) return -1;
  const double tolerance = config_.relative_free_space_tolerance * diameter_;
  const Eigen::Vector3d centre = pose * center_;
  if (!(centre.z() > 1e-6)) return -1;
  const double cell = std::max(1.0, 0.5 * (camera_.fx() + camera_.fy()) * 0.05 * diameter_ / centre.z());
  struct Projected {
    double z;
    long u, v;
    int64_t key;
  };
  std::vector<Projected> points;
  std::unordered_map<int64_t, double> nearest;  // per grid cell: the nearest posed model depth
  for (const pcl::PointXYZ& m : *model_) {
    const Eigen::Vector3d x = pose * m.getVector3fMap().cast<double>();
    if (!(x.z() > 1e-6)) continue;
    const double fu = camera_.fx() * x.x() / x.z() + camera_.cx(), fv = camera_.fy() * x.y() / x.z() + camera_.cy();
    const long u = std::lround(fu), v = std::lround(fv);
    if (u < 0 || v < 0 || u >= camera_.width || v >= camera_.height) continue;
    // Shifted unsigned: a pixel just left of column 0.5 has cell -1, and a negative value
    // shifted left is undefined.
    const auto iu = static_cast<int64_t>(std::floor(fu / cell)), iv = static_cast<int64_t>(std::floor(fv / cell));
    const int64_t key = static_cast<int64_t>((static_cast<uint64_t>(iu) << 32) ^ (static_cast<uint64_t>(iv) & 0xffffffffu));
    points.push_back({x.z(), u, v, key});
    auto it = nearest.find(key);
    if (it == nearest.end()) nearest.emplace(key, x.z());
    else it->second = std::min(it->second, x.z());
  }
  int facing = 0;
  for (const Projected& p : points) {
    if (p.z > nearest[p.key] + tolerance) continue;  // behind the model's own front
    const size_t pixel = static_cast<size_t>(p.v) * camera_.width + p.u;
    const float d = depth_[pixel];
    if (!(d > 0.f)) continue;
    ++facing;
    if (std::abs(d - p.z) <= tolerance) confirmed.push_back(static_cast<int>(pixel));
  }
  return facing;
}

double DensePoseSearch::visibleSupport(const Pose& pose) const {
  std::vector<int> confirmed;
  const int facing = facingPoints(pose, confirmed);
  return facing <= 0 ? -1.0 : static_cast<double>(confirmed.size()) / facing;
}

std::vector<int> DensePoseSearch::confirmedPixels(const Pose& pose) const {
  std::vector<int> confirmed;
  facingPoints(pose, confirmed);
  std::sort(confirmed.begin(), confirmed.end());
  confirmed.erase(std::unique(confirmed.begin(), confirmed.end()), confirmed.end());
  return confirmed;
}

DensePoseScore DensePoseSearch::score(const Pose& pose, const Cloud& scene, bool full, bool see_through,
                                      double need_above, bool* below) const {
  if (below) *below = false;
  DensePoseScore terms;
  const double max_d = config_.relative_inlier_distance * diameter_;
  const float max_d2 = static_cast<float>(max_d * max_d);
  const Pose to_object = pose.inverse();
  double mean_depth = 0.0;
  for (const pcl::PointXYZ& s : scene) mean_depth += s.z / static_cast<double>(scene.size());
  // Nearest posed model depth per line-of-sight bin (angular bins: x/z, y/z).
  const double bin = std::max(1e-6, config_.relative_ray_bin * diameter_ / std::max(mean_depth, 1e-3));
  auto key = [bin](double x, double y, double z) {
    const int64_t ix = static_cast<int64_t>(std::floor(x / z / bin)), iy = static_cast<int64_t>(std::floor(y / z / bin));
    // Shifted unsigned: a negative ix (left of the optical axis) shifted left is undefined.
    return static_cast<int64_t>((static_cast<uint64_t>(ix) << 32) ^ (static_cast<uint64_t>(iy) & 0xffffffffu));
  };
  std::vector<float> queries, d2;
  std::vector<int> nn;
  toObject(scene, to_object, queries);
  if (config_.fast_correspondences)
    model_index_->nearestFast(queries, nn, d2, static_cast<float>(max_d));
  else
    model_index_->nearest(queries, nn, d2);
  const bool colours = full && hasColours();
  const float colour_tolerance = static_cast<float>(config_.colour_tolerance);
  int inliers = 0, violations = 0, mismatches = 0;
  for (size_t j = 0; j < scene.size(); ++j) {
    if (d2[j] <= max_d2) {
      ++inliers;
      // NaN (unseen model point, dark pixel) compares false: no evidence either way.
      if (colours && (scene_chroma_[j] - model_chroma_[nn[j]]).lpNorm<1>() > colour_tolerance) ++mismatches;
    }
  }
  terms.inlier_ratio = static_cast<double>(inliers) / static_cast<double>(scene.size());
  terms.colour_mismatch_ratio = static_cast<double>(mismatches) / static_cast<double>(scene.size());
  if (full) terms.keypoint_error = keypointError(pose);
  // The violations and the see-through points only lower the value: without them it is an
  // upper bound, and when that cannot beat `need_above` the model's projection (most of a
  // score's cost) is not needed.
  if (below && terms.value(config_) <= need_above) {
    *below = true;
    return terms;
  }
  NearestDepthPerBin front(model_->size());
  for (const pcl::PointXYZ& m : *model_) {
    const Eigen::Vector3d x = pose * m.getVector3fMap().cast<double>();
    if (!(x.z() > 1e-6)) continue;
    front.add(key(x.x(), x.y(), x.z()), x.z());
  }
  const double tolerance = config_.relative_free_space_tolerance * diameter_;
  for (const pcl::PointXYZ& s : scene) {
    const Eigen::Vector3d sc = s.getVector3fMap().cast<double>();
    if (!(sc.z() > 1e-6)) continue;
    // (NaN, an empty bin, compares false.)
    if (front.find(key(sc.x(), sc.y(), sc.z())) < sc.z() - tolerance) ++violations;
  }
  terms.violation_ratio = static_cast<double>(violations) / static_cast<double>(scene.size());
  if (full && see_through && !depth_.empty()) terms.see_through_ratio = seeThrough(pose);
  return terms;
}

void DensePoseSearch::searchPosition(const std::vector<Pose>& turned, const Eigen::Vector3d& shift, size_t first,
                                     const Cloud& fine, const Cloud& coarse, double stop_at,
                                     DensePoseSearchResult& best) const {
  std::vector<Pose> poses;
  for (const Pose& p : turned) poses.push_back({p.R, p.t + shift});
  // Which starts get the full refinement: all, or (coarse pass) the first and the best
  // `refined_starts` of the others after a short ICP on a scene subsample.
  std::vector<size_t> refine = {0};
  if (config_.refined_starts + 1 >= static_cast<int>(poses.size())) {
    for (size_t j = 1; j < poses.size(); ++j) refine.push_back(j);
  } else {
    std::vector<std::pair<double, size_t>> ranked;
    for (size_t j = 1; j < poses.size(); ++j) {
      ranked.emplace_back(score(icp(poses[j], coarse, config_.coarse_iterations), coarse, false, false).value(config_), j);
    }
    std::sort(ranked.begin(), ranked.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
    for (size_t r = 0; r < ranked.size() && static_cast<int>(r) < config_.refined_starts; ++r)
      refine.push_back(ranked[r].second);
    std::sort(refine.begin(), refine.end());
  }
  best.starts += static_cast<int>(poses.size());
  if (config_.threads > 1 && refine.size() >= 8) {  // fewer: not worth starting threads
    refineInParallel(poses, refine, first, fine, stop_at, best);
    return;
  }
  for (size_t j : refine) {
    if (best.score >= stop_at) return;
    const size_t i = first + j;
    bool abandoned = false;
    const Pose refined = icp(poses[j], fine, config_.iterations, abandonBelow(i, best), &abandoned);
    if (abandoned) {
      ++best.abandoned;
      continue;
    }
    consider(refined, i, best);
  }
}

void DensePoseSearch::consider(const Pose& refined, size_t i, DensePoseSearchResult& best) const {
  // The see-through term only lowers the score, so it is only worth computing for a start
  // that wins without it (most of the cost of a score on a 240 x 240 frame).
  auto wins = [&](double value) {
    return i == 0 || (value > best.score && value > best.start_score + config_.switch_margin);
  };
  bool below = false;
  DensePoseScore terms = score(refined, *scene_, true, false,
                               i == 0 ? -std::numeric_limits<double>::infinity()
                                      : std::max(best.score, best.start_score + config_.switch_margin),
                               &below);
  if (below || !wins(terms.value(config_))) return;
  if (!depth_.empty()) terms.see_through_ratio = seeThrough(refined);
  const double value = terms.value(config_);
  if (wins(value)) {
    best.pose = refined;
    best.score = value;
    best.terms = terms;
    best.chosen = static_cast<int>(i);
    if (i == 0) best.start_score = value;
  }
}

DensePoseSearchResult DensePoseSearch::search(const Pose& start) const {
  if (!model_) throw InvalidInput("DensePoseSearch: field 'model points': not set");
  if (!scene_) throw InvalidInput("DensePoseSearch: field 'scene': not set");
  if (!(diameter_ > 0.0) || !std::isfinite(diameter_))
    throw InvalidInput("DensePoseSearch: field 'diameter': must be > 0");
  if (!start.R.allFinite() || !start.t.allFinite()) throw InvalidInput("DensePoseSearch: field 'start': NaN pose");
  if (!model_chroma_.empty() && model_chroma_.size() != model_->size())
    throw InvalidInput("DensePoseSearch: field 'model colours': " + std::to_string(model_chroma_.size()) +
                       " for " + std::to_string(model_->size()) + " model points");
  if (!depth_.empty() && (camera_.width <= 0 || camera_.height <= 0 ||
                          depth_.size() != static_cast<size_t>(camera_.width) * camera_.height))
    throw InvalidInput("DensePoseSearch: field 'depth image': " + std::to_string(depth_.size()) + " values for a " +
                       std::to_string(camera_.width) + " x " + std::to_string(camera_.height) + " camera");
  if (!scene_chroma_.empty() && scene_chroma_.size() != scene_->size())
    throw InvalidInput("DensePoseSearch: field 'scene colours': " + std::to_string(scene_chroma_.size()) +
                       " for " + std::to_string(scene_->size()) + " scene points");
  DensePoseSearchResult best;
  const std::vector<Pose> turned = starts(start, true, &best.merged);
  const Cloud fine = subsample(*scene_, config_.max_scene_points);
  const Cloud coarse = subsample(*scene_, config_.coarse_scene_points);
  // The start's own position first; start index 0 is the given pose.
  searchPosition(turned, Eigen::Vector3d::Zero(), 0, fine, coarse, config_.accept_score, best);
  // The other positions are only worth their cost while the best explains too little of the
  // scene. They fit the whole scene too: fitting each to its own cluster was tried, but a
  // cluster can be part of the object, and the fit to it then scores below the truth.
  if (best.score < config_.cluster_search_below) {
    const std::vector<Eigen::Vector3d> shifts = clusterShifts(start);
    best.clusters = static_cast<int>(shifts.size());
    const std::vector<Pose> at_clusters = config_.uniform_rotations_at_clusters ? turned : starts(start, false);
    for (size_t p = 1; p < shifts.size(); ++p)
      searchPosition(at_clusters, shifts[p], p * turned.size(), fine, coarse, config_.cluster_search_below, best);
  }
  describeSymmetry(start, best);
  return best;
}

DensePoseSearchResult DensePoseSearch::searchAlongLineOfSight(const DensePoseSearchResult& result,
                                                              const std::vector<double>& relative_shifts) const {
  DensePoseSearch single = *this;
  single.config_.hypotheses = RotationHypotheses::kNone;
  single.config_.relative_cluster_tolerance = 0.0;
  const Eigen::Vector3d ray = (result.pose * center_).normalized();
  DensePoseSearchResult best = result;
  for (double f : relative_shifts) {
    DensePoseSearchResult alt = single.search({result.pose.R, result.pose.t + f * diameter_ * ray});
    if (alt.score > best.score + config_.switch_margin) {
      alt.starts += best.starts;
      best = alt;
    }
  }
  return best;
}

}  // namespace registration
}  // namespace pcl_gaml
