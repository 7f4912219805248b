#include "pcl_gaml/synth/depth_noise.h"

#include <cmath>

#include "pcl_gaml/error.h"

namespace pcl_gaml::synth {

namespace {

/// Pixels within `band` (Chebyshev) of a depth edge (a 4-neighbour step over `jump`, or a
/// neighbour without depth).
cv::Mat edgeMask(const cv::Mat& depth, float jump, int band) {
  cv::Mat edge(depth.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      if (z <= 0.f) continue;
      const int du[4] = {-1, 1, 0, 0}, dv[4] = {0, 0, -1, 1};
      for (int k = 0; k < 4; ++k) {
        const int uu = u + du[k], vv = v + dv[k];
        if (uu < 0 || vv < 0 || uu >= depth.cols || vv >= depth.rows) continue;
        const float n = depth.at<float>(vv, uu);
        if (n <= 0.f || std::abs(n - z) > jump) {
          edge.at<uchar>(v, u) = 255;
          break;
        }
      }
    }
  if (band <= 0) return edge;
  cv::Mat grown = edge.clone();
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      if (!edge.at<uchar>(v, u)) continue;
      for (int dv = -band; dv <= band; ++dv)
        for (int du = -band; du <= band; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu >= 0 && vv >= 0 && uu < depth.cols && vv < depth.rows) grown.at<uchar>(vv, uu) = 255;
        }
    }
  return grown;
}

}  // namespace

void applyDepthNoise(cv::Mat& depth, const DepthNoiseConfig& config, Rng& rng, const cv::Mat& bgr) {
  if (!config.enabled) return;
  if (config.sensor && (bgr.type() != CV_8UC3 || bgr.size() != depth.size()))
    throw InvalidInput("applyDepthNoise: the sensor model needs the colour image of the depth's size");
  const cv::Mat clean = depth.clone();
  const cv::Mat band = config.sensor ? edgeMask(clean, config.edge_jump, config.edge_band) : cv::Mat();
  for (int v = 0; v < depth.rows; ++v) {
    float* out = depth.ptr<float>(v);
    const float* row = clean.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u) {
      const float z = row[u];
      if (z <= 0.f) continue;
      bool edge = false;
      const int du[4] = {-1, 1, 0, 0}, dv[4] = {0, 0, -1, 1};
      for (int k = 0; k < 4 && !edge; ++k) {
        const int uu = u + du[k], vv = v + dv[k];
        if (uu < 0 || vv < 0 || uu >= depth.cols || vv >= depth.rows) continue;
        const float n = clean.at<float>(vv, uu);
        edge = n <= 0.f || std::abs(n - z) > config.edge_jump;
      }
      // Draw both numbers for every pixel so that the stream does not depend on the scene.
      const double drop = rng.uniform(), noise = rng.normal();
      if (config.sensor) {
        edge = band.at<uchar>(v, u) != 0;
        const cv::Vec3b c = bgr.at<cv::Vec3b>(v, u);
        const double lum = (0.114 * c[0] + 0.587 * c[1] + 0.299 * c[2]) / 255.0;
        double p_hole = 0.0;
        if (lum < config.dark_level) p_hole = config.dark_dropout * (1.0 - lum / config.dark_level);
        if (lum > config.specular_level) p_hole = config.specular_dropout;
        const double hole = rng.uniform();
        if (hole < p_hole || z > config.max_range) { out[u] = 0.f; continue; }
      }
      if (edge && drop < config.edge_dropout) { out[u] = 0.f; continue; }
      float noisy = std::max(1e-4f, z + static_cast<float>(noise) * config.sigma_at_1m * z * z);
      if (config.sensor && config.quantisation_at_1m > 0) {
        // In disparity (1/z), steps of q: in depth that is ~q z^2.
        const float q = config.quantisation_at_1m;
        const float levels = std::max(1.f, std::round(1.f / (noisy * q)));
        noisy = 1.f / (levels * q);
      }
      out[u] = noisy;
    }
  }
}

}  // namespace pcl_gaml::synth
