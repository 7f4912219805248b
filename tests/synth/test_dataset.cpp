// Dataset generator: byte-identical output for a seed (any thread count), resume, user meshes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "pcl_gaml/error.h"
#include "pcl_gaml/io/bop.h"
#include "pcl_gaml/synth/dataset_generator.h"
#include "pcl_gaml/synth/user_meshes.h"

namespace fs = std::filesystem;

namespace pcl_gaml::synth {
namespace {

std::string tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("gaml_synth_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p.string();
}

std::map<std::string, std::string> readTree(const std::string& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) {
      std::ifstream in(e.path(), std::ios::binary);
      std::stringstream ss;
      ss << in.rdbuf();
      files[fs::relative(e.path(), root).string()] = ss.str();
    }
  return files;
}

DatasetConfig smallConfig(const std::string& out, int threads) {
  DatasetConfig c;
  c.out = out;
  c.scene.preset = Preset::Occlusion;
  c.categories = {"mug", "laptop"};
  c.objects_per_category = 2;
  c.images_per_object = 2;
  c.seed = 5;
  c.threads = threads;
  return c;
}

TEST(Dataset, SameSeedIdenticalBytesAnyThreadCountAndResumes) {
  const std::string a = tempDir("a"), b = tempDir("b");
  const DatasetReport ra = DatasetGenerator(smallConfig(a, 1)).run();
  const DatasetReport rb = DatasetGenerator(smallConfig(b, 2)).run();
  EXPECT_EQ(ra.objects, 4);
  EXPECT_EQ(ra.scenes_written, 4);
  EXPECT_EQ(ra.images, 8);
  EXPECT_EQ(rb.scenes_written, 4);
  const auto fa = readTree(a), fb = readTree(b);
  ASSERT_GT(fa.size(), 20u);
  ASSERT_EQ(fa.size(), fb.size());
  for (const auto& [name, bytes] : fa) {
    ASSERT_TRUE(fb.count(name)) << name;
    EXPECT_TRUE(fb.at(name) == bytes) << name << " differs";
  }
  // A second run finds every scene complete and rewrites none of them.
  const DatasetReport again = DatasetGenerator(smallConfig(a, 2)).run();
  EXPECT_EQ(again.scenes_skipped, 4);
  EXPECT_EQ(again.scenes_written, 0);
  fs::remove_all(b);

  // Read it back: one gt per image (the scene's object), visib_fract in the occlusion range.
  const io::BopDataset ds(a, "train");
  EXPECT_EQ(ds.objectIds().size(), 4u);
  EXPECT_EQ(ds.categories().at(3), "laptop");
  for (const auto& key : ds.images()) {
    const auto gt = ds.groundTruth(key);
    ASSERT_EQ(gt.size(), 1u);
    EXPECT_EQ(gt[0].obj_id, key.scene_id);
    EXPECT_GE(gt[0].visible_fraction, 0.80);
    EXPECT_LE(gt[0].visible_fraction, 0.95);
  }
  fs::remove_all(a);
}

TEST(Dataset, PartsOfOneDatasetMakeTheFilesOfOneRun) {
  // What two ranks of `mpirun gaml synth` do: each writes its part into the same folder.
  const std::string whole = tempDir("whole"), split = tempDir("split");
  DatasetGenerator(smallConfig(whole, 1)).run();
  int scenes = 0;
  for (int part = 1; part >= 0; --part) {  // in either order
    DatasetConfig c = smallConfig(split, 1);
    c.part = part;
    c.parts = 2;
    const DatasetReport r = DatasetGenerator(c).run();
    EXPECT_EQ(r.objects, 4);
    EXPECT_EQ(r.scenes, 2);  // equal costs: two scenes each
    scenes += r.scenes_written;
  }
  EXPECT_EQ(scenes, 4);
  EXPECT_EQ(readTree(whole), readTree(split));
  DatasetConfig bad = smallConfig(split, 1);
  bad.part = 2;
  bad.parts = 2;
  EXPECT_THROW(DatasetGenerator(bad).run(), InvalidInput);
  fs::remove_all(whole);
  fs::remove_all(split);
}

TEST(Dataset, CopiesAreAnnotatedAsInstancesOfTheSameObject) {
  const std::string out = tempDir("copies");
  DatasetConfig c = smallConfig(out, 2);
  c.scene.preset = Preset::Pbr;
  c.scene.camera = CameraIntrinsics::linemod();
  c.scene.min_object_pixels = 60;
  c.scene.max_object_pixels = 110;
  c.scene.min_copies = 2;
  c.scene.max_copies = 3;
  c.categories = {"mug"};
  const DatasetReport r = DatasetGenerator(c).run();
  ASSERT_EQ(r.scenes_written, 2);
  const io::BopDataset ds(out, "train");
  for (const auto& key : ds.images()) {
    const auto gt = ds.groundTruth(key);
    ASSERT_GE(gt.size(), 2u);
    ASSERT_LE(gt.size(), 3u);
    for (size_t g = 0; g < gt.size(); ++g) {
      EXPECT_EQ(gt[g].obj_id, key.scene_id);
      EXPECT_EQ(gt[g].gt_index, static_cast<int>(g));
      const cv::Mat mask = ds.loadVisibleMask(key, gt[g].gt_index);
      EXPECT_GT(cv::countNonZero(mask), 50);
      // The pose puts the object's centre inside its own mask's box.
      const Eigen::Vector3d centre = gt[g].object_to_camera * ds.loadModel(key.scene_id).bbox.center().cast<double>();
      const Eigen::Vector2d uv = c.scene.camera.project(centre);
      const cv::Rect box = cv::boundingRect(mask);
      EXPECT_TRUE(box.contains(cv::Point(static_cast<int>(uv.x()), static_cast<int>(uv.y())))) << g;
    }
    // The first is the query, as without copies: its view is what registration uses.
    EXPECT_EQ(ds.loadView(key, key.scene_id).object_to_camera.t, gt[0].object_to_camera.t);
  }
  fs::remove_all(out);
}

// Tracking data: after the random images, a sequence in one room whose camera moves a few
// degrees per frame around the object at one distance; the random images are unchanged.
TEST(Dataset, SequenceFramesFollowASmoothCameraPath) {
  const std::string out = tempDir("sequence"), plain = tempDir("plain");
  DatasetConfig c = smallConfig(out, 2);
  c.scene.preset = Preset::Pbr;
  c.categories = {"mug"};
  c.objects_per_category = 1;
  c.sequence_frames = 10;
  c.sequence_degrees = 45.0;
  const DatasetReport r = DatasetGenerator(c).run();
  EXPECT_EQ(r.images, 2 + 10);
  DatasetConfig without = c;
  without.out = plain;
  without.sequence_frames = 0;
  DatasetGenerator(without).run();
  const io::BopDataset ds(out, "train"), ref(plain, "train");
  const auto keys = ds.imagesOf(1);
  ASSERT_EQ(keys.size(), 12u);
  for (int im = 0; im < 2; ++im)
    EXPECT_EQ(ds.groundTruth(keys[im])[0].object_to_camera.t, ref.groundTruth(ref.imagesOf(1)[im])[0].object_to_camera.t);
  const Eigen::Vector3d centre = ds.loadModel(1).bbox.center().cast<double>();
  int smooth = 0;
  for (int im = 3; im < 12; ++im) {
    const Pose a = ds.groundTruth(keys[im - 1])[0].object_to_camera, b = ds.groundTruth(keys[im])[0].object_to_camera;
    const double turn = Pose::rotationError(a, b) * 180.0 / M_PI;
    EXPECT_GT(turn, 0.5) << im;  // it moves...
    // ...by about 45 / 9 = 5 degrees of azimuth and a little elevation per frame, at one
    // distance from the object.
    smooth += turn < 8.0 && std::abs((a * centre).norm() - (b * centre).norm()) < 2e-3;
  }
  EXPECT_EQ(smooth, 9) << "a path whose frames all pass is found for this mug";
  fs::remove_all(out);
  fs::remove_all(plain);
}

TEST(Dataset, TrainAndTestSplitsHaveDifferentObjects) {
  DatasetConfig c = smallConfig("", 1);
  const auto train = DatasetGenerator(c).buildObjects();
  c.split = "test";
  const auto test = DatasetGenerator(c).buildObjects();
  ASSERT_EQ(train.size(), test.size());
  EXPECT_NE(train[0].model.diameter, test[0].model.diameter);
}

TEST(UserMeshes, LoadsObjFolderInMillimetres) {
  const std::string dir = tempDir("meshes") + "/widgets";
  fs::create_directories(dir);
  std::ofstream obj(dir + "/cube.obj");
  // A 100 mm cube as 6 quads.
  obj << "v 0 0 0\nv 100 0 0\nv 100 100 0\nv 0 100 0\nv 0 0 100\nv 100 0 100\nv 100 100 100\nv 0 100 100\n"
         "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  obj.close();
  const auto objects = loadUserCategory(dir, 0.001f, 40, 1);
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_EQ(objects[0].model.id, 40);
  EXPECT_EQ(objects[0].model.category, "widgets");
  EXPECT_EQ(objects[0].model.mesh.faces.size(), 12u);
  EXPECT_NEAR(objects[0].model.diameter, 0.1 * std::sqrt(3.0), 1e-5);
  EXPECT_NEAR(objects[0].model.bbox.center().norm(), 0.0, 1e-6);
  EXPECT_THROW(loadUserCategory(dir + "/missing", 1.f, 1, 1), IoError);
  fs::remove_all(fs::path(dir).parent_path());
}

}  // namespace
}  // namespace pcl_gaml::synth
