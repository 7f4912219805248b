#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "pcl_gaml/error.h"
#include "pcl_gaml/registration/gaussian_mean_shift.h"
#include "pcl_gaml/registration/keypoint_vote_clustering.h"
#include "synthetic_votes.h"

using namespace pcl_gaml;
using namespace pcl_gaml::registration;

namespace {

std::vector<Eigen::Vector3f> blob(const Eigen::Vector3f& c, double sigma, int n, std::mt19937& rng) {
  std::normal_distribution<float> g(0.f, static_cast<float>(sigma));
  std::vector<Eigen::Vector3f> out;
  for (int i = 0; i < n; ++i) out.push_back(c + Eigen::Vector3f(g(rng), g(rng), g(rng)));
  return out;
}

}  // namespace

TEST(GaussianMeanShift, PicksTheDenserOfTwoClusters) {
  std::mt19937 rng(4);
  const Eigen::Vector3f a(0.1f, 0.0f, 0.6f), b(0.2f, 0.05f, 0.6f);
  auto votes = blob(a, 0.002, 120, rng);
  const auto minor = blob(b, 0.002, 80, rng);
  votes.insert(votes.end(), minor.begin(), minor.end());
  GaussianMeanShift ms;
  MeanShiftConfig cfg;
  cfg.bandwidth = 0.02;
  cfg.max_starts = 0;  // every vote shifted
  ms.setConfig(cfg);
  ms.setInput(votes);
  const MeanShiftResult r = ms.compute();
  // The mode of a 2 mm blob of 120 votes is its mean to within ~3 sigma/sqrt(120).
  EXPECT_LT((r.mode - a).norm(), 0.001);
  EXPECT_EQ(r.inliers.size(), 120u);
  EXPECT_NEAR(r.inlier_fraction, 0.6, 1e-12);
  // RMS radius of an isotropic 3D Gaussian is sqrt(3) sigma.
  EXPECT_NEAR(r.spread, std::sqrt(3.0) * 0.002, 0.0006);
  EXPECT_EQ(r.converged, 200);

  // Strided starts (12 of the 20 in the denser blob): the same mode to the tolerance, the
  // same inliers among all the votes; only the starts were shifted.
  for (int starts : {20, 32}) {
    cfg.max_starts = starts;
    ms.setConfig(cfg);
    const MeanShiftResult s = ms.compute();
    EXPECT_LT((s.mode - r.mode).norm(), 3 * cfg.tolerance * cfg.bandwidth) << starts;
    EXPECT_EQ(s.inliers.size(), 120u);
    EXPECT_NEAR(s.spread, r.spread, 1e-6);
    EXPECT_EQ(s.converged, starts);
    EXPECT_LT(s.iterations, r.iterations);
  }
  // As many starts as votes or more: every vote, bit for bit.
  cfg.max_starts = 200;
  ms.setConfig(cfg);
  EXPECT_EQ(ms.compute().mode, r.mode);
  // Strided starts can only find a mode some start lies near: starts 0 and 100 (both in the
  // denser blob) find it; one start at the minor blob (the input reordered, its votes first)
  // finds the minor mode, with its 80 inliers.
  cfg.max_starts = 2;
  ms.setConfig(cfg);
  EXPECT_LT((ms.compute().mode - a).norm(), 0.001);
  std::vector<Eigen::Vector3f> reordered(votes.begin() + 120, votes.end());
  reordered.insert(reordered.end(), votes.begin(), votes.begin() + 120);
  cfg.max_starts = 1;
  ms.setConfig(cfg);
  ms.setInput(reordered);
  const MeanShiftResult minor_mode = ms.compute();
  EXPECT_LT((minor_mode.mode - b).norm(), 0.001);
  EXPECT_EQ(minor_mode.inliers.size(), 80u);
}

TEST(GaussianMeanShift, RejectsBadInput) {
  GaussianMeanShift ms;
  MeanShiftConfig cfg;
  cfg.bandwidth = 0.0;
  EXPECT_THROW(ms.setConfig(cfg), InvalidInput);
  cfg.bandwidth = 0.02;
  cfg.max_starts = -1;
  EXPECT_THROW(ms.setConfig(cfg), InvalidInput);
  EXPECT_THROW(ms.compute(), InvalidInput);  // empty
  ms.setInput({Eigen::Vector3f(std::numeric_limits<float>::quiet_NaN(), 0.f, 0.f)});
  EXPECT_THROW(ms.compute(), InvalidInput);
}

TEST(KeypointVoteClustering, BandwidthIsRelativeClampedOrAbsolute) {
  KeypointVoteClustering c;
  EXPECT_THROW(c.bandwidth(), InvalidInput);  // relative without a diameter
  c.setDiameter(0.15);
  EXPECT_NEAR(c.bandwidth(), 0.2 * 0.15, 1e-12);
  c.setDiameter(2.0);
  EXPECT_NEAR(c.bandwidth(), 0.08, 1e-12);
  c.setDiameter(0.01);
  EXPECT_NEAR(c.bandwidth(), 0.005, 1e-12);
  VoteClusteringConfig cfg;
  cfg.bandwidth = 0.033;
  c.setConfig(cfg);
  EXPECT_NEAR(c.bandwidth(), 0.033, 1e-12);
}

TEST(KeypointVoteClustering, CenterFilterRemovesOutlierPoints) {
  std::mt19937 rng(5);
  const auto obj = test::makeObject(rng);
  const Pose pose = test::randomPose(rng);
  Eigen::MatrixXi outlier;
  const KeypointVotes votes = test::makeVotes(obj, pose, 200, 0.002, 0.3, rng, &outlier);
  KeypointVoteClustering c;
  c.setDiameter(obj.diameter);
  c.setVotes(votes);
  const VoteClusteringResult r = c.compute();

  int expected_kept = 0, outliers_kept = 0;
  for (int i = 0; i < votes.size(); ++i) {
    const bool kept = std::binary_search(r.kept_points.begin(), r.kept_points.end(), i);
    const Eigen::Vector3f mode = r.keypoints[kCenterKeypoint].position;
    const bool inside = (votes.vote(i, kCenterKeypoint) - mode).norm() <= r.bandwidth;
    EXPECT_EQ(kept, inside) << "point " << i;
    expected_kept += inside;
    if (kept && outlier(i, kCenterKeypoint)) ++outliers_kept;
  }
  EXPECT_EQ(static_cast<int>(r.kept_points.size()), expected_kept);
  // Outlier centre votes are uniform over a (2 d)^3 cube; the share inside a ball of
  // radius 0.2 d is 4/3 pi 0.2^3 / 8 ~ 0.4%, so a handful at most survive out of ~60.
  EXPECT_LE(outliers_kept, 3);
  EXPECT_GT(expected_kept, 120);
  for (int k = 0; k < kNumKeypoints; ++k) {
    if (k != kCenterKeypoint) {
      EXPECT_EQ(r.keypoints[k].votes, expected_kept);
    }
    const Eigen::Vector3d truth = pose * obj.keypoints[k].cast<double>();
    EXPECT_LT((r.keypoints[k].position.cast<double>() - truth).norm(), 0.002) << "keypoint " << k;
  }

  VoteClusteringConfig off;
  off.filter_by_center = false;
  c.setConfig(off);
  EXPECT_EQ(static_cast<int>(c.compute().kept_points.size()), votes.size());
}
