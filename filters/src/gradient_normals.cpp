#include "gradient_normals.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <pcl/features/normal_3d.h>

namespace pcl_gaml::filters::detail {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

/// One entry of PCL's difference images: DX(r, c) = P(r, c + 1) - P(r, c - 1) and
/// DY(r, c) = P(r + 1, c) - P(r - 1, c) inside the frame's one-pixel border, zero (a finite
/// entry) on it, as initAverage3DGradientMethod fills them.
struct Differences {
  const SeedCloud& cloud;
  int width, height;

  bool inner(int x, int y) const { return x >= 1 && x <= width - 2 && y >= 1 && y <= height - 2; }
  Eigen::Vector3f dx(int x, int y) const {
    if (!inner(x, y)) return Eigen::Vector3f::Zero();
    const SeedPoint& r = cloud[static_cast<std::size_t>(y) * width + x + 1];
    const SeedPoint& l = cloud[static_cast<std::size_t>(y) * width + x - 1];
    return {r.x - l.x, r.y - l.y, r.z - l.z};
  }
  Eigen::Vector3f dy(int x, int y) const {
    if (!inner(x, y)) return Eigen::Vector3f::Zero();
    const SeedPoint& d = cloud[static_cast<std::size_t>(y + 1) * width + x];
    const SeedPoint& u = cloud[static_cast<std::size_t>(y - 1) * width + x];
    return {d.x - u.x, d.y - u.y, d.z - u.z};
  }
};

/// A rectangle's sums of one difference image, as IntegralImage2D::get*SE gives them for
/// pixels [sx, ex) x [sy, ey): the finite entries (all three components finite: PCL tests
/// the entry's sum) and their count.
struct RectSums {
  unsigned count = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
};

template <typename Entry>
RectSums rectSums(const Entry& entry, int sx, int sy, int ex, int ey) {
  RectSums out;
  for (int y = sy; y < ey; ++y)
    for (int x = sx; x < ex; ++x) {
      const Eigen::Vector3f e = entry(x, y);
      if (!std::isfinite(e.sum())) continue;
      out.sum += e.cast<double>();
      ++out.count;
    }
  return out;
}

/// rectSums of both difference images over [sx, ex) x [sy, ey) inside their zero border (no
/// fold: sumArea adds the one rectangle), in one pass: the same entries in the same order.
void interiorSums(const SeedCloud& cloud, int width, int sx, int sy, int ex, int ey, RectSums& gx, RectSums& gy) {
  for (int y = sy; y < ey; ++y) {
    const SeedPoint* row = &cloud[static_cast<std::size_t>(y) * width];
    const SeedPoint* above = row - width;
    const SeedPoint* below = row + width;
    for (int x = sx; x < ex; ++x) {
      const Eigen::Vector3f dx(row[x + 1].x - row[x - 1].x, row[x + 1].y - row[x - 1].y, row[x + 1].z - row[x - 1].z);
      const Eigen::Vector3f dy(below[x].x - above[x].x, below[x].y - above[x].y, below[x].z - above[x].z);
      if (std::isfinite(dx.sum())) {
        gx.sum += dx.cast<double>();
        ++gx.count;
      }
      if (std::isfinite(dy.sum())) {
        gy.sum += dy.cast<double>();
        ++gy.count;
      }
    }
  }
}

/// PCL's sumArea (integral_image_normal.hpp): the window [start, end) folded back into the
/// frame at its borders, as the rectangles PCL adds, in PCL's order. `handles()` keeps every
/// window within one fold of the frame.
template <typename Entry>
RectSums mirroredSums(const Entry& entry, int start_x, int start_y, int end_x, int end_y, int width, int height) {
  RectSums total;
  auto add = [&](int sx, int sy, int ex, int ey) {
    const RectSums r = rectSums(entry, sx, sy, ex, ey);
    total.count += r.count;
    total.sum += r.sum;
  };
  if (start_x < 0) {
    if (start_y < 0) {
      add(0, 0, end_x, end_y);
      add(0, 0, -start_x, -start_y);
      add(0, 0, -start_x, end_y);
      add(0, 0, end_x, -start_y);
    } else if (end_y >= height) {
      add(0, start_y, end_x, height - 1);
      add(0, start_y, -start_x, height - 1);
      add(0, height - (end_y - (height - 1)), end_x, height - 1);
      add(0, height - (end_y - (height - 1)), -start_x, height - 1);
    } else {
      add(0, start_y, end_x, end_y);
      add(0, start_y, -start_x, end_y);
    }
  } else if (start_y < 0) {
    if (end_x >= width) {
      add(start_x, 0, width - 1, end_y);
      add(start_x, 0, width - 1, -start_y);
      add(width - (end_x - (width - 1)), 0, width - 1, end_y);
      add(width - (end_x - (width - 1)), 0, width - 1, -start_y);
    } else {
      add(start_x, 0, end_x, end_y);
      add(start_x, 0, end_x, -start_y);
    }
  } else if (end_x >= width) {
    if (end_y >= height) {
      add(start_x, start_y, width - 1, height - 1);
      add(start_x, height - (end_y - (height - 1)), width - 1, height - 1);
      add(width - (end_x - (width - 1)), start_y, width - 1, height - 1);
      add(width - (end_x - (width - 1)), height - (end_y - (height - 1)), width - 1, height - 1);
    } else {
      add(start_x, start_y, width - 1, end_y);
      add(width - (end_x - (width - 1)), start_y, width - 1, end_y);
    }
  } else if (end_y >= height) {
    add(start_x, start_y, end_x, height - 1);
    add(start_x, height - (end_y - (height - 1)), end_x, height - 1);
  } else {
    add(start_x, start_y, end_x, end_y);
  }
  return total;
}

}  // namespace

bool GradientNormalsAt::handles(const RgbdToCloud::Config& config, const SeedCloud& cloud) {
  return config.normal_method == RgbdToCloud::NormalMethod::kAverage3DGradient && !config.depth_dependent_smoothing &&
         config.normal_smoothing_size == 5.0f && cloud.width >= 16 && cloud.height >= 16;
}

void GradientNormalsAt::distanceMap(const SeedCloud& cloud, float max_depth_change_factor) {
  // computeFeature's depth-change map: a pixel is a change (0) when its depth, or that of its
  // right or lower neighbour, is not finite or differs from it by more than the allowed step;
  // the comparisons cover rows 0..h-2 and columns 0..w-2 and mark both pixels compared.
  const std::size_t width = cloud.width, height = cloud.height, n = cloud.size();
  depth_.resize(n);
  for (std::size_t i = 0; i < n; ++i) depth_[i] = cloud[i].z;
  const float* z = depth_.data();
  right_.assign(n, 0);
  down_.assign(n, 0);
  for (std::size_t ri = 0; ri + 1 < height; ++ri) {
    const float* row = z + ri * width;  // the next row follows it
    unsigned char* r = right_.data() + ri * width;
    unsigned char* d = down_.data() + ri * width;
    for (std::size_t ci = 0; ci + 1 < width; ++ci) {
      const float depth = row[ci], depth_r = row[ci + 1], depth_d = row[ci + width];
      const float allowed = (max_depth_change_factor * (std::abs(depth) + 1.0f) * 2.0f);
      const bool finite = std::isfinite(depth);
      r[ci] = std::fabs(depth - depth_r) > allowed || !finite || !std::isfinite(depth_r);
      d[ci] = std::fabs(depth - depth_d) > allowed || !finite || !std::isfinite(depth_d);
    }
  }
  // PCL's chamfer distance map (steps 1 and 1.4) needs only min(distance, 5) here, the
  // smoothing it allows: the same two passes, in tenths of a pixel, capped at 50. No sum of
  // at most five steps of 1 and 1.4 lies within rounding of an integer unless it is made of
  // 1s alone (exact in float too), so the window each point gets (the integer part of the
  // capped distance, none at 2 or less) is PCL's exactly. Each pass takes the previous row's
  // three neighbours for the whole row first, then the neighbour in the row, in PCL's order;
  // PCL's border reads stay (the last column's upper-right neighbour is the row's first
  // pixel; the first column's lower-left one, the row's last).
  constexpr unsigned char kCap = 50, kStep = 10, kDiagonal = 14;
  distance_.resize(n);
  row_.resize(width);
  unsigned char* map = distance_.data();
  for (std::size_t ri = 0; ri < height; ++ri) {
    const unsigned char* r = right_.data() + ri * width;
    const unsigned char* d = down_.data() + ri * width;
    const unsigned char* up = ri > 0 ? down_.data() + (ri - 1) * width : nullptr;
    unsigned char* out = map + ri * width;
    for (std::size_t ci = 0; ci < width; ++ci) {
      const bool change = r[ci] | d[ci] | (ci > 0 ? r[ci - 1] : 0) | (up ? up[ci] : 0);
      out[ci] = change ? 0 : kCap;
    }
  }
  for (std::size_t ri = 1; ri < height; ++ri) {
    const unsigned char* previous = map + (ri - 1) * width;
    unsigned char* current = map + ri * width;
    const std::size_t last = width - 1;
    for (std::size_t ci = 1; ci < last; ++ci) {
      const unsigned char a = previous[ci - 1] + kDiagonal, b = previous[ci] + kStep, c = previous[ci + 1] + kDiagonal;
      current[ci] = std::min(std::min(current[ci], a), std::min(b, c));
    }
    current[last] = std::min<int>({current[last], previous[last - 1] + kDiagonal, previous[last] + kStep,
                                   current[0] + kDiagonal});
    alongRow(current, width, true);
  }
  for (std::size_t r = height - 1; r-- > 0;) {
    const unsigned char* next = map + (r + 1) * width;
    unsigned char* current = map + r * width;
    current[0] = std::min<int>({current[0], current[width - 1] + kDiagonal, next[0] + kStep, next[1] + kDiagonal});
    for (std::size_t ci = 1; ci + 1 < width; ++ci) {
      const unsigned char a = next[ci - 1] + kDiagonal, b = next[ci] + kStep, c = next[ci + 1] + kDiagonal;
      current[ci] = std::min(std::min(current[ci], a), std::min(b, c));
    }
    alongRow(current, width, false);
  }
}

void GradientNormalsAt::alongRow(unsigned char* row, std::size_t width, bool rightwards) {
  // PCL's in-row step (forward: from the left neighbour, columns 1..w-1; backward: from the
  // right one, columns w-2..0), s[c] = min(a[c], s[c -/+ 1] + 10), is the least of
  // a[c -/+ k] + 10 k over k; with every value at most 50 only k <= 5 can matter, so three
  // doublings (k < 8) give it exactly, without the scan's chain from pixel to pixel.
  unsigned char* tmp = row_.data();
  for (int shift = 1; shift <= 4; shift *= 2) {
    const auto add = static_cast<unsigned char>(10 * shift);
    std::copy(row, row + width, tmp);
    if (rightwards) {
      for (std::size_t c = shift; c < width; ++c) row[c] = std::min<unsigned char>(tmp[c], tmp[c - shift] + add);
    } else {
      for (std::size_t c = 0; c + shift < width; ++c) row[c] = std::min<unsigned char>(tmp[c], tmp[c + shift] + add);
    }
  }
}

void GradientNormalsAt::compute(const SeedCloud& cloud, const pcl::Indices& indices, const RgbdToCloud::Config& config,
                                pcl::PointCloud<pcl::Normal>& out) {
  out.resize(indices.size());
  for (auto& n : out) n.normal_x = n.normal_y = n.normal_z = n.curvature = kNaN;
  if (indices.empty()) return;
  distanceMap(cloud, config.max_depth_change_factor);
  const int width = static_cast<int>(cloud.width), height = static_cast<int>(cloud.height);
  const Differences diff{cloud, width, height};
  auto dx = [&diff](int x, int y) { return diff.dx(x, y); };
  auto dy = [&diff](int x, int y) { return diff.dy(x, y); };
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const auto index = static_cast<unsigned>(indices[k]);
    const SeedPoint& p = cloud[index];
    if (!std::isfinite(p.z)) continue;
    // computeFeaturePart (BORDER_POLICY_MIRROR, constant smoothing), then
    // computePointNormalMirror (AVERAGE_3D_GRADIENT).
    // PCL: smoothing = min(distance, 5); no normal unless smoothing > 2; a window of
    // int(smoothing) pixels.
    const int tenths = distance_[index];
    if (tenths <= 20) continue;
    const int rect = tenths / 10;
    const int u = static_cast<int>(index % cloud.width), v = static_cast<int>(index / cloud.width);
    const int start_x = u - rect / 2, start_y = v - rect / 2;
    const int end_x = start_x + rect, end_y = start_y + rect;
    RectSums gx, gy;
    if (start_x >= 1 && start_y >= 1 && end_x <= width - 1 && end_y <= height - 1) {
      interiorSums(cloud, width, start_x, start_y, end_x, end_y, gx, gy);  // most points: one rectangle
    } else {
      gx = mirroredSums(dx, start_x, start_y, end_x, end_y, width, height);
      gy = mirroredSums(dy, start_x, start_y, end_x, end_y, width, height);
    }
    if (gx.count == 0 || gy.count == 0) continue;
    Eigen::Vector3d normal_vector = gy.sum.cross(gx.sum);
    const double normal_length = normal_vector.squaredNorm();
    if (normal_length == 0.0f) continue;
    normal_vector /= std::sqrt(normal_length);
    float nx = static_cast<float>(normal_vector[0]);
    float ny = static_cast<float>(normal_vector[1]);
    float nz = static_cast<float>(normal_vector[2]);
    pcl::flipNormalTowardsViewpoint(p, 0.f, 0.f, 0.f, nx, ny, nz);
    out[k].normal_x = nx;
    out[k].normal_y = ny;
    out[k].normal_z = nz;
  }
}

}  // namespace pcl_gaml::filters::detail
