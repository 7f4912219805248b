#pragma once
/// \file contact_sheet.h
/// A labelled grid of renders, one cell per object: a quick look at what a run will produce.
#include <opencv2/core.hpp>
#include <vector>

#include "pcl_gaml/pose.h"
#include "pcl_gaml/synth/categories.h"

namespace pcl_gaml::synth {

/// World-to-camera pose of a camera at `eye` looking at `target`; world +z is up in the
/// image (camera y points down).  Throws InvalidInput when eye == target or looking along up.
Pose lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
            const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

/// Renders each object from 35 degrees elevation on a light grey backdrop into a
/// `cell` x `cell` tile labelled with its category, `columns` tiles per row (BGR, CV_8UC3).
///   cv::Mat sheet = renderContactSheet(objects, 160, 7);
cv::Mat renderContactSheet(const std::vector<SynthObject>& objects, int cell = 160, int columns = 7);

}  // namespace pcl_gaml::synth
