#pragma once
// Internal: random scene ingredients shared by the presets.
#include <opencv2/core.hpp>

#include "pcl_gaml/pose.h"
#include "pcl_gaml/synth/renderer.h"
#include "pcl_gaml/synth/rng.h"

namespace pcl_gaml::synth::detail {

/// Procedural background picture: gradient, value-noise texture, random shapes and lines.
cv::Mat makeBackground(Rng& rng, int width, int height);
/// A textured floor/wall material (checker, stripes, noise, gradient or solid).
Material randomSurface(Rng& rng);
/// A box mesh of the given size centred at the origin with one material.
TexturedMesh::ConstPtr makeSlab(const Eigen::Vector3f& size, const Material& material);
/// Uniformly distributed rotation (random unit quaternion).
Eigen::Matrix3d randomRotation(Rng& rng);
/// Light from the upper hemisphere of the world (z up), expressed in the camera frame.
Light randomLight(Rng& rng, const Eigen::Matrix3d& R_cam_world);

}  // namespace pcl_gaml::synth::detail
