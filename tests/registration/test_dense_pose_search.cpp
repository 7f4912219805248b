#include <gtest/gtest.h>

#include <algorithm>

#include <map>
#include <random>

#include <Eigen/Eigenvalues>

#include "pcl_gaml/error.h"
#include "pcl_gaml/registration/dense_pose_search.h"
#include "dense_search_scene.h"
#include "synthetic_votes.h"

using namespace pcl_gaml;
using namespace pcl_gaml::registration;

using namespace pcl_gaml::test;

TEST(DensePoseSearch, StartSetsAreDistinctProperRotationsAboutTheCentre) {
  Fixture f;
  const Pose start = f.truth;
  const std::vector<Pose> cube = f.search.starts(start);
  ASSERT_EQ(cube.size(), 24u);
  EXPECT_LT(Pose::rotationError(cube[0], start), 1e-12);
  for (size_t i = 0; i < cube.size(); ++i) {
    EXPECT_NEAR(cube[i].R.determinant(), 1.0, 1e-9);
    EXPECT_LT((cube[i].R.transpose() * cube[i].R - Eigen::Matrix3d::Identity()).norm(), 1e-9);
    for (size_t j = 0; j < i; ++j) EXPECT_GT(Pose::rotationError(cube[i], cube[j]), 1.0) << i << " vs " << j;
  }
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : f.model) centroid += p.cast<double>() / static_cast<double>(f.model.size());
  // Turns are about the object centre: it stays where the start put it.
  for (const Pose& p : cube) EXPECT_LT((p * centroid - start * centroid).norm(), 1e-9);
  DensePoseSearchConfig flips;
  flips.hypotheses = RotationHypotheses::kFlips;
  flips.uniform_rotations = 0;
  f.search.setConfig(flips);
  EXPECT_EQ(f.search.starts(start).size(), 4u);
  flips.hypotheses = RotationHypotheses::kNone;
  f.search.setConfig(flips);
  EXPECT_EQ(f.search.starts(start).size(), 1u);
}

TEST(DensePoseSearch, PerturbedStartConvergesToTheTruth) {
  Fixture f;
  const Pose start = test::perturb(f.truth, 10.0 * M_PI / 180.0, 0.01, f.rng);
  const DensePoseSearchResult r = f.search.search(start);
  EXPECT_LT(add(f.model, r.pose, f.truth), 0.01 * kDiameter);
  EXPECT_GT(r.terms.inlier_ratio, 0.95);
  EXPECT_LT(r.terms.violation_ratio, 0.02);
  EXPECT_EQ(r.starts, 24);
}

// The keypoints' typical failure: the right place, the object turned end over end.
TEST(DensePoseSearch, TurnedStartIsRecoveredByTheCubeSearchOnly) {
  Fixture f;
  // End over end: half a turn about the model's shortest principal axis, through its centroid.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : f.model) centroid += p.cast<double>() / static_cast<double>(f.model.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : f.model) cov += (p.cast<double>() - centroid) * (p.cast<double>() - centroid).transpose();
  const Eigen::Vector3d axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
  const Eigen::Matrix3d half_turn = Eigen::AngleAxisd(M_PI, axis).toRotationMatrix();
  const Pose flipped{f.truth.R * half_turn, f.truth.R * (centroid - half_turn * centroid) + f.truth.t};
  const Pose turned = test::perturb(flipped, 5.0 * M_PI / 180.0, 0.005, f.rng);
  ASSERT_GT(add(f.model, turned, f.truth), 0.3 * kDiameter);
  const DensePoseSearchResult r = f.search.search(turned);
  EXPECT_LT(add(f.model, r.pose, f.truth), 0.05 * kDiameter);
  EXPECT_NE(r.chosen, 0) << r.starts << " starts, " << r.clusters << " positions";
  EXPECT_GT(r.score, r.start_score);

  // The coarse pass (rank the turned starts on 48 scene points, refine the best 2) finds it too.
  DensePoseSearchConfig coarse = f.search.config();
  coarse.refined_starts = 2;
  f.search.setConfig(coarse);
  EXPECT_LT(add(f.model, f.search.search(turned).pose, f.truth), 0.05 * kDiameter);

  // So do the starts' rounds before the abandon check on 32 of the scene points.
  DensePoseSearchConfig early = f.search.config();
  early.refined_starts = 1 << 30;
  early.early_scene_points = 32;
  f.search.setConfig(early);
  const DensePoseSearchResult e = f.search.search(turned);
  EXPECT_LT(add(f.model, e.pose, f.truth), 0.05 * kDiameter);
  EXPECT_NE(e.chosen, 0);
  EXPECT_GT(e.score, e.start_score);

  Fixture single(RotationHypotheses::kNone);
  const DensePoseSearchResult icp_only = single.search.search(turned);
  EXPECT_GT(add(single.model, icp_only.pose, single.truth), 0.2 * kDiameter);
  EXPECT_EQ(icp_only.chosen, 0);
}

// early_scene_points: the rounds before the abandon check run on the subsample, the others on
// all the points. (A converged run ends on the same correspondences either way, so the
// final poses of a full search are no evidence.)
TEST(DensePoseSearch, EarlyPointsServeTheRoundsBeforeTheCheckOnly) {
  Fixture f;
  const Pose start = test::perturb(f.truth, 20.0 * M_PI / 180.0, 0.02, f.rng);
  auto icpWith = [&](int early_points, int iterations, int check_round) {
    DensePoseSearchConfig c = f.search.config();
    c.early_scene_points = early_points;
    c.iterations = iterations;
    c.abandon_check_round = check_round;
    f.search.setConfig(c);
    return f.search.icp(start);
  };
  auto same = [](const Pose& a, const Pose& b) { return a.R == b.R && a.t == b.t; };
  const size_t n = visibleScene(f.object, f.truth)->size();  // the fixture's scene
  ASSERT_GT(n, 64u);
  // Every round before the check: the subsample changes the run.
  EXPECT_FALSE(same(icpWith(32, 10, 10), icpWith(0, 10, 10)));
  // A check at round 0: no round comes before it, the same run to the bit.
  EXPECT_TRUE(same(icpWith(32, 10, 0), icpWith(0, 10, 0)));
  // As many early points as the scene has: the same run too.
  EXPECT_TRUE(same(icpWith(static_cast<int>(n), 10, 10), icpWith(0, 10, 10)));
  // Fewer points early, the same convergence.
  EXPECT_LT(add(f.model, icpWith(32, 30, 10), f.truth), 0.01 * kDiameter);
}

// A model pushed towards the camera hides the points the camera saw: free-space violations.
TEST(DensePoseSearch, ScoreCountsInliersAndFreeSpaceViolations) {
  Fixture f;
  const DensePoseScore at_truth = f.search.score(f.truth);
  EXPECT_GT(at_truth.inlier_ratio, 0.98);
  EXPECT_LT(at_truth.violation_ratio, 0.02);
  const Eigen::Vector3d towards_camera = -f.truth.t.normalized() * 0.1;
  EXPECT_GT(f.search.score({f.truth.R, f.truth.t + towards_camera}).violation_ratio, 0.25);
}

TEST(DensePoseSearch, MissingOrBadInputIsRejected) {
  DensePoseSearch search;
  EXPECT_THROW(search.search(Pose{}), InvalidInput);  // no model
  EXPECT_THROW(search.setModelPoints({Eigen::Vector3f::Zero()}), InvalidInput);
  EXPECT_THROW(search.setScene(DensePoseSearch::Cloud::Ptr(new DensePoseSearch::Cloud)), InvalidInput);
  Fixture f;
  Pose nan = f.truth;
  nan.t.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(f.search.search(nan), InvalidInput);
  f.search.setDiameter(0.0);
  EXPECT_THROW(f.search.search(f.truth), InvalidInput);
}

namespace {
// `scene` and the hemisphere of a 4 cm ball at `centre` facing the camera, `fraction` x as
// many points as the scene has (random, seeded).
DensePoseSearch::Cloud::Ptr withBallInFront(const DensePoseSearch::Cloud& scene, const Eigen::Vector3f& centre,
                                            double fraction, unsigned seed) {
  DensePoseSearch::Cloud::Ptr out(new DensePoseSearch::Cloud(scene));
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.f, 1.f);
  while (out->size() < scene.size() + static_cast<size_t>(fraction * scene.size())) {
    const Eigen::Vector3f n = Eigen::Vector3f(g(rng), g(rng), g(rng)).normalized();
    if (n.dot(centre) > 0) continue;
    const Eigen::Vector3f p = centre + 0.04f * n;
    out->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  return out;
}

}  // namespace

// An occluder the segmentation also took: the votes put the object on it. The start moved
// onto the scene's other cluster gets back to the object (within 0.15 d: the occluder's
// points still pull the fit a little); with cluster starts off it stays on the occluder.
TEST(DensePoseSearch, ClusterStartsRecoverAPoseVotedOntoAnOccluder) {
  Fixture f;
  // 0.8 diameter in front of the object centre, its back 7 cm clear of the object's front.
  const Eigen::Vector3f occluder_centre = (f.truth.t - 0.8 * f.truth.t.normalized() * kDiameter).cast<float>();
  const DensePoseSearch::Cloud::Ptr scene = withBallInFront(*visibleScene(f.object, f.truth), occluder_centre, 0.5, 5);
  f.search.setScene(scene);
  const Pose on_occluder{f.truth.R, occluder_centre.cast<double>()};
  ASSERT_GT(add(f.model, on_occluder, f.truth), 0.5 * kDiameter);
  const DensePoseSearchResult r = f.search.search(on_occluder);
  EXPECT_GE(r.clusters, 2);
  EXPECT_LT(add(f.model, r.pose, f.truth), 0.15 * kDiameter);

  DensePoseSearchConfig no_clusters = f.search.config();
  no_clusters.relative_cluster_tolerance = 0.0;
  f.search.setConfig(no_clusters);
  const DensePoseSearchResult lost = f.search.search(on_occluder);
  EXPECT_EQ(lost.clusters, 1);
  EXPECT_GT(add(f.model, lost.pose, f.truth), 0.5 * kDiameter);
}

namespace {
// A box that every half turn about its axes maps onto itself, red where x > 0 and blue where
// x < 0: only the colours tell the truth from its turns.
Eigen::Vector3f twoToneChroma(const Eigen::Vector3f& object_point) {
  return object_point.x() > 0 ? DensePoseSearch::chromaticity(0.8f, 0.1f, 0.1f)
                              : DensePoseSearch::chromaticity(0.1f, 0.1f, 0.8f);
}
}  // namespace

TEST(DensePoseSearch, ChromaticityIgnoresBrightnessAndRefusesDarkPixels) {
  const Eigen::Vector3f c = DensePoseSearch::chromaticity(0.6f, 0.3f, 0.1f);
  EXPECT_NEAR(c.sum(), 1.f, 1e-6f);
  EXPECT_LT((c - DensePoseSearch::chromaticity(0.3f, 0.15f, 0.05f)).lpNorm<1>(), 1e-6f);  // half as bright
  EXPECT_FALSE(DensePoseSearch::chromaticity(0.02f, 0.03f, 0.01f).allFinite());
}

TEST(DensePoseSearch, ColoursTellTheTurnsOfASymmetricShapeApart) {
  std::mt19937 rng(8);
  Surface box;
  addBox(box, {0, 0, 0}, {0.10f, 0.05f, 0.03f}, 4000, rng);
  const std::vector<Eigen::Vector3f> model = everyOther(box.points);
  const double diameter = 0.235;
  const Pose truth{Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix(),
                   Eigen::Vector3d(-0.02, 0.04, 0.65)};
  const DensePoseSearch::Cloud::Ptr scene = visibleScene(box, truth);
  std::vector<Eigen::Vector3f> model_chroma, scene_chroma;
  for (const auto& p : model) model_chroma.push_back(twoToneChroma(p));
  for (const auto& q : *scene)
    scene_chroma.push_back(twoToneChroma((truth.inverse() * q.getVector3fMap().cast<double>()).cast<float>()));
  // Half a turn about z swaps the red and blue ends; the shape is unchanged.
  const Pose turned{truth.R * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix(), truth.t};
  ASSERT_GT(add(model, turned, truth), 0.3 * diameter);

  DensePoseSearch search;
  search.setModelPoints(model);
  search.setScene(scene);
  search.setDiameter(diameter);
  const DensePoseSearchResult geometry_only = search.search(turned);
  EXPECT_GT(add(model, geometry_only.pose, truth), 0.3 * diameter) << "geometry alone cannot tell the turns apart";

  search.setColours(model_chroma, scene_chroma);
  const DensePoseSearchResult r = search.search(turned);
  EXPECT_LT(add(model, r.pose, truth), 0.02 * diameter);
  EXPECT_NE(r.chosen, 0);
  EXPECT_LT(r.terms.colour_mismatch_ratio, 0.05);
  EXPECT_GT(search.score(turned).colour_mismatch_ratio, 0.8);  // every inlier of the turned pose has the other end's colour

  // Unseen model points (NaN) are no evidence: with none seen the turn stays.
  search.setColours(std::vector<Eigen::Vector3f>(model.size(), Eigen::Vector3f::Constant(NAN)), scene_chroma);
  EXPECT_GT(add(model, search.search(turned).pose, truth), 0.3 * diameter);

  search.setColours(model_chroma, std::vector<Eigen::Vector3f>(3, Eigen::Vector3f::Zero()));
  EXPECT_THROW(search.search(turned), InvalidInput);  // one colour per scene point
}

namespace {
// A depth image of `s` posed by `pose` in front of a wall at 1 m (each sample splatted over
// 3 x 3 pixels so that the surface has no holes).
std::vector<float> depthImage(const Surface& s, const Pose& pose, const CameraIntrinsics& cam) {
  std::vector<float> depth(static_cast<size_t>(cam.width) * cam.height, 1.0f);
  for (const Eigen::Vector3f& p : s.points) {
    const Eigen::Vector3d x = pose * p.cast<double>();
    const long u0 = std::lround(cam.fx() * x.x() / x.z() + cam.cx()), v0 = std::lround(cam.fy() * x.y() / x.z() + cam.cy());
    for (long v = v0 - 1; v <= v0 + 1; ++v)
      for (long u = u0 - 1; u <= u0 + 1; ++u)
        if (u >= 0 && v >= 0 && u < cam.width && v < cam.height) {
          float& d = depth[static_cast<size_t>(v) * cam.width + u];
          d = std::min(d, static_cast<float>(x.z()));
        }
  }
  return depth;
}
}  // namespace

// A pose slid sideways leaves part of the model over the wall behind: depth farther than it.
TEST(DensePoseSearch, SeeThroughCountsModelPointsOverFartherDepth) {
  Fixture f;
  const CameraIntrinsics cam = CameraIntrinsics::fromFocal(350, 350, 160, 120, 320, 240);
  f.search.setDepthImage(cam, depthImage(f.object, f.truth, cam));
  EXPECT_LT(f.search.score(f.truth).see_through_ratio, 0.05);
  const Pose slid{f.truth.R, f.truth.t + Eigen::Vector3d(0.3 * kDiameter, 0, 0)};
  const DensePoseScore off = f.search.score(slid);
  EXPECT_GT(off.see_through_ratio, 0.2);
  // Without the depth image the term is absent.
  f.search.setDepthImage(cam, {});
  EXPECT_EQ(f.search.score(slid).see_through_ratio, 0.0);
  // Points without depth (0) are no evidence.
  f.search.setDepthImage(cam, std::vector<float>(static_cast<size_t>(cam.width) * cam.height, 0.f));
  EXPECT_EQ(f.search.score(slid).see_through_ratio, 0.0);
  f.search.setDepthImage(cam, std::vector<float>(10, 1.f));
  EXPECT_THROW(f.search.search(f.truth), InvalidInput);  // one depth per pixel
}

// Visible support: at the truth the depth confirms nearly all the model points facing the
// camera; pushed behind the wall (hidden), or slid half off the object (over the wall
// behind it), few; without depth, not measured.
TEST(DensePoseSearch, VisibleSupportIsTheShareOfTheFacingModelTheDepthConfirms) {
  Fixture f;
  const CameraIntrinsics cam = CameraIntrinsics::fromFocal(350, 350, 160, 120, 320, 240);
  EXPECT_EQ(f.search.visibleSupport(f.truth), -1.0);
  f.search.setDepthImage(cam, depthImage(f.object, f.truth, cam));
  EXPECT_GT(f.search.visibleSupport(f.truth), 0.9);
  const Eigen::Vector3d ray = f.truth.t.normalized();
  const Pose hidden{f.truth.R, f.truth.t + (1.0 - f.truth.t.z() + 0.8 * kDiameter) / ray.z() * ray};
  ASSERT_GT(hidden.t.z(), 1.0);  // its centre behind the wall at 1 m
  EXPECT_LT(f.search.visibleSupport(hidden), 0.1);
  const Pose slid{f.truth.R, f.truth.t + Eigen::Vector3d(0.6 * kDiameter, 0, 0)};
  EXPECT_LT(f.search.visibleSupport(slid), 0.6);
  f.search.setDepthImage(cam, std::vector<float>(static_cast<size_t>(cam.width) * cam.height, 0.f));
  EXPECT_EQ(f.search.visibleSupport(f.truth), -1.0);  // no depth anywhere: no evidence
}

// The confirmed pixels: at the truth they are where the depth shows the object (the depth
// there within the tolerance of the posed model, the object nearer than the wall behind
// it), many and each once; hidden behind the wall, none; slid half off, fewer, and those
// still on the object's pixels.
TEST(DensePoseSearch, ConfirmedPixelsAreWhereTheDepthShowsThePosedModel) {
  Fixture f;
  const CameraIntrinsics cam = CameraIntrinsics::fromFocal(350, 350, 160, 120, 320, 240);
  EXPECT_TRUE(f.search.confirmedPixels(f.truth).empty());
  const std::vector<float> depth = depthImage(f.object, f.truth, cam);
  f.search.setDepthImage(cam, depth);
  const std::vector<int> at_truth = f.search.confirmedPixels(f.truth);
  ASSERT_GT(at_truth.size(), 100u);
  EXPECT_TRUE(std::is_sorted(at_truth.begin(), at_truth.end()));
  EXPECT_EQ(std::adjacent_find(at_truth.begin(), at_truth.end()), at_truth.end());
  for (int px : at_truth) {
    ASSERT_GE(px, 0);
    ASSERT_LT(px, cam.width * cam.height);
    EXPECT_LT(depth[static_cast<size_t>(px)], 0.99f) << px;  // the object's pixels, not the wall's at 1 m
  }
  const Eigen::Vector3d ray = f.truth.t.normalized();
  const Pose hidden{f.truth.R, f.truth.t + (1.0 - f.truth.t.z() + 0.8 * kDiameter) / ray.z() * ray};
  EXPECT_TRUE(f.search.confirmedPixels(hidden).empty());
  const Pose slid{f.truth.R, f.truth.t + Eigen::Vector3d(0.6 * kDiameter, 0, 0)};
  const std::vector<int> off = f.search.confirmedPixels(slid);
  EXPECT_LT(off.size(), 0.7 * at_truth.size());
}

// The view's points fitted too far along the line of sight: moving the pose back along it
// and refining recovers the truth; no shifts, no change.
TEST(DensePoseSearch, LineOfSightShiftsRecoverAPoseTooFarAway) {
  Fixture f;
  const CameraIntrinsics cam = CameraIntrinsics::fromFocal(350, 350, 160, 120, 320, 240);
  f.search.setDepthImage(cam, depthImage(f.object, f.truth, cam));
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : f.model) centroid += p.cast<double>() / static_cast<double>(f.model.size());
  const Eigen::Vector3d ray = (f.truth * centroid).normalized();
  DensePoseSearchResult far;
  far.pose = {f.truth.R, f.truth.t + 0.4 * kDiameter * ray};
  const DensePoseScore terms = f.search.score(far.pose);
  far.terms = terms;
  far.score = terms.value(f.search.config());
  ASSERT_GT(add(f.model, far.pose, f.truth), 0.3 * kDiameter);
  EXPECT_EQ(f.search.searchAlongLineOfSight(far, {}).pose.t, far.pose.t);
  const DensePoseSearchResult r = f.search.searchAlongLineOfSight(far, {-0.4, -0.2, 0.2});
  EXPECT_LT(add(f.model, r.pose, f.truth), 0.02 * kDiameter);
  EXPECT_GT(r.score, far.score + f.search.config().switch_margin);
}

// DensePoseSearchConfig::threads: the same answer, bit for bit, on 1, 2 and 3 threads, from
// starts the search keeps, abandons (most turned starts) and moves onto another cluster;
// also with every term of the score (depth and a keypoint prior) and the early rounds on fewer
// points.
TEST(DensePoseSearch, ThreadsGiveTheOneThreadAnswerBitForBit) {
  Fixture f;
  const Eigen::Vector3f blob = (f.truth.t - 0.8 * f.truth.t.normalized() * kDiameter).cast<float>();
  const DensePoseSearch::Cloud::Ptr scene = withBallInFront(*visibleScene(f.object, f.truth), blob, 1.0 / 3.0, 9);
  std::vector<Pose> starts = {test::perturb(f.truth, 10.0 * M_PI / 180.0, 0.01, f.rng),
                              test::perturb(f.truth, M_PI / 2, 0.02, f.rng), Pose{f.truth.R, blob.cast<double>()}};
  for (int k = 0; k < 3; ++k) starts.push_back(test::perturb(f.truth, M_PI, 0.03, f.rng));
  DensePoseSearchConfig uniform = f.search.config();
  uniform.uniform_rotations = 48;
  f.search.setConfig(uniform);
  const CameraIntrinsics cam = CameraIntrinsics::fromFocal(350, 350, 160, 120, 320, 240);
  std::vector<Eigen::Vector3d> canonical, voted;
  for (size_t k = 0; k < 9; ++k) {
    canonical.push_back(f.model[k * f.model.size() / 9].cast<double>());
    voted.push_back(f.truth * canonical.back() + Eigen::Vector3d(0.03, -0.05, 0.04) * kDiameter * (k % 3));
  }
  for (const int variant : {0, 1, 2}) {
    const bool with_blob = variant > 0;
    if (with_blob) f.search.setScene(scene);
    if (variant == 2) {  // and the rounds before the abandon check on fewer points
      DensePoseSearchConfig c = f.search.config();
      c.early_scene_points = 64;
      f.search.setConfig(c);
      f.search.setDepthImage(cam, depthImage(f.object, f.truth, cam));
      f.search.setKeypointPrior(canonical, voted, std::vector<double>(9, 1.0));
    }
    int abandoned = 0, turned_wins = 0;
    for (size_t s = 0; s < starts.size(); ++s) {
      DensePoseSearchConfig c = f.search.config();
      c.threads = 1;
      f.search.setConfig(c);
      const DensePoseSearchResult one = f.search.search(starts[s]);
      abandoned += one.abandoned;
      turned_wins += one.chosen != 0;
      for (int threads : {2, 3}) {
        c.threads = threads;
        f.search.setConfig(c);
        const DensePoseSearchResult r = f.search.search(starts[s]);
        const std::string where = "start " + std::to_string(s) + (with_blob ? " with the blob" : "") +
                                  (variant == 2 ? ", depth and keypoints" : "") + ", " + std::to_string(threads) +
                                  " threads";
        EXPECT_TRUE(r.pose.R == one.pose.R && r.pose.t == one.pose.t) << where;
        EXPECT_EQ(r.score, one.score) << where;
        EXPECT_EQ(r.start_score, one.start_score) << where;
        EXPECT_EQ(r.chosen, one.chosen) << where;
        EXPECT_EQ(r.abandoned, one.abandoned) << where;
        EXPECT_EQ(r.starts, one.starts) << where;
        EXPECT_EQ(r.clusters, one.clusters) << where;
        EXPECT_EQ(r.terms.inlier_ratio, one.terms.inlier_ratio) << where;
        EXPECT_EQ(r.terms.see_through_ratio, one.terms.see_through_ratio) << where;
        EXPECT_EQ(r.terms.keypoint_error, one.terms.keypoint_error) << where;
      }
      if (variant == 2) {
        EXPECT_GT(one.terms.keypoint_error, 0.0);  // the terms were there to compute
      }
    }
    // The cases the threads must agree on happened: starts abandoned, turned starts winning.
    EXPECT_GT(abandoned, 0);
    EXPECT_GT(turned_wins, 0);
  }
}
