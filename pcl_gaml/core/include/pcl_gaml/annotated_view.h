#pragma once
/// \file annotated_view.h
/// A context view: a frame with the object's ground-truth pose and visible mask.
#include <opencv2/core.hpp>

#include "pcl_gaml/pose.h"
#include "pcl_gaml/rgbd_frame.h"

namespace pcl_gaml {

struct AnnotatedView {
  RgbdFrame frame;
  Pose object_to_camera;
  /// CV_8UC1, same size as the frame, non-zero where the object is visible.
  cv::Mat visible_mask;
  int object_id = 0;
  /// Fraction of the object's projection that is visible (BOP's visib_fract), or -1.
  double visible_fraction = -1.0;
  /// Drawn from the object's mesh to register it (synth::renderMeshViews), not a captured
  /// view. An object registered from such views alone is searched a little differently
  /// (GamlPoseEstimationConfig::mesh_switch_margin).
  bool rendered_from_mesh = false;
};

}  // namespace pcl_gaml
