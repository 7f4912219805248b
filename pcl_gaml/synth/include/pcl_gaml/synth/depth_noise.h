#pragma once
/// \file depth_noise.h
/// A structured-light / time-of-flight depth sensor model. The simple model (the default,
/// what every crop dataset so far was made with): axial Gaussian noise growing with z^2 and
/// dropout along depth discontinuities, where real sensors lose the pattern. The sensor
/// model (`sensor = true`, what `gaml synth` uses for real-camera sizes) adds what a Kinect,
/// RealSense or Azure Kinect does besides: holes on dark surfaces (too little returned
/// light) and on specular highlights (saturated or mirrored pattern), and depth quantised
/// in disparity steps that grow with z^2.
#include <opencv2/core.hpp>

#include "pcl_gaml/synth/rng.h"

namespace pcl_gaml::synth {

struct DepthNoiseConfig {
  bool enabled = true;
  float sigma_at_1m = 0.0015f;    ///< metres of noise at 1 m depth; scales with z^2
  float edge_jump = 0.02f;        ///< metres; a larger step to a 4-neighbour marks an edge
  float edge_dropout = 0.5f;      ///< probability that an edge pixel reads 0
  /// The sensor model's extras; off by default so that simple-model datasets stay identical.
  bool sensor = false;
  /// Pixels whose luminance (0..1) is below `dark_level` read 0 with a probability rising
  /// linearly to `dark_dropout` at black.
  float dark_level = 0.1f;
  float dark_dropout = 0.8f;
  /// Pixels whose luminance is above `specular_level` (a highlight) read 0 with this probability.
  float specular_level = 0.94f;
  float specular_dropout = 0.7f;
  /// Disparity quantisation: depth is rounded to steps of this many metres at 1 m, growing
  /// with z^2 (a Kinect-like baseline x focal of ~43 m px at 1/8 sub-pixel: ~2.9 mm at 1 m).
  float quantisation_at_1m = 0.0029f;
  /// The sensor model's edge dropout extends this many pixels beyond the edge (shadow band).
  int edge_band = 1;
  /// The sensor model reads nothing beyond this range, metres.
  float max_range = 6.0f;
};

/// Adds noise to a CV_32FC1 depth image in place (0 stays 0). Deterministic for the Rng state.
/// `bgr` (CV_8UC3 of the same size) drives the dark and specular holes of the sensor model;
/// it may be empty for the simple model.
///
///   DepthNoiseConfig sensor;
///   sensor.sensor = true;
///   applyDepthNoise(view.depth, sensor, rng, view.rgb);
void applyDepthNoise(cv::Mat& depth, const DepthNoiseConfig& config, Rng& rng, const cv::Mat& bgr = cv::Mat());

}  // namespace pcl_gaml::synth
