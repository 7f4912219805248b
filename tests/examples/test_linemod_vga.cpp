// Linemod_preprocessed as it is, at full resolution: a generated VGA fixture written in that
// layout (640x480, LineMOD's camera, depth in mm, 3-channel masks, object 02's gt.yml listing
// another object too, models in mm) is read, and the few-shot protocol runs on it with every
// frame searched at the training scale.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <opencv2/imgproc.hpp>

#include "examples_fixture.h"
#include "example_common.h"
#include "linemod_fewshot.h"
#include "pcl_gaml/io/bop.h"
#include "pcl_gaml/io/image.h"
#include "pcl_gaml/io/linemod_preprocessed.h"
#include "pcl_gaml/io/ply.h"

namespace gaml_examples {
namespace {

namespace fs = std::filesystem;

std::string gtEntry(const pcl_gaml::Pose& pose, const cv::Rect& box, int obj_id) {
  char buf[512];
  const Eigen::Matrix3d& R = pose.R;
  std::snprintf(buf, sizeof(buf),
                "- cam_R_m2c: [%.8f, %.8f, %.8f, %.8f, %.8f, %.8f, %.8f, %.8f, %.8f]\n"
                "  cam_t_m2c: [%.4f, %.4f, %.4f]\n  obj_bb: [%d, %d, %d, %d]\n  obj_id: %d\n",
                R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2), 1000 * pose.t.x(),
                1000 * pose.t.y(), 1000 * pose.t.z(), box.x, box.y, box.width, box.height, obj_id);
  return buf;
}

/// Objects 1 (mug) and 2 (laptop), 5 VGA frames each (0-2 train, 3-4 test).
std::string writeLinemodTree(const std::string& tmp) {
  pcl_gaml::synth::DatasetConfig c;
  c.out = tmp + "/bop_vga";
  c.scene.camera = pcl_gaml::CameraIntrinsics::linemod();
  c.scene.min_object_pixels = 70;
  c.scene.max_object_pixels = 140;
  c.scene.noise.sensor = true;
  c.categories = {"mug", "laptop"};
  c.objects_per_category = 1;
  c.images_per_object = 5;
  c.split = "test";
  c.seed = 3;
  c.threads = 1;
  c.depth_scale_mm = 1.0;
  pcl_gaml::synth::DatasetGenerator(c).run();
  const pcl_gaml::io::BopDataset bop(c.out, "test");
  const std::string root = tmp + "/Linemod_preprocessed";
  fs::create_directories(root + "/models");
  std::ofstream models_info(root + "/models/models_info.yml");
  for (int id : {1, 2}) {
    char nn[8];
    std::snprintf(nn, sizeof(nn), "%02d", id);
    const std::string d = root + "/data/" + nn + "/";
    for (const char* sub : {"rgb", "depth", "mask"}) fs::create_directories(d + sub);
    std::string gt;
    const auto keys = bop.imagesOf(id);
    for (size_t f = 0; f < keys.size(); ++f) {
      const pcl_gaml::AnnotatedView v = bop.loadView(keys[f], id);
      char name[16];
      std::snprintf(name, sizeof(name), "%04d.png", static_cast<int>(f));
      pcl_gaml::io::writeImage(d + "rgb/" + name, v.frame.rgb);
      cv::Mat mm;
      v.frame.depth.convertTo(mm, CV_16UC1, 1000.0);
      pcl_gaml::io::writeImage(d + "depth/" + name, mm);
      cv::Mat mask3;
      cv::cvtColor(v.visible_mask, mask3, cv::COLOR_GRAY2BGR);
      pcl_gaml::io::writeImage(d + "mask/" + name, mask3);
      gt += std::to_string(f) + ":\n";
      // As in LineMOD's folder 02, the frame lists another object before this one.
      if (id == 2) gt += gtEntry(v.object_to_camera * pcl_gaml::Pose(Eigen::Matrix3d::Identity(), {0.3, 0, 0}), {0, 0, 5, 5}, 1);
      gt += gtEntry(v.object_to_camera, cv::boundingRect(v.visible_mask), id);
    }
    std::ofstream(d + "gt.yml") << gt;
    std::ofstream(d + "train.txt") << "0\n1\n2\n";
    std::ofstream(d + "test.txt") << "3\n4\n";
    const pcl_gaml::ObjectModel model = bop.loadModel(id);
    pcl_gaml::TriangleMesh mesh = model.mesh;
    mesh.scale(1000.f);
    pcl_gaml::io::writePly(root + "/models/obj_" + nn + ".ply", mesh);
    const Eigen::Vector3f lo = 1000 * model.bbox.min(), size = 1000 * model.bbox.sizes();
    models_info << id << ": {diameter: " << 1000 * model.diameter << ", min_x: " << lo.x() << ", min_y: " << lo.y()
                << ", min_z: " << lo.z() << ", size_x: " << size.x() << ", size_y: " << size.y()
                << ", size_z: " << size.z() << "}\n";
  }
  return root;
}

TEST(LinemodVga, FullResolutionFramesAreReadAndSearchedAtTheTrainingScale) {
  const auto& data = testing::exampleData();
  const std::string root = writeLinemodTree(data.tmp);
  const pcl_gaml::io::LinemodPreprocessedDataset lm(root, "test");
  ASSERT_EQ(lm.objectIds(), (std::vector<int>{1, 2}));
  const auto keys = lm.imagesOf(2);
  ASSERT_EQ(keys.size(), 2u);
  const pcl_gaml::AnnotatedView target = lm.loadView(keys[0], 2);
  EXPECT_EQ(target.frame.rgb.cols, 640);
  EXPECT_EQ(target.frame.depth.rows, 480);
  // Depth in mm comes back in metres, at the posed object's distance.
  const double z = target.object_to_camera.t.z();
  const cv::Rect box = cv::boundingRect(target.visible_mask);
  const float d = target.frame.depth.at<float>(box.y + box.height / 2, box.x + box.width / 2);
  EXPECT_GT(d, z - lm.loadModel(2).diameter);
  EXPECT_LT(d, z + lm.loadModel(2).diameter);

  // The estimator registers from full-resolution views and estimates in one, zoomed.
  auto estimator = makeEstimator(data.model);
  const pcl_gaml::io::LinemodPreprocessedDataset train(root, "train");
  std::vector<pcl_gaml::AnnotatedView> views;
  for (const auto& k : train.imagesOf(2)) views.push_back(train.loadView(k, 2));
  estimator->setContext(views, lm.loadModel(2));
  estimator->setInputFrame(target.frame);
  estimator->setSegmentationMask(target.visible_mask);
  const pcl_gaml::GamlPoseResult r = estimator->estimate();
  EXPECT_TRUE(r.zoomed);
  ASSERT_FALSE(r.object_indices.empty());
  for (auto i : r.object_indices) ASSERT_NE(target.visible_mask.at<uchar>(i / 640, i % 640), 0);

  // And the example's protocol runs on the tree as it is.
  LinemodFewshotOptions o;
  o.data = root;
  o.objects = {1, 2};
  o.views = 3;
  o.gt_segmentation = true;
  const LinemodFewshotReport report = runLinemodFewshot(o, *estimator);
  ASSERT_EQ(report.objects.size(), 2u);
  EXPECT_EQ(report.objects[0].targets, 2);
  EXPECT_EQ(report.objects[1].targets, 2);
}

}  // namespace
}  // namespace gaml_examples
