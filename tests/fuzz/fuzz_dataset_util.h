#pragma once
// Minimal valid BOP and Linemod_preprocessed folders for the dataset harnesses: the harness
// lays one out once per process, then each input replaces one of its files and the whole
// dataset is read (index, models, frames, masks), as gaml's commands read it.
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "fuzz_util.h"
#include "pcl_gaml/io/bop.h"
#include "pcl_gaml/io/linemod_preprocessed.h"

namespace gaml_fuzz {

// A tetrahedron in mm: the model of both layouts.
inline const char* const kTinyPly =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n40 0 0\n0 40 0\n0 0 40\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

inline void writeFrameImages(const std::string& rgb, const std::string& depth, const std::string& mask) {
  cv::imwrite(pathOf(rgb), cv::Mat(6, 8, CV_8UC3, cv::Scalar(10, 20, 30)));
  cv::imwrite(pathOf(depth), cv::Mat(6, 8, CV_16UC1, cv::Scalar(7000)));
  cv::imwrite(pathOf(mask), cv::Mat(6, 8, CV_8UC1, cv::Scalar(255)));
}

/// Reads every part of a dataset; any pcl_gaml::Error is a refusal.
inline void readAll(const pcl_gaml::io::PoseDataset& ds) {
  ds.categories();
  for (const int id : ds.objectIds()) run([&] { ds.loadModel(id); });
  for (const auto& key : ds.images()) {
    const auto gts = ds.groundTruth(key);
    run([&] { ds.loadFrame(key); });
    for (size_t g = 0; g < gts.size(); ++g) run([&] { ds.loadVisibleMask(key, static_cast<int>(g)); });
  }
}

/// BOP: root/models/{models_info.json,obj_000001.ply}, root/train/000000/{scene_*.json, images}.
/// `fuzzed` is the path (relative to the root) that gets the input.
inline int fuzzBop(const std::string& fuzzed, const uint8_t* data, size_t size) {
  static const std::string root = [] {
    writeFile(pathOf("bop/models/models_info.json"),
              "{\"1\": {\"diameter\": 69.3, \"min_x\": 0, \"min_y\": 0, \"min_z\": 0, \"size_x\": 40, "
              "\"size_y\": 40, \"size_z\": 40}}");
    writeFile(pathOf("bop/models/obj_000001.ply"), kTinyPly);
    writeFile(pathOf("bop/categories.json"), "{\"1\": \"tetra\"}");
    writeFile(pathOf("bop/train/000000/scene_gt.json"),
              "{\"0\": [{\"cam_R_m2c\": [1, 0, 0, 0, 1, 0, 0, 0, 1], \"cam_t_m2c\": [0, 0, 700], \"obj_id\": 1}]}");
    writeFile(pathOf("bop/train/000000/scene_camera.json"),
              "{\"0\": {\"cam_K\": [52.5, 0, 3.5, 0, 51, 2.5, 0, 0, 1], \"depth_scale\": 0.1, \"width\": 8, "
              "\"height\": 6}}");
    writeFile(pathOf("bop/train/000000/scene_gt_info.json"), "{\"0\": [{\"visib_fract\": 0.8}]}");
    writeFrameImages("bop/train/000000/rgb/000000.png", "bop/train/000000/depth/000000.png",
                     "bop/train/000000/mask_visib/000000_000000.png");
    return (workDir() / "bop").string();
  }();
  writeFile(root + "/" + fuzzed, data, size);
  return run([] { readAll(pcl_gaml::io::BopDataset(root, "train")); });
}

/// Linemod_preprocessed: root/models/{models_info.yml,obj_01.ply}, root/data/01/{gt.yml,info.yml,
/// train.txt,rgb,depth,mask}.
inline int fuzzLinemod(const std::string& fuzzed, const uint8_t* data, size_t size) {
  static const std::string root = [] {
    writeFile(pathOf("lm/models/models_info.yml"),
              "1: {diameter: 69.3, min_x: 0, min_y: 0, min_z: 0, size_x: 40, size_y: 40, size_z: 40}\n");
    writeFile(pathOf("lm/models/obj_01.ply"), kTinyPly);
    writeFile(pathOf("lm/data/01/gt.yml"),
              "0:\n- cam_R_m2c: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n  cam_t_m2c: [0, 0, 700]\n  obj_bb: [1, 1, 4, 4]\n"
              "  obj_id: 1\n");
    writeFile(pathOf("lm/data/01/info.yml"),
              "0:\n  cam_K: [572.4, 0, 325.3, 0, 573.6, 242.0, 0, 0, 1]\n  depth_scale: 1.0\n");
    writeFile(pathOf("lm/data/01/train.txt"), "0\n");
    writeFrameImages("lm/data/01/rgb/0000.png", "lm/data/01/depth/0000.png", "lm/data/01/mask/0000.png");
    return (workDir() / "lm").string();
  }();
  writeFile(root + "/" + fuzzed, data, size);
  return run([] { readAll(pcl_gaml::io::LinemodPreprocessedDataset(root, "train")); });
}

}  // namespace gaml_fuzz
