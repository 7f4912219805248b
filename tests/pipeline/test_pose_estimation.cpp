// GamlPoseEstimation end to end on generated scenes, with a small untrained model: what is
// checked here is the plumbing and the answers to bad input, not accuracy (see gaml eval).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include <opencv2/imgproc.hpp>
#include <pcl/kdtree/kdtree_flann.h>

#include "pcl_gaml/error.h"
#include "pcl_gaml/io/bop.h"
#include "pcl_gaml/learn/learned_feature.h"
#include "pcl_gaml/learn/runtime.h"
#include "pcl_gaml/keypoints.h"
#include "pcl_gaml/pipeline/dataset_evaluation.h"
#include "pcl_gaml/pipeline/gaml_pose_estimation.h"
#include "pcl_gaml/pipeline/model_colours.h"
#include "pcl_gaml/pipeline/multi_object_estimation.h"
#include "pcl_gaml/registration/dense_pose_search.h"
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

  /// For the plumbing with the untrained network: every seed is "object", so poses are found
  /// (random votes still give one), and the search is small.
  GamlPoseEstimationConfig plumbingConfig() const {
    GamlPoseEstimationConfig c = est_->config();
    c.predict.object_threshold = -1.f;
    c.colour_gate_tolerance = 0.0;
    c.pose.search.uniform_rotations = 8;
    c.resegment_uniform_rotations = 8;
    c.pose.min_center_support = 0.0;
    c.pose.max_relative_spread = 10.0;
    return c;
  }
  /// A VGA frame of a generated mug 70-110 pixels across.
  static RgbdFrame vgaMugFrame() {
    synth::SceneConfig sc;
    sc.camera = CameraIntrinsics::linemod();
    sc.min_object_pixels = 70;
    sc.max_object_pixels = 110;
    return synth::SceneGenerator(sc).render(synth::generateObject("mug", 11, 1), {}, 103).frame;
  }

  /// The bytes of `e`'s embedding file, saved as root_/name.emb.
  static std::string embeddingBytes(const GamlPoseEstimation& e, const std::string& name) {
    const std::string path = root_ + "/" + name + ".emb";
    e.objectEmbedding().save(path);
    std::ifstream f(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), {});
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

// setContext prepares the views on several threads: the same embedding as on one, and a bad
// view still named (the first of them).
TEST_F(PoseEstimation, ContextViewsPreparedInParallelGiveTheSameEmbedding) {
  GamlPoseEstimationConfig one = est_->config(), three = est_->config();
  one.context_workers = 1;
  three.context_workers = 3;
  GamlPoseEstimation a(model_, one), b(model_, three);
  a.setContext(views_, object_);
  b.setContext(views_, object_);
  const std::string ba = embeddingBytes(a, "one"), bb = embeddingBytes(b, "three");
  ASSERT_GT(ba.size(), 1000u);
  EXPECT_EQ(ba, bb) << "the embedding files differ";
  std::vector<AnnotatedView> bad = views_;
  bad[2].object_to_camera.t += Eigen::Vector3d(0.0, 0.0, 5.0);  // the pose does not fit view 2
  try {
    b.setContext(bad, object_);
    FAIL() << "a view whose pose does not fit was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("view 2"), std::string::npos) << e.what();
  }
}

// context_seeds sets each context view's seeds: 0 is the targets' count, the same embedding
// as that count given; another count, another embedding.
TEST_F(PoseEstimation, ContextSeedsSetTheSeedsOfEachContextView) {
  auto embeddingWith = [&](int context_seeds) {
    GamlPoseEstimationConfig c = est_->config();
    c.context_seeds = context_seeds;
    GamlPoseEstimation e(model_, c);
    e.setContext(views_, object_);
    return embeddingBytes(e, "ctx" + std::to_string(context_seeds));
  };
  ASSERT_EQ(est_->config().seeds.num_seeds, 256);
  const std::string same = embeddingWith(0), given = embeddingWith(256), fewer = embeddingWith(128);
  ASSERT_GT(same.size(), 1000u);
  EXPECT_EQ(same, given) << "context_seeds 0 is not the targets' seed count";
  EXPECT_NE(same, fewer) << "context_seeds 128 made the embedding of 256 seeds per view";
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
  // The file carries the model points, so the embedding alone runs the dense stage: the
  // same pose as with the context and the mesh.
  ASSERT_EQ(other.objectEmbedding().model_points.size(), static_cast<size_t>(est_->config().dense_model_points));
  if (direct.found) {
    EXPECT_TRUE(direct.dense_stage);
    EXPECT_TRUE(loaded.dense_stage);
    EXPECT_LT(Pose::rotationError(loaded.pose, direct.pose), 1e-9);
    EXPECT_LT((loaded.pose.t - direct.pose.t).norm(), 1e-9);
    EXPECT_DOUBLE_EQ(loaded.confidence, direct.confidence);
  }
  // An embedding without them (files written before session 7) and no mesh: the keypoint
  // pose, flagged, at most half confidence.
  learn::ObjectEmbedding old = learn::ObjectEmbedding::load(path);
  old.model_points.clear();
  other.setObjectEmbedding(old);
  const GamlPoseResult coarse = other.estimate();
  ASSERT_EQ(coarse.found, direct.found);
  if (coarse.found) {
    EXPECT_FALSE(coarse.dense_stage);
    EXPECT_LE(coarse.confidence, kUnverifiedConfidence * coarse.details.confidence + 1e-12);
    EXPECT_LE(coarse.confidence, kUnverifiedConfidence);
  }

  // With the object's mesh the saved embedding runs the dense search with the context's
  // colours, as setContext did: the same pose, and the colours are in the file.
  ASSERT_FALSE(est_->objectEmbedding().appearance_points.empty());
  other.setObjectEmbedding(path, &object_);
  EXPECT_EQ(other.objectEmbedding().appearance_points.size(), est_->objectEmbedding().appearance_points.size());
  const GamlPoseResult searched = other.estimate();
  ASSERT_EQ(searched.found, direct.found);
  if (direct.found) {
    EXPECT_LT(Pose::rotationError(searched.pose, direct.pose), 1e-9);
    EXPECT_LT((searched.pose.t - direct.pose.t).norm(), 1e-9);
    EXPECT_DOUBLE_EQ(searched.details.search.terms.colour_mismatch_ratio, direct.details.search.terms.colour_mismatch_ratio);
  }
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

// FrameSeeds estimates the normals at its seeds alone: the seeds and their inputs are those
// of the whole frame's cloud with its normals.
TEST_F(PoseEstimation, SeedNormalsAreTheWholeFramesNormals) {
  const learn::FrameSeeds seeder;
  pcl::Indices seeds;
  filters::SeedCloud::Ptr bare;
  const learn::SeedInput in = seeder.compute(views_[0].frame, 7, &seeds, &bare);
  filters::SeedCloud::Ptr whole(new filters::SeedCloud);
  filters::RgbdToCloud to_cloud;
  to_cloud.setInputFrame(views_[0].frame);
  to_cloud.compute(*whole);
  EXPECT_EQ(seeder.sampleSeeds(whole, 7), seeds);
  const learn::SeedInput ref = seeder.fromCloud(*whole, seeds, views_[0].frame.rgb);
  ASSERT_EQ(in.size(), ref.size());
  EXPECT_TRUE(in.xyz == ref.xyz);
  EXPECT_TRUE(in.normals == ref.normals);
  EXPECT_TRUE(in.neighbours == ref.neighbours);
  int away = 0;  // the whole cloud has normals the seeds' cloud left out
  for (size_t i = 0; i < whole->size(); ++i) away += std::isfinite((*whole)[i].normal_x) && !std::isfinite((*bare)[i].normal_x);
  EXPECT_GT(away, 1000);
  pcl::PointCloud<pcl::Normal> wrong(3, 1);
  EXPECT_THROW(seeder.fromCloud(*whole, seeds, views_[0].frame.rgb, &wrong), InvalidInput);
  // The pipeline's seeder (local_normals, its default) gives the same seeds and inputs.
  const GamlPoseEstimationConfig pipeline;
  ASSERT_TRUE(pipeline.seeds.local_normals);
  const learn::SeedInput local = learn::FrameSeeds(pipeline.seeds).compute(views_[0].frame, 7);
  EXPECT_TRUE(local.xyz == ref.xyz);
  EXPECT_TRUE(local.neighbours == ref.neighbours);
  EXPECT_LT((local.normals - ref.normals).cwiseAbs().maxCoeff(), 1e-6f);
}

// The seeds' neighbours come from one batch of FLANN queries: the same lists, in the same
// order, as pcl::KdTreeFLANN asked one seed at a time, with duplicated seeds among them.
TEST_F(PoseEstimation, SeedNeighboursAreKdTreeFlannsOneQueryAtATime) {
  const learn::FrameSeeds seeder;
  pcl::Indices seeds;
  filters::SeedCloud::Ptr cloud;
  seeder.compute(views_[0].frame, 3, &seeds, &cloud);
  for (int i = 0; i < 40; ++i) seeds.push_back(seeds[static_cast<size_t>(5 * i)]);  // the same points twice
  const learn::SeedInput in = seeder.fromCloud(*cloud, seeds, views_[0].frame.rgb);
  pcl::PointCloud<pcl::PointXYZ>::Ptr xyz(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto i : seeds) xyz->push_back(pcl::PointXYZ((*cloud)[i].x, (*cloud)[i].y, (*cloud)[i].z));
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(xyz);
  const int k = static_cast<int>(in.neighbours.cols());
  ASSERT_EQ(k, 16);
  pcl::Indices found;
  std::vector<float> d2;
  for (int i = 0; i < static_cast<int>(seeds.size()); ++i) {
    tree.nearestKSearch((*xyz)[static_cast<size_t>(i)], static_cast<unsigned>(k), found, d2);
    std::vector<int> expected{i};
    for (size_t j = 0; j < found.size() && static_cast<int>(expected.size()) < k; ++j)
      if (found[j] != i) expected.push_back(found[j]);
    for (int c = 0; c < k; ++c) ASSERT_EQ(in.neighbours(i, c), expected[static_cast<size_t>(c)]) << "seed " << i;
    for (int c = 2; c < k; ++c)  // nearest first
      ASSERT_LE((in.xyz.row(i) - in.xyz.row(in.neighbours(i, c - 1))).norm(),
                (in.xyz.row(i) - in.xyz.row(in.neighbours(i, c))).norm() + 1e-7f);
  }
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

// The colours recorded on the model are the ones the views show where the model point projects.
TEST_F(PoseEstimation, ModelColoursAreTheContextPixelsWhereThePointsProject) {
  const std::vector<Eigen::Vector3f> points = sampleSurface(object_.mesh, 1500, 0);
  const double near = 0.02 * object_.diameter;
  const std::vector<Eigen::Vector3f> one = modelChromaticity(points, {views_[0]}, near);
  const std::vector<Eigen::Vector3f> all = modelChromaticity(points, views_, near);
  ASSERT_EQ(one.size(), points.size());
  auto seen = [](const std::vector<Eigen::Vector3f>& c) {
    return std::count_if(c.begin(), c.end(), [](const Eigen::Vector3f& v) { return v.allFinite(); });
  };
  // One view sees less than half of a mug (its back and inside are hidden); more views see more.
  EXPECT_GT(seen(one), 100);
  EXPECT_LT(seen(one), static_cast<long>(points.size()) / 2);
  EXPECT_GT(seen(all), seen(one));

  // Each seen point's colour against the pixel it projects to in view 0 (where the depth agrees).
  const AnnotatedView& v = views_[0];
  const CameraIntrinsics& cam = v.frame.camera;
  int compared = 0, close = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!one[i].allFinite()) continue;
    const Eigen::Vector3d x = v.object_to_camera * points[i].cast<double>();
    const int u = static_cast<int>(std::lround(cam.fx() * x.x() / x.z() + cam.cx()));
    const int r = static_cast<int>(std::lround(cam.fy() * x.y() / x.z() + cam.cy()));
    if (u < 0 || r < 0 || u >= cam.width || r >= cam.height || !v.visible_mask.at<uchar>(r, u)) continue;
    if (std::abs(v.frame.depth.at<float>(r, u) - x.z()) > 0.003) continue;
    const cv::Vec3b bgr = v.frame.rgb.at<cv::Vec3b>(r, u);
    const Eigen::Vector3f pixel = registration::DensePoseSearch::chromaticity(bgr[2] / 255.f, bgr[1] / 255.f, bgr[0] / 255.f);
    if (!pixel.allFinite()) continue;
    ++compared;
    close += (pixel - one[i]).lpNorm<1>() < 0.08f;
  }
  ASSERT_GT(compared, 50);
  EXPECT_GT(close, compared * 8 / 10) << close << " of " << compared;
  EXPECT_THROW(modelChromaticity({}, views_, near), InvalidInput);
}

// Seed precision and recall against the mask: 3 of 4 segmented seeds inside it, 3 of 6 seeds
// inside it segmented.
TEST(SegmentationQuality, CountsSeedsInsideTheMask) {
  cv::Mat mask = cv::Mat::zeros(4, 5, CV_8UC1);
  mask.rowRange(0, 2).setTo(255);  // pixels 0..9
  GamlPoseResult r;
  r.seed_indices = {0, 3, 7, 8, 9, 12, 15, 19, 2};
  r.object_indices = {0, 3, 7, 12};
  double precision = 0, recall = 0;
  segmentationQuality(r, mask, precision, recall);
  EXPECT_DOUBLE_EQ(precision, 0.75);
  EXPECT_DOUBLE_EQ(recall, 0.5);
  r.object_indices.clear();
  segmentationQuality(r, mask, precision, recall);
  EXPECT_EQ(precision, 0.0);
  EXPECT_EQ(recall, 0.0);
}

TEST(FailureAnalysis, SortsFailuresByWhatTheTruthScored) {
  auto frame = [](bool found, double add, bool scored, double answer, double truth, double truth_icp_add) {
    FrameRecord f;
    f.found = found;
    f.add = add;
    f.search.score = answer;
    f.has_ground_truth_score = scored;
    f.ground_truth_search.score = truth;
    f.ground_truth_icp_add = truth_icp_add;
    return f;
  };
  const std::vector<FrameRecord> frames = {
      frame(true, 0.05, true, 0.9, 0.95, 0.01),  // a success: not counted
      frame(false, 0.0, false, 0, 0, 0),         // not found: not a failure here
      frame(true, 0.4, true, 0.7, 0.9, 0.02),    // the truth scores higher: search miss
      frame(true, 0.3, true, 0.9, 0.8, 0.01),    // lower: score fault
      frame(true, 0.3, true, 0.9, 0.9, 0.01),    // equal: score fault
      frame(true, 0.5, true, 0.6, 0.9, 0.2),     // the truth's ICP drifted
      frame(true, 0.5, false, 0.6, 0, 0),        // no ground-truth score
  };
  const FailureAnalysis a = analyseFailures(frames);
  EXPECT_EQ(a.failures, 5);
  EXPECT_EQ(a.scored, 4);
  EXPECT_EQ(a.search_misses, 1);
  EXPECT_EQ(a.score_faults, 2);
  EXPECT_EQ(a.truth_drifts, 1);
}

TEST(ModelColours, PaletteMatchingAndTransfer) {
  const Eigen::Vector3f red(0.7f, 0.2f, 0.1f), blue(0.1f, 0.2f, 0.7f), nan = Eigen::Vector3f::Constant(NAN);
  const std::vector<bool> m = matchesPalette({red, blue, nan}, {red + Eigen::Vector3f(0.02f, -0.02f, 0.f),
                                                                 Eigen::Vector3f(0.2f, 0.6f, 0.2f), nan}, 0.05);
  EXPECT_EQ(m, (std::vector<bool>{true, false, true}));  // near red; green is not the object's; dark: no evidence
  EXPECT_EQ(matchesPalette({nan}, {Eigen::Vector3f(0.2f, 0.6f, 0.2f)}, 0.05), std::vector<bool>{true});

  const std::vector<Eigen::Vector3f> to =
      transferChromaticity({{0, 0, 0}, {0.1f, 0, 0}}, {red, blue}, {{0.001f, 0, 0}, {0.099f, 0, 0}, {0.05f, 0.05f, 0}}, 0.01);
  EXPECT_EQ(to[0], red);
  EXPECT_EQ(to[1], blue);
  EXPECT_FALSE(to[2].allFinite());  // nothing within 1 cm: unseen
  EXPECT_THROW(transferChromaticity({{0, 0, 0}}, {}, {{0, 0, 0}}, 0.01), InvalidInput);
}

// "Not here" by colour: every seed is segmented (the untrained network at threshold -1) in a
// frame painted green outside the object, so the share of segmented seeds with the object's
// colours is the share of seeds on the object (its visible mask); below absent_colour_below
// the object is reported not found before decoding, above it the answer is the one without.
TEST_F(PoseEstimation, TooFewSegmentedSeedsWithTheObjectsColoursMeanNotHere) {
  GamlPoseEstimationConfig c = est_->config();
  c.predict.object_threshold = -1.f;
  c.pose.search.uniform_rotations = 8;  // small: plumbing, not accuracy
  c.resegment_uniform_rotations = 8;
  c.pose.min_center_support = 0.0;
  c.pose.max_relative_spread = 10.0;
  c.colour_gate_min_kept = 0.0;  // the gate always applies
  c.absent_colour_below = 0.0;
  const AnnotatedView target = dataset_->loadView(keys_[4], 1);
  RgbdFrame painted = target.frame;
  painted.rgb = target.frame.rgb.clone();
  painted.rgb.setTo(cv::Scalar(30, 200, 30), target.visible_mask == 0);
  GamlPoseEstimation est(model_, c);
  est.setContext(views_, object_);
  est.setInputFrame(painted);
  const GamlPoseResult off = est.estimate();
  ASSERT_TRUE(off.found) << off.reason;
  int on_object = 0;
  const int w = target.frame.depth.cols;
  for (auto i : off.seed_indices) on_object += target.visible_mask.at<uchar>(i / w, i % w) != 0;
  const double share = static_cast<double>(on_object) / static_cast<double>(off.seed_indices.size());
  ASSERT_GT(share, 0.1);
  EXPECT_NEAR(off.colour_match, share, 0.1);
  // The gate kept the seeds of the object's colours: nearly all on the object.
  int kept_on_object = 0;
  for (auto i : off.object_indices) kept_on_object += target.visible_mask.at<uchar>(i / w, i % w) != 0;
  EXPECT_GT(kept_on_object, 0.9 * off.object_indices.size());

  c.absent_colour_below = off.colour_match + 0.05;
  est.setConfig(c);
  est.setContext(views_, object_);
  const GamlPoseResult absent = est.estimate();
  EXPECT_FALSE(absent.found);
  EXPECT_EQ(absent.reason.rfind("not here: ", 0), 0u) << absent.reason;
  EXPECT_DOUBLE_EQ(absent.colour_match, off.colour_match);
  EXPECT_TRUE(absent.object_indices.empty());  // nothing decoded
  EXPECT_FALSE(absent.dense_stage);

  c.absent_colour_below = off.colour_match - 0.05;
  est.setConfig(c);
  est.setContext(views_, object_);
  const GamlPoseResult present = est.estimate();
  ASSERT_TRUE(present.found) << present.reason;
  EXPECT_EQ(present.object_indices, off.object_indices);
  EXPECT_LT(Pose::rotationError(present.pose, off.pose), 1e-12);
  EXPECT_LT((present.pose.t - off.pose.t).norm(), 1e-12);
}

// min_confidence: an answer of lower confidence is "not here", on a crop and on a camera
// frame; below its confidence nothing changes. The confidence is the fit of its score and
// visible support.
TEST_F(PoseEstimation, AnAnswerBelowMinConfidenceIsNotHereAndTheConfidenceFollowsTheScore) {
  const GamlPoseEstimationConfig c = plumbingConfig();
  const RgbdFrame vga = vgaMugFrame();
  for (const RgbdFrame& frame : {dataset_->loadView(keys_[4], 1).frame, vga}) {
    GamlPoseEstimation est(model_, c);
    est.setContext(views_, object_);
    est.setInputFrame(frame);
    const GamlPoseResult kept = est.estimate();
    ASSERT_TRUE(kept.found) << kept.reason;
    ASSERT_GT(kept.details.search.starts, 0);
    const double score = kept.details.search.score;
    // The confidence is the validation fit's chance of a right answer at this score and
    // visible support (-1, not measured, counts as none: the untrained network's pose may
    // lie where no depth is).
    ASSERT_TRUE(kept.visible_support == -1.0 || (kept.visible_support >= 0.0 && kept.visible_support <= 1.0));
    const double z = c.confidence_bias + c.confidence_score_weight * score +
                     c.confidence_visible_weight * std::max(0.0, kept.visible_support);
    EXPECT_NEAR(kept.confidence, 1.0 / (1.0 + std::exp(-z)), 1e-12);
    ASSERT_GT(kept.confidence, 0.0);
    ASSERT_LT(kept.confidence, 1.0);
    GamlPoseEstimationConfig above = c;
    above.min_confidence = 0.5 * (1.0 + kept.confidence);
    est.setConfig(above);
    const GamlPoseResult absent = est.estimate();
    EXPECT_FALSE(absent.found);
    EXPECT_EQ(absent.reason.rfind("not here: confidence ", 0), 0u) << absent.reason;
    EXPECT_NE(absent.reason.find("min_confidence"), std::string::npos) << absent.reason;
    GamlPoseEstimationConfig below = c;
    below.min_confidence = 0.5 * kept.confidence;
    est.setConfig(below);
    const GamlPoseResult present = est.estimate();
    ASSERT_TRUE(present.found) << present.reason;
    EXPECT_LT(Pose::rotationError(present.pose, kept.pose), 1e-12);
    EXPECT_LT((present.pose.t - kept.pose.t).norm(), 1e-12);
  }
}

// The segmentation a pose implies: at the true pose, the seeds near the posed model are the
// ones in the visible mask.
TEST_F(PoseEstimation, SeedsNearThePosedModelAreTheObjectsSeeds) {
  const AnnotatedView target = dataset_->loadView(keys_[4], 1);
  est_->setContext(views_, object_);
  est_->setInputFrame(target.frame);
  const GamlPoseResult r = est_->estimate();  // for its seeds
  filters::SeedCloud cloud;
  filters::RgbdToCloud to_cloud;
  to_cloud.setInputFrame(target.frame);
  to_cloud.compute(cloud);
  std::vector<Eigen::Vector3f> xyz;
  int in_mask = 0;
  for (int i : r.seed_indices) {
    xyz.push_back(cloud[i].getVector3fMap());
    in_mask += target.visible_mask.at<uchar>(i / cloud.width, i % cloud.width) != 0;
  }
  const std::vector<Eigen::Vector3f> model = sampleSurface(object_.mesh, 2000, 0);
  const std::vector<int> near = pointsNearPosedModel(xyz, model, target.object_to_camera, 0.05 * object_.diameter);
  int hits = 0;
  for (int j : near) hits += target.visible_mask.at<uchar>(r.seed_indices[j] / cloud.width, r.seed_indices[j] % cloud.width) != 0;
  ASSERT_GT(in_mask, 20);
  EXPECT_GT(hits, 0.9 * near.size());   // precision
  EXPECT_GT(hits, 0.9 * in_mask);       // recall
  // Posed 2 diameters away, nothing is near.
  Pose away = target.object_to_camera;
  away.t.x() += 2 * object_.diameter;
  EXPECT_LT(pointsNearPosedModel(xyz, model, away, 0.05 * object_.diameter).size(), near.size() / 10 + 1);
}

// With the second pass off the network's segmentation is the answer's.
TEST_F(PoseEstimation, SecondPassOffKeepsTheNetworksSegmentation) {
  GamlPoseEstimationConfig c = est_->config();
  c.predict.object_threshold = -1.f;  // every seed is "object"
  c.predict.max_object_points = 10000;
  c.colour_gate_tolerance = 0.0;
  c.resegment_below = 0.0;
  est_->setConfig(c);
  est_->setContext(views_, object_);
  est_->setInputFrame(dataset_->loadView(keys_[4], 1).frame);
  const GamlPoseResult r = est_->estimate();
  EXPECT_FALSE(r.resegmented);
  EXPECT_EQ(r.object_indices.size(), r.seed_indices.size());
}

// With the ground-truth mask as segmentation, the ground truth explains the segment: its
// ICP stays at it, and most of the segment are inliers. A pose 3 diameters away (beyond
// the ICP's gate, so it stays there) explains nothing. It needs a segmentation, not a pose: the untrained model's votes may be too spread
// for one. Without an object model there is nothing to score against.
TEST_F(PoseEstimation, ScorePoseExplainsAResultAgainstTheTruth) {
  est_->setContext(views_, object_);
  const AnnotatedView target = dataset_->loadView(keys_[4], 1);
  est_->setInputFrame(target.frame);
  est_->setSegmentationMask(target.visible_mask);
  const GamlPoseResult r = est_->estimate();
  ASSERT_GE(r.object_indices.size(), 20u) << r.reason;
  const registration::DensePoseSearchResult at_truth = est_->scorePose(r, target.object_to_camera);
  EXPECT_LT((at_truth.pose.t - target.object_to_camera.t).norm(), 0.05 * object_.diameter);
  EXPECT_GT(at_truth.terms.inlier_ratio, 0.7);
  Pose away = target.object_to_camera;
  away.t.x() += 3.0 * object_.diameter;
  const registration::DensePoseSearchResult far = est_->scorePose(r, away);
  EXPECT_LT((far.pose.t - away.t).norm(), 1e-9);
  EXPECT_EQ(far.terms.inlier_ratio, 0.0);

  GamlPoseEstimation no_model(model_, est_->config());
  learn::ObjectEmbedding bare = est_->objectEmbedding();
  bare.model_points.clear();  // as written before session 7, and no ObjectModel: no dense stage
  no_model.setObjectEmbedding(bare);
  no_model.setInputFrame(target.frame);
  EXPECT_THROW(no_model.scorePose(r, target.object_to_camera), InvalidInput);
}

// A VGA camera frame: the context views and the target are zoomed to the training scale,
// and what comes back is in the input's pixels. With a given mask the region is the mask's:
// every segmented seed is a pixel of it. With a region of interest, every segmented seed is
// inside it. Bad regions and masks are refused.
TEST_F(PoseEstimation, CameraFramesAreZoomedToTheTrainingScale) {
  synth::SceneConfig sc;
  sc.camera = CameraIntrinsics::linemod();
  sc.min_object_pixels = 70;
  sc.max_object_pixels = 110;
  const synth::SceneGenerator gen(sc);
  const synth::SynthObject mug = synth::generateObject("mug", 11, 1);
  std::vector<AnnotatedView> views;
  for (int i = 0; i < 4; ++i) {
    synth::SynthView v = gen.render(mug, {}, 100 + i);
    AnnotatedView a;
    a.frame = v.frame;
    a.frame.source = "vga " + std::to_string(i);
    a.object_to_camera = v.object_to_camera;
    a.visible_mask = v.visible_mask;
    views.push_back(a);
  }
  est_->setContext({views[0], views[1], views[2]}, mug.model);
  // The same context, registered again under another configuration, and the target estimated.
  auto estimateWith = [&](const GamlPoseEstimationConfig& config) {
    est_->setConfig(config);
    est_->setContext({views[0], views[1], views[2]}, mug.model);
    return est_->estimate();
  };
  const AnnotatedView& target = views[3];
  est_->setInputFrame(target.frame);
  est_->setSegmentationMask(target.visible_mask);
  const GamlPoseResult r = est_->estimate();
  EXPECT_TRUE(r.zoomed);
  EXPECT_EQ(r.regions_tried, 1);
  // The object's ~90 px diameter is shown at 0.76 x 240 = 182 px.
  const double projected = 0.5 * (sc.camera.fx() + sc.camera.fy()) * mug.model.diameter /
                           (target.object_to_camera * mug.model.keypoints[kCenterKeypoint].cast<double>()).z();
  EXPECT_NEAR(r.zoom, 0.76 * 240 / projected, 0.25 * r.zoom);
  ASSERT_GE(r.object_indices.size(), 20u) << r.reason;
  for (auto i : r.object_indices) ASSERT_NE(target.visible_mask.at<uchar>(i / 640, i % 640), 0) << i;
  const cv::Rect box = cv::boundingRect(target.visible_mask);
  EXPECT_TRUE((r.window & cv::Rect2d(box)).area() > 0.99 * box.area());

  // A region of interest: segmented seeds only inside it.
  est_->setSegmentationMask(cv::Mat());
  GamlPoseEstimationConfig c = est_->config();
  c.predict.object_threshold = -1.f;  // the untrained network: every seed is "object"
  c.colour_gate_tolerance = 0.0;
  est_->setConfig(c);
  est_->setContext({views[0], views[1], views[2]}, mug.model);
  const cv::Rect roi(box.x + box.width / 4, box.y, box.width / 2, box.height);
  est_->setRegionOfInterest(roi);
  const GamlPoseResult in_roi = est_->estimate();
  EXPECT_TRUE(in_roi.zoomed);
  ASSERT_FALSE(in_roi.object_indices.empty());
  for (auto i : in_roi.object_indices) ASSERT_TRUE(roi.contains(cv::Point(i % 640, i / 640))) << i;
  // Without one, the coarse pass finds candidate regions over the whole frame.
  est_->setRegionOfInterest(cv::Rect());
  const GamlPoseResult coarse = est_->estimate();
  EXPECT_GE(coarse.regions_found, 1);
  EXPECT_GE(coarse.regions_tried, 1);
  // A coarse region's zoomed pass takes as the object only seeds in a square of region_box x
  // its projected diameter around its centre (every seed here is "object").
  GamlPoseEstimationConfig boxed = c;
  boxed.region_box = 0.5;
  boxed.region_snap = false;  // (a region in a cluster would take the cluster's box)
  boxed.coarse_retry = GamlPoseEstimationConfig::CoarseRetry::kOff;
  const GamlPoseResult in_box = estimateWith(boxed);
  ASSERT_GE(in_box.chosen_region, 0);
  ASSERT_FALSE(in_box.object_indices.empty());
  const ObjectRegion& chosen = in_box.region_attempts[static_cast<size_t>(in_box.chosen_region)].region;
  const double half = 0.25 * chosen.projected_diameter + 1.0;  // + a pixel for the zoom's rounding
  for (auto i : in_box.object_indices)
    ASSERT_TRUE(std::abs(i % 640 - chosen.u) <= half && std::abs(i / 640 - chosen.v) <= half)
        << i % 640 << "," << i / 640 << " outside the box around " << chosen.u << "," << chosen.v;
  EXPECT_LT(in_box.object_indices.size(), coarse.object_indices.size());
  // With its seeds among the mug's colours (every seed still "object"), the coarse pass's
  // densest region is the mug, not the room's clutter, once the clutter's colours differ
  // from the mug's (here painted green: the room's greys are the mug's too).
  RgbdFrame painted = target.frame;
  painted.rgb = target.frame.rgb.clone();
  painted.rgb.setTo(cv::Scalar(30, 200, 30), target.visible_mask == 0);
  GamlPoseEstimationConfig coloured = c;
  coloured.colour_gate_tolerance = 0.05;
  coloured.coarse_colour_seeds = true;
  coloured.region_full_searches = 2;
  coloured.coarse_retry = GamlPoseEstimationConfig::CoarseRetry::kOff;
  est_->setConfig(coloured);
  est_->setContext({views[0], views[1], views[2]}, mug.model);
  est_->setInputFrame(painted);
  const GamlPoseResult by_colour = est_->estimate();
  ASSERT_FALSE(by_colour.region_attempts.empty());
  // A full search on a second region can only raise the answer's score.
  coloured.region_full_searches = 1;
  const GamlPoseResult one_full = estimateWith(coloured);
  ASSERT_EQ(one_full.found, by_colour.found);
  if (by_colour.found) {
    EXPECT_GE(by_colour.details.search.score, one_full.details.search.score);
    ASSERT_GE(by_colour.chosen_region, 0);
    EXPECT_LT(by_colour.chosen_region, static_cast<int>(by_colour.region_attempts.size()));
  }
  // region_snap: the mug stands on the room's floor, so the coarse region on it lies in a
  // cluster off the floor's plane and takes that cluster's box, the mug's outline (not a
  // square around the region's centre); the chosen region's object seeds lie in its box.
  GamlPoseEstimationConfig snapping = coloured;
  snapping.region_snap = true;
  const GamlPoseResult snapped = estimateWith(snapping);
  const Eigen::Vector2d mug_px =
      target.frame.camera.project(target.object_to_camera * mug.model.keypoints[kCenterKeypoint].cast<double>());
  int on_mug = 0;
  for (const auto& a : snapped.region_attempts) {
    if ((Eigen::Vector2d(a.region.u, a.region.v) - mug_px).norm() > 0.5 * a.region.projected_diameter) continue;
    ++on_mug;
    ASSERT_FALSE(a.region.box.empty());
    // The cluster lies on the mug and holds most of it (its bottom went with the floor).
    const double overlap = (a.region.box & cv::Rect2d(box)).area();
    EXPECT_GT(overlap, 0.8 * a.region.box.area()) << a.region.box << " mask box " << box;
    EXPECT_GT(overlap, 0.5 * box.area()) << a.region.box << " mask box " << box;
    EXPECT_TRUE(a.region.box.contains(cv::Point2d(mug_px.x(), mug_px.y())));
  }
  EXPECT_GE(on_mug, 1);
  ASSERT_GE(snapped.chosen_region, 0);
  const cv::Rect2d b = snapped.region_attempts[static_cast<size_t>(snapped.chosen_region)].region.box;
  const cv::Rect2d grown(b.x - 1, b.y - 1, b.width + 2, b.height + 2);  // a pixel for the zoom's rounding
  if (!b.empty()) {
    for (auto i : snapped.object_indices)
      ASSERT_TRUE(grown.contains(cv::Point2d(i % 640, i / 640))) << i % 640 << "," << i / 640;
  }
  // A second coarse pass over the whole frame when the answer is not convincing (here always:
  // no score reaches 2): its regions (the clutter's: every seed is "object") follow the
  // first's, and its answer, never convincing either, does not replace the first.
  EXPECT_FALSE(by_colour.coarse_retried);
  GamlPoseEstimationConfig retrying = coloured;
  retrying.region_full_searches = 2;
  retrying.coarse_retry = GamlPoseEstimationConfig::CoarseRetry::kWholeFrame;
  retrying.coarse_retry_below = 2.0;
  retrying.surface_regions = 0;
  const GamlPoseResult retried = estimateWith(retrying);
  EXPECT_TRUE(retried.coarse_retried);
  EXPECT_GT(retried.region_attempts.size(), by_colour.region_attempts.size());
  EXPECT_GT(retried.regions_tried, by_colour.regions_tried);
  EXPECT_EQ(retried.found, by_colour.found);
  EXPECT_LT((retried.pose.R - by_colour.pose.R).norm() + (retried.pose.t - by_colour.pose.t).norm(), 1e-12);
  if (retried.found) {
    ASSERT_GE(retried.chosen_region, 0);
    EXPECT_LT(retried.chosen_region, static_cast<int>(retried.region_attempts.size()));
  }
  EXPECT_FALSE(retried.surface_regions_looked);
  // Then regions from the geometry: the mug stands on the room's floor, so some cluster off
  // its planes is the mug's size; those a diameter from the regions tried are searched, and
  // their answer, not convincing either, does not replace the first.
  GamlPoseEstimationConfig surface = retrying;
  surface.surface_regions = 3;
  const GamlPoseResult looked = estimateWith(surface);
  EXPECT_TRUE(looked.surface_regions_looked);
  EXPECT_GE(looked.region_attempts.size(), retried.region_attempts.size());
  EXPECT_EQ(looked.found, retried.found);
  EXPECT_LT((looked.pose.R - retried.pose.R).norm() + (looked.pose.t - retried.pose.t).norm(), 1e-12);
  // Found by neither pass (no segmentation has a million seeds): the reason tells both.
  GamlPoseEstimationConfig unfindable = retrying;
  unfindable.min_object_points = 1000000;
  const GamlPoseResult neither = estimateWith(unfindable);
  EXPECT_FALSE(neither.found);
  EXPECT_TRUE(neither.coarse_retried);
  EXPECT_EQ(neither.reason.rfind("segmentation found ", 0), 0u) << neither.reason;
  EXPECT_NE(neither.reason.find("; second coarse pass: " + std::to_string(neither.regions_tried - by_colour.regions_tried) +
                                " region(s), segmentation found "),
            std::string::npos)
      << neither.reason;
  est_->setConfig(retrying);
  est_->setContext({views[0], views[1], views[2]}, mug.model);
  // A given region never retries.
  est_->setRegionOfInterest(roi);
  EXPECT_FALSE(est_->estimate().coarse_retried);
  est_->setRegionOfInterest(cv::Rect());
  const ObjectRegion& first = by_colour.region_attempts.front().region;
  EXPECT_TRUE(cv::Rect(box.x - box.width / 2, box.y - box.height / 2, 2 * box.width, 2 * box.height)
                  .contains(cv::Point(static_cast<int>(first.u), static_cast<int>(first.v))))
      << first.u << "," << first.v << " box " << box;
  est_->setConfig(c);
  est_->setContext({views[0], views[1], views[2]}, mug.model);
  est_->setInputFrame(target.frame);

  // A region without depth holds nothing: "not found", not an error.
  RgbdFrame holed = target.frame;
  holed.depth = holed.depth.clone();
  holed.depth(cv::Rect(0, 0, 50, 50)).setTo(0.f);
  est_->setInputFrame(holed);
  est_->setRegionOfInterest(cv::Rect(0, 0, 50, 50));
  const GamlPoseResult nothing = est_->estimate();
  EXPECT_FALSE(nothing.found);
  EXPECT_NE(nothing.reason.find("holds no depth"), std::string::npos) << nothing.reason;
  est_->setInputFrame(target.frame);
  est_->setRegionOfInterest(cv::Rect(600, 400, 100, 100));  // beyond the frame
  EXPECT_THROW(est_->estimate(), InvalidInput);
  est_->setRegionOfInterest(cv::Rect(10, 10, -5, 10));
  EXPECT_THROW(est_->estimate(), InvalidInput);
  est_->setRegionOfInterest(cv::Rect());
  est_->setSegmentationMask(cv::Mat(240, 240, CV_8UC1, cv::Scalar(255)));  // the wrong size
  try {
    est_->estimate();
    FAIL() << "a mask of the wrong size was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("640x480"), std::string::npos) << e.what();
  }
}

// Several objects in one frame share the cloud, seeds and backbone, and each gets exactly the
// answer it gets alone: in a training-scale crop and in a camera frame (coarse pass, zoom).
TEST_F(PoseEstimation, SeveralObjectsShareTheFrameWorkAndGetTheirOwnAnswers) {
  const GamlPoseEstimationConfig c = plumbingConfig();
  const learn::ObjectEmbedding a = [&] {
    GamlPoseEstimation e(model_, c);
    e.setContext({views_[0], views_[1], views_[2]}, object_);
    return e.objectEmbedding();
  }();
  const learn::ObjectEmbedding b = [&] {
    GamlPoseEstimation e(model_, c);
    e.setContext({views_[1], views_[2]}, object_);
    return e.objectEmbedding();
  }();
  const RgbdFrame vga = vgaMugFrame();
  for (const RgbdFrame& frame : {dataset_->loadView(keys_[4], 1).frame, vga}) {
    MultiObjectPoseEstimation multi(model_, c);
    EXPECT_EQ(multi.addObject(a), 0);
    EXPECT_EQ(multi.addObject(b), 1);  // no mesh: the embeddings' model points
    multi.setInputFrame(frame);
    const std::vector<GamlPoseResult> together = multi.estimate();
    ASSERT_EQ(together.size(), 2u);
    for (int i = 0; i < 2; ++i) {
      GamlPoseEstimation alone(model_, c);
      alone.setObjectEmbedding(i == 0 ? a : b);
      alone.setInputFrame(frame);
      const GamlPoseResult r = alone.estimate();
      const GamlPoseResult& t = together[static_cast<size_t>(i)];
      ASSERT_EQ(r.found, t.found) << i << " " << r.reason << " / " << t.reason;
      EXPECT_EQ(r.seed_indices, t.seed_indices) << i;
      EXPECT_EQ(r.object_indices, t.object_indices) << i;
      EXPECT_EQ(r.zoomed, t.zoomed);
      EXPECT_EQ(r.regions_found, t.regions_found);
      if (r.found) {
        EXPECT_TRUE(t.dense_stage);
        EXPECT_LT(Pose::rotationError(r.pose, t.pose), 1e-12) << i;
        EXPECT_LT((r.pose.t - t.pose.t).norm(), 1e-12) << i;
      }
    }
    EXPECT_TRUE(together[0].found || together[1].found) << together[0].reason << " / " << together[1].reason;
  }
  EXPECT_THROW(MultiObjectPoseEstimation(model_, c).estimate(), InvalidInput);  // no objects
  learn::FeatureMatrix wrong(3, 4);
  EXPECT_THROW(model_->predict(learn::SeedInput(), wrong, a), InvalidInput);
}
