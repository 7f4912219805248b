#include "pcl_gaml/synth/depth_noise.h"

#include <cmath>

namespace pcl_gaml::synth {

void applyDepthNoise(cv::Mat& depth, const DepthNoiseConfig& config, Rng& rng) {
  if (!config.enabled) return;
  const cv::Mat clean = depth.clone();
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
      if (edge && drop < config.edge_dropout) { out[u] = 0.f; continue; }
      out[u] = std::max(1e-4f, z + static_cast<float>(noise) * config.sigma_at_1m * z * z);
    }
  }
}

}  // namespace pcl_gaml::synth
