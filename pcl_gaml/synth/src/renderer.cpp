#include "pcl_gaml/synth/renderer.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "pcl_gaml/error.h"
#include "raster.h"

namespace pcl_gaml::synth {
namespace {

constexpr int kSubBits = 8;  // 1/256 pixel snapping for exact, crack-free coverage
constexpr double kSub = 1 << kSubBits;

/// A clipped-polygon vertex: camera-frame point and barycentrics on the original face.
struct ClipVertex {
  Eigen::Vector3f p;
  Eigen::Vector3f bary;
};

struct TriangleRaster {
  detail::FragmentBuffer& buf;
  double fx, fy, cx, cy;

  void draw(const ClipVertex* v, int face, int item) const {
    double su[3], sv[3];
    for (int i = 0; i < 3; ++i) {
      su[i] = fx * v[i].p.x() / v[i].p.z() + cx;
      sv[i] = fy * v[i].p.y() / v[i].p.z() + cy;
      if (std::abs(su[i]) > 1e6 || std::abs(sv[i]) > 1e6) return;
    }
    std::int64_t X[3], Y[3];
    for (int i = 0; i < 3; ++i) {
      X[i] = std::llround(su[i] * kSub);
      Y[i] = std::llround(sv[i] * kSub);
    }
    std::int64_t area = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
    if (area == 0) return;
    int order[3] = {0, 1, 2};
    if (area < 0) std::swap(order[1], order[2]);
    const std::int64_t x0 = X[order[0]], y0 = Y[order[0]], x1 = X[order[1]], y1 = Y[order[1]],
                       x2 = X[order[2]], y2 = Y[order[2]];
    // Affine functions of (u, v): 1/z and bary/z are exactly linear in screen space.
    const double du1 = su[1] - su[0], dv1 = sv[1] - sv[0], du2 = su[2] - su[0], dv2 = sv[2] - sv[0];
    const double den = du1 * dv2 - du2 * dv1;
    if (den == 0.0) return;
    double f[3][3];  // [quantity][vertex]: 1/z, b1/z, b2/z
    for (int i = 0; i < 3; ++i) {
      const double w = 1.0 / v[i].p.z();
      f[0][i] = w;
      f[1][i] = w * v[i].bary.y();
      f[2][i] = w * v[i].bary.z();
    }
    double c0[3], cu[3], cv[3];
    for (int q = 0; q < 3; ++q) {
      cu[q] = ((f[q][1] - f[q][0]) * dv2 - (f[q][2] - f[q][0]) * dv1) / den;
      cv[q] = ((f[q][2] - f[q][0]) * du1 - (f[q][1] - f[q][0]) * du2) / den;
      c0[q] = f[q][0] - cu[q] * su[0] - cv[q] * sv[0];
    }
    const int umin = std::max<int>(0, static_cast<int>(std::ceil(std::min({su[0], su[1], su[2]}) - 1e-9)));
    const int umax = std::min<int>(buf.width - 1, static_cast<int>(std::floor(std::max({su[0], su[1], su[2]}))));
    const int vmin = std::max<int>(0, static_cast<int>(std::ceil(std::min({sv[0], sv[1], sv[2]}) - 1e-9)));
    const int vmax = std::min<int>(buf.height - 1, static_cast<int>(std::floor(std::max({sv[0], sv[1], sv[2]}))));
    if (umin > umax || vmin > vmax) return;
    // Edge e_k(P) = (B - A) x (P - A) for edge A->B; inside when all >= 0 (area > 0 order).
    // Top-left rule: on an edge that is not top or left a zero value is outside.
    auto edgeBias = [](std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by) {
      const bool top = ay == by && bx > ax, left = by < ay;
      return (top || left) ? 0 : -1;
    };
    const std::int64_t ax[3] = {x1, x2, x0}, ay[3] = {y1, y2, y0}, bx[3] = {x2, x0, x1}, by[3] = {y2, y0, y1};
    std::int64_t row[3], step_u[3], step_v[3];
    const std::int64_t pu0 = static_cast<std::int64_t>(umin) << kSubBits, pv0 = static_cast<std::int64_t>(vmin) << kSubBits;
    for (int e = 0; e < 3; ++e) {
      row[e] = (bx[e] - ax[e]) * (pv0 - ay[e]) - (by[e] - ay[e]) * (pu0 - ax[e]) + edgeBias(ax[e], ay[e], bx[e], by[e]);
      // Times 2^kSubBits, not shifted: the steps are negative as often as not.
      step_u[e] = -(by[e] - ay[e]) * (std::int64_t{1} << kSubBits);
      step_v[e] = (bx[e] - ax[e]) * (std::int64_t{1} << kSubBits);
    }
    for (int pv = vmin; pv <= vmax; ++pv) {
      std::int64_t e0 = row[0], e1 = row[1], e2 = row[2];
      const size_t base = static_cast<size_t>(pv) * buf.width;
      for (int pu = umin; pu <= umax; ++pu) {
        if ((e0 | e1 | e2) >= 0) {
          const float iz = static_cast<float>(c0[0] + cu[0] * pu + cv[0] * pv);
          const size_t idx = base + pu;
          if (iz > buf.inv_z[idx]) {
            buf.inv_z[idx] = iz;
            buf.face[idx] = face;
            buf.item[idx] = static_cast<std::int16_t>(item);
            buf.b1[idx] = static_cast<float>((c0[1] + cu[1] * pu + cv[1] * pv) / iz);
            buf.b2[idx] = static_cast<float>((c0[2] + cu[2] * pu + cv[2] * pv) / iz);
          }
        }
        e0 += step_u[0];
        e1 += step_u[1];
        e2 += step_u[2];
      }
      row[0] += step_v[0];
      row[1] += step_v[1];
      row[2] += step_v[2];
    }
  }
};

/// Sutherland-Hodgman against z = near; returns the vertex count (0, 3 or 4).
int clipNear(const ClipVertex in[3], float near, ClipVertex out[4]) {
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const ClipVertex& a = in[i];
    const ClipVertex& b = in[(i + 1) % 3];
    const bool a_in = a.p.z() >= near, b_in = b.p.z() >= near;
    if (a_in) out[n++] = a;
    if (a_in != b_in) {
      const float t = (near - a.p.z()) / (b.p.z() - a.p.z());
      out[n++] = {a.p + t * (b.p - a.p), a.bary + t * (b.bary - a.bary)};
    }
  }
  return n;
}

}  // namespace

void Renderer::setBackground(const cv::Mat& bgr) { background_ = bgr.clone(); }

RenderOutput Renderer::render(const std::vector<RenderItem>& items, bool shade) const {
  if (!camera_.valid()) throw InvalidInput("Renderer: camera intrinsics are not set");
  detail::FragmentBuffer buf;
  buf.reset(camera_.width, camera_.height);
  const TriangleRaster raster{buf, camera_.fx(), camera_.fy(), camera_.cx(), camera_.cy()};
  std::vector<Eigen::Vector3f> cam_vertices;
  for (size_t it = 0; it < items.size(); ++it) {
    const RenderItem& item = items[it];
    if (!item.mesh) throw InvalidInput("Renderer: item " + std::to_string(it) + " has no mesh");
    const TriangleMesh& mesh = item.mesh->mesh;
    const Eigen::Matrix3f R = item.pose.R.cast<float>();
    const Eigen::Vector3f t = item.pose.t.cast<float>();
    cam_vertices.resize(mesh.vertices.size());
    for (size_t i = 0; i < mesh.vertices.size(); ++i) cam_vertices[i] = R * mesh.vertices[i] + t;
    for (size_t f = 0; f < mesh.faces.size(); ++f) {
      const Eigen::Vector3i& face = mesh.faces[f];
      const ClipVertex tri[3] = {{cam_vertices[face[0]], Eigen::Vector3f(1, 0, 0)},
                                 {cam_vertices[face[1]], Eigen::Vector3f(0, 1, 0)},
                                 {cam_vertices[face[2]], Eigen::Vector3f(0, 0, 1)}};
      if (!item.two_sided && (tri[1].p - tri[0].p).cross(tri[2].p - tri[0].p).dot(tri[0].p) >= 0.f) continue;
      const float zmin = std::min({tri[0].p.z(), tri[1].p.z(), tri[2].p.z()});
      if (zmin >= near_) {
        raster.draw(tri, static_cast<int>(f), static_cast<int>(it));
        continue;
      }
      ClipVertex poly[4];
      const int n = clipNear(tri, near_, poly);
      for (int k = 1; k + 1 < n; ++k) {
        const ClipVertex fan[3] = {poly[0], poly[k], poly[k + 1]};
        raster.draw(fan, static_cast<int>(f), static_cast<int>(it));
      }
    }
  }
  RenderOutput out;
  out.depth.create(camera_.height, camera_.width, CV_32FC1);
  out.instance.create(camera_.height, camera_.width, CV_16SC1);
  for (int v = 0; v < camera_.height; ++v) {
    float* d = out.depth.ptr<float>(v);
    std::int16_t* id = out.instance.ptr<std::int16_t>(v);
    for (int u = 0; u < camera_.width; ++u) {
      const size_t idx = static_cast<size_t>(v) * camera_.width + u;
      d[u] = buf.item[idx] >= 0 ? 1.f / buf.inv_z[idx] : 0.f;
      id[u] = buf.item[idx];
    }
  }
  if (shade) {
    if (background_.empty()) out.rgb = cv::Mat::zeros(camera_.height, camera_.width, CV_8UC3);
    else if (background_.size() == cv::Size(camera_.width, camera_.height)) out.rgb = background_.clone();
    else cv::resize(background_, out.rgb, cv::Size(camera_.width, camera_.height), 0, 0, cv::INTER_AREA);
    detail::shadeFragments(buf, items, camera_, light_, out.rgb);
  }
  return out;
}

}  // namespace pcl_gaml::synth
