#pragma once
/// \file keypoints.h
/// Surface sampling and farthest point sampling for the 9 canonical keypoints.
#include <vector>

#include "pcl_gaml/object_model.h"

namespace pcl_gaml {

/// Samples `count` points uniformly over the surface (triangles picked by area, then a
/// uniform barycentric point), so that a finely tessellated part does not dominate.
/// Deterministic for a given seed.
std::vector<Eigen::Vector3f> sampleSurface(const TriangleMesh& mesh, int count, unsigned seed);

/// Picks `count` indices of `points` by farthest point sampling, starting from the
/// point farthest from `start_near` (deterministic; ties go to the lowest index).
std::vector<int> farthestPointSampling(const std::vector<Eigen::Vector3f>& points, int count,
                                       const Eigen::Vector3f& start_near);

/// The 9 keypoints of a mesh: 8 FPS points over `surface_samples` area-weighted surface
/// samples (FPS starts from the sample farthest from the box centre), then the box centre.
///
///   Keypoints kp = computeKeypoints(model.mesh, /*seed=*/0);
Keypoints computeKeypoints(const TriangleMesh& mesh, unsigned seed, int surface_samples = 20000);

}  // namespace pcl_gaml
