#pragma once
/// \file bop.h
/// The BOP format (https://bop.felk.cvut.cz): reader and writer.
///
/// Layout: root/models/obj_XXXXXX.ply (mm) + models_info.json;
///         root/<split>/XXXXXX/{rgb,depth,mask_visib}/ + scene_gt.json, scene_gt_info.json,
///         scene_camera.json. LineMOD's BOP form ("lm") loads as it is.
/// pcl_gaml extensions, ignored by other BOP tools:
///  - models_info.json may hold "keypoints": 9 [x,y,z] in mm, the canonical keypoints;
///  - root/categories.json maps obj_id (as a string) to a category name;
///  - scene_camera.json entries may hold "width" and "height" (BopWriter writes them).
///
/// Reading:
///  - symmetries_discrete (4x4 row-major, translation in mm) and symmetries_continuous ("axis",
///    "offset" in mm) fill ObjectModel::symmetry (metres); the object is symmetric when either
///    is non-empty. A rotation off by more than 1e-3 or a last row other than 0 0 0 1 is a
///    FormatError naming the entry ("7/symmetries_discrete/1"); rotations are re-orthonormalised;
///  - the image size is the scene_camera.json "width"/"height", else root/camera_<sensor>.json
///    for a split "<type>_<sensor>" (T-LESS), else root/camera.json, else the rgb image's own;
///  - rgb/XXXXXX.png, else rgb/XXXXXX.jpg (train_pbr);
///  - a scene folder without scene_gt.json is incomplete and skipped; scene_gt_info.json is
///    optional (visible_fraction is then -1);
///  - every error names the file and the field, e.g. "scene_gt.json: field '3/0/cam_R_m2c'".
/// Writing:
///  - ObjectModel::symmetry is written as BOP's symmetries_discrete / symmetries_continuous
///    (rotation entries and axes rounded to 1e-9); a model with `symmetric` set but no
///    symmetry is refused (InvalidInput): BOP has no "symmetric, but unknown how";
///  - model quantities in mm are rounded to 1e-5 mm; poses are written at full double precision;
///  - visib_fract is GtInstance::visible_fraction, else px_count_visib / px_count_all from the
///    full mask, else -1 (unknown); bbox_obj and px_count_all only when full masks are given;
///  - the output is a function of the input only (same input, same bytes).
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
  /// Writes BOP's dataset-level camera.json (nominal intrinsics and image size), which BOP tools
  /// expect. BopDataset does not need it: writeScene stores every image's camera and size.
  void writeCamera(const CameraIntrinsics& camera, double depth_scale_mm = 0.1) const;
  /// Writes split/XXXXXX/ with rgb, depth, masks and the three scene JSONs. Throws InvalidInput
  /// before writing anything when a frame fails RgbdFrame::validate, masks are missing or not
  /// frame-sized CV_8UC1, or an im_id repeats; and while writing when a depth does not fit
  /// 16 bits (max 65535 * depth_scale_mm, 6.55 m at 0.1 mm). The scene then stays incomplete.
  void writeScene(const std::string& split, int scene_id, const std::vector<BopImageRecord>& images,
                  double depth_scale_mm = 0.1) const;
  /// True when split/XXXXXX/scene_gt.json exists (the scene was written completely).
  bool sceneComplete(const std::string& split, int scene_id) const;

 private:
  std::string root_;
};

}  // namespace pcl_gaml::io
