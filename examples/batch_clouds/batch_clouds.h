#pragma once
/// \file batch_clouds.h
/// Pose estimation over a folder of organized PCD files, as a function the tests can call.
/// A file named SSSSSS_IIIIII.pcd is image IIIIII of scene SSSSSS in the results CSV.
#include <ostream>
#include <string>
#include <vector>

#include "pcl_gaml/eval/bop_results.h"
#include "pcl_gaml/io/dataset.h"
#include "pcl_gaml/pipeline/gaml_pose_estimation.h"

namespace gaml_examples {

/// Writes one organized binary PCD per image of `dataset` (at most `max_images`, 0 = all)
/// into `dir`, named SSSSSS_IIIIII.pcd. Even-numbered files are PointXYZRGBNormal, odd ones
/// PointXYZRGB without normals, so both loading paths of loadOrganizedCloud get exercised.
/// Returns the paths written. Throws IoError when a file cannot be written.
std::vector<std::string> makeDemoFolder(const pcl_gaml::io::PoseDataset& dataset, const std::string& dir,
                                        int max_images = 0);

/// Loads an organized PCD as the pipeline's cloud type. Files with normal_x/y/z keep their
/// normals; others are read as PointXYZRGB and get normals from
/// pcl::IntegralImageNormalEstimation (viewing direction where it gives none). Throws IoError
/// when unreadable and InvalidInput naming the file when the cloud is empty, unorganized
/// (height 1) or has no finite point.
pcl_gaml::filters::SeedCloud::Ptr loadOrganizedCloud(const std::string& path);

/// Scene and image ids from a file name "SSSSSS_IIIIII.pcd"; false for any other name.
bool parseImageName(const std::string& path, int& scene_id, int& im_id);

struct BatchReport {
  std::vector<pcl_gaml::eval::BopResult> results;  ///< one per file where the object was found
  int files = 0;
  int not_found = 0;
  std::vector<std::string> failures;  ///< "file: why", one per file that could not be processed
};

/// Estimates object `obj_id` (already registered in `estimator`) in every *.pcd of `dir`
/// (sorted by name). A bad file is reported in `failures` (and on `log`) and skipped; the
/// others are still processed. Files with other names get scene 0 and their position as im_id.
/// Throws IoError when `dir` is not a folder and InvalidInput when it holds no .pcd file.
BatchReport runBatch(const std::string& dir, pcl_gaml::GamlPoseEstimation& estimator, int obj_id,
                     std::ostream* log = nullptr);

}  // namespace gaml_examples
