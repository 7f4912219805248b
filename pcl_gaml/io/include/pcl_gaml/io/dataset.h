#pragma once
/// \file dataset.h
/// A dataset of annotated RGB-D images, independent of its layout on disk.
/// BopDataset and LinemodPreprocessedDataset implement it.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pcl_gaml/annotated_view.h"
#include "pcl_gaml/object_model.h"

namespace pcl_gaml::io {

/// One image of the dataset.
struct ImageKey {
  int scene_id = 0;
  int im_id = 0;
  bool operator<(const ImageKey& o) const {
    return scene_id != o.scene_id ? scene_id < o.scene_id : im_id < o.im_id;
  }
  bool operator==(const ImageKey& o) const { return scene_id == o.scene_id && im_id == o.im_id; }
};

/// One annotated object instance in an image (BOP's scene_gt + scene_gt_info entry).
struct GtInstance {
  int obj_id = 0;
  int gt_index = 0;  ///< position in the image's scene_gt list (names the mask file)
  Pose object_to_camera;
  double visible_fraction = -1.0;  ///< -1 when the dataset does not say
};

class PoseDataset {
 public:
  using Ptr = std::shared_ptr<PoseDataset>;
  virtual ~PoseDataset() = default;

  /// Object ids that have a model, ascending.
  virtual std::vector<int> objectIds() const = 0;
  /// Model in metres, with diameter, box, symmetry and keypoints (stored ones when the
  /// dataset has them, else computed with seed 0). Throws FormatError/IoError.
  virtual ObjectModel loadModel(int obj_id) const = 0;
  /// Every image of the split, sorted.
  virtual std::vector<ImageKey> images() const = 0;
  virtual std::vector<GtInstance> groundTruth(const ImageKey& key) const = 0;
  virtual RgbdFrame loadFrame(const ImageKey& key) const = 0;
  /// Visible mask of one instance, CV_8UC1, frame-sized.
  virtual cv::Mat loadVisibleMask(const ImageKey& key, int gt_index) const = 0;
  /// Category of each object id (empty map when the dataset has none).
  virtual std::map<int, std::string> categories() const = 0;

  /// The images in which obj_id is annotated.
  std::vector<ImageKey> imagesOf(int obj_id) const;
  /// Frame + pose + visible mask of obj_id in one image; throws NotFound when absent.
  AnnotatedView loadView(const ImageKey& key, int obj_id) const;
};

/// Opens `path` as whichever layout it is: a BOP dataset root (models/ and a split
/// folder), or a Linemod_preprocessed root (data/NN/). `split` is "train"/"test" etc.
PoseDataset::Ptr openDataset(const std::string& path, const std::string& split);

}  // namespace pcl_gaml::io
