#pragma once
/// \file overlay.h
/// Result pictures in the style of the paper's figures.
#include <opencv2/core.hpp>

#include "pcl_gaml/camera.h"
#include "pcl_gaml/object_model.h"
#include "pcl_gaml/pose.h"

namespace pcl_gaml {

/// Draws on a copy of `bgr`: the outline of the model at the estimated pose (green; red at
/// the ground truth when given), ground-truth keypoints as triangles and predicted ones as
/// circles. `predicted_keypoints` are camera-frame points (e.g. GamlPoseResult).
cv::Mat drawPoseOverlay(const cv::Mat& bgr, const CameraIntrinsics& camera, const ObjectModel& object,
                        const Pose* estimate, const std::array<Eigen::Vector3f, kNumKeypoints>* predicted_keypoints,
                        const Pose* ground_truth);

}  // namespace pcl_gaml
