#pragma once
// Tiny analytic training frames for the learn/ tests: a coloured sphere (the object) in
// front of a plane, seeds with exact labels. No renderer needed.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>
#include <random>

#include "pcl_gaml/camera.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/learn/trainer.h"

namespace gaml_test {

using namespace pcl_gaml;
using namespace pcl_gaml::learn;

struct SphereObject {
  float radius;
  cv::Scalar color;  // BGR
  Keypoints keypoints;  // object coordinates
  Eigen::Matrix3f rotation;  // the same in every frame, so a tiny model can overfit quickly
};

inline void setRow(FeatureMatrix& m, int i, const Eigen::Vector3f& v) {
  // Element-wise: GCC 12 warns falsely on Eigen's packet copy of a Vector3f into a row.
  for (int c = 0; c < 3; ++c) m(i, c) = v[c];
}

inline SphereObject makeObject(int id) {
  SphereObject o;
  o.radius = 0.05f + 0.02f * static_cast<float>(id % 4);
  o.color = cv::Scalar(40 + 50 * (id % 5), 200 - 30 * (id % 6), 60 + 70 * (id % 3));
  for (int u = 0; u < 8; ++u) {
    const float a = 0.785f * u + 0.3f * id, b = (u % 2 ? 0.6f : -0.6f);
    o.keypoints[u] = o.radius * Eigen::Vector3f(std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), std::sin(b));
  }
  o.keypoints[8] = Eigen::Vector3f::Zero();
  o.rotation = Eigen::AngleAxisf(0.9f * id, Eigen::Vector3f(1.f, 0.5f, 0.2f * id).normalized()).toRotationMatrix();
  return o;
}

/// One frame of `object` at a random pose; `n` seeds, about `object_fraction` on it.
inline LabeledFrame makeFrame(const SphereObject& object, unsigned seed, int n = 192, float object_fraction = 0.4f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(-1.f, 1.f);
  const CameraIntrinsics cam = CameraIntrinsics::mcmsDefault();
  const Eigen::Matrix3f R = object.rotation;
  const Eigen::Vector3f centre(0.05f * U(rng), 0.05f * U(rng), 0.6f + 0.05f * U(rng));
  LabeledFrame f;
  SeedInput& in = f.input;
  in.xyz.resize(n, 3);
  in.normals.resize(n, 3);
  in.rgb.resize(n, 3);
  in.pixels.resize(n, 2);
  f.targets.is_object.assign(n, 0);
  f.targets.offsets = FeatureMatrix::Zero(n, 27);
  in.image = cv::Mat(cam.height, cam.width, CV_8UC3, cv::Scalar(90, 90, 90));
  const Eigen::Vector2d c2 = cam.project(centre.cast<double>());
  const int r_px = static_cast<int>(cam.fx() * object.radius / centre.z());
  cv::circle(in.image, cv::Point(int(c2.x()), int(c2.y())), r_px, object.color, cv::FILLED);
  const cv::Vec3b obj_bgr(object.color[0], object.color[1], object.color[2]);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3f p, normal;
    const bool on_object = U(rng) * 0.5f + 0.5f < object_fraction;
    if (on_object) {
      // Visible hemisphere: normals facing the camera.
      Eigen::Vector3f d(U(rng), U(rng), -std::abs(U(rng)) - 0.2f);
      normal = d.normalized();
      p = centre + object.radius * normal;
    } else {
      p = Eigen::Vector3f(0.3f * U(rng), 0.3f * U(rng), 0.8f);
      normal = -Eigen::Vector3f::UnitZ();
    }
    const Eigen::Vector2d uv = cam.project(p.cast<double>());
    const int u = std::clamp(int(uv.x()), 0, cam.width - 1), v = std::clamp(int(uv.y()), 0, cam.height - 1);
    setRow(in.xyz, i, p);
    setRow(in.normals, i, normal);
    // The object is painted by its object-frame normal, so its orientation can be seen.
    cv::Vec3b bgr(90, 90, 90);
    if (on_object) {
      const Eigen::Vector3f n_obj = R.transpose() * normal;
      for (int c = 0; c < 3; ++c) bgr[2 - c] = static_cast<uchar>(127.5f + 100.f * n_obj[c]);
      bgr[0] = static_cast<uchar>((bgr[0] + obj_bgr[0]) / 2);
      cv::circle(in.image, cv::Point(u, v), 3, cv::Scalar(bgr[0], bgr[1], bgr[2]), cv::FILLED);
    }
    setRow(in.rgb, i, Eigen::Vector3f(bgr[2], bgr[1], bgr[0]) / 255.f);
    in.pixels(i, 0) = u;
    in.pixels(i, 1) = v;
    if (on_object) {
      f.targets.is_object[i] = 1;
      for (int k = 0; k < 9; ++k)
        for (int c = 0; c < 3; ++c) f.targets.offsets(i, 3 * k + c) = (R * object.keypoints[k] + centre - p)[c];
    }
  }
  // Brute-force kNN: fine for a few hundred seeds; itself first.
  const int K = 16;
  in.neighbours.resize(n, K);
  for (int i = 0; i < n; ++i) {
    std::vector<std::pair<float, int>> d;
    for (int j = 0; j < n; ++j) d.emplace_back((in.xyz.row(i) - in.xyz.row(j)).squaredNorm() + (i == j ? -1.f : 0.f), j);
    std::partial_sort(d.begin(), d.begin() + K, d.end());
    for (int k = 0; k < K; ++k) in.neighbours(i, k) = d[k].second;
  }
  return f;
}

inline ObjectTask makeTask(int object_id, unsigned seed, int contexts = 2, int targets = 2) {
  const SphereObject o = makeObject(object_id);
  ObjectTask t;
  t.keypoints = o.keypoints;
  for (int i = 0; i < contexts; ++i) t.context.push_back(makeFrame(o, seed * 100 + i));
  for (int i = 0; i < targets; ++i) t.targets.push_back(makeFrame(o, seed * 100 + 50 + i));
  return t;
}

/// A small model config so tests run in seconds.
inline ModelConfig smallConfig(KeypointDecoderType decoder = KeypointDecoderType::kGnn) {
  ModelConfig c;
  c.backbone.feature_dim = 32;
  c.backbone.image_channels = {8, 16};
  c.backbone.point_channels = {16, 16};
  c.backbone.point_neighbours = 8;
  c.meta.latent_dim = 32;
  c.meta.encoder_layers = {32, 32};
  c.meta.segmentation_layers = {32, 32};
  c.meta.local_layers = {32, 32};
  c.meta.global_layers = {32};
  c.meta.decoder = decoder;
  c.loss.max_object_points = 48;
  return c;
}

}  // namespace gaml_test
