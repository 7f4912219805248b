// A second model for camera frames (GamlPoseEstimation::setCameraFrameModel), with the two
// shipped models: crops keep the first model, a LineMOD-sized frame is searched with the second
// exactly as an estimator built on it alone would, and its latents travel with the embedding.
#include <gtest/gtest.h>

#include <filesystem>

#include "pcl_gaml/error.h"
#include "pcl_gaml/pipeline/multi_object_estimation.h"
#include "pose_error.h"
#include "shipped_mug.h"

using namespace pcl_gaml;
using pcl_gaml::test::addInDiameters;

namespace {

class CameraFrameModel : public pcl_gaml::test::ShippedMug {
 protected:
  void SetUp() override {
    ShippedMug::SetUp();
    crops = model;
    frames = std::make_shared<learn::GamlModel>(learn::GamlModel::load(GAML_SHIPPED_FRAME_MODEL));
    context = meshViews();
  }
  /// An estimator on `first` (with `frame_model` for camera frames), the mug registered.
  std::unique_ptr<GamlPoseEstimation> registered(std::shared_ptr<learn::GamlModel> first,
                                                 std::shared_ptr<learn::GamlModel> frame_model) const {
    auto est = std::make_unique<GamlPoseEstimation>(first);
    est->setCameraFrameModel(frame_model);
    est->setContext(context, mug.model);
    return est;
  }
  static GamlPoseResult estimateOn(GamlPoseEstimation& est, const RgbdFrame& frame) {
    est.setInputFrame(frame);
    return est.estimate();
  }
  /// `from_embedding`: one of the two was set from an embedding, whose colours are carried at
  /// its points and passed on to the model's points when set (a point the views never showed
  /// takes its neighbours'), so the search's colour term, and the confidence of its score, may
  /// differ by a point or two of the scene.
  static void expectIdentical(const GamlPoseResult& a, const GamlPoseResult& b, bool from_embedding = false) {
    ASSERT_EQ(a.found, b.found) << a.reason << " / " << b.reason;
    EXPECT_EQ(a.pose.R, b.pose.R);
    EXPECT_EQ(a.pose.t, b.pose.t);
    if (from_embedding)
      EXPECT_NEAR(a.confidence, b.confidence, 0.01);
    else
      EXPECT_EQ(a.confidence, b.confidence);
    EXPECT_EQ(a.object_indices, b.object_indices);
  }
  std::shared_ptr<learn::GamlModel> crops, frames;
  std::vector<AnnotatedView> context;
  const CameraIntrinsics vga = CameraIntrinsics::linemod();
};

}  // namespace

TEST_F(CameraFrameModel, CropsKeepTheFirstModelAndCameraFramesUseTheSecond) {
  ASSERT_NE(crops->modelId(), frames->modelId());
  const double d = mug.model.diameter;
  const Pose at_crop(turn, Eigen::Vector3d(0.02, -0.01, 2.2 * d));
  const double z = 0.5 * (vga.fx() + vga.fy()) * d / 100.0;  // about 100 px across
  const Pose at_vga(turn, Eigen::Vector3d(0.25 * z, -0.1 * z, z));
  const RgbdFrame crop = frameOf(CameraIntrinsics::mcmsDefault(), {at_crop}, "a crop");
  const RgbdFrame camera_frame = frameOf(vga, {at_vga}, "a VGA frame");

  auto both = registered(crops, frames), crops_only = registered(crops, nullptr), frames_only = registered(frames, nullptr);
  const GamlPoseResult crop_both = estimateOn(*both, crop);
  ASSERT_TRUE(crop_both.found) << crop_both.reason;
  EXPECT_LT(addInDiameters(mug.model, crop_both.pose, at_crop), 0.1);
  EXPECT_GT(crop_both.visible_support, 0.8);  // a right pose: the depth shows the mug where it is
  expectIdentical(crop_both, estimateOn(*crops_only, crop));

  const GamlPoseResult vga_both = estimateOn(*both, camera_frame);
  ASSERT_TRUE(vga_both.found) << vga_both.reason;
  ASSERT_TRUE(vga_both.zoomed);
  EXPECT_LT(addInDiameters(mug.model, vga_both.pose, at_vga), 0.1);
  EXPECT_GT(vga_both.visible_support, 0.8);
  expectIdentical(vga_both, estimateOn(*frames_only, camera_frame));
  const GamlPoseResult vga_crops_only = estimateOn(*crops_only, camera_frame);
  EXPECT_NE(vga_both.pose.t, vga_crops_only.pose.t) << "the two models' answers differ here, so the checks can tell them apart";

  // The object's latents from both models are in its embedding; from it alone, a new
  // estimator gives the same answers, and without the camera-frame latents it uses the first.
  const learn::ObjectEmbedding e = both->objectEmbedding();
  EXPECT_EQ(e.model_id, crops->modelId());
  EXPECT_EQ(e.camera_frames.model_id, frames->modelId());
  GamlPoseEstimation from_file(crops);
  from_file.setCameraFrameModel(frames);
  from_file.setObjectEmbedding(e, &mug.model);
  expectIdentical(estimateOn(from_file, camera_frame), vga_both, true);
  expectIdentical(estimateOn(from_file, crop), crop_both, true);
  learn::ObjectEmbedding bare = e;
  bare.camera_frames = learn::ObjectEmbedding::Latents();
  from_file.setObjectEmbedding(bare, &mug.model);
  // (Against the first model alone set from the same embedding: the colours the search sees
  // are then the same too, and the answers bit for bit.)
  GamlPoseEstimation crops_from_file(crops);
  crops_from_file.setObjectEmbedding(bare, &mug.model);
  const GamlPoseResult vga_bare = estimateOn(from_file, camera_frame);
  expectIdentical(vga_bare, estimateOn(crops_from_file, camera_frame));
  EXPECT_NE(vga_bare.pose.t, vga_both.pose.t);

  // Several objects per frame: the same choice per frame.
  MultiObjectPoseEstimation multi(crops);
  multi.setCameraFrameModel(frames);
  multi.addObject(e, &mug.model);
  multi.setInputFrame(camera_frame);
  expectIdentical(multi.estimate().at(0), vga_both, true);
}

TEST_F(CameraFrameModel, MismatchedModelsAreRefused) {
  // Latents of another camera-frame model: refused when a camera frame needs them.
  learn::ObjectEmbedding e = registered(crops, frames)->objectEmbedding();
  GamlPoseEstimation other(crops);
  other.setCameraFrameModel(crops);  // the same model twice: one model for every frame
  EXPECT_EQ(other.cameraFrameModel(), nullptr);
  e.camera_frames.model_id = "0123456789abcdef";
  GamlPoseEstimation est(crops);
  est.setCameraFrameModel(frames);
  est.setObjectEmbedding(e, &mug.model);
  const double z = 0.5 * (vga.fx() + vga.fy()) * mug.model.diameter / 100.0;
  est.setInputFrame(frameOf(vga, {Pose(turn, Eigen::Vector3d(0, 0, z))}, "a VGA frame"));
  try {
    est.estimate();
    ADD_FAILURE() << "latents of another camera-frame model were used";
  } catch (const InvalidInput& ex) {
    EXPECT_NE(std::string(ex.what()).find("0123456789abcdef"), std::string::npos) << ex.what();
  }
  // A camera-frame model on another backbone cannot share the seeds.
  const std::string fpfh = std::filesystem::path(GAML_SHIPPED_MODEL).parent_path() / "gaml_pbr_gnn_fpfh.model";
  EXPECT_THROW(est.setCameraFrameModel(std::make_shared<learn::GamlModel>(learn::GamlModel::load(fpfh))), InvalidInput);
}
