// PoseTracker with the shipped model on a generated sequence: the first frame is estimated,
// the others tracked at their true poses; a frame where the object has jumped is lost and
// estimated again; a start far from the object finds nothing.
#include <gtest/gtest.h>

#include <filesystem>

#include "pcl_gaml/error.h"
#include "pcl_gaml/io/bop.h"
#include "pcl_gaml/learn/runtime.h"
#include "pcl_gaml/pipeline/pose_tracker.h"
#include "pcl_gaml/synth/dataset_generator.h"
#include "pose_error.h"

namespace fs = std::filesystem;
using namespace pcl_gaml;
using pcl_gaml::test::addInDiameters;

namespace {

struct Sequence {
  std::string root;
  std::shared_ptr<io::BopDataset> data;
  ObjectModel model;
  std::vector<io::ImageKey> keys;  ///< 4 context views, then 8 sequence frames
  Pose truth(size_t i) const { return data->groundTruth(keys[i])[0].object_to_camera; }
};

Sequence makeSequence() {
  Sequence s;
  s.root = (fs::temp_directory_path() / ("gaml_tracking_" + std::to_string(::getpid()))).string();
  fs::remove_all(s.root);
  synth::DatasetConfig c;
  c.out = s.root;
  c.scene.preset = synth::Preset::Pbr;
  c.categories = {"camera"};
  c.objects_per_category = 1;
  c.images_per_object = 4;
  c.sequence_frames = 8;
  c.sequence_degrees = 30.0;
  c.split = "test";
  c.seed = 11;
  synth::DatasetGenerator(c).run();
  s.data = std::make_shared<io::BopDataset>(s.root, "test");
  s.model = s.data->loadModel(1);
  s.keys = s.data->imagesOf(1);
  return s;
}
}  // namespace

TEST(Tracking, FollowsTheObjectThroughASequenceAndReestimatesWhenItJumps) {
  learn::configureRuntime(1);
  auto network = std::make_shared<learn::GamlModel>(learn::GamlModel::load(GAML_SHIPPED_MODEL));
  const Sequence s = makeSequence();
  ASSERT_EQ(s.keys.size(), 12u);
  auto estimator = std::make_shared<GamlPoseEstimation>(network);
  std::vector<AnnotatedView> views;
  for (int i = 0; i < 4; ++i) views.push_back(s.data->loadView(s.keys[i], 1));
  estimator->setContext(views, s.model);

  PoseTracker tracker(estimator);
  for (size_t i = 4; i < 12; ++i) {
    const TrackResult r = tracker.track(s.data->loadFrame(s.keys[i]));
    ASSERT_TRUE(r.found) << i;
    EXPECT_EQ(r.tracked, i > 4) << "the first frame is estimated, the others tracked: " << i;
    EXPECT_LT(addInDiameters(s.model, r.pose, s.truth(i)), 0.05) << i;
    if (r.tracked) {
      EXPECT_GT(r.scene_points, 50) << i;
    }
  }
  // A context view: the same object seen from elsewhere, far from the last pose. The track
  // is lost, and the answer is the full estimate's.
  const RgbdFrame elsewhere = s.data->loadFrame(s.keys[0]);
  ASSERT_GT(addInDiameters(s.model, s.truth(0), s.truth(11)), 0.5);
  const TrackResult jumped = tracker.track(elsewhere);
  EXPECT_FALSE(jumped.tracked);
  EXPECT_FALSE(jumped.kept_over_estimate);
  EXPECT_LT(jumped.lost_score, 0.5);
  ASSERT_TRUE(jumped.found);
  estimator->setInputFrame(elsewhere);
  const GamlPoseResult alone = estimator->estimate();
  ASSERT_TRUE(alone.found);
  EXPECT_LT(addInDiameters(s.model, jumped.pose, alone.pose), 1e-9);
  // ...and tracking resumes from it on the next frame.
  const TrackResult again = tracker.track(elsewhere);
  EXPECT_TRUE(again.tracked);
  EXPECT_LT(addInDiameters(s.model, again.pose, jumped.pose), 0.05);

  // The local search alone: from the truth it stays there; from a pose half a diameter to
  // the side it finds no object.
  const RgbdFrame frame = s.data->loadFrame(s.keys[6]);
  const TrackResult from_truth = tracker.localSearch(frame, s.truth(6));
  EXPECT_TRUE(from_truth.found);
  EXPECT_LT(addInDiameters(s.model, from_truth.pose, s.truth(6)), 0.03);
  Pose aside = s.truth(6);
  aside.t += Eigen::Vector3d(0.5 * s.model.diameter, 0, 0);
  const TrackResult off = tracker.localSearch(frame, aside);
  EXPECT_FALSE(off.found) << "score " << off.score;
  EXPECT_LT(off.score, from_truth.score - 0.15);

  // Bad input: a frame without depth is refused, naming its source.
  RgbdFrame empty = frame;
  empty.depth = cv::Mat::zeros(frame.depth.size(), CV_32FC1);
  empty.source = "blank.png";
  try {
    tracker.track(empty);
    FAIL() << "a frame without depth was tracked";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("blank.png"), std::string::npos) << e.what();
  }
  fs::remove_all(s.root);
}

TEST(Tracking, NeedsAnObjectModel) {
  learn::configureRuntime(1);
  auto network = std::make_shared<learn::GamlModel>(learn::GamlModel::load(GAML_SHIPPED_MODEL));
  auto estimator = std::make_shared<GamlPoseEstimation>(network);
  EXPECT_THROW(PoseTracker(nullptr), InvalidInput);
  PoseTracker tracker(estimator);
  RgbdFrame frame;
  frame.camera = CameraIntrinsics::mcmsDefault();
  frame.rgb = cv::Mat(frame.camera.height, frame.camera.width, CV_8UC3, cv::Scalar(90, 90, 90));
  frame.depth = cv::Mat(frame.camera.height, frame.camera.width, CV_32FC1, cv::Scalar(0.8f));
  frame.source = "flat";
  EXPECT_THROW(tracker.localSearch(frame, Pose()), InvalidInput);
}
