#include "pcl_gaml/io/dataset.h"

#include <algorithm>
#include <filesystem>

#include "io_util.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/bop.h"
#include "pcl_gaml/io/linemod_preprocessed.h"

namespace fs = std::filesystem;

namespace pcl_gaml::io {

std::vector<ImageKey> PoseDataset::imagesOf(int obj_id) const {
  std::vector<ImageKey> out;
  for (const ImageKey& key : images()) {
    const std::vector<GtInstance> gt = groundTruth(key);
    if (std::any_of(gt.begin(), gt.end(), [&](const GtInstance& g) { return g.obj_id == obj_id; }))
      out.push_back(key);
  }
  return out;
}

AnnotatedView PoseDataset::loadView(const ImageKey& key, int obj_id) const {
  const std::vector<GtInstance> gt = groundTruth(key);
  const auto it = std::find_if(gt.begin(), gt.end(), [&](const GtInstance& g) { return g.obj_id == obj_id; });
  if (it == gt.end())
    throw NotFound("object " + std::to_string(obj_id) + " is not annotated in scene " +
                   std::to_string(key.scene_id) + " image " + std::to_string(key.im_id));
  AnnotatedView view;
  view.frame = loadFrame(key);
  view.object_to_camera = it->object_to_camera;
  view.visible_mask = loadVisibleMask(key, it->gt_index);
  view.object_id = obj_id;
  view.visible_fraction = it->visible_fraction;
  return view;
}

namespace {

/// Linemod_preprocessed: root/data/ holds numbered object folders (01, 02, ...).
bool isLinemodPreprocessed(const fs::path& root) {
  std::error_code ec;
  if (!fs::is_directory(root / "data", ec)) return false;
  for (const auto& entry : fs::directory_iterator(root / "data", ec)) {
    int id = 0;
    if (entry.is_directory() && detail::parseInt(entry.path().filename().string(), id)) return true;
  }
  return false;
}

}  // namespace

PoseDataset::Ptr openDataset(const std::string& path, const std::string& split) {
  const fs::path root(path);
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw IoError(path, "dataset folder not found");
  if (isLinemodPreprocessed(root)) return std::make_shared<LinemodPreprocessedDataset>(path, split);
  // BopDataset names the missing piece (models_info.json or the split folder) itself.
  if (fs::is_directory(root / "models", ec) || fs::is_directory(root / split, ec))
    return std::make_shared<BopDataset>(path, split);
  throw IoError(path, "not a dataset: expected a BOP root (models/models_info.json and a '" + split +
                          "' split folder) or a Linemod_preprocessed root (data/NN/ object folders)");
}

}  // namespace pcl_gaml::io
