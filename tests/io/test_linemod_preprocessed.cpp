#include <gtest/gtest.h>

#include <cstdio>

#include "../core/test_meshes.h"
#include "io_test_util.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/bop.h"
#include "pcl_gaml/io/image.h"
#include "pcl_gaml/io/linemod_preprocessed.h"
#include "pcl_gaml/io/ply.h"
#include "pcl_gaml/keypoints.h"

using namespace pcl_gaml;
using namespace gaml_test;

namespace {

const char* kGt01 = R"(0:
- cam_R_m2c: [0.09630630, 0.99404401, 0.05100790, 0.57332098, -0.01350810, -0.81922001, -0.81365103, 0.10814000, -0.57120699]
  cam_t_m2c: [-105.35775150, -117.52119142, 1014.87701320]
  obj_bb: [244, 150, 44, 58]
  obj_id: 1
1:
- cam_R_m2c: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
  cam_t_m2c: [10.0, -20.0, 800.0]
  obj_bb: [1, 2, 3, 4]
  obj_id: 1
2:
- cam_R_m2c: [0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]
  cam_t_m2c: [0.0, 0.0, 650.5]
  obj_bb: [1, 2, 3, 4]
  obj_id: 1
)";

// data/02/gt.yml lists every object of the frame; only obj_id 2 belongs to folder 02.
const char* kGt02 = R"(0:
- cam_R_m2c: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
  cam_t_m2c: [1.0, 1.0, 1000.0]
  obj_bb: [1, 2, 3, 4]
  obj_id: 1
- cam_R_m2c: [0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0]
  cam_t_m2c: [50.0, 60.0, 1100.0]
  obj_bb: [1, 2, 3, 4]
  obj_id: 2
- cam_R_m2c: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
  cam_t_m2c: [3.0, 3.0, 900.0]
  obj_bb: [1, 2, 3, 4]
  obj_id: 5
)";

/// A Linemod_preprocessed tree: objects 01 (frames 0-2) and 02 (frame 0), models in mm.
struct LinemodTree {
  std::string root;
  explicit LinemodTree(const std::string& r) : root(r) {
    writeBytes(root + "/data/01/gt.yml", kGt01);
    writeBytes(root + "/data/01/info.yml",
               "1:\n  cam_K: [600.0, 0.0, 320.0, 0.0, 610.0, 240.0, 0.0, 0.0, 1.0]\n  depth_scale: 1.0\n");
    writeBytes(root + "/data/01/train.txt", "0000\n0002\n");
    writeBytes(root + "/data/01/test.txt", "0001\r\n\n");
    writeBytes(root + "/data/02/gt.yml", kGt02);
    writeBytes(root + "/data/02/train.txt", "0\n");
    writeBytes(root + "/data/02/test.txt", "");
    for (int f = 0; f < 3; ++f) frame("01", f, 700 + 100 * f);
    frame("02", 0, 1100);
    io::writePly(root + "/models/obj_01.ply", makeBox({-37.9f, -38.7f, -45.9f}, {37.9f, 38.7f, 45.9f}));
    io::writePly(root + "/models/obj_02.ply", makeBox({-10, -20, -30}, {10, 20, 30}));
    writeBytes(root + "/models/models_info.yml",
               "1: {diameter: 102.09865663, min_x: -37.93430000, min_y: -38.79960000, min_z: -45.88450000, "
               "size_x: 75.86860000, size_y: 77.59920000, size_z: 91.76900000}\n");
  }
  void frame(const std::string& obj, int f, int depth_mm) const {
    char name[16];
    std::snprintf(name, sizeof(name), "%04d.png", f);
    const std::string d = root + "/data/" + obj + "/";
    io::writeImage(d + "rgb/" + name, cv::Mat(480, 640, CV_8UC3, cv::Scalar(f, 2, 3)));
    cv::Mat depth(480, 640, CV_16UC1, cv::Scalar(0));
    depth(cv::Rect(300, 200, 40, 30)).setTo(depth_mm);
    io::writeImage(d + "depth/" + name, depth);
    // 3-channel mask, as Linemod_preprocessed stores them.
    cv::Mat mask(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
    mask(cv::Rect(300, 200, 20, 10)).setTo(cv::Scalar(255, 255, 255));
    mask(cv::Rect(320, 200, 5, 10)).setTo(cv::Scalar(0, 0, 9));
    io::writeImage(d + "mask/" + name, mask);
  }
};

}  // namespace

TEST(LinemodPreprocessed, NamesAndSymmetry) {
  EXPECT_EQ(io::linemodObjectName(1), "ape");
  EXPECT_EQ(io::linemodObjectName(2), "benchvise");
  EXPECT_EQ(io::linemodObjectName(8), "driller");
  EXPECT_EQ(io::linemodObjectName(10), "eggbox");
  EXPECT_EQ(io::linemodObjectName(12), "holepuncher");
  EXPECT_EQ(io::linemodObjectName(15), "phone");
  EXPECT_THROW(io::linemodObjectName(0), InvalidInput);
  EXPECT_THROW(io::linemodObjectName(16), InvalidInput);
  for (int id = 1; id <= 15; ++id) EXPECT_EQ(io::linemodIsSymmetric(id), id == 10 || id == 11) << id;
}

TEST(LinemodPreprocessed, LoadsPosesInMetresImagesAndSplits) {
  TempDir dir;
  const LinemodTree tree(dir("Linemod_preprocessed"));
  const io::LinemodPreprocessedDataset train(tree.root, "train");
  EXPECT_EQ(train.objectIds(), (std::vector<int>{1, 2}));
  EXPECT_EQ(train.images(), (std::vector<io::ImageKey>{{1, 0}, {1, 2}, {2, 0}}));
  const io::LinemodPreprocessedDataset test(tree.root, "test");
  EXPECT_EQ(test.images(), (std::vector<io::ImageKey>{{1, 1}}));
  const io::LinemodPreprocessedDataset all(tree.root, "all");
  EXPECT_EQ(all.images().size(), 4u);

  auto gt = train.groundTruth({1, 0});
  ASSERT_EQ(gt.size(), 1u);
  EXPECT_EQ(gt[0].obj_id, 1);
  EXPECT_EQ(gt[0].gt_index, 0);
  EXPECT_DOUBLE_EQ(gt[0].visible_fraction, -1.0);
  EXPECT_NEAR(gt[0].object_to_camera.t.x(), -0.10535775150, 1e-12);
  EXPECT_NEAR(gt[0].object_to_camera.t.z(), 1.01487701320, 1e-12);
  EXPECT_NEAR(gt[0].object_to_camera.R(1, 2), -0.81922001, 1e-12);
  // Folder 02 keeps only the obj_id 2 entry.
  gt = train.groundTruth({2, 0});
  ASSERT_EQ(gt.size(), 1u);
  EXPECT_EQ(gt[0].obj_id, 2);
  EXPECT_TRUE(gt[0].object_to_camera.t.isApprox(Eigen::Vector3d(0.05, 0.06, 1.1), 1e-12));
  EXPECT_DOUBLE_EQ(gt[0].object_to_camera.R(0, 1), 1.0);

  const RgbdFrame f = train.loadFrame({1, 2});
  EXPECT_EQ(f.rgb.type(), CV_8UC3);
  EXPECT_EQ(f.rgb.at<cv::Vec3b>(0, 0), cv::Vec3b(2, 2, 3));
  EXPECT_FLOAT_EQ(f.depth.at<float>(210, 310), 0.9f);
  EXPECT_EQ(f.depth.at<float>(0, 0), 0.f);
  EXPECT_TRUE(f.camera.K.isApprox(CameraIntrinsics::linemod().K));
  EXPECT_EQ(f.camera.width, 640);
  // info.yml gives frame 1 its own K.
  const RgbdFrame f1 = test.loadFrame({1, 1});
  EXPECT_DOUBLE_EQ(f1.camera.fx(), 600.0);
  EXPECT_DOUBLE_EQ(f1.camera.fy(), 610.0);

  const cv::Mat mask = train.loadVisibleMask({1, 0}, 0);
  ASSERT_EQ(mask.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(mask), 250);  // both rectangles: any non-zero channel counts
  EXPECT_THROW(train.loadVisibleMask({1, 0}, 1), InvalidInput);
  EXPECT_THROW(train.groundTruth({1, 1}), InvalidInput);  // frame 1 is in test, not train

  const AnnotatedView view = train.loadView({2, 0}, 2);
  EXPECT_EQ(view.object_id, 2);
  EXPECT_FLOAT_EQ(view.frame.depth.at<float>(210, 310), 1.1f);
  EXPECT_THROW(train.loadView({2, 0}, 5), NotFound);

  EXPECT_EQ(train.categories(), (std::map<int, std::string>{{1, "ape"}, {2, "benchvise"}}));
}

TEST(LinemodPreprocessed, ModelsInMetres) {
  TempDir dir;
  const LinemodTree tree(dir("lm"));
  const io::LinemodPreprocessedDataset ds(tree.root, "train");
  const ObjectModel ape = ds.loadModel(1);
  EXPECT_EQ(ape.name, "ape");
  EXPECT_FALSE(ape.symmetric);
  EXPECT_NEAR(ape.diameter, 0.10209865663, 1e-12);  // models_info.yml
  EXPECT_NEAR(ape.bbox.min().x(), -0.0379343f, 1e-7f);
  EXPECT_NEAR(ape.bbox.max().z(), -0.0458845f + 0.091769f, 1e-7f);
  EXPECT_NEAR(ape.mesh.boundingBox().max().x(), 0.0379f, 1e-6f);
  const Keypoints kp = computeKeypoints(ape.mesh, 0);
  for (int k = 0; k < kNumKeypoints; ++k) EXPECT_EQ(ape.keypoints[k], kp[k]);
  // No models_info.yml entry: diameter and box come from the mesh.
  const ObjectModel vise = ds.loadModel(2);
  EXPECT_EQ(vise.name, "benchvise");
  EXPECT_NEAR(vise.diameter, std::sqrt(0.02 * 0.02 + 0.04 * 0.04 + 0.06 * 0.06), 1e-6);
  EXPECT_NEAR(vise.bbox.max().y(), 0.02f, 1e-7f);
  EXPECT_THROW(ds.loadModel(7), IoError);  // no obj_07.ply
}

TEST(LinemodPreprocessed, EggboxAndGlueAreSymmetricByIdWithTheirMeshsTransforms) {
  TempDir dir;
  const LinemodTree tree(dir("lm"));
  // An eggbox-like box (3 half turns) and a "glue" whose mesh shows no symmetry.
  io::writePly(tree.root + "/models/obj_10.ply", makeBox({-50, -90, -40}, {50, 90, 30}));
  TriangleMesh l = makeBox({0, 0, 0}, {120, 40, 30});
  l.append(makeBox({0, 40, 0}, {30, 90, 30}));
  io::writePly(tree.root + "/models/obj_11.ply", l);
  const io::LinemodPreprocessedDataset ds(tree.root, "train");
  const ObjectModel eggbox = ds.loadModel(10);
  EXPECT_TRUE(eggbox.symmetric);
  EXPECT_EQ(eggbox.symmetry.discrete.size(), 3u) << eggbox.symmetry.describe();
  const ObjectModel glue = ds.loadModel(11);
  EXPECT_TRUE(glue.symmetric);  // the protocol's flag stays
  EXPECT_TRUE(glue.symmetry.empty());
  // The protocol's other objects are not searched for symmetries (obj_02 is a box too).
  const ObjectModel vise = ds.loadModel(2);
  EXPECT_FALSE(vise.symmetric);
  EXPECT_TRUE(vise.symmetry.empty());
}

TEST(LinemodPreprocessed, ErrorsNameTheFileAndTheField) {
  TempDir dir;
  const LinemodTree tree(dir("lm"));
  const std::string d1 = tree.root + "/data/01/";
  auto construct = [&] { io::LinemodPreprocessedDataset(tree.root, "train"); };

  writeBytes(d1 + "train.txt", "0000\n0005\n");
  auto e = formatErrorOf(construct);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->path(), d1 + "train.txt");
  EXPECT_EQ(e->field(), "line 2");
  writeBytes(d1 + "train.txt", "0000\nzero\n");
  e = formatErrorOf(construct);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field(), "line 2");
  writeBytes(d1 + "train.txt", "0000\n0002\n");

  std::string gt = kGt01;
  gt.replace(gt.find("  cam_t_m2c: [10.0"), 2, "  x");
  writeBytes(d1 + "gt.yml", gt);
  e = formatErrorOf(construct);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->path(), d1 + "gt.yml");
  EXPECT_EQ(e->field(), "1/0/cam_t_m2c");
  gt = kGt01;
  const std::string identity = "[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]";
  gt.replace(gt.find(identity), identity.size(), "[1.0, 0.0, 0.0]");
  writeBytes(d1 + "gt.yml", gt);
  e = formatErrorOf(construct);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field(), "1/0/cam_R_m2c");
  EXPECT_PRED2(contains, e->what(), "expected 9 numbers, got 3");
  writeBytes(d1 + "gt.yml", "0: [unclosed\n");
  e = formatErrorOf(construct);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field(), "yaml");
  writeBytes(d1 + "gt.yml", kGt01);

  std::string gt2 = kGt02;
  gt2.replace(gt2.find("obj_id: 2"), 9, "obj_id: 4");
  writeBytes(tree.root + "/data/02/gt.yml", gt2);
  e = formatErrorOf(construct);
  ASSERT_TRUE(e);
  EXPECT_PRED2(contains, e->what(), "obj_id 2");
  writeBytes(tree.root + "/data/02/gt.yml", kGt02);

  writeBytes(tree.root + "/models/models_info.yml", "1: {diameter: 10.0}\n");
  e = formatErrorOf(construct);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field(), "1/min_x");
  fs::remove(tree.root + "/models/models_info.yml");  // optional: diameters then come from the meshes
  EXPECT_NO_THROW(construct());

  fs::remove(d1 + "train.txt");
  EXPECT_PRED2(contains, messageOf<IoError>(construct), "train.txt");
  EXPECT_PRED2(contains, messageOf<IoError>([&] { io::LinemodPreprocessedDataset(dir("none"), "train"); }),
               "data");

  // Image sizes are checked against LineMOD's 640x480 camera.
  const io::LinemodPreprocessedDataset ds(tree.root, "test");
  io::writeImage(d1 + "rgb/0001.png", cv::Mat(240, 320, CV_8UC3, cv::Scalar(0, 0, 0)));
  e = formatErrorOf([&] { ds.loadFrame({1, 1}); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->path(), d1 + "rgb/0001.png");
}
