#pragma once
/// \file icp_refinement.h
/// The stock-PCL half of pcl_pipeline: the object's scene points -> pcl::VoxelGrid ->
/// pcl::StatisticalOutlierRemoval -> pcl::IterativeClosestPoint against the posed mesh.
#include <cstddef>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/types.h>

#include "pcl_gaml/filters/rgbd_to_cloud.h"
#include "pcl_gaml/object_model.h"
#include "pcl_gaml/pose.h"

namespace gaml_examples {

struct IcpRefinementConfig {
  /// VoxelGrid leaf, x diameter (2.5%: a few hundred points on a table-top object).
  double relative_leaf = 1.0 / 40.0;
  /// StatisticalOutlierRemoval: neighbours and standard-deviation multiplier (PCL's tutorial values).
  int outlier_neighbours = 20;
  double outlier_stddev = 1.0;
  /// ICP correspondences farther than this x diameter are rejected.
  double relative_max_correspondence = 0.1;
  int max_iterations = 50;
  /// Points sampled on the mesh surface as the ICP target.
  int model_points = 3000;
};

struct IcpRefinementResult {
  pcl_gaml::Pose pose;  ///< refined object -> camera
  bool converged = false;
  double fitness = 0.0;  ///< PCL's fitness score (mean squared distance, m^2)
  std::size_t region_points = 0, voxel_points = 0, scene_points = 0;
};

/// The segmented seeds are sparse (about one pixel in fifty), too few for ICP: takes every
/// finite pixel inside their image-space convex hull and within their depth range
/// (+- 0.1 diameter).
pcl::PointCloud<pcl::PointXYZ>::Ptr objectRegion(const pcl_gaml::filters::SeedCloud& organized,
                                                 const pcl::Indices& object_indices, double diameter);

/// Refines `initial` on the object's region of `organized`. The scene is partial and the model
/// whole, so ICP aligns scene -> posed model (every scene point has a true partner on the
/// model, not the other way round). Throws pcl_gaml::NotFound when fewer than 10 scene
/// points survive the filters, InvalidInput on an unorganized cloud or no indices.
IcpRefinementResult refineWithIcp(const pcl_gaml::filters::SeedCloud& organized, const pcl::Indices& object_indices,
                                  const pcl_gaml::ObjectModel& model, const pcl_gaml::Pose& initial,
                                  const IcpRefinementConfig& config = {});

}  // namespace gaml_examples
