#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../core/test_meshes.h"
#include "io_test_util.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/bop.h"
#include "pcl_gaml/io/image.h"
#include "pcl_gaml/io/ply.h"
#include "pcl_gaml/keypoints.h"

using namespace pcl_gaml;
using namespace gaml_test;
using nlohmann::json;

namespace {

constexpr int kW = 40, kH = 30;
constexpr double kDepthScale = 0.1;  // mm per raw unit

CameraIntrinsics camera() { return CameraIntrinsics::fromFocal(52.5, 51.0, 19.5, 14.25, kW, kH); }

ObjectModel boxModel(int id, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, bool symmetric) {
  ObjectModel m;
  m.id = id;
  m.mesh = makeBox(lo, hi);
  m.updateFromMesh(true, 5);  // seed 5: stored keypoints differ from the reader's seed-0 fallback
  if (symmetric) m.detectSymmetry();  // the square prism of obj 2: 4-fold + 4 half turns
  return m;
}

/// 2 models, 2 scenes x 2 images. Scene 0 has full masks; scene 3 has none.
struct Synthetic {
  std::vector<ObjectModel> models;
  std::map<int, std::string> categories{{1, "box"}, {2, "can"}};
  std::map<int, std::vector<io::BopImageRecord>> scenes;

  Synthetic() {
    models.push_back(boxModel(1, {-0.05f, -0.03f, -0.02f}, {0.05f, 0.03f, 0.02f}, false));
    models.push_back(boxModel(2, {-0.02f, -0.02f, 0.f}, {0.02f, 0.02f, 0.08f}, true));
    for (int scene : {0, 3})
      for (int im : {0, 1}) scenes[scene].push_back(record(scene, im));
  }

  static io::BopImageRecord record(int scene, int im) {
    io::BopImageRecord r;
    r.im_id = im * 5 + 2;  // 2 and 7: ids need not be contiguous
    r.frame.camera = camera();
    r.frame.rgb = cv::Mat(kH, kW, CV_8UC3);
    r.frame.depth = cv::Mat(kH, kW, CV_32FC1);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        r.frame.rgb.at<cv::Vec3b>(y, x) = cv::Vec3b((x * 6 + scene) % 256, (y * 8 + im) % 256, (x * y) % 256);
        r.frame.depth.at<float>(y, x) =
            (x < 3 && y < 3) ? 0.f : 0.6f + 0.00731f * x + 0.0113f * y + 0.05f * im;
      }
    const int n = im == 0 ? 2 : 1;
    for (int g = 0; g < n; ++g) {
      io::GtInstance gt;
      gt.obj_id = g == 0 ? 1 : 2;
      const Eigen::Vector3d axis = Eigen::Vector3d(1 + scene, 2 - g, 0.5 + im).normalized();
      gt.object_to_camera = Pose(Eigen::AngleAxisd(0.3 + scene + 0.7 * im + g, axis).toRotationMatrix(),
                                 Eigen::Vector3d(0.01 * g - 0.02, 0.015 * im, 0.7 + 0.1 * scene));
      gt.visible_fraction = g == 0 ? 0.8125 : -1.0;
      r.gt.push_back(gt);
      cv::Mat visible(kH, kW, CV_8UC1, cv::Scalar(0));
      visible(cv::Rect(5 + 10 * g, 4 + im, 8, 6 + scene)).setTo(255);
      r.visible_masks.push_back(visible);
      if (scene == 0) {
        cv::Mat full(kH, kW, CV_8UC1, cv::Scalar(0));
        full(cv::Rect(5 + 10 * g, 4 + im, 8, 12)).setTo(1);  // any non-zero value is "inside"
        r.full_masks.push_back(full);
      }
    }
    return r;
  }

  void write(const std::string& root) const {
    io::BopWriter w(root);
    for (const auto& m : models) w.writeModel(m);
    w.writeModelsInfo(models);
    w.writeCategories(categories);
    w.writeCamera(camera(), kDepthScale);
    for (const auto& [id, images] : scenes) w.writeScene("train", id, images, kDepthScale);
  }
};

/// Every regular file under root, relative path -> bytes.
std::map<std::string, std::string> snapshot(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) files[fs::relative(e.path(), root).string()] = readBytes(e.path().string());
  return files;
}

json readJson(const std::string& path) { return json::parse(readBytes(path)); }
void writeJson(const std::string& path, const json& j) { writeBytes(path, j.dump()); }

}  // namespace

TEST(Bop, WriteThenReadRoundTripsEveryField) {
  TempDir dir;
  const Synthetic data;
  data.write(dir());
  const io::BopDataset ds(dir(), "train");
  EXPECT_EQ(ds.root(), dir());
  EXPECT_EQ(ds.split(), "train");

  EXPECT_EQ(ds.objectIds(), (std::vector<int>{1, 2}));
  EXPECT_EQ(ds.categories(), data.categories);
  for (const ObjectModel& expected : data.models) {
    const ObjectModel m = ds.loadModel(expected.id);
    EXPECT_EQ(m.id, expected.id);
    EXPECT_EQ(m.category, data.categories.at(expected.id));
    EXPECT_EQ(m.symmetric, expected.symmetric);
    ASSERT_EQ(m.symmetry.discrete.size(), expected.symmetry.discrete.size());
    for (size_t i = 0; i < m.symmetry.discrete.size(); ++i)  // rotations to 1e-9, mm to 1e-5
      EXPECT_LT((m.symmetry.discrete[i].matrix() - expected.symmetry.discrete[i].matrix()).cwiseAbs().maxCoeff(),
                1e-8)
          << "symmetry " << i;
    EXPECT_TRUE(m.symmetry.continuous.empty());
    EXPECT_NEAR(m.diameter, expected.diameter, 1e-8);  // stored in mm to 1e-5 mm
    EXPECT_LT((m.bbox.min() - expected.bbox.min()).norm(), 1e-7f);
    EXPECT_LT((m.bbox.max() - expected.bbox.max()).norm(), 1e-7f);
    ASSERT_EQ(m.mesh.vertices.size(), expected.mesh.vertices.size());
    for (size_t i = 0; i < m.mesh.vertices.size(); ++i)
      EXPECT_LT((m.mesh.vertices[i] - expected.mesh.vertices[i]).norm(), 1e-7f);  // mm on disk, m here
    EXPECT_EQ(m.mesh.faces, expected.mesh.faces);
    for (int k = 0; k < kNumKeypoints; ++k)
      EXPECT_LT((m.keypoints[k] - expected.keypoints[k]).norm(), 1e-7f) << "keypoint " << k;
  }
  EXPECT_THROW(ds.loadModel(9), InvalidInput);

  std::vector<io::ImageKey> expected_keys;
  for (const auto& [scene, images] : data.scenes)
    for (const auto& r : images) expected_keys.push_back({scene, r.im_id});
  EXPECT_EQ(ds.images(), expected_keys);

  for (const auto& [scene, images] : data.scenes) {
    for (const io::BopImageRecord& r : images) {
      const io::ImageKey key{scene, r.im_id};
      SCOPED_TRACE("scene " + std::to_string(scene) + " image " + std::to_string(r.im_id));
      const std::vector<io::GtInstance> gt = ds.groundTruth(key);
      ASSERT_EQ(gt.size(), r.gt.size());
      for (size_t g = 0; g < gt.size(); ++g) {
        EXPECT_EQ(gt[g].obj_id, r.gt[g].obj_id);
        EXPECT_EQ(gt[g].gt_index, static_cast<int>(g));
        EXPECT_LT((gt[g].object_to_camera.R - r.gt[g].object_to_camera.R).cwiseAbs().maxCoeff(), 1e-6);
        EXPECT_LT((gt[g].object_to_camera.t - r.gt[g].object_to_camera.t).cwiseAbs().maxCoeff(), 1e-6);
        // Given fractions are kept; unknown ones come from the full mask when there is one.
        const double expected_fract = r.gt[g].visible_fraction >= 0 ? r.gt[g].visible_fraction
                                      : r.full_masks.empty()        ? -1.0
                                                                    : (6.0 + scene) / 12.0;
        EXPECT_DOUBLE_EQ(gt[g].visible_fraction, expected_fract);
        const cv::Mat mask = ds.loadVisibleMask(key, static_cast<int>(g));
        ASSERT_EQ(mask.type(), CV_8UC1);
        EXPECT_EQ(cv::norm(mask, r.visible_masks[g], cv::NORM_INF), 0.0);
      }
      EXPECT_THROW(ds.loadVisibleMask(key, static_cast<int>(gt.size())), InvalidInput);

      const RgbdFrame f = ds.loadFrame(key);
      EXPECT_EQ(f.camera.width, kW);
      EXPECT_EQ(f.camera.height, kH);
      EXPECT_TRUE(f.camera.K.isApprox(camera().K, 1e-12));
      EXPECT_DOUBLE_EQ(f.camera.depth_scale, kDepthScale);
      EXPECT_EQ(cv::norm(f.rgb, r.frame.rgb, cv::NORM_INF), 0.0);
      ASSERT_EQ(f.depth.type(), CV_32FC1);
      EXPECT_LE(cv::norm(f.depth, r.frame.depth, cv::NORM_INF), 0.5 * kDepthScale / 1000 + 1e-6);
      EXPECT_EQ(f.depth.at<float>(0, 0), 0.f);
      EXPECT_PRED2(contains, f.source, "depth");
    }
  }
  EXPECT_THROW(ds.groundTruth({0, 3}), InvalidInput);

  // Object 2 is in the first image of each scene only.
  EXPECT_EQ(ds.imagesOf(2), (std::vector<io::ImageKey>{{0, 2}, {3, 2}}));
  EXPECT_EQ(ds.imagesOf(1).size(), 4u);
  EXPECT_TRUE(ds.imagesOf(5).empty());
  const AnnotatedView view = ds.loadView({3, 2}, 2);
  EXPECT_EQ(view.object_id, 2);
  EXPECT_DOUBLE_EQ(view.visible_fraction, -1.0);
  EXPECT_LT((view.object_to_camera.t - data.scenes.at(3)[0].gt[1].object_to_camera.t).norm(), 1e-9);
  EXPECT_EQ(cv::norm(view.visible_mask, data.scenes.at(3)[0].visible_masks[1], cv::NORM_INF), 0.0);
  EXPECT_EQ(view.frame.rgb.size(), cv::Size(kW, kH));
  const std::string msg = messageOf<NotFound>([&] { ds.loadView({3, 7}, 2); });
  EXPECT_PRED2(contains, msg, "object 2");
  EXPECT_PRED2(contains, msg, "image 7");
  EXPECT_PRED2(contains, msg, "scene 3");
}

TEST(Bop, SceneFilesFollowBop) {
  TempDir dir;
  const Synthetic data;
  data.write(dir());
  const std::string scene0 = dir("train/000000/");
  for (const char* f : {"rgb/000002.png", "depth/000007.png", "mask_visib/000002_000001.png",
                        "mask/000002_000001.png", "scene_gt.json", "scene_gt_info.json", "scene_camera.json"})
    EXPECT_TRUE(fs::exists(scene0 + f)) << f;
  EXPECT_FALSE(fs::exists(dir("train/000003/mask")));  // no full masks given there
  EXPECT_TRUE(fs::exists(dir("models/obj_000002.ply")));
  EXPECT_TRUE(fs::exists(dir("camera.json")));

  // The model file is in millimetres.
  const TriangleMesh mm = io::readPly(dir("models/obj_000001.ply"));
  EXPECT_NEAR(mm.boundingBox().max().x(), 50.f, 1e-4f);

  const json info = readJson(dir("models/models_info.json"));
  EXPECT_NEAR(info["1"]["diameter"].get<double>(), data.models[0].diameter * 1000, 1e-5);
  EXPECT_NEAR(info["1"]["min_x"].get<double>(), -50.0, 1e-4);
  EXPECT_NEAR(info["1"]["size_z"].get<double>(), 40.0, 1e-4);
  EXPECT_EQ(info["1"]["keypoints"].size(), 9u);
  // Object 1 was given no symmetry; object 2 (a square prism standing on z = 0) has the 7
  // turns of its square: BOP's 16 numbers, translation in mm.
  EXPECT_FALSE(info["1"].contains("symmetries_discrete"));
  EXPECT_FALSE(info["1"].contains("symmetries_continuous"));
  ASSERT_EQ(info["2"]["symmetries_discrete"].size(), 7u);
  int flips_through_centre = 0;
  for (const json& t : info["2"]["symmetries_discrete"]) {
    ASSERT_EQ(t.size(), 16u);
    EXPECT_EQ(t[12], 0);
    EXPECT_EQ(t[15], 1);
    // A half turn about a horizontal axis through the centre (0, 0, 40 mm) lifts z by 80 mm.
    flips_through_centre += t[10] == -1 && std::abs(t[11].get<double>() - 80.0) < 1e-5;
  }
  EXPECT_EQ(flips_through_centre, 4);

  const json gt = readJson(scene0 + "scene_gt.json");
  EXPECT_EQ(gt["2"].size(), 2u);
  EXPECT_EQ(gt["2"][1]["obj_id"], 2);
  EXPECT_EQ(gt["2"][0]["cam_R_m2c"].size(), 9u);
  EXPECT_NEAR(gt["2"][0]["cam_t_m2c"][2].get<double>(), 700.0, 1e-9);
  // Image 2 (the first one), instance 1: visible 8x6 at (15, 4), full 8x12, depth valid everywhere there.
  const json gi = readJson(scene0 + "scene_gt_info.json")["2"][1];
  EXPECT_EQ(gi["px_count_visib"], 48);
  EXPECT_EQ(gi["px_count_valid"], 48);
  EXPECT_EQ(gi["px_count_all"], 96);
  EXPECT_EQ(gi["bbox_visib"], json::array({15, 4, 8, 6}));
  EXPECT_EQ(gi["bbox_obj"], json::array({15, 4, 8, 12}));
  EXPECT_DOUBLE_EQ(gi["visib_fract"].get<double>(), 0.5);
  const json cam = readJson(scene0 + "scene_camera.json")["7"];
  EXPECT_EQ(cam["cam_K"].size(), 9u);
  EXPECT_DOUBLE_EQ(cam["depth_scale"].get<double>(), kDepthScale);
  EXPECT_EQ(cam["width"], kW);
  EXPECT_EQ(cam["height"], kH);
  const json nominal = readJson(dir("camera.json"));
  EXPECT_EQ(nominal["width"], kW);
  EXPECT_DOUBLE_EQ(nominal["fy"].get<double>(), 51.0);
  EXPECT_DOUBLE_EQ(nominal["cx"].get<double>(), 19.5);
  const cv::Mat raw = cv::imread(scene0 + "depth/000002.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  EXPECT_EQ(raw.at<uint16_t>(10, 20),
            static_cast<uint16_t>(std::lround((0.6 + 0.00731 * 20 + 0.0113 * 10) * 1e4)));
  EXPECT_EQ(json::parse(readBytes(dir("categories.json"))), json({{"1", "box"}, {"2", "can"}}));

  io::BopWriter w(dir());
  EXPECT_TRUE(w.sceneComplete("train", 0));
  EXPECT_TRUE(w.sceneComplete("train", 3));
  EXPECT_FALSE(w.sceneComplete("train", 1));
  EXPECT_FALSE(w.sceneComplete("test", 0));
  // Atomic writes leave no temporaries behind.
  for (const auto& [rel, bytes] : snapshot(dir.path())) EXPECT_FALSE(contains(rel, ".tmp.")) << rel;
}

TEST(Bop, OutputIsDeterministic) {
  TempDir a("bop_a"), b("bop_b");
  const Synthetic data;
  data.write(a());
  data.write(b());
  const auto first = snapshot(a.path());
  EXPECT_EQ(first, snapshot(b.path()));
  EXPECT_GT(first.size(), 20u);
  data.write(a());  // rewriting in place changes nothing either
  EXPECT_EQ(first, snapshot(a.path()));
}

TEST(Bop, WriterRejectsInconsistentInput) {
  TempDir dir;
  io::BopWriter w(dir());
  Synthetic data;
  auto images = data.scenes[0];
  images[0].visible_masks.pop_back();
  EXPECT_THROW(w.writeScene("train", 0, images, kDepthScale), InvalidInput);
  images = data.scenes[0];
  images[1].im_id = images[0].im_id;
  EXPECT_THROW(w.writeScene("train", 0, images, kDepthScale), InvalidInput);
  images = data.scenes[0];
  images[0].visible_masks[0] = cv::Mat(kH, kW + 1, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(w.writeScene("train", 0, images, kDepthScale), InvalidInput);
  images = data.scenes[0];
  images[0].frame.depth.setTo(0.f);
  EXPECT_THROW(w.writeScene("train", 0, images, kDepthScale), InvalidInput);
  EXPECT_FALSE(w.sceneComplete("train", 0));
  ObjectModel bare;
  bare.id = 4;
  bare.mesh = makeBox({0, 0, 0}, {1, 1, 1});  // updateFromMesh never called
  EXPECT_THROW(w.writeModelsInfo({bare}), InvalidInput);
  // "Symmetric" without the transforms has no BOP form.
  ObjectModel flagged = data.models[0];
  flagged.setSymmetry({});
  flagged.symmetric = true;
  EXPECT_PRED2(contains, messageOf<InvalidInput>([&] { w.writeModelsInfo({flagged}); }), "object 1");
  ObjectModel mirrored = data.models[1];
  mirrored.symmetry.discrete[0].linear() = Eigen::Vector3d(-1, 1, 1).asDiagonal();  // a reflection
  EXPECT_PRED2(contains, messageOf<InvalidInput>([&] { w.writeModelsInfo({mirrored}); }), "symmetries_discrete/0");
  EXPECT_PRED2(contains, messageOf<InvalidInput>([&] { w.writeModelsInfo({mirrored}); }), "object 2");
}

TEST(Bop, ModelWithoutStoredKeypointsGetsSeedZeroKeypoints) {
  TempDir dir;
  Synthetic().write(dir());
  json info = readJson(dir("models/models_info.json"));
  info["1"].erase("keypoints");
  writeJson(dir("models/models_info.json"), info);
  const io::BopDataset ds(dir(), "train");
  const ObjectModel m = ds.loadModel(1);
  const Keypoints expected = computeKeypoints(m.mesh, 0);
  for (int k = 0; k < kNumKeypoints; ++k) EXPECT_EQ(m.keypoints[k], expected[k]) << "keypoint " << k;
}

TEST(Bop, ErrorsNameTheFileAndTheField) {
  TempDir dir;
  const Synthetic data;
  data.write(dir());
  const std::string scene = dir("train/000003/");

  // Each case damages one file, checks the error, then restores the file.
  auto damaged = [&](const std::string& path, const std::string& bytes, auto&& check) {
    const std::string original = readBytes(path);
    writeBytes(path, bytes);
    check();
    writeBytes(path, original);
  };
  auto construct = [&] { io::BopDataset ds(dir(), "train"); };

  // Malformed JSON.
  damaged(scene + "scene_gt.json", "{\"2\": [", [&] {
    auto e = formatErrorOf(construct);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->path(), scene + "scene_gt.json");
    EXPECT_EQ(e->field(), "json");
  });
  // Missing key.
  json cam = readJson(scene + "scene_camera.json");
  cam["7"].erase("cam_K");
  damaged(scene + "scene_camera.json", cam.dump(), [&] {
    auto e = formatErrorOf(construct);
    ASSERT_TRUE(e);
    EXPECT_PRED2(contains, e->what(), "scene_camera.json");
    EXPECT_PRED2(contains, e->what(), "cam_K");
    EXPECT_EQ(e->field(), "7/cam_K");
  });
  // Wrong-length array.
  json gt = readJson(scene + "scene_gt.json");
  gt["2"][1]["cam_R_m2c"] = json::array({1, 0, 0, 0, 1, 0});
  damaged(scene + "scene_gt.json", gt.dump(), [&] {
    auto e = formatErrorOf(construct);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->field(), "2/1/cam_R_m2c");
    EXPECT_PRED2(contains, e->what(), "expected 9 numbers, got 6");
  });
  // Not a rotation.
  gt = readJson(scene + "scene_gt.json");
  gt["7"][0]["cam_R_m2c"] = json::array({1, 0, 0, 0, 1, 0, 0, 0, 2});
  damaged(scene + "scene_gt.json", gt.dump(), [&] {
    auto e = formatErrorOf(construct);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->field(), "7/0/cam_R_m2c");
  });
  // Missing obj_id; a string where a number belongs.
  gt = readJson(scene + "scene_gt.json");
  gt["7"][0].erase("obj_id");
  damaged(scene + "scene_gt.json", gt.dump(), [&] {
    auto e = formatErrorOf(construct);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->field(), "7/0/obj_id");
  });
  cam = readJson(scene + "scene_camera.json");
  cam["2"]["depth_scale"] = "0.1";
  damaged(scene + "scene_camera.json", cam.dump(), [&] {
    auto e = formatErrorOf(construct);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->field(), "2/depth_scale");
  });
  // scene_gt_info with a different number of instances.
  json gi = readJson(scene + "scene_gt_info.json");
  gi["2"].erase(1);
  damaged(scene + "scene_gt_info.json", gi.dump(), [&] {
    auto e = formatErrorOf(construct);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->path(), scene + "scene_gt_info.json");
    EXPECT_EQ(e->field(), "2");
  });
  // models_info.json: missing diameter, bad keypoints.
  json info = readJson(dir("models/models_info.json"));
  info["2"].erase("diameter");
  damaged(dir("models/models_info.json"), info.dump(), [&] {
    auto e = formatErrorOf(construct);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->field(), "2/diameter");
  });
  info = readJson(dir("models/models_info.json"));
  info["1"]["keypoints"][4] = json::array({1, 2});
  damaged(dir("models/models_info.json"), info.dump(), [&] {
    auto e = formatErrorOf(construct);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->field(), "1/keypoints/4");
  });
  // Symmetries: a matrix of 12 numbers, a reflection, a bad last row, a continuous entry
  // without offset, a zero axis, a string list.
  const std::vector<std::pair<json, std::string>> bad_symmetries = {
      {{{"symmetries_discrete", {{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}}}}, "2/symmetries_discrete/0"},
      {{{"symmetries_discrete", {{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1},
                                 {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}}},
       "2/symmetries_discrete/1"},
      {{{"symmetries_discrete", {{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1}}}}, "2/symmetries_discrete/0"},
      {{{"symmetries_continuous", {{{"axis", {0, 0, 1}}}}}}, "2/symmetries_continuous/0/offset"},
      {{{"symmetries_continuous", {{{"axis", {0, 0, 0}}, {"offset", {0, 0, 0}}}}}}, "2/symmetries_continuous/0/axis"},
      {{{"symmetries_continuous", "z"}}, "2/symmetries_continuous"},
  };
  for (const auto& [entry, field] : bad_symmetries) {
    info = readJson(dir("models/models_info.json"));
    info["2"].erase("symmetries_discrete");
    info["2"].update(entry);
    damaged(dir("models/models_info.json"), info.dump(), [&, f = field] {
      auto e = formatErrorOf(construct);
      ASSERT_TRUE(e) << f;
      EXPECT_EQ(e->path(), dir("models/models_info.json"));
      EXPECT_EQ(e->field(), f);
    });
  }
  // categories.json with a non-string name.
  damaged(dir("categories.json"), "{\"1\": 5}", [&] {
    auto e = formatErrorOf(construct);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->field(), "1");
  });

  // Missing files.
  fs::rename(scene + "scene_camera.json", scene + "moved.json");
  EXPECT_PRED2(contains, messageOf<IoError>(construct), "scene_camera.json");
  fs::rename(scene + "moved.json", scene + "scene_camera.json");
  EXPECT_PRED2(contains, messageOf<IoError>([&] { io::BopDataset(dir(), "val"); }), "val");
  EXPECT_PRED2(contains, messageOf<IoError>([&] { io::BopDataset(dir("nowhere"), "train"); }), "nowhere");

  // Image problems surface when the image is loaded (lazily), naming the image file.
  const io::BopDataset ds(dir(), "train");
  const io::ImageKey key{3, 7};
  const std::string rgb = scene + "rgb/000007.png", depth = scene + "depth/000007.png",
                    mask = scene + "mask_visib/000007_000000.png";
  damaged(rgb, readBytes(rgb), [&] { EXPECT_NO_THROW(ds.loadFrame(key)); });
  io::writeImage(scene + "rgb/small.png", cv::Mat(kH / 2, kW, CV_8UC3, cv::Scalar(1, 2, 3)));
  damaged(rgb, readBytes(scene + "rgb/small.png"), [&] {
    auto e = formatErrorOf([&] { ds.loadFrame(key); });
    ASSERT_TRUE(e);
    EXPECT_EQ(e->path(), rgb);
    EXPECT_PRED2(contains, e->what(), "40x15");
  });
  io::writeDepth(scene + "depth/small.png", cv::Mat(kH, kW + 2, CV_32FC1, cv::Scalar(1.f)), kDepthScale);
  damaged(depth, readBytes(scene + "depth/small.png"), [&] {
    auto e = formatErrorOf([&] { ds.loadFrame(key); });
    ASSERT_TRUE(e);
    EXPECT_EQ(e->path(), depth);
  });
  io::writeImage(scene + "mask_visib/small.png", cv::Mat(kH + 1, kW, CV_8UC1, cv::Scalar(0)));
  damaged(mask, readBytes(scene + "mask_visib/small.png"), [&] {
    auto e = formatErrorOf([&] { ds.loadVisibleMask(key, 0); });
    ASSERT_TRUE(e);
    EXPECT_EQ(e->path(), mask);
  });
  damaged(depth, "\x89PNG\r\n\x1a\ngarbage", [&] {
    auto e = formatErrorOf([&] { ds.loadFrame(key); });
    ASSERT_TRUE(e);
    EXPECT_EQ(e->path(), depth);
  });
  io::writeImage(scene + "depth/eight_bit.png", cv::Mat(kH, kW, CV_8UC1, cv::Scalar(9)));
  damaged(depth, readBytes(scene + "depth/eight_bit.png"), [&] {
    auto e = formatErrorOf([&] { ds.loadFrame(key); });
    ASSERT_TRUE(e);
    EXPECT_EQ(e->path(), depth);
  });
  io::writeDepth(scene + "depth/zero.png", cv::Mat(kH, kW, CV_32FC1, cv::Scalar(0.f)), kDepthScale);
  damaged(depth, readBytes(scene + "depth/zero.png"), [&] {
    const std::string msg = messageOf<InvalidInput>([&] { ds.loadFrame(key); });
    EXPECT_PRED2(contains, msg, depth);
    EXPECT_PRED2(contains, msg, "no valid");
  });
  fs::remove(rgb);
  EXPECT_PRED2(contains, messageOf<IoError>([&] { ds.loadFrame(key); }), "000007.png");
  // Models load lazily too.
  writeBytes(dir("models/obj_000002.ply"),
             "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n");
  EXPECT_THROW(ds.loadModel(2), FormatError);
}

TEST(Bop, IncompleteScenesAreSkipped) {
  TempDir dir;
  Synthetic().write(dir());
  fs::remove(dir("train/000003/scene_gt.json"));  // as if the writer was interrupted
  const io::BopDataset ds(dir(), "train");
  for (const auto& key : ds.images()) EXPECT_EQ(key.scene_id, 0);
  EXPECT_EQ(ds.images().size(), 2u);
}

// LineMOD as BOP ships it ("lm"): models in mm with symmetries, test/000001/ with png rgb,
// no pcl_gaml extensions (no keypoints, no categories, no per-image width/height).
TEST(Bop, LoadsLinemodInBopFormAsItIs) {
  TempDir dir;
  const std::string root = dir("lm");
  TriangleMesh mm = makeBox({-37.9f, -38.7f, -45.9f}, {37.9f, 38.7f, 45.9f});
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
      "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : mm.vertices)
    ply += std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) +
           " 0 0 1 200 100 50\n";
  for (const auto& f : mm.faces)
    ply += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  writeBytes(root + "/models/obj_000001.ply", ply);
  writeBytes(root + "/models/obj_000010.ply", ply);
  writeBytes(root + "/models/models_info.json", R"({
    "1": {"diameter": 102.09865663, "min_x": -37.9343, "min_y": -38.7996, "min_z": -45.8845,
          "size_x": 75.8686, "size_y": 77.5992, "size_z": 91.769},
    "10": {"diameter": 172.016, "min_x": -50.0, "min_y": -90.0, "min_z": -40.0, "size_x": 100.0,
           "size_y": 180.0, "size_z": 80.0,
           "symmetries_discrete": [[-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]]}
  })");
  const std::string s = root + "/test/000001/";
  writeBytes(s + "scene_gt.json", R"({
    "0": [{"cam_R_m2c": [0.0963063, 0.99404401, 0.0510079, 0.57332098, -0.0135081, -0.81922001, -0.81365103, 0.10814, -0.57120699], "cam_t_m2c": [-105.3577515, -117.52119142, 1014.8770132], "obj_id": 1}],
    "1": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 900], "obj_id": 1}]
  })");
  writeBytes(s + "scene_gt_info.json", R"({
    "0": [{"bbox_obj": [244, 150, 44, 58], "bbox_visib": [244, 150, 44, 58], "px_count_all": 1827, "px_count_valid": 1827, "px_count_visib": 1827, "visib_fract": 1.0}],
    "1": [{"bbox_obj": [1, 1, 2, 2], "bbox_visib": [1, 1, 2, 2], "px_count_all": 4, "px_count_valid": 4, "px_count_visib": 3, "visib_fract": 0.75}]
  })");
  writeBytes(s + "scene_camera.json", R"({
    "0": {"cam_K": [572.4114, 0.0, 325.2611, 0.0, 573.57043, 242.04899, 0.0, 0.0, 1.0], "depth_scale": 1.0},
    "1": {"cam_K": [572.4114, 0.0, 325.2611, 0.0, 573.57043, 242.04899, 0.0, 0.0, 1.0], "depth_scale": 1.0}
  })");
  // Small images: without camera.json the size comes from the rgb image.
  for (const char* im : {"000000", "000001"}) {
    io::writeImage(s + "rgb/" + im + ".png", cv::Mat(12, 16, CV_8UC3, cv::Scalar(10, 20, 30)));
    cv::Mat depth(12, 16, CV_16UC1, cv::Scalar(0));
    depth(cv::Rect(2, 2, 5, 5)).setTo(1015);
    io::writeImage(s + "depth/" + im + ".png", depth);
    cv::Mat mask(12, 16, CV_8UC1, cv::Scalar(0));
    mask(cv::Rect(2, 2, 5, 5)).setTo(255);
    io::writeImage(s + "mask_visib/" + im + "_000000.png", mask);
  }

  const io::BopDataset ds(root, "test");
  EXPECT_EQ(ds.objectIds(), (std::vector<int>{1, 10}));
  EXPECT_TRUE(ds.categories().empty());
  const ObjectModel ape = ds.loadModel(1);
  EXPECT_FALSE(ape.symmetric);
  EXPECT_NEAR(ape.diameter, 0.10209865663, 1e-12);
  EXPECT_NEAR(ape.bbox.min().x(), -0.0379343f, 1e-7f);
  EXPECT_NEAR(ape.mesh.boundingBox().max().z(), 0.0459f, 1e-6f);
  ASSERT_EQ(ape.mesh.colors.size(), 8u);
  EXPECT_EQ(ape.mesh.faces.size(), 12u);
  const Keypoints kp = computeKeypoints(ape.mesh, 0);
  for (int k = 0; k < kNumKeypoints; ++k) EXPECT_EQ(ape.keypoints[k], kp[k]);
  const ObjectModel eggbox = ds.loadModel(10);
  EXPECT_TRUE(eggbox.symmetric);
  ASSERT_EQ(eggbox.symmetry.discrete.size(), 1u);
  EXPECT_TRUE(eggbox.symmetry.discrete[0].linear().isApprox(Eigen::Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix()));
  EXPECT_TRUE(eggbox.symmetry.continuous.empty());

  EXPECT_EQ(ds.images(), (std::vector<io::ImageKey>{{1, 0}, {1, 1}}));
  const auto gt = ds.groundTruth({1, 0});
  ASSERT_EQ(gt.size(), 1u);
  EXPECT_NEAR(gt[0].object_to_camera.t.z(), 1.0148770132, 1e-12);
  EXPECT_NEAR(gt[0].object_to_camera.R(0, 1), 0.99404401, 1e-12);
  EXPECT_NEAR(gt[0].object_to_camera.R(2, 0), -0.81365103, 1e-12);
  EXPECT_DOUBLE_EQ(ds.groundTruth({1, 1})[0].visible_fraction, 0.75);
  const RgbdFrame f = ds.loadFrame({1, 0});
  EXPECT_EQ(f.camera.width, 16);
  EXPECT_EQ(f.camera.height, 12);
  EXPECT_NEAR(f.depth.at<float>(3, 3), 1.015f, 1e-6f);
  EXPECT_DOUBLE_EQ(f.camera.fy(), 573.57043);
  EXPECT_EQ(cv::countNonZero(ds.loadVisibleMask({1, 1}, 0)), 25);
  const AnnotatedView view = ds.loadView({1, 1}, 1);
  EXPECT_EQ(view.object_id, 1);
  EXPECT_DOUBLE_EQ(view.visible_fraction, 0.75);
  EXPECT_NEAR(view.object_to_camera.t.z(), 0.9, 1e-12);

  // With BOP's camera.json at the root, images of another size are rejected.
  writeBytes(root + "/camera.json", R"({"cx": 325.2611, "cy": 242.04899, "depth_scale": 1.0,
    "fx": 572.4114, "fy": 573.57043, "height": 480, "width": 640})");
  const io::BopDataset sized(root, "test");
  auto e = formatErrorOf([&] { sized.loadFrame({1, 0}); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->path(), s + "rgb/000000.png");
  EXPECT_PRED2(contains, e->what(), "640x480");
  e = formatErrorOf([&] { sized.loadVisibleMask({1, 0}, 0); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->path(), s + "mask_visib/000000_000000.png");
}

TEST(Bop, JpegRgbAndSensorSpecificCameraFile) {
  TempDir dir;
  Synthetic data;
  data.scenes.erase(3);
  io::BopWriter(dir()).writeScene("train_primesense", 0, data.scenes[0], kDepthScale);
  io::BopWriter(dir()).writeModelsInfo(data.models);
  // BOP's train_pbr ships jpg colour images.
  const std::string s = dir("train_primesense/000000/");
  io::writeImage(s + "rgb/000002.jpg", data.scenes[0][0].frame.rgb);
  fs::remove(s + "rgb/000002.png");
  // T-LESS style: camera_primesense.json is picked for *_primesense splits. Drop the
  // per-image sizes so the file is what decides.
  json cam = readJson(s + "scene_camera.json");
  for (auto& [id, c] : cam.items()) c.erase("width"), c.erase("height");
  writeJson(s + "scene_camera.json", cam);
  writeBytes(dir("camera_primesense.json"), R"({"width": 40, "height": 30})");
  writeBytes(dir("camera.json"), R"({"width": 400, "height": 300})");
  const io::BopDataset ds(dir(), "train_primesense");
  const RgbdFrame f = ds.loadFrame({0, 2});
  EXPECT_EQ(f.rgb.cols, kW);
  EXPECT_LT(cv::norm(f.rgb, data.scenes[0][0].frame.rgb, cv::NORM_L1) / (kW * kH * 3), 8.0);  // lossy
  EXPECT_NO_THROW(ds.loadFrame({0, 7}));
}

TEST(Bop, ContinuousSymmetriesRoundTripInMillimetres) {
  TempDir dir;
  ObjectModel can;
  can.id = 3;
  can.mesh = makeCylinder(0.03f, 0.01f, 0.09f, 48);  // capped both ends: axis + one flip
  can.updateFromMesh(true);
  can.detectSymmetry();
  ASSERT_EQ(can.symmetry.continuous.size(), 1u);
  ASSERT_EQ(can.symmetry.discrete.size(), 1u);
  io::BopWriter w(dir());
  w.writeModel(can);
  w.writeModelsInfo({can});
  const json info = readJson(dir("models/models_info.json"));
  const json& c = info["3"]["symmetries_continuous"][0];
  EXPECT_EQ(c["axis"].size(), 3u);
  EXPECT_NEAR(std::abs(c["axis"][2].get<double>()), 1.0, 1e-9);
  EXPECT_NEAR(c["offset"][2].get<double>(), 50.0, 1e-4);  // the centroid, 5 cm up, in mm

  // Written by hand the way BOP ships it, too.
  json edited = info;
  edited["3"]["symmetries_continuous"] = json::array({{{"axis", {0, 0, 2}}, {"offset", {0, 0, 50}}}});
  edited["3"].erase("symmetries_discrete");
  writeJson(dir("models/models_info.json"), edited);
  fs::create_directories(dir("train"));
  const ObjectModel back = io::BopDataset(dir(), "train").loadModel(3);
  EXPECT_TRUE(back.symmetric);
  ASSERT_EQ(back.symmetry.continuous.size(), 1u);
  EXPECT_TRUE(back.symmetry.continuous[0].axis.isApprox(Eigen::Vector3d::UnitZ()));  // normalised
  EXPECT_TRUE(back.symmetry.continuous[0].offset.isApprox(Eigen::Vector3d(0, 0, 0.05)));
  EXPECT_TRUE(back.symmetry.discrete.empty());

  writeJson(dir("models/models_info.json"), info);
  const ObjectModel same = io::BopDataset(dir(), "train").loadModel(3);
  ASSERT_EQ(same.symmetry.discrete.size(), 1u);
  EXPECT_LT((same.symmetry.discrete[0].matrix() - can.symmetry.discrete[0].matrix()).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((same.symmetry.continuous[0].axis - can.symmetry.continuous[0].axis).norm(), 1e-8);
}
