#pragma once
/// \file bop.h
/// The BOP format (https://bop.felk.cvut.cz): reader and writer.
///
/// Layout: root/models/obj_XXXXXX.ply (mm) + models_info.json;
///         root/<split>/XXXXXX/{rgb,depth,mask_visib}/ + scene_gt.json, scene_gt_info.json,
///         scene_camera.json. LineMOD's BOP form ("lm") loads as it is.
/// pcl_gaml extensions, ignored by other BOP tools:
///  - models_info.json may hold "keypoints": 9 [x,y,z] in mm, the canonical keypoints;
///  - root/categories.json maps obj_id (as a string) to a category name.
#include "pcl_gaml/io/dataset.h"

namespace pcl_gaml::io {

class BopDataset : public PoseDataset {
 public:
  /// Reads models_info.json and the split's scene folders (index only; images load lazily).
  /// `split` may also be "train_pbr", "test_primesense", ... any folder under root.
  BopDataset(const std::string& root, const std::string& split);

  std::vector<int> objectIds() const override;
  ObjectModel loadModel(int obj_id) const override;
  std::vector<ImageKey> images() const override;
  std::vector<GtInstance> groundTruth(const ImageKey& key) const override;
  RgbdFrame loadFrame(const ImageKey& key) const override;
  cv::Mat loadVisibleMask(const ImageKey& key, int gt_index) const override;
  std::map<int, std::string> categories() const override;

  const std::string& root() const { return root_; }
  const std::string& split() const { return split_; }

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
  std::string root_, split_;
};

/// One rendered or captured image to write.
struct BopImageRecord {
  int im_id = 0;
  RgbdFrame frame;
  std::vector<GtInstance> gt;
  std::vector<cv::Mat> visible_masks;  ///< one per gt, CV_8UC1
  std::vector<cv::Mat> full_masks;     ///< optional (BOP's mask/), one per gt or empty
};

/// Writes BOP datasets. Every file is written atomically; scene JSONs are written last, so a
/// scene folder with scene_gt.json is complete (that is how resumable generators skip it).
class BopWriter {
 public:
  explicit BopWriter(std::string root);
  /// Writes models/obj_XXXXXX.ply (in mm) for one model.
  void writeModel(const ObjectModel& model) const;
  /// Writes models/models_info.json for all models (diameter, extents, keypoints, symmetry).
  void writeModelsInfo(const std::vector<ObjectModel>& models) const;
  void writeCategories(const std::map<int, std::string>& categories) const;
  /// Writes split/XXXXXX/ with rgb, depth, masks and the three scene JSONs.
  void writeScene(const std::string& split, int scene_id, const std::vector<BopImageRecord>& images,
                  double depth_scale_mm = 0.1) const;
  /// True when split/XXXXXX/scene_gt.json exists (the scene was written completely).
  bool sceneComplete(const std::string& split, int scene_id) const;

 private:
  std::string root_;
};

}  // namespace pcl_gaml::io
