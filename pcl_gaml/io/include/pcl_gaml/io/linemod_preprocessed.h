#pragma once
/// \file linemod_preprocessed.h
/// The "Linemod_preprocessed" layout used by DenseFusion, PVN3D and FFB6D:
///   root/data/NN/{rgb,depth,mask}/XXXX.png, gt.yml, info.yml (optional), train.txt, test.txt
///   root/models/obj_NN.ply (mm), models_info.yml
/// Each object folder NN is one "scene" (scene_id = NN); im_id is the frame number.
/// Depth is in mm; the camera is LineMOD's unless info.yml gives cam_K.
/// Symmetry follows the LineMOD protocol: eggbox (10) and glue (11) are `symmetric` by id, and
/// get ObjectModel::symmetry from their mesh (detectSymmetries with tolerance 0.02 and
/// percentile_tolerance 0.06, for a scan); the flag stays even when the scan shows none.
#include "pcl_gaml/io/dataset.h"

namespace pcl_gaml::io {

class LinemodPreprocessedDataset : public PoseDataset {
 public:
  /// `split` is "train" or "test" (the NN/train.txt or NN/test.txt lists); "all" takes every
  /// frame in gt.yml.
  LinemodPreprocessedDataset(const std::string& root, const std::string& split);

  std::vector<int> objectIds() const override;
  ObjectModel loadModel(int obj_id) const override;
  std::vector<ImageKey> images() const override;
  std::vector<GtInstance> groundTruth(const ImageKey& key) const override;
  RgbdFrame loadFrame(const ImageKey& key) const override;
  cv::Mat loadVisibleMask(const ImageKey& key, int gt_index) const override;
  /// LineMOD's objects have no categories here; returns the object names instead.
  std::map<int, std::string> categories() const override;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

/// LineMOD object names by id (1 ape ... 15 phone), and the symmetric ones (eggbox, glue).
std::string linemodObjectName(int obj_id);
bool linemodIsSymmetric(int obj_id);

}  // namespace pcl_gaml::io
