#pragma once
/// \file renderer.h
/// Headless, deterministic CPU rasteriser: z-buffer, perspective-correct interpolation,
/// top-left fill rule on a 1/256-pixel grid, deferred Blinn-Phong shading of visible pixels.
/// Pixel (u, v) samples the ray through the pixel coordinates (u, v) exactly, the
/// convention of CameraIntrinsics::project.
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "pcl_gaml/camera.h"
#include "pcl_gaml/pose.h"
#include "pcl_gaml/synth/textured_mesh.h"

namespace pcl_gaml::synth {

/// One directional light, given in camera coordinates.
struct Light {
  Eigen::Vector3f direction{0.3f, -0.6f, -0.75f};  ///< towards the light (normalised on use)
  Eigen::Vector3f color{1.f, 1.f, 1.f};
  float ambient = 0.35f;
  float diffuse = 0.7f;
  float specular = 0.5f;  ///< scales each material's specular weight
};

/// A mesh placed in the camera frame (pose = object to camera).
struct RenderItem {
  TexturedMesh::ConstPtr mesh;
  Pose pose;
  /// Single-sided surfaces are culled from behind; planes seen from below set this.
  bool two_sided = false;
};

struct RenderOutput {
  cv::Mat rgb;       ///< CV_8UC3 BGR; empty for depth-only renders
  cv::Mat depth;     ///< CV_32FC1 z-depth in metres, 0 where nothing was hit
  cv::Mat instance;  ///< CV_16SC1 index into the item list, -1 where nothing was hit
  /// Pixels of instance i.
  cv::Mat mask(int i) const { return instance == i; }
};

class Renderer {
 public:
  using Ptr = std::shared_ptr<Renderer>;

  explicit Renderer(const CameraIntrinsics& camera = CameraIntrinsics::mcmsDefault()) : camera_(camera) {}
  void setCamera(const CameraIntrinsics& camera) { camera_ = camera; }
  const CameraIntrinsics& camera() const { return camera_; }
  void setLight(const Light& light) { light_ = light; }
  /// CV_8UC3 image shown where nothing is hit (resized to the camera); empty = black.
  void setBackground(const cv::Mat& bgr);
  /// Geometry closer than this (metres) is clipped away. Default 0.01.
  void setNearPlane(float near) { near_ = near; }

  /// Renders all items; with `shade` false only depth and instance ids are produced
  /// (the fast path for masks).  Throws InvalidInput on an invalid camera or mesh.
  ///   RenderOutput out = renderer.render({{mesh, pose}});
  RenderOutput render(const std::vector<RenderItem>& items, bool shade = true) const;

 private:
  CameraIntrinsics camera_;
  Light light_;
  cv::Mat background_;
  float near_ = 0.01f;
};

}  // namespace pcl_gaml::synth
