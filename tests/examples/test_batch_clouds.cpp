// batch_clouds: demo PCDs from a generated BOP split, the batch, and the CSV read back.
#include <gtest/gtest.h>

#include <fstream>

#include <pcl/io/pcd_io.h>

#include "batch_clouds.h"
#include "example_common.h"
#include "examples_fixture.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/eval/bop_results.h"
#include "pcl_gaml/filters/rgbd_to_cloud.h"
#include "pcl_gaml/io/bop.h"

namespace gaml_examples {
namespace {

namespace fs = std::filesystem;
using pcl_gaml::filters::SeedCloud;

std::shared_ptr<pcl_gaml::GamlPoseEstimation> registeredEstimator(int obj_id) {
  const auto& data = testing::exampleData();
  auto est = makeEstimator(data.model);
  const pcl_gaml::io::BopDataset train(data.root, "train");
  est->setContext(contextViews(train, obj_id, 2), train.loadModel(obj_id));
  return est;
}

TEST(BatchClouds, DemoFolderHoldsTheFramesAsOrganizedClouds) {
  const auto& data = testing::exampleData();
  const pcl_gaml::io::BopDataset test(data.root, "test");
  const std::string dir = data.tmp + "/demo_clouds";
  const auto files = makeDemoFolder(test, dir, 3);
  ASSERT_EQ(files.size(), 3u);
  const auto keys = test.images();
  pcl_gaml::filters::RgbdToCloud to_cloud;
  for (size_t i = 0; i < files.size(); ++i) {
    int scene = -1, im = -1;
    ASSERT_TRUE(parseImageName(files[i], scene, im)) << files[i];
    EXPECT_EQ(scene, keys[i].scene_id);
    EXPECT_EQ(im, keys[i].im_id);
    const pcl_gaml::RgbdFrame frame = test.loadFrame(keys[i]);
    SeedCloud expected;
    to_cloud.setInputFrame(frame);
    to_cloud.compute(expected);
    const SeedCloud::Ptr cloud = loadOrganizedCloud(files[i]);
    ASSERT_EQ(cloud->width, static_cast<uint32_t>(frame.camera.width));
    ASSERT_EQ(cloud->height, static_cast<uint32_t>(frame.camera.height));
    EXPECT_EQ(pcl_gaml::filters::countFinitePoints(*cloud), frame.validDepthCount());
    for (size_t p = 0; p < cloud->size(); ++p) {
      const auto& a = (*cloud)[p];
      const auto& b = expected[p];
      ASSERT_EQ(pcl::isFinite(a), pcl::isFinite(b)) << files[i] << " point " << p;
      if (!pcl::isFinite(a)) continue;
      ASSERT_EQ(a.getVector3fMap(), b.getVector3fMap());
      ASSERT_EQ(a.rgba, b.rgba);
      // File 1 has no normals (re-estimated, same estimator settings); all are unit length.
      ASSERT_NEAR(a.getNormalVector3fMap().norm(), 1.0f, 1e-3f) << files[i] << " point " << p;
      if (i % 2 == 0) {
        ASSERT_EQ(a.getNormalVector3fMap(), b.getNormalVector3fMap());
      }
    }
  }
}

TEST(BatchClouds, BatchResultsRoundTripThroughTheBopCsv) {
  const auto& data = testing::exampleData();
  const pcl_gaml::io::BopDataset test(data.root, "test");
  const std::string dir = data.tmp + "/batch_clouds";
  const auto files = makeDemoFolder(test, dir, 4);
  auto est = registeredEstimator(1);
  const BatchReport report = runBatch(dir, *est, 1);
  EXPECT_EQ(report.files, 4);
  EXPECT_TRUE(report.failures.empty());
  EXPECT_EQ(static_cast<int>(report.results.size()) + report.not_found, 4);

  const std::string csv = data.tmp + "/batch_results.csv";
  pcl_gaml::eval::writeBopResults(csv, report.results);
  const auto back = pcl_gaml::eval::readBopResults(csv);
  ASSERT_EQ(back.size(), report.results.size());
  for (size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].obj_id, 1);
    EXPECT_EQ(back[i].scene_id, report.results[i].scene_id);
    EXPECT_EQ(back[i].im_id, report.results[i].im_id);
    EXPECT_LT(pcl_gaml::Pose::translationError(back[i].object_to_camera, report.results[i].object_to_camera), 1e-6);
    EXPECT_LT(pcl_gaml::Pose::rotationError(back[i].object_to_camera, report.results[i].object_to_camera), 1e-6);
  }
}

TEST(BatchClouds, BadFilesAreReportedByNameAndTheOthersStillRun) {
  const auto& data = testing::exampleData();
  const std::string dir = data.tmp + "/bad_clouds";
  fs::create_directories(dir);
  const auto good = makeDemoFolder(pcl_gaml::io::BopDataset(data.root, "test"), data.tmp + "/one_cloud", 1);
  fs::copy_file(good[0], dir + "/000001_000000.pcd", fs::copy_options::overwrite_existing);

  SeedCloud flat;  // unorganized
  flat.resize(50);
  for (auto& p : flat) p.getVector3fMap() = Eigen::Vector3f(0.1f, 0.2f, 0.5f);
  ASSERT_EQ(pcl::io::savePCDFileBinary(dir + "/flat.pcd", flat), 0);
  SeedCloud nan_only(8, 6);
  for (auto& p : nan_only) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  ASSERT_EQ(pcl::io::savePCDFileBinary(dir + "/nan_only.pcd", nan_only), 0);
  std::ofstream(dir + "/garbage.pcd") << "this is not a PCD file\n";
  std::ofstream(dir + "/empty.pcd") << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                                       "WIDTH 0\nHEIGHT 0\nPOINTS 0\nDATA ascii\n";

  auto est = registeredEstimator(1);
  const BatchReport report = runBatch(dir, *est, 1);
  EXPECT_EQ(report.files, 5);
  ASSERT_EQ(report.failures.size(), 4u);
  EXPECT_EQ(static_cast<int>(report.results.size()) + report.not_found, 1);
  auto failure = [&](const std::string& name) {
    for (const auto& f : report.failures)
      if (f.find(name) != std::string::npos) return f;
    return std::string();
  };
  EXPECT_NE(failure("flat.pcd").find("not organized"), std::string::npos) << failure("flat.pcd");
  EXPECT_NE(failure("nan_only.pcd").find("no finite point"), std::string::npos) << failure("nan_only.pcd");
  EXPECT_NE(failure("garbage.pcd").find("cannot read"), std::string::npos) << failure("garbage.pcd");
  EXPECT_NE(failure("empty.pcd").find("empty"), std::string::npos) << failure("empty.pcd");
  for (const auto& r : report.results) EXPECT_EQ(r.im_id, 0);
}

TEST(BatchClouds, FolderWithoutCloudsIsInvalidInput) {
  const std::string dir = testing::exampleData().tmp + "/empty_folder";
  fs::create_directories(dir);
  auto est = registeredEstimator(2);
  EXPECT_THROW(runBatch(dir, *est, 2), pcl_gaml::InvalidInput);
  EXPECT_THROW(runBatch(dir + "/missing", *est, 2), pcl_gaml::IoError);
}

TEST(BatchClouds, ImageIdsComeFromSceneImageFileNames) {
  int scene = -1, im = -1;
  EXPECT_TRUE(parseImageName("/x/000013_000042.pcd", scene, im));
  EXPECT_EQ(scene, 13);
  EXPECT_EQ(im, 42);
  EXPECT_FALSE(parseImageName("/x/scan_7.pcd", scene, im));
  EXPECT_FALSE(parseImageName("/x/000013_000042.ply", scene, im));
}

}  // namespace
}  // namespace gaml_examples
