// GamlPoseEstimation end to end on generated scenes, with a small untrained model: what is
// checked here is the plumbing and the answers to bad input, not accuracy (see gaml eval).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "pcl_gaml/error.h"
#include "pcl_gaml/io/bop.h"
#include "pcl_gaml/learn/learned_feature.h"
#include "pcl_gaml/learn/runtime.h"
#include "pcl_gaml/pipeline/gaml_pose_estimation.h"
#include "pcl_gaml/synth/dataset_generator.h"

using namespace pcl_gaml;
namespace fs = std::filesystem;

namespace {

learn::ModelConfig smallModel() {
  learn::ModelConfig c;
  c.backbone.feature_dim = 32;
  c.backbone.image_channels = {8, 16};
  c.backbone.point_channels = {16, 16};
  c.meta.latent_dim = 32;
  c.meta.encoder_layers = {32, 32};
  c.meta.segmentation_layers = {32, 32};
  c.meta.local_layers = {32, 32};
  c.meta.global_layers = {32};
  return c;
}

class PoseEstimation : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    learn::configureRuntime(1);  // ctest runs suites in parallel: one thread each
    root_ = (fs::temp_directory_path() / ("gaml_pipeline_" + std::to_string(::getpid()))).string();
    synth::DatasetConfig dc;
    dc.out = root_;
    dc.categories = {"mug"};
    dc.objects_per_category = 1;
    dc.images_per_object = 5;
    dc.split = "test";
    dc.seed = 3;
    dc.threads = 1;
    synth::DatasetGenerator(dc).run();
    dataset_ = std::make_shared<io::BopDataset>(root_, "test");
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  void SetUp() override {
    model_ = std::make_shared<learn::GamlModel>(smallModel(), 1);
    GamlPoseEstimationConfig c;
    c.seeds.num_seeds = 256;
    est_ = std::make_shared<GamlPoseEstimation>(model_, c);
    object_ = dataset_->loadModel(1);
    keys_ = dataset_->imagesOf(1);
    for (int i = 0; i < 3; ++i) views_.push_back(dataset_->loadView(keys_[i], 1));
  }

  static std::string root_;
  static std::shared_ptr<io::BopDataset> dataset_;
  std::shared_ptr<learn::GamlModel> model_;
  GamlPoseEstimation::Ptr est_;
  ObjectModel object_;
  std::vector<io::ImageKey> keys_;
  std::vector<AnnotatedView> views_;
};
std::string PoseEstimation::root_;
std::shared_ptr<io::BopDataset> PoseEstimation::dataset_;

TEST_F(PoseEstimation, RunsEndToEndAndIsDeterministic) {
  est_->setContext(views_, object_);
  const AnnotatedView target = dataset_->loadView(keys_[4], 1);
  est_->setInputFrame(target.frame);
  est_->setSegmentationMask(target.visible_mask);  // GT segmentation: the pose stage must run
  const GamlPoseResult a = est_->estimate();
  const GamlPoseResult b = est_->estimate();
  ASSERT_GE(a.object_indices.size(), 20u) << a.reason;
  EXPECT_EQ(a.object_indices, b.object_indices);
  EXPECT_EQ(a.found, b.found);
  EXPECT_TRUE(a.pose.R.isApprox(b.pose.R));
  EXPECT_GT(a.times.total, 0.0);
  // Every segmented seed is a pixel of the mask.
  for (auto i : a.object_indices)
    EXPECT_NE(target.visible_mask.at<uchar>(i / target.frame.camera.width, i % target.frame.camera.width), 0);
}

TEST_F(PoseEstimation, SavedEmbeddingGivesTheSameAnswerAsTheContext) {
  est_->setContext(views_, object_);
  const std::string path = root_ + "/mug.emb";
  est_->objectEmbedding().save(path);
  const AnnotatedView target = dataset_->loadView(keys_[3], 1);
  est_->setInputFrame(target.frame);
  est_->setSegmentationMask(target.visible_mask);
  const GamlPoseResult direct = est_->estimate();
  GamlPoseEstimation other(model_, est_->config());
  other.setObjectEmbedding(path);
  other.setInputFrame(target.frame);
  other.setSegmentationMask(target.visible_mask);
  const GamlPoseResult loaded = other.estimate();
  EXPECT_EQ(direct.object_indices, loaded.object_indices);
  EXPECT_EQ(direct.found, loaded.found);
  for (int k = 0; k < kNumKeypoints; ++k) EXPECT_TRUE(direct.voted_keypoints[k].isApprox(loaded.voted_keypoints[k]));
}

TEST_F(PoseEstimation, OrganizedCloudInputEqualsFrameInput) {
  est_->setContext(views_, object_);
  const AnnotatedView target = dataset_->loadView(keys_[4], 1);
  est_->setInputFrame(target.frame);
  const GamlPoseResult from_frame = est_->estimate();
  filters::SeedCloud::Ptr cloud(new filters::SeedCloud);
  filters::RgbdToCloud to_cloud;
  to_cloud.setInputFrame(target.frame);
  to_cloud.compute(*cloud);
  est_->setInputCloud(cloud);
  const GamlPoseResult from_cloud = est_->estimate();
  EXPECT_EQ(from_frame.object_indices, from_cloud.object_indices);
}

TEST_F(PoseEstimation, AnEmptySegmentationIsNotFound) {
  est_->setContext(views_, object_);
  const AnnotatedView target = dataset_->loadView(keys_[4], 1);
  est_->setInputFrame(target.frame);
  est_->setSegmentationMask(cv::Mat::zeros(target.visible_mask.size(), CV_8UC1));
  const GamlPoseResult r = est_->estimate();
  EXPECT_FALSE(r.found);
  EXPECT_NE(r.reason.find("segmentation found 0"), std::string::npos) << r.reason;
}

TEST_F(PoseEstimation, BadInputIsRefusedWithAClearMessage) {
  EXPECT_THROW(est_->estimate(), InvalidInput);  // no object yet
  EXPECT_THROW(est_->setContext({views_[0]}, object_), InvalidInput);  // one view < min 2
  std::vector<AnnotatedView> wrong = views_;
  wrong[1].object_to_camera.t += Eigen::Vector3d(0.0, 0.0, 2.0 * object_.diameter + 0.3);
  try {
    est_->setContext(wrong, object_);
    FAIL() << "a wrong context pose was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("view 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pose does not fit"), std::string::npos) << e.what();
  }
  std::vector<AnnotatedView> empty_mask = views_;
  empty_mask[0].visible_mask = cv::Mat(empty_mask[0].visible_mask.size(), CV_8UC1, cv::Scalar(0));  // new buffer: = zeros() would write into the shared one
  EXPECT_THROW(est_->setContext(empty_mask, object_), InvalidInput);

  est_->setContext(views_, object_);
  RgbdFrame nan = views_[0].frame;
  nan.depth = nan.depth.clone();
  nan.depth.at<float>(3, 3) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(est_->setInputFrame(nan), InvalidInput);
  RgbdFrame zero = views_[0].frame;
  zero.depth = cv::Mat(zero.depth.size(), CV_32FC1, cv::Scalar(0));
  EXPECT_THROW(est_->setInputFrame(zero), InvalidInput);
  filters::SeedCloud::Ptr flat(new filters::SeedCloud);
  flat->resize(10);  // unorganized
  EXPECT_THROW(est_->setInputCloud(flat), InvalidInput);
  // An embedding made by another model is refused when used.
  GamlPoseEstimation other(std::make_shared<learn::GamlModel>(smallModel(), 2), est_->config());
  other.setObjectEmbedding(est_->objectEmbedding());
  other.setInputFrame(views_[0].frame);
  EXPECT_THROW(other.estimate(), InvalidInput);
}

TEST_F(PoseEstimation, BackbonesWorkAsPclFeatures) {
  filters::SeedCloud::Ptr cloud(new filters::SeedCloud);
  filters::RgbdToCloud to_cloud;
  to_cloud.setInputFrame(views_[0].frame);
  to_cloud.compute(*cloud);
  filters::SeedSampler sampler;
  sampler.setInputCloud(cloud);
  sampler.setNumSeeds(128);
  pcl::IndicesPtr seeds(new pcl::Indices);
  sampler.filter(*seeds);

  learn::LearnedFeature learned(model_);
  learned.setInputCloud(cloud);
  learned.setIndices(seeds);
  learn::FeatureCloud out;
  learned.compute(out);
  ASSERT_EQ(out.size(), seeds->size());
  const learn::FeatureMatrix direct = model_->features(
      learn::FrameSeeds().fromCloud(*cloud, *seeds, learn::FrameSeeds::imageOf(*cloud)));
  for (int c = 0; c < 32; ++c) EXPECT_FLOAT_EQ(out[5].descriptor[c], direct(5, c));
  EXPECT_FLOAT_EQ(out[5].descriptor[100], 0.f);  // beyond the model's 32 features

  learn::FpfhColorFeature fpfh;
  fpfh.setInputCloud(cloud);
  fpfh.setIndices(seeds);
  learn::FeatureCloud hist;
  fpfh.compute(hist);
  ASSERT_EQ(hist.size(), seeds->size());
  const auto& p = (*cloud)[(*seeds)[0]];
  EXPECT_FLOAT_EQ(hist[0].descriptor[33], p.r / 255.f);
  EXPECT_FLOAT_EQ(hist[0].descriptor[36], p.normal_x);
  float fpfh_sum = 0;
  for (int c = 0; c < 33; ++c) fpfh_sum += hist[0].descriptor[c];
  EXPECT_NEAR(fpfh_sum, 3.f, 0.05f);  // three 11-bin histograms of 100% each, scaled by 1/100
}

}  // namespace
