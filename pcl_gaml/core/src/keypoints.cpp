#include "pcl_gaml/keypoints.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "pcl_gaml/error.h"

namespace pcl_gaml {

std::vector<Eigen::Vector3f> sampleSurface(const TriangleMesh& mesh, int count, unsigned seed) {
  if (mesh.faces.empty()) throw InvalidInput("sampleSurface: mesh has no faces");
  if (count <= 0) throw InvalidInput("sampleSurface: count must be positive");
  std::vector<double> cumulative(mesh.faces.size());
  double total = 0.0;
  for (size_t i = 0; i < mesh.faces.size(); ++i) {
    const auto& f = mesh.faces[i];
    const Eigen::Vector3f& a = mesh.vertices[f[0]];
    total += 0.5 * (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a).norm();
    cumulative[i] = total;
  }
  if (!(total > 0.0)) throw InvalidInput("sampleSurface: mesh has zero surface area");

  // mt19937 + our own uniform mapping: std::uniform_real_distribution is not
  // specified bit-exactly across standard libraries, and keypoints must not change.
  std::mt19937 rng(seed);
  auto uniform = [&rng]() { return (rng() >> 8) * (1.0 / 16777216.0); };
  std::vector<Eigen::Vector3f> samples;
  samples.reserve(count);
  for (int s = 0; s < count; ++s) {
    const double pick = uniform() * total;
    const size_t fi = std::min(cumulative.size() - 1,
        static_cast<size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin()));
    const auto& f = mesh.faces[fi];
    double r1 = std::sqrt(uniform()), r2 = uniform();
    const float wa = static_cast<float>(1.0 - r1), wb = static_cast<float>(r1 * (1.0 - r2)),
                wc = static_cast<float>(r1 * r2);
    samples.push_back(wa * mesh.vertices[f[0]] + wb * mesh.vertices[f[1]] + wc * mesh.vertices[f[2]]);
  }
  return samples;
}

std::vector<int> farthestPointSampling(const std::vector<Eigen::Vector3f>& points, int count,
                                       const Eigen::Vector3f& start_near) {
  if (count <= 0 || points.size() < static_cast<size_t>(count))
    throw InvalidInput("farthestPointSampling: asked for " + std::to_string(count) + " of " +
                       std::to_string(points.size()) + " points");
  std::vector<float> dist(points.size());
  for (size_t i = 0; i < points.size(); ++i) dist[i] = (points[i] - start_near).squaredNorm();
  std::vector<int> picked;
  picked.reserve(count);
  while (static_cast<int>(picked.size()) < count) {
    const int next = static_cast<int>(std::max_element(dist.begin(), dist.end()) - dist.begin());
    picked.push_back(next);
    for (size_t i = 0; i < points.size(); ++i)
      dist[i] = std::min(dist[i], (points[i] - points[next]).squaredNorm());
  }
  return picked;
}

Keypoints computeKeypoints(const TriangleMesh& mesh, unsigned seed, int surface_samples) {
  const std::vector<Eigen::Vector3f> samples = sampleSurface(mesh, surface_samples, seed);
  const Eigen::Vector3f centre = mesh.boundingBox().center();
  const std::vector<int> fps = farthestPointSampling(samples, kNumKeypoints - 1, centre);
  Keypoints kp;
  for (int i = 0; i < kNumKeypoints - 1; ++i) kp[i] = samples[fps[i]];
  kp[kCenterKeypoint] = centre;
  return kp;
}

}  // namespace pcl_gaml
