#include "pcl_gaml/symmetry.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include <Eigen/Eigenvalues>

#include "pcl_gaml/error.h"
#include "pcl_gaml/keypoints.h"

namespace pcl_gaml {

namespace {

constexpr double kPi = 3.14159265358979323846;

double rotationAngle(const Eigen::Matrix3d& r) {
  return std::acos(std::clamp((r.trace() - 1.0) / 2.0, -1.0, 1.0));
}

/// x -> c + R (x - c): the rotation `r` about the point `c`.
Eigen::Isometry3d aboutPoint(const Eigen::Matrix3d& r, const Eigen::Vector3d& c) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = c - r * c;
  return t;
}

Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c) {
  // Voronoi regions of the triangle's vertices, edges and face, in that order.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

/// Distances to a triangle mesh up to `cap`, from a uniform grid of cells `cap` wide that
/// lists the triangles passing through each cell (so the 27 cells around a point hold every
/// triangle within `cap` of it).
class SurfaceDistance {
 public:
  SurfaceDistance(const TriangleMesh& mesh, double cap) : cap_(cap) {
    for (const auto& f : mesh.faces) {
      const Eigen::Vector3d a = mesh.vertices[f[0]].cast<double>(), b = mesh.vertices[f[1]].cast<double>(),
                            c = mesh.vertices[f[2]].cast<double>();
      if ((b - a).cross(c - a).norm() > 0.0) tris_.push_back({a, b, c});
    }
    Eigen::AlignedBox3d box;
    for (const auto& t : tris_)
      for (const auto& v : t) box.extend(v);
    origin_ = box.min().array() - cap_;
    for (int k = 0; k < 3; ++k) dims_[k] = static_cast<int>(std::floor((box.max()[k] + cap_ - origin_[k]) / cap_)) + 1;
    const size_t cells = static_cast<size_t>(dims_[0]) * dims_[1] * dims_[2];
    std::vector<std::vector<int>> lists(cells);
    const double half_diagonal = 0.5 * std::sqrt(3.0) * cap_;
    for (size_t i = 0; i < tris_.size(); ++i) {
      Eigen::AlignedBox3d tb;
      for (const auto& v : tris_[i]) tb.extend(v);
      const Eigen::Array3i lo = cellOf(tb.min()), hi = cellOf(tb.max());
      for (int x = lo[0]; x <= hi[0]; ++x)
        for (int y = lo[1]; y <= hi[1]; ++y)
          for (int z = lo[2]; z <= hi[2]; ++z) {
            // A cell meets the triangle only if its centre is within half a diagonal of it.
            const Eigen::Vector3d centre = origin_ + ((Eigen::Array3d(x, y, z) + 0.5) * cap_).matrix();
            const auto& t = tris_[i];
            if ((closestOnTriangle(centre, t[0], t[1], t[2]) - centre).norm() <= half_diagonal)
              lists[index(x, y, z)].push_back(static_cast<int>(i));
          }
    }
    offsets_.assign(cells + 1, 0);
    for (size_t i = 0; i < cells; ++i) offsets_[i + 1] = offsets_[i] + static_cast<int>(lists[i].size());
    entries_.reserve(offsets_.back());
    for (const auto& l : lists) entries_.insert(entries_.end(), l.begin(), l.end());
  }

  bool empty() const { return tris_.empty(); }

  /// Distance from p to the surface, or `cap` when it is farther.
  double distance(const Eigen::Vector3d& p) const {
    const Eigen::Array3i home = cellOf(p);
    double best2 = cap_ * cap_;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const Eigen::Array3i cell = home + Eigen::Array3i(dx, dy, dz);
          if ((cell < 0).any() || (cell >= dims_).any()) continue;
          // Skip a cell that cannot hold anything nearer than the best so far.
          const Eigen::Array3d lo = origin_.array() + cell.cast<double>() * cap_;
          const Eigen::Array3d gap = (lo - p.array()).max(p.array() - (lo + cap_)).max(0.0);
          if (gap.matrix().squaredNorm() >= best2) continue;
          const size_t c = index(cell[0], cell[1], cell[2]);
          for (int e = offsets_[c]; e < offsets_[c + 1]; ++e) {
            const auto& t = tris_[entries_[e]];
            best2 = std::min(best2, (closestOnTriangle(p, t[0], t[1], t[2]) - p).squaredNorm());
          }
        }
    return std::sqrt(best2);
  }

 private:
  Eigen::Array3i cellOf(const Eigen::Vector3d& p) const {
    const Eigen::Array3d f = ((p - origin_).array() / cap_).floor();
    // Far outside the grid: any cell two steps out is as good (nothing within reach).
    return f.max(-2.0).min(dims_.cast<double>() + 1.0).cast<int>();
  }
  size_t index(int x, int y, int z) const {
    return (static_cast<size_t>(z) * dims_[1] + static_cast<size_t>(y)) * dims_[0] + static_cast<size_t>(x);
  }

  double cap_;
  std::vector<std::array<Eigen::Vector3d, 3>> tris_;
  Eigen::Vector3d origin_;
  Eigen::Array3i dims_;
  std::vector<int> offsets_, entries_;
};

/// The shared state of one detection: samples, distance grid, thresholds.
class Tester {
 public:
  Tester(const TriangleMesh& mesh, double diameter, const SymmetryDetectionConfig& config)
      : config_(config),
        grid_(mesh, 2.0 * config.percentile_tolerance * diameter),
        mean_limit_(config.tolerance * diameter),
        far_limit_(config.percentile_tolerance * diameter) {
    for (const Eigen::Vector3f& s : sampleSurface(mesh, config.samples, config.seed)) samples_.push_back(s.cast<double>());
    max_far_ = static_cast<int>(std::floor((1.0 - config.percentile) * samples_.size()));
  }

  const std::vector<Eigen::Vector3d>& samples() const { return samples_; }

  /// True when `t` maps the samples onto the surface (mean and quantile within limits).
  /// Stops as soon as either limit cannot be met any more.
  bool accepts(const Eigen::Isometry3d& t) const {
    ++tests_;
    const double sum_limit = mean_limit_ * samples_.size();
    double sum = 0.0;
    int far = 0;
    for (const Eigen::Vector3d& s : samples_) {
      const double d = grid_.distance(t * s);
      sum += d;
      far += d > far_limit_;
      if (far > max_far_ || sum > sum_limit) return false;
    }
    return true;
  }

  SymmetryFit fit(const Eigen::Isometry3d& t) const {
    std::vector<double> d;
    d.reserve(samples_.size());
    for (const Eigen::Vector3d& s : samples_) d.push_back(grid_.distance(t * s));
    SymmetryFit f;
    f.mean = std::accumulate(d.begin(), d.end(), 0.0) / static_cast<double>(d.size());
    const size_t q = std::min(d.size() - 1, static_cast<size_t>(std::ceil(config_.percentile * d.size())) - 1);
    std::nth_element(d.begin(), d.begin() + static_cast<long>(q), d.end());
    f.quantile = d[q];
    return f;
  }

  int tests() const { return tests_; }

 private:
  const SymmetryDetectionConfig& config_;
  SurfaceDistance grid_;
  std::vector<Eigen::Vector3d> samples_;
  double mean_limit_, far_limit_;
  int max_far_ = 0;
  mutable int tests_ = 0;
};

void checkInputs(const TriangleMesh& mesh, double diameter, const SymmetryDetectionConfig& c) {
  const std::string who = "detectSymmetries: ";
  if (mesh.faces.empty()) throw InvalidInput(who + "field 'mesh': no faces");
  mesh.validate("detectSymmetries: mesh");
  if (!(diameter > 0.0) || !std::isfinite(diameter)) throw InvalidInput(who + "field 'diameter': must be > 0");
  if (c.samples < 10) throw InvalidInput(who + "field 'samples': must be at least 10");
  if (!(c.tolerance > 0.0) || !(c.percentile_tolerance > 0.0))
    throw InvalidInput(who + "field 'tolerance': tolerances must be > 0");
  if (!(c.percentile > 0.0 && c.percentile <= 1.0)) throw InvalidInput(who + "field 'percentile': must be in (0, 1]");
  if (c.max_order < 2) throw InvalidInput(who + "field 'max_order': must be at least 2");
  if (c.continuous_angles < 1 || c.continuous_angles > 8)
    throw InvalidInput(who + "field 'continuous_angles': must be 1 to 8");
  if (!(c.duplicate_angle_deg > 0.0)) throw InvalidInput(who + "field 'duplicate_angle_deg': must be > 0");
}

/// Area-weighted centroid and covariance of the surface (exact, per triangle).
void surfaceMoments(const TriangleMesh& mesh, Eigen::Vector3d& centroid, Eigen::Matrix3d& covariance) {
  double area = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d a = mesh.vertices[f[0]].cast<double>(), b = mesh.vertices[f[1]].cast<double>(),
                          c = mesh.vertices[f[2]].cast<double>();
    const double w = 0.5 * (b - a).cross(c - a).norm();
    const Eigen::Vector3d s = a + b + c;
    area += w;
    first += w * s / 3.0;
    // The mean of x x^T over a triangle: (a a^T + b b^T + c c^T + s s^T) / 12.
    second += w / 12.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (!(area > 0.0)) throw InvalidInput("detectSymmetries: field 'mesh': zero surface area");
  centroid = first / area;
  covariance = second / area - centroid * centroid.transpose();
}

/// Adds `a` (normalised, sign-free) unless parallel to one already there.
void addAxis(std::vector<Eigen::Vector3d>& axes, const Eigen::Vector3d& a) {
  const double n = a.norm();
  if (!(n > 1e-9)) return;
  const Eigen::Vector3d u = a / n;
  for (const Eigen::Vector3d& b : axes)
    if (std::abs(u.dot(b)) > std::cos(kPi / 180.0)) return;
  axes.push_back(u);
}

/// The directions of the largest flat parts: face normals (sign-free) clustered within 5
/// degrees, those with at least 5% of the area, largest first, at most 6.
std::vector<Eigen::Vector3d> dominantNormals(const TriangleMesh& mesh) {
  struct Cluster {
    Eigen::Vector3d n;
    double area;
  };
  std::vector<Cluster> clusters;
  double total = 0.0;
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d a = mesh.vertices[f[0]].cast<double>();
    const Eigen::Vector3d cr = (mesh.vertices[f[1]].cast<double>() - a).cross(mesh.vertices[f[2]].cast<double>() - a);
    const double area = 0.5 * cr.norm();
    if (!(area > 0.0)) continue;
    total += area;
    const Eigen::Vector3d n = cr.normalized();
    bool merged = false;
    for (Cluster& c : clusters)
      if (std::abs(c.n.dot(n)) > std::cos(5.0 * kPi / 180.0)) {
        c.area += area;
        merged = true;
        break;
      }
    if (!merged && clusters.size() < 256) clusters.push_back({n, area});
  }
  std::sort(clusters.begin(), clusters.end(), [](const Cluster& x, const Cluster& y) { return x.area > y.area; });
  std::vector<Eigen::Vector3d> out;
  for (const Cluster& c : clusters)
    if (c.area >= 0.05 * total && out.size() < 6) out.push_back(c.n);
  return out;
}

/// A unit vector perpendicular to `a`, from `r` projected (nullopt-like: zero when parallel).
Eigen::Vector3d perpendicular(const Eigen::Vector3d& a, const Eigen::Vector3d& r) {
  const Eigen::Vector3d p = r - r.dot(a) * a;
  return p.norm() > 1e-3 * r.norm() ? Eigen::Vector3d(p.normalized()) : Eigen::Vector3d::Zero();
}

/// Symmetries found so far, with the duplicate and "is it a continuous turn" checks.
class Found {
 public:
  Found(const Eigen::Vector3d& centre, double duplicate_angle) : centre_(centre), dup_(duplicate_angle) {}

  std::vector<ContinuousSymmetry> continuous;
  std::vector<Eigen::Isometry3d> discrete;

  bool hasContinuousAbout(const Eigen::Vector3d& axis) const {
    for (const auto& c : continuous)
      if (std::abs(c.axis.dot(axis)) > std::cos(dup_)) return true;
    return false;
  }
  /// True when `r` (a rotation about the centre) is the identity, a turn about a continuous
  /// axis, or equal to a discrete one up to such a turn.
  bool known(const Eigen::Matrix3d& r) const {
    if (absorbed(r)) return true;
    for (const auto& d : discrete)
      if (absorbed(d.linear().transpose() * r)) return true;
    return false;
  }
  void addDiscrete(const Eigen::Matrix3d& r) { discrete.push_back(aboutPoint(r, centre_)); }

 private:
  bool absorbed(const Eigen::Matrix3d& r) const {
    const double angle = rotationAngle(r);
    if (angle < dup_) return true;
    const Eigen::AngleAxisd aa(r);
    for (const auto& c : continuous)
      if (std::abs(aa.axis().dot(c.axis)) > std::cos(dup_)) return true;
    return false;
  }
  Eigen::Vector3d centre_;
  double dup_;
};

}  // namespace

Eigen::Isometry3d ContinuousSymmetry::transform(double angle) const {
  return aboutPoint(Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(), offset);
}

std::vector<Eigen::Isometry3d> ObjectSymmetry::expand(int continuous_steps, bool with_identity) const {
  std::vector<Eigen::Isometry3d> base = {Eigen::Isometry3d::Identity()};
  base.insert(base.end(), discrete.begin(), discrete.end());
  std::vector<Eigen::Isometry3d> out = base;
  if (!continuous.empty()) {
    if (continuous_steps < 1) throw InvalidInput("ObjectSymmetry::expand: field 'continuous_steps': must be >= 1");
    for (size_t a = 0; a < std::min<size_t>(2, continuous.size()); ++a) {
      std::vector<Eigen::Isometry3d> next;
      for (int k = 0; k < continuous_steps; ++k) {
        const Eigen::Isometry3d turn = continuous[a].transform(2.0 * kPi * k / continuous_steps);
        for (const Eigen::Isometry3d& b : out) next.push_back(turn * b);
      }
      out = std::move(next);
    }
  }
  if (!with_identity) out.erase(out.begin());  // k = 0 of every axis times the identity
  return out;
}

void ObjectSymmetry::validate(const std::string& what) const {
  for (size_t i = 0; i < discrete.size(); ++i) {
    const Eigen::Matrix3d r = discrete[i].linear();
    if (!discrete[i].matrix().allFinite() || (r * r.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-4 ||
        std::abs(r.determinant() - 1.0) > 1e-4)
      throw InvalidInput(what + ": field 'symmetries_discrete/" + std::to_string(i) +
                         "': not a rigid transform (rotation with det +1)");
  }
  for (size_t i = 0; i < continuous.size(); ++i)
    if (!continuous[i].axis.allFinite() || !continuous[i].offset.allFinite() ||
        std::abs(continuous[i].axis.norm() - 1.0) > 1e-4)
      throw InvalidInput(what + ": field 'symmetries_continuous/" + std::to_string(i) +
                         "': axis must be a finite unit vector");
}

std::string ObjectSymmetry::describe() const {
  if (empty()) return "none";
  std::string s;
  char buf[96];
  for (const auto& c : continuous) {
    std::snprintf(buf, sizeof(buf), "%scontinuous about (%.3f, %.3f, %.3f)", s.empty() ? "" : " + ", c.axis.x(),
                  c.axis.y(), c.axis.z());
    s += buf;
  }
  if (!discrete.empty()) s += (s.empty() ? "" : " + ") + std::to_string(discrete.size()) + " discrete";
  return s;
}

SymmetryFit symmetryFit(const TriangleMesh& mesh, double diameter, const Eigen::Isometry3d& transform,
                        const SymmetryDetectionConfig& config) {
  checkInputs(mesh, diameter, config);
  return Tester(mesh, diameter, config).fit(transform);
}

ObjectSymmetry detectSymmetries(const TriangleMesh& mesh, double diameter, const SymmetryDetectionConfig& config) {
  checkInputs(mesh, diameter, config);
  Eigen::Vector3d centre;
  Eigen::Matrix3d covariance;
  surfaceMoments(mesh, centre, covariance);
  const Tester tester(mesh, diameter, config);
  const double dup = config.duplicate_angle_deg * kPi / 180.0;
  Found found(centre, dup);
  auto turn = [&](const Eigen::Vector3d& axis, double angle) {
    return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  };
  // A discrete symmetry turns by at least 2 pi / max_order; a smaller turn that passes (a
  // product of two half turns about axes a few degrees apart) is the tolerances' slack.
  const double min_turn = 0.75 * 2.0 * kPi / config.max_order;
  auto passes = [&](const Eigen::Matrix3d& r) {
    return rotationAngle(r) >= min_turn && tester.accepts(aboutPoint(r, centre));
  };

  // Candidate axes: principal axes, plus box axes and flat parts' normals when the principal
  // axes are not well defined (a cube's, a cylinder's in its cross-section).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);
  const Eigen::Vector3d lambda = eig.eigenvalues();
  std::vector<Eigen::Vector3d> axes;
  for (int k = 2; k >= 0; --k) addAxis(axes, eig.eigenvectors().col(k));
  const double gap = config.degenerate_eigenvalues * std::max(lambda[2], 1e-30);
  const bool degenerate = lambda[1] - lambda[0] < gap || lambda[2] - lambda[1] < gap;
  std::vector<Eigen::Vector3d> normals;
  if (degenerate) {
    normals = dominantNormals(mesh);
    for (int k = 0; k < 3; ++k) addAxis(axes, Eigen::Vector3d::Unit(k));
    for (const Eigen::Vector3d& n : normals) addAxis(axes, n);
  }
  // In-plane references for the half turns perpendicular to an axis.
  std::vector<Eigen::Vector3d> references = axes;
  // ...and the farthest vertex (a corner of a prism or box lies on such an axis).
  Eigen::Vector3d farthest = centre;
  for (const Eigen::Vector3f& v : mesh.vertices)
    if ((v.cast<double>() - centre).squaredNorm() > (farthest - centre).squaredNorm()) farthest = v.cast<double>();
  references.push_back(farthest - centre);

  // Fractions of a full turn at least 9 degrees from every k / n, n <= 8.
  const double continuous_fractions[8] = {0.225, 0.464, 0.0625, 0.775, 0.6, 0.31, 0.86, 0.105};
  for (const Eigen::Vector3d& axis : axes) {
    if (found.hasContinuousAbout(axis)) continue;
    bool continuous = true;
    for (int k = 0; k < config.continuous_angles && continuous; ++k)
      continuous = tester.accepts(aboutPoint(turn(axis, 2.0 * kPi * continuous_fractions[k]), centre));
    int order = 1;
    if (continuous) {
      found.continuous.push_back({axis, centre});
    } else {
      // The highest order all of whose turns pass: a near-symmetric shape can pass 1/8 of a
      // turn and fail 1/4 (tolerances do not make a group), and then has neither.
      for (int n = config.max_order; n >= 2 && order == 1; --n) {
        bool all = true;
        for (int k = 1; k <= n / 2 && all; ++k)  // turn -k is the mirror image of turn k
          all = passes(turn(axis, 2.0 * kPi * k / n)) && (2 * k == n || passes(turn(axis, -2.0 * kPi * k / n)));
        if (all) order = n;
      }
      for (int k = 1; k < order; ++k) {
        const Eigen::Matrix3d r = turn(axis, 2.0 * kPi * k / order);
        if (!found.known(r)) found.addDiscrete(r);
      }
    }
    if (order == 1 && !continuous) continue;
    // Half turns about perpendicular axes: with a continuous symmetry any one direction
    // stands for all; with order n they repeat every pi / n, offset by pi / (2 n) between
    // the two families (through vertices, through edges), so 2 n directions per reference.
    const int steps = continuous ? 1 : 2 * order;
    for (const Eigen::Vector3d& ref : references) {
      const Eigen::Vector3d u0 = perpendicular(axis, ref);
      if (u0.isZero()) continue;
      bool any = false;
      for (int k = 0; k < steps; ++k) {
        const Eigen::Vector3d u = turn(axis, kPi * k / steps) * u0;
        const Eigen::Matrix3d r = turn(u, kPi);
        if (found.known(r)) continue;
        if (passes(r)) {
          found.addDiscrete(r);
          any = true;
        }
      }
      if (continuous && any) break;
    }
  }

  // Close the set under products (each product checked like a candidate).
  bool grew = config.close_group;
  while (grew) {
    grew = false;
    const std::vector<Eigen::Isometry3d> current = found.discrete;
    for (size_t i = 0; i < current.size(); ++i)
      for (size_t j = 0; j < current.size(); ++j) {
        if (static_cast<int>(found.discrete.size()) + 1 >= config.max_group_size) break;
        const Eigen::Matrix3d r = current[i].linear() * current[j].linear();
        if (found.known(r) || !passes(r)) continue;
        found.addDiscrete(r);
        grew = true;
      }
  }
  ObjectSymmetry out;
  out.continuous = found.continuous;
  out.discrete = found.discrete;
  return out;
}

}  // namespace pcl_gaml
