#include "example_common.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "pcl_gaml/error.h"
#include "pcl_gaml/learn/runtime.h"

namespace gaml_examples {

std::string defaultModelPath() { return GAML_EXAMPLES_DEFAULT_MODEL; }

std::shared_ptr<pcl_gaml::GamlPoseEstimation> makeEstimator(const std::string& model_path,
                                                            const pcl_gaml::GamlPoseEstimationConfig& config) {
  const std::string path = model_path.empty() ? defaultModelPath() : model_path;
  if (!std::filesystem::is_regular_file(path))
    throw pcl_gaml::IoError(path, "no such model file (train one with `gaml train`, or pass --model)");
  pcl_gaml::learn::configureRuntime(2);
  auto model = std::make_shared<pcl_gaml::learn::GamlModel>(pcl_gaml::learn::GamlModel::load(path));
  auto estimator = std::make_shared<pcl_gaml::GamlPoseEstimation>(model, config);
  // The shipped model comes with its camera-frame model; a model of one's own serves every frame.
  if (model_path.empty() && std::filesystem::is_regular_file(GAML_EXAMPLES_DEFAULT_FRAME_MODEL))
    estimator->setCameraFrameModel(std::make_shared<pcl_gaml::learn::GamlModel>(
        pcl_gaml::learn::GamlModel::load(GAML_EXAMPLES_DEFAULT_FRAME_MODEL)));
  return estimator;
}

void requireObject(const pcl_gaml::io::PoseDataset& dataset, int obj_id, const std::string& what) {
  const std::vector<int> ids = dataset.objectIds();
  if (std::find(ids.begin(), ids.end(), obj_id) != ids.end()) return;
  std::string have;
  for (int id : ids) have += (have.empty() ? "" : ",") + std::to_string(id);
  throw pcl_gaml::InvalidInput(what + ": no object " + std::to_string(obj_id) + " (objects: " +
                               (have.empty() ? "none" : have) + ")");
}

std::vector<pcl_gaml::AnnotatedView> contextViews(const pcl_gaml::io::PoseDataset& dataset, int obj_id, int count,
                                                  const std::set<pcl_gaml::io::ImageKey>& exclude,
                                                  std::vector<pcl_gaml::io::ImageKey>* keys) {
  if (count < 1) throw pcl_gaml::InvalidInput("context: need at least one view, got " + std::to_string(count));
  std::vector<pcl_gaml::io::ImageKey> candidates;
  for (const auto& k : dataset.imagesOf(obj_id))
    if (!exclude.count(k)) candidates.push_back(k);
  if (static_cast<int>(candidates.size()) < count)
    throw pcl_gaml::InvalidInput("context: object " + std::to_string(obj_id) + " has " +
                                 std::to_string(candidates.size()) + " usable images, " + std::to_string(count) +
                                 " views asked");
  std::vector<pcl_gaml::AnnotatedView> views;
  for (int i = 0; i < count; ++i) {
    const auto& key = candidates[static_cast<size_t>(i) * candidates.size() / static_cast<size_t>(count)];
    views.push_back(dataset.loadView(key, obj_id));
    if (keys) keys->push_back(key);
  }
  return views;
}


}  // namespace gaml_examples
