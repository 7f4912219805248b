#include <gtest/gtest.h>

#include "../core/test_meshes.h"
#include "io_test_util.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/bop.h"
#include "pcl_gaml/io/dataset.h"
#include "pcl_gaml/io/linemod_preprocessed.h"

using namespace pcl_gaml;
using namespace gaml_test;

namespace {

void writeTinyBop(const std::string& root) {
  ObjectModel m;
  m.id = 1;
  m.mesh = makeBox({0, 0, 0}, {0.1f, 0.1f, 0.1f});
  m.updateFromMesh(true);
  io::BopImageRecord r;
  r.frame.camera = CameraIntrinsics::fromFocal(20, 20, 4, 3, 8, 6);
  r.frame.rgb = cv::Mat(6, 8, CV_8UC3, cv::Scalar(1, 2, 3));
  r.frame.depth = cv::Mat(6, 8, CV_32FC1, cv::Scalar(0.5f));
  io::GtInstance gt;
  gt.obj_id = 1;
  r.gt.push_back(gt);
  r.visible_masks.push_back(cv::Mat(6, 8, CV_8UC1, cv::Scalar(255)));
  const io::BopWriter w(root);
  w.writeModel(m);
  w.writeModelsInfo({m});
  w.writeScene("test", 1, {r});
}

void writeTinyLinemod(const std::string& root) {
  writeBytes(
      root + "/data/04/gt.yml",
      "0:\n- cam_R_m2c: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n  cam_t_m2c: [0, 0, 500]\n  obj_bb: [0, 0, 1, 1]\n"
      "  obj_id: 4\n");
  writeBytes(root + "/data/04/test.txt", "0\n");
}

}  // namespace

TEST(OpenDataset, DetectsBop) {
  TempDir dir;
  writeTinyBop(dir("bop"));
  const io::PoseDataset::Ptr ds = io::openDataset(dir("bop"), "test");
  ASSERT_NE(dynamic_cast<io::BopDataset*>(ds.get()), nullptr);
  EXPECT_EQ(ds->images(), (std::vector<io::ImageKey>{{1, 0}}));
  EXPECT_EQ(ds->loadView({1, 0}, 1).visible_mask.rows, 6);
  // A BOP root without the asked-for split says which folder is missing.
  EXPECT_PRED2(contains, messageOf<IoError>([&] { io::openDataset(dir("bop"), "train_pbr"); }), "train_pbr");
}

TEST(OpenDataset, DetectsLinemodPreprocessed) {
  TempDir dir;
  writeTinyLinemod(dir("Linemod_preprocessed"));
  const io::PoseDataset::Ptr ds = io::openDataset(dir("Linemod_preprocessed"), "test");
  ASSERT_NE(dynamic_cast<io::LinemodPreprocessedDataset*>(ds.get()), nullptr);
  EXPECT_EQ(ds->images(), (std::vector<io::ImageKey>{{4, 0}}));
  EXPECT_NEAR(ds->groundTruth({4, 0})[0].object_to_camera.t.z(), 0.5, 1e-12);
  EXPECT_EQ(ds->imagesOf(4).size(), 1u);
  EXPECT_TRUE(ds->imagesOf(1).empty());
}

TEST(OpenDataset, NeitherLayoutIsAnIoErrorSayingWhatWasExpected) {
  TempDir dir;
  fs::create_directories(dir("empty/data/not_a_number"));
  const std::string msg = messageOf<IoError>([&] { io::openDataset(dir("empty"), "test"); });
  EXPECT_PRED2(contains, msg, dir("empty"));
  EXPECT_PRED2(contains, msg, "BOP");
  EXPECT_PRED2(contains, msg, "Linemod_preprocessed");
  EXPECT_PRED2(contains, messageOf<IoError>([&] { io::openDataset(dir("missing"), "test"); }), "missing");
}
