#pragma once
/// \file model_colours.h
/// The object's appearance as the context views saw it: a chromaticity per model point, for
/// the dense search's colour check (registration::DensePoseSearch::setColours); and the
/// segmentation a pose implies.
#include <vector>

#include <Eigen/Core>

#include "pcl_gaml/annotated_view.h"

namespace pcl_gaml {

/// Each view's visible object pixels (every `pixel_stride`-th row and column, with depth) are
/// moved into object coordinates by the view's pose and given to the nearest model point
/// when it lies within `max_distance` metres; a point's chromaticity is the mean of what it
/// got, NaN when it got nothing (never seen). Throws InvalidInput when `model_points` is empty.
///
///   auto chroma = modelChromaticity(sampleSurface(object.mesh, 2000, 0), views, 0.02 * object.diameter);
std::vector<Eigen::Vector3f> modelChromaticity(const std::vector<Eigen::Vector3f>& model_points,
                                               const std::vector<AnnotatedView>& views, double max_distance,
                                               int pixel_stride = 2);

/// The chromaticity of each of `to_points`: that of the nearest of `from_points` within
/// `max_distance`, else NaN. How an embedding file's appearance reaches a model sampled anew.
/// Throws InvalidInput when `from_points` and `from_chroma` differ in size.
std::vector<Eigen::Vector3f> transferChromaticity(const std::vector<Eigen::Vector3f>& from_points,
                                                  const std::vector<Eigen::Vector3f>& from_chroma,
                                                  const std::vector<Eigen::Vector3f>& to_points, double max_distance);

/// For each of `colours` (chromaticities): is there one of `palette` (the object's seen
/// colours; NaN entries ignored) within `tolerance` (Euclidean)? NaN colours (too dark to
/// tell) match. An empty or all-NaN palette matches everything.
std::vector<bool> matchesPalette(const std::vector<Eigen::Vector3f>& palette, const std::vector<Eigen::Vector3f>& colours,
                                 double tolerance);

/// Indices of `points` (camera frame) within `max_distance` of `model_points` posed by
/// `object_to_camera`: the segmentation a pose implies (the pipeline's second pass).
std::vector<int> pointsNearPosedModel(const std::vector<Eigen::Vector3f>& points,
                                      const std::vector<Eigen::Vector3f>& model_points, const Pose& object_to_camera,
                                      double max_distance);

}  // namespace pcl_gaml
