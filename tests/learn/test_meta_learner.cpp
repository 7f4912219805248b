// CNP encoder, aggregation and decoders through the public, torch-free API.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "pcl_gaml/learn/runtime.h"
#include "synthetic_frames.h"

using namespace gaml_test;

// Every suite here runs with the library's allocator settings and 1 thread: ctest runs suites
// in parallel, and OpenMP teams of 2 on a busy 2-core machine stall (180 s instead of 9).
static const bool kRuntimeConfigured = (pcl_gaml::learn::configureRuntime(1), true);

namespace {

// Reorders the seeds of a frame (and remaps its neighbour indices) by `perm`.
LabeledFrame permuted(const LabeledFrame& f, const std::vector<int>& perm) {
  LabeledFrame g = f;
  std::vector<int> inverse(perm.size());
  for (size_t i = 0; i < perm.size(); ++i) inverse[perm[i]] = static_cast<int>(i);
  for (size_t i = 0; i < perm.size(); ++i) {
    const int s = perm[i];
    g.input.xyz.row(i) = f.input.xyz.row(s);
    g.input.normals.row(i) = f.input.normals.row(s);
    g.input.rgb.row(i) = f.input.rgb.row(s);
    g.input.pixels.row(i) = f.input.pixels.row(s);
    for (int k = 0; k < f.input.neighbours.cols(); ++k) g.input.neighbours(i, k) = inverse[f.input.neighbours(s, k)];
    g.targets.is_object[i] = f.targets.is_object[s];
    g.targets.offsets.row(i) = f.targets.offsets.row(s);
  }
  return g;
}

}  // namespace

TEST(MetaLearner, EmbeddingShapesAndSegLatentIsMaxOverKeypoints) {
  GamlModel model(smallConfig(), 1);
  const ObjectTask task = makeTask(0, 1, 3, 0);
  const ObjectEmbedding e = model.encode(task.context, task.keypoints);
  ASSERT_EQ(e.z_kp.rows(), 9);
  ASSERT_EQ(e.z_kp.cols(), 32);
  ASSERT_EQ(e.z_seg.size(), 32);
  for (int c = 0; c < 32; ++c) EXPECT_FLOAT_EQ(e.z_seg[c], e.z_kp.col(c).maxCoeff());
  // After ReLU and max aggregation every latent is >= 0, and they are not all equal.
  EXPECT_GE(e.z_kp.minCoeff(), 0.f);
  EXPECT_GT((e.z_kp.row(0) - e.z_kp.row(3)).norm(), 0.f);
}

TEST(MetaLearner, AggregationIsPermutationInvariant) {
  GamlModel model(smallConfig(), 2);
  const ObjectTask task = makeTask(1, 2, 3, 0);
  const ObjectEmbedding base = model.encode(task.context, task.keypoints);

  std::vector<LabeledFrame> views = {task.context[2], task.context[0], task.context[1]};
  EXPECT_TRUE(model.encode(views, task.keypoints).z_kp.isApprox(base.z_kp, 1e-6f));

  std::vector<int> perm(task.context[0].input.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::reverse(perm.begin(), perm.end());
  std::swap(perm[3], perm[40]);
  std::vector<LabeledFrame> shuffled = task.context;
  shuffled[0] = permuted(task.context[0], perm);
  EXPECT_TRUE(model.encode(shuffled, task.keypoints).z_kp.isApprox(base.z_kp, 1e-5f));

  // ...while changing the context does change it.
  std::vector<LabeledFrame> fewer = {task.context[0]};
  EXPECT_FALSE(model.encode(fewer, task.keypoints).z_kp.isApprox(base.z_kp, 1e-3f));
}

TEST(MetaLearner, PredictGivesProbabilitiesAndOffsetsForObjectPoints) {
  GamlModel model(smallConfig(), 3);
  const ObjectTask task = makeTask(2, 3, 2, 1);
  const ObjectEmbedding e = model.encode(task.context, task.keypoints);
  PredictOptions opt;
  opt.object_threshold = 0.f;  // untrained: take every seed
  opt.max_object_points = 50;
  const Prediction p = model.predict(task.targets[0].input, e, opt);
  ASSERT_EQ(static_cast<int>(p.object_probability.size()), task.targets[0].input.size());
  for (float v : p.object_probability) ASSERT_TRUE(v >= 0.f && v <= 1.f);
  ASSERT_EQ(p.object_indices.size(), 50u);
  EXPECT_TRUE(std::is_sorted(p.object_indices.begin(), p.object_indices.end()));
  EXPECT_EQ(p.offsets.rows(), 50);
  EXPECT_EQ(p.offsets.cols(), 27);
}

TEST(MetaLearner, FewerDecodedPointsKeepTheSegmentationAndDecodeASubsetOfIt) {
  ModelConfig c = smallConfig(KeypointDecoderType::kGnn);
  c.meta.object_context = true;  // the decoded points' centroid matters: the subset is decoded on its own
  GamlModel model(c, 3);
  const ObjectTask task = makeTask(2, 3, 2, 1);
  const ObjectEmbedding e = model.encode(task.context, task.keypoints);
  PredictOptions opt;
  opt.object_threshold = 0.f;
  opt.max_object_points = 50;
  opt.max_decoded_points = 0;  // every object point
  const Prediction all = model.predict(task.targets[0].input, e, opt);
  EXPECT_EQ(all.decoded_indices, all.object_indices);
  PredictOptions fewer = opt;
  fewer.max_decoded_points = 20;
  const Prediction p = model.predict(task.targets[0].input, e, fewer);
  EXPECT_EQ(p.object_indices, all.object_indices);  // the segmentation is not touched
  EXPECT_EQ(p.object_probability, all.object_probability);
  ASSERT_EQ(p.decoded_indices.size(), 20u);
  ASSERT_EQ(p.offsets.rows(), 20);
  EXPECT_TRUE(std::is_sorted(p.decoded_indices.begin(), p.decoded_indices.end()));
  EXPECT_TRUE(std::includes(all.object_indices.begin(), all.object_indices.end(), p.decoded_indices.begin(),
                            p.decoded_indices.end()));
  // The same offsets as decoding those 20 seeds as given object points, and the same draw again.
  PredictOptions given = opt;
  given.given_object_indices = p.decoded_indices;
  EXPECT_TRUE(model.predict(task.targets[0].input, e, given).offsets.isApprox(p.offsets, 1e-6f));
  EXPECT_EQ(model.predict(task.targets[0].input, e, fewer).decoded_indices, p.decoded_indices);
  // Given the object points as the pipeline does when it decodes later: the same subset.
  PredictOptions later = fewer;
  later.given_object_indices = all.object_indices;
  EXPECT_EQ(model.predict(task.targets[0].input, e, later).decoded_indices, p.decoded_indices);
  // More than there are: every object point.
  fewer.max_decoded_points = 500;
  EXPECT_EQ(model.predict(task.targets[0].input, e, fewer).decoded_indices, all.object_indices);
}

TEST(MetaLearner, GnnSelfEdgeOnlyDiffersFromFullGraph) {
  GamlModel model(smallConfig(KeypointDecoderType::kGnn), 4);
  const ObjectTask task = makeTask(3, 4, 2, 1);
  const ObjectEmbedding e = model.encode(task.context, task.keypoints);
  PredictOptions opt;
  opt.object_threshold = 0.f;
  const Prediction full = model.predict(task.targets[0].input, e, opt);
  model.setGraphNeighbours(0);
  const Prediction self_only = model.predict(task.targets[0].input, e, opt);
  model.setGraphNeighbours(8);
  const Prediction again = model.predict(task.targets[0].input, e, opt);
  ASSERT_EQ(full.offsets.rows(), self_only.offsets.rows());
  EXPECT_GT((full.offsets - self_only.offsets).cwiseAbs().maxCoeff(), 1e-4f);
  EXPECT_TRUE(full.offsets.isApprox(again.offsets, 1e-6f));
  EXPECT_THROW(model.setGraphNeighbours(9), pcl_gaml::InvalidInput);
}

TEST(MetaLearner, MlpAndGnnDecodersBothWork) {
  for (auto type : {KeypointDecoderType::kMlp, KeypointDecoderType::kGnn}) {
    GamlModel model(smallConfig(type), 5);
    const ObjectTask task = makeTask(4, 5, 2, 1);
    PredictOptions opt;
    opt.object_threshold = 0.f;
    const Prediction p = model.predict(task.targets[0].input, model.encode(task.context, task.keypoints), opt);
    EXPECT_TRUE(p.offsets.allFinite());
    EXPECT_GT(p.offsets.rows(), 0);
  }
}

TEST(MetaLearner, BadInputIsRejected) {
  GamlModel model(smallConfig(), 6);
  ObjectTask task = makeTask(0, 6, 1, 0);
  EXPECT_THROW(model.encode({}, task.keypoints), pcl_gaml::InvalidInput);
  std::vector<LabeledFrame> background = task.context;
  std::fill(background[0].targets.is_object.begin(), background[0].targets.is_object.end(), 0);
  EXPECT_THROW(model.encode(background, task.keypoints), pcl_gaml::InvalidInput);
  std::vector<LabeledFrame> nan = task.context;
  nan[0].input.xyz(0, 0) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(model.encode(nan, task.keypoints), pcl_gaml::InvalidInput);
  // An embedding from another model is refused.
  GamlModel other(smallConfig(), 7);
  const ObjectEmbedding e = other.encode(task.context, task.keypoints);
  EXPECT_THROW(model.predict(task.context[0].input, e), pcl_gaml::InvalidInput);
}

TEST(MetaLearner, ObjectContextDecoderUsesThePointsPlaceOnTheObject) {
  ModelConfig c = smallConfig();
  c.meta.object_context = true;
  GamlModel model(c, 8);
  const ObjectTask task = makeTask(1, 8, 2, 1);
  const ObjectEmbedding e = model.encode(task.context, task.keypoints);
  PredictOptions opt;
  opt.given_object_indices = {};
  for (int i = 0; i < task.targets[0].input.size(); ++i)
    if (task.targets[0].targets.is_object[i]) opt.given_object_indices.push_back(i);
  const Prediction p = model.predict(task.targets[0].input, e, opt);
  ASSERT_EQ(p.offsets.rows(), static_cast<int>(opt.given_object_indices.size()));
  EXPECT_TRUE(p.offsets.allFinite());
  // Half the object points move the centroid, and with it point 0's prediction...
  PredictOptions half_opt = opt;
  half_opt.given_object_indices.resize(opt.given_object_indices.size() / 2);
  const Prediction half = model.predict(task.targets[0].input, e, half_opt);
  EXPECT_GT((half.offsets.row(0) - p.offsets.row(0)).cwiseAbs().maxCoeff(), 1e-6f);
  // ...while without object context each point's prediction is its own business.
  GamlModel plain(smallConfig(), 8);
  const ObjectEmbedding pe = plain.encode(task.context, task.keypoints);
  const Prediction full_plain = plain.predict(task.targets[0].input, pe, opt);
  const Prediction half_plain = plain.predict(task.targets[0].input, pe, half_opt);
  EXPECT_TRUE(half_plain.offsets.row(0).isApprox(full_plain.offsets.row(0), 1e-6f));
  // A file written with the option loads with it.
  const std::string path = ::testing::TempDir() + "ctx.model";
  model.save(path);
  EXPECT_TRUE(GamlModel::load(path).config().meta.object_context);
  MetaTrainer trainer(model, TrainerConfig{});
  EXPECT_TRUE(std::isfinite(trainer.step({task}).loss));
}

// The instance-level baseline ignores its context: zero latents, so two different objects'
// context views give the same embedding and the same predictions.
TEST(MetaLearner, ContextFreeBaselineIgnoresTheContext) {
  ModelConfig c = smallConfig();
  c.meta.context_free = true;
  GamlModel model(c, 9);
  const ObjectTask a = makeTask(1, 6, 2, 1), b = makeTask(2, 6, 2, 1);
  const ObjectEmbedding ea = model.encode(a.context, a.keypoints), eb = model.encode(b.context, a.keypoints);
  EXPECT_EQ(ea.z_kp.cwiseAbs().maxCoeff(), 0.f);
  EXPECT_EQ(ea.z_seg.cwiseAbs().maxCoeff(), 0.f);
  const Prediction pa = model.predict(a.targets[0].input, ea), pb = model.predict(a.targets[0].input, eb);
  EXPECT_EQ(pa.object_probability, pb.object_probability);
  // A meta-learner is conditioned on its context: other views, another embedding.
  GamlModel meta(smallConfig(), 9);
  EXPECT_GT((meta.encode(a.context, a.keypoints).z_kp - meta.encode(b.context, a.keypoints).z_kp).cwiseAbs().maxCoeff(),
            1e-6f);
  const std::string path = ::testing::TempDir() + "instance.model";
  model.save(path);
  EXPECT_TRUE(GamlModel::load(path).config().meta.context_free);
  MetaTrainer trainer(model, TrainerConfig{});
  EXPECT_TRUE(std::isfinite(trainer.step({a}).loss));
}

// The view descriptor (an option measured to add nothing after 300 iterations; see DESIGN.md)
// needs the object context, trains, and survives a save.
TEST(MetaLearner, GlobalContextNeedsObjectContextAndRoundTrips) {
  ModelConfig c = smallConfig();
  c.meta.global_context = true;
  EXPECT_THROW(GamlModel(c, 3), pcl_gaml::InvalidInput);
  c.meta.object_context = true;
  GamlModel model(c, 3);
  const ObjectTask task = makeTask(1, 8, 2, 1);
  const ObjectEmbedding e = model.encode(task.context, task.keypoints);
  PredictOptions opt;
  for (int i = 0; i < task.targets[0].input.size(); ++i)
    if (task.targets[0].targets.is_object[i]) opt.given_object_indices.push_back(i);
  ASSERT_GE(opt.given_object_indices.size(), 4u);
  const Prediction p = model.predict(task.targets[0].input, e, opt);
  EXPECT_TRUE(p.offsets.allFinite());
  const std::string path = ::testing::TempDir() + "global.model";
  model.save(path);
  const GamlModel loaded = GamlModel::load(path);
  EXPECT_TRUE(loaded.config().meta.global_context);
  EXPECT_TRUE(loaded.predict(task.targets[0].input, e, opt).offsets.isApprox(p.offsets));
  MetaTrainer trainer(model, TrainerConfig{});
  EXPECT_TRUE(std::isfinite(trainer.step({task}).loss));
}

// The coarse image branch widens what a seed's feature sees: a change of the image far from
// a seed (beyond the fine branch's receptive field) now reaches its feature, and the option
// survives a save.
TEST(MetaLearner, CoarseImageBranchSeesFartherAndRoundTrips) {
  const ObjectTask task = makeTask(1, 4, 2, 1);
  SeedInput far = task.targets[0].input;
  far.image = far.image.clone();
  // Paint the columns more than 20 px from seed 0: outside the fine branch's field (7 px,
  // +-8 with bilinear sampling), inside the coarse branch's (63 px).
  const int u0 = far.pixels(0, 0), w = far.image.cols;
  for (int y = 0; y < far.image.rows; ++y)
    for (int x = 0; x < w; ++x)
      if (std::abs(x - u0) > 20) far.image.at<cv::Vec3b>(y, x) = cv::Vec3b(255, 0, 255);
  auto feature0 = [](const GamlModel& m, const SeedInput& in) { return m.features(in).row(0).eval(); };
  const GamlModel fine(smallConfig(), 4);
  ModelConfig c = smallConfig();
  c.backbone.image_context_channels = {16, 16, 16};
  const GamlModel coarse(c, 4);
  EXPECT_GT((feature0(coarse, far) - feature0(coarse, task.targets[0].input)).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_LT((feature0(fine, far) - feature0(fine, task.targets[0].input)).cwiseAbs().maxCoeff(), 1e-6f);
  const std::string path = ::testing::TempDir() + "coarse.model";
  coarse.save(path);
  const GamlModel loaded = GamlModel::load(path);
  EXPECT_EQ(loaded.config().backbone.image_context_channels, (std::vector<int>{16, 16, 16}));
  EXPECT_TRUE(feature0(loaded, far).isApprox(feature0(coarse, far)));
}

// The refine hook runs between segmentation and decoding: the points it keeps are decoded as
// if only they had been segmented (same offsets as giving them), and it cannot add seeds
// that do not exist.
TEST(MetaLearner, RefineHookChangesTheObjectPointsBeforeDecoding) {
  ModelConfig c = smallConfig();
  c.meta.object_context = true;
  GamlModel model(c, 9);
  const ObjectTask task = makeTask(1, 8, 2, 1);
  const ObjectEmbedding e = model.encode(task.context, task.keypoints);
  const SeedInput& target = task.targets[0].input;
  PredictOptions opt;
  opt.object_threshold = 0.f;  // every seed is an object point before the hook
  std::vector<int> kept;
  const ObjectIndicesRefiner every_other = [&](std::vector<int>& indices) {
    std::vector<int> even;
    for (size_t j = 0; j < indices.size(); j += 2) even.push_back(indices[j]);
    indices = kept = even;
  };
  const Prediction hooked = model.predict(target, e, opt, every_other);
  ASSERT_FALSE(kept.empty());
  EXPECT_EQ(hooked.object_indices, kept);
  PredictOptions given;
  given.given_object_indices = kept;
  const Prediction direct = model.predict(target, e, given);
  EXPECT_TRUE(hooked.offsets.isApprox(direct.offsets, 1e-6f));
  const ObjectIndicesRefiner bad = [&](std::vector<int>& indices) { indices.push_back(target.size()); };
  EXPECT_THROW(model.predict(target, e, opt, bad), pcl_gaml::InvalidInput);
}

// GamlModel::warmUp runs the networks once on a synthetic frame and keeps nothing: a warmed
// model answers bit for bit as a twin that was never warmed, with either decoder and with a
// precomputed-feature backbone, and more decoded points than seeds are clamped.
TEST(MetaLearner, WarmUpChangesNoAnswer) {
  for (auto type : {KeypointDecoderType::kMlp, KeypointDecoderType::kGnn}) {
    const GamlModel cold(smallConfig(type), 11), warm(smallConfig(type), 11);
    warm.warmUp(256, 64);
    warm.warmUp(256, 64);  // the second call does nothing
    const ObjectTask task = makeTask(1, 12, 2, 1);
    const ObjectEmbedding ec = cold.encode(task.context, task.keypoints), ew = warm.encode(task.context, task.keypoints);
    EXPECT_EQ(ec.z_kp, ew.z_kp);
    PredictOptions opt;
    opt.object_threshold = 0.f;
    const Prediction pc = cold.predict(task.targets[0].input, ec, opt), pw = warm.predict(task.targets[0].input, ew, opt);
    ASSERT_GT(pc.offsets.rows(), 0);
    EXPECT_EQ(pc.object_indices, pw.object_indices);
    EXPECT_EQ(pc.object_probability, pw.object_probability);
    EXPECT_EQ(pc.offsets, pw.offsets);
  }
  ModelConfig fpfh = smallConfig();
  fpfh.backbone.type = BackboneType::kPrecomputed;
  EXPECT_NO_THROW(GamlModel(fpfh, 3).warmUp(64, 1000));
}
