#include "icp_refinement.h"

#include <algorithm>
#include <limits>

#include <opencv2/imgproc.hpp>
#include <pcl/common/transforms.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/registration/icp.h>

#include "pcl_gaml/error.h"
#include "pcl_gaml/keypoints.h"

namespace gaml_examples {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud::Ptr objectRegion(const pcl_gaml::filters::SeedCloud& organized, const pcl::Indices& object_indices,
                        double diameter) {
  if (!organized.isOrganized()) throw pcl_gaml::InvalidInput("objectRegion: the cloud is not organized");
  if (object_indices.empty()) throw pcl_gaml::InvalidInput("objectRegion: no object points");
  std::vector<cv::Point> pixels;
  float z_min = std::numeric_limits<float>::max(), z_max = 0;
  for (int i : object_indices) {
    pixels.push_back(pcl_gaml::filters::indexToPixel(i, static_cast<int>(organized.width)));
    z_min = std::min(z_min, organized[i].z);
    z_max = std::max(z_max, organized[i].z);
  }
  std::vector<cv::Point> hull;
  cv::convexHull(pixels, hull);
  cv::Mat mask = cv::Mat::zeros(static_cast<int>(organized.height), static_cast<int>(organized.width), CV_8UC1);
  cv::fillConvexPoly(mask, hull, cv::Scalar(255));
  const float margin = static_cast<float>(0.1 * diameter);
  Cloud::Ptr out(new Cloud);
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      const auto& p = organized.at(u, v);
      if (mask.at<uchar>(v, u) && pcl::isFinite(p) && p.z >= z_min - margin && p.z <= z_max + margin)
        out->push_back(pcl::PointXYZ(p.x, p.y, p.z));
    }
  return out;
}

IcpRefinementResult refineWithIcp(const pcl_gaml::filters::SeedCloud& organized, const pcl::Indices& object_indices,
                                  const pcl_gaml::ObjectModel& model, const pcl_gaml::Pose& initial,
                                  const IcpRefinementConfig& config) {
  IcpRefinementResult out;
  const Cloud::Ptr region = objectRegion(organized, object_indices, model.diameter);
  Cloud::Ptr voxels(new Cloud), scene(new Cloud);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  const float leaf = static_cast<float>(config.relative_leaf * model.diameter);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setInputCloud(region);
  grid.filter(*voxels);
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> outliers;
  outliers.setMeanK(config.outlier_neighbours);
  outliers.setStddevMulThresh(config.outlier_stddev);
  outliers.setInputCloud(voxels);
  outliers.filter(*scene);
  out.region_points = region->size();
  out.voxel_points = voxels->size();
  out.scene_points = scene->size();
  if (scene->size() < 10)
    throw pcl_gaml::NotFound("only " + std::to_string(scene->size()) + " scene points left for ICP");

  Cloud::Ptr posed_model(new Cloud);
  for (const auto& p : pcl_gaml::sampleSurface(model.mesh, config.model_points, 0))
    posed_model->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::transformPointCloud(*posed_model, *posed_model, initial.matrix4f());
  // Double precision: the pose is composed in double anyway (and GCC 12 reports a false
  // -Warray-bounds inside Eigen's float Umeyama).
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ, double> icp;
  icp.setInputSource(scene);
  icp.setInputTarget(posed_model);
  icp.setMaxCorrespondenceDistance(config.relative_max_correspondence * model.diameter);
  icp.setMaximumIterations(config.max_iterations);
  Cloud aligned;
  icp.align(aligned);
  out.converged = icp.hasConverged();
  out.fitness = icp.getFitnessScore();
  out.pose = pcl_gaml::Pose::fromMatrix(icp.getFinalTransformation()).inverse() * initial;
  return out;
}

}  // namespace gaml_examples
