#pragma once
/// \file depth_noise.h
/// A simple structured-light depth sensor model: axial Gaussian noise growing with z^2
/// and dropout along depth discontinuities, where real sensors lose the pattern.
#include <opencv2/core.hpp>

#include "pcl_gaml/synth/rng.h"

namespace pcl_gaml::synth {

struct DepthNoiseConfig {
  bool enabled = true;
  float sigma_at_1m = 0.0015f;    ///< metres of noise at 1 m depth; scales with z^2
  float edge_jump = 0.02f;        ///< metres; a larger step to a 4-neighbour marks an edge
  float edge_dropout = 0.5f;      ///< probability that an edge pixel reads 0
};

/// Adds noise to a CV_32FC1 depth image in place (0 stays 0). Deterministic for the Rng state.
void applyDepthNoise(cv::Mat& depth, const DepthNoiseConfig& config, Rng& rng);

}  // namespace pcl_gaml::synth
