#pragma once
// A posed test object and what a camera at the origin sees of it, for the dense search's tests.
#include <map>
#include <random>
#include <vector>

#include "pcl_gaml/registration/dense_pose_search.h"
#include "synthetic_votes.h"  // add()

namespace pcl_gaml {
namespace test {

using registration::DensePoseSearch;
using registration::DensePoseSearchConfig;
using registration::RotationHypotheses;

struct Surface {
  std::vector<Eigen::Vector3f> points, normals;
};

// Surface samples of an axis-aligned box (centre c, half-sizes h) with outward normals.
inline void addBox(Surface& s, const Eigen::Vector3f& c, const Eigen::Vector3f& h, int n, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  std::uniform_int_distribution<int> face(0, 5);
  for (int i = 0; i < n; ++i) {
    const int f = face(rng), axis = f / 2;
    const float sign = f % 2 ? 1.f : -1.f;
    Eigen::Vector3f p(u(rng), u(rng), u(rng));
    p[axis] = sign;
    Eigen::Vector3f normal = Eigen::Vector3f::Zero();
    normal[axis] = sign;
    s.points.push_back(c + p.cwiseProduct(h));
    s.normals.push_back(normal);
  }
}

// A box with a block on one end of its top: no rotation maps it onto itself, so a turned
// start can only be told from the truth by the geometry the search scores.
inline Surface asymmetricObject(std::mt19937& rng) {
  Surface s;
  addBox(s, {0, 0, 0}, {0.10f, 0.05f, 0.03f}, 3000, rng);
  addBox(s, {0.07f, 0.02f, 0.05f}, {0.03f, 0.03f, 0.02f}, 1000, rng);
  return s;
}

// What a camera at the origin sees: samples facing it and in front in a z-buffer of
// 2 mm pixels at 0.7 m (f = 350 px per unit of x/z).
inline DensePoseSearch::Cloud::Ptr visibleScene(const Surface& s, const Pose& pose) {
  std::map<std::pair<int, int>, double> zbuffer;
  std::vector<Eigen::Vector3d> posed;
  auto pixel = [](const Eigen::Vector3d& x) {
    return std::make_pair(static_cast<int>(std::floor(350 * x.x() / x.z())), static_cast<int>(std::floor(350 * x.y() / x.z())));
  };
  for (size_t i = 0; i < s.points.size(); ++i) {
    posed.push_back(pose * s.points[i].cast<double>());
    auto [it, fresh] = zbuffer.emplace(pixel(posed.back()), posed.back().z());
    if (!fresh) it->second = std::min(it->second, posed.back().z());
  }
  DensePoseSearch::Cloud::Ptr cloud(new DensePoseSearch::Cloud);
  for (size_t i = 0; i < s.points.size(); ++i) {
    const Eigen::Vector3d& x = posed[i];
    if ((pose.R * s.normals[i].cast<double>()).dot(-x) <= 0.0 || x.z() > zbuffer[pixel(x)] + 0.005) continue;
    cloud->push_back(pcl::PointXYZ(static_cast<float>(x.x()), static_cast<float>(x.y()), static_cast<float>(x.z())));
  }
  return cloud;
}

inline std::vector<Eigen::Vector3f> everyOther(const std::vector<Eigen::Vector3f>& v) {
  std::vector<Eigen::Vector3f> out;
  for (size_t i = 0; i < v.size(); i += 2) out.push_back(v[i]);
  return out;
}

constexpr double kDiameter = 0.26;  // of asymmetricObject, rounded up

struct Fixture {
  std::mt19937 rng{21};
  Surface object = asymmetricObject(rng);
  std::vector<Eigen::Vector3f> model = everyOther(object.points);
  Pose truth{Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 2, 0.5).normalized()).toRotationMatrix(),
             Eigen::Vector3d(0.05, -0.03, 0.7)};
  DensePoseSearch search;
  Fixture(RotationHypotheses h = RotationHypotheses::kCube) {
    DensePoseSearchConfig c;
    c.hypotheses = h;
    c.uniform_rotations = 0;  // the turns of the principal frame alone (see withUniformRotations)
    search.setConfig(c);
    search.setModelPoints(model);
    search.setScene(visibleScene(object, truth));
    search.setDiameter(kDiameter);
  }
};

}  // namespace test
}  // namespace pcl_gaml
