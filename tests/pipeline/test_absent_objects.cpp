// Several registered objects, one of them in the frame, with the shipped model: the present
// one's right pose is confident, and the others' answers are not (the confidence of
// GamlPoseEstimationConfig: the chance that a pose of its score and visible support is right).
// The bench's set: a mug in the frame, a laptop and a camera registered beside it. With
// taken_surface_share, the others' answers, which sit on the mug's surface, are not here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "pcl_gaml/error.h"
#include "pcl_gaml/pipeline/multi_object_estimation.h"
#include "pcl_gaml/pipeline/shared_surface.h"
#include "pose_error.h"
#include "shipped_mug.h"

using namespace pcl_gaml;
using pcl_gaml::test::addInDiameters;

namespace {
class AbsentObjects : public pcl_gaml::test::ShippedMug {
 protected:
  /// The bench's set in one call: the mug (object 1), then a laptop and a camera (2, 3), each
  /// registered from views of its mesh; `others` gets the two.
  std::unique_ptr<MultiObjectPoseEstimation> benchObjects(const GamlPoseEstimationConfig& c,
                                                          std::vector<synth::SynthObject>& others) {
    auto multi = std::make_unique<MultiObjectPoseEstimation>(model, c);
    multi->addObject(meshViews(), mug.model);
    int id = 2;
    for (const char* category : {"laptop", "camera"}) {
      others.push_back(synth::generateObject(category, 21, id++));
      multi->addObject(synth::renderMeshViews(others.back().model, views), others.back().model);
    }
    return multi;
  }
  /// The mug in a crop at the training scale.
  Pose atCrop() const { return Pose(turn, Eigen::Vector3d(0.02, -0.01, 2.2 * mug.model.diameter)); }
  RgbdFrame mugCrop() const { return frameOf(CameraIntrinsics::mcmsDefault(), {atCrop()}, "a crop of the mug"); }
  /// The others' colours differ from the mug's, which alone would turn them away before the
  /// search (absent_colour_below); off, as for the bench's olive laptop beside the olive mug,
  /// they reach it. Each answer as it is (no shared-surface resolution).
  static GamlPoseEstimationConfig reachingTheSearch() {
    GamlPoseEstimationConfig c;
    c.absent_colour_below = 0.0;
    c.taken_surface_share = 0.0;
    return c;
  }
};
}  // namespace

TEST_F(AbsentObjects, OnlyThePresentObjectsPoseIsConfident) {
  const Pose at_crop = atCrop();
  const RgbdFrame crop = mugCrop();
  // The others reach the search, and the confidence must tell.
  GamlPoseEstimationConfig c = reachingTheSearch();  // each answer as it is (the default below)
  c.taken_seeds_share = 0.0;                          // every object searched (the next test)
  std::vector<synth::SynthObject> others;
  const auto bench = benchObjects(c, others);
  MultiObjectPoseEstimation& multi = *bench;
  multi.setInputFrame(crop);
  const std::vector<GamlPoseResult> rs = multi.estimate();
  ASSERT_EQ(rs.size(), 3u);
  ASSERT_TRUE(rs[0].found) << rs[0].reason;
  EXPECT_LT(addInDiameters(mug.model, rs[0].pose, at_crop), 0.1);
  EXPECT_GT(rs[0].confidence, 0.5);
  EXPECT_GT(rs[0].visible_support, 0.8);
  for (size_t k = 1; k < rs.size(); ++k) {
    const std::string& what = others[k - 1].model.category;
    EXPECT_GT(rs[k].details.search.starts, 0) << what << ": " << rs[k].reason;  // it reached the search
    if (!rs[k].found) continue;
    EXPECT_LT(rs[k].confidence, 0.5) << what << " is not in the frame";
    EXPECT_LT(rs[k].confidence, rs[0].confidence);
  }

  // One pixel's depth shows one surface: the mug's answer claims it first, and an answer
  // lying on it is not here, its reason naming the mug. The mug's answer is the same.
  c.taken_surface_share = GamlPoseEstimationConfig().taken_surface_share;
  ASSERT_GT(c.taken_surface_share, 0.0);
  MultiObjectPoseEstimation resolved(model, c);
  resolved.addObject(multi.object(0).objectEmbedding(), &mug.model);
  for (size_t k = 0; k < others.size(); ++k) resolved.addObject(multi.object(k + 1).objectEmbedding(), &others[k].model);
  resolved.setInputFrame(crop);
  const std::vector<GamlPoseResult> rr = resolved.estimate();
  ASSERT_TRUE(rr[0].found) << rr[0].reason;
  EXPECT_LT((rr[0].pose.t - rs[0].pose.t).norm(), 1e-9);
  EXPECT_LT(Pose::rotationError(rr[0].pose, rs[0].pose), 1e-9);
  int on_the_mug = 0;
  for (size_t k = 1; k < rr.size(); ++k) {
    if (!rs[k].found) continue;
    const double share = shareOn(multi.object(k).claimedSurface(rs[k]), multi.object(0).claimedSurface(rs[0]));
    if (share < c.taken_surface_share) {
      // Off the mug: kept, unless the other absent object's more confident answer took it.
      if (!rr[k].found) {
        EXPECT_EQ(rr[k].reason.find("object 1's"), std::string::npos) << rr[k].reason;
      }
      continue;
    }
    ++on_the_mug;
    EXPECT_FALSE(rr[k].found) << share;
    EXPECT_EQ(rr[k].reason.rfind("not here: ", 0), 0u) << rr[k].reason;
    EXPECT_NE(rr[k].reason.find("object 1's"), std::string::npos) << rr[k].reason;
  }
  EXPECT_GE(on_the_mug, 1);  // the bench's laptop lies on the mug
}

TEST_F(AbsentObjects, SeedsOnAConfidentAnswerAreNotSearched) {
  const RgbdFrame crop = mugCrop();
  GamlPoseEstimationConfig c = reachingTheSearch();  // unless their seeds are taken
  const double share = c.taken_seeds_share;  // the default
  ASSERT_GT(share, 0.0);
  c.taken_seeds_share = 0.0;
  std::vector<synth::SynthObject> others;
  const auto bench = benchObjects(c, others);
  MultiObjectPoseEstimation& searched = *bench;
  searched.setInputFrame(crop);
  const std::vector<GamlPoseResult> rs = searched.estimate();
  ASSERT_TRUE(rs[0].found) << rs[0].reason;
  ASSERT_GE(rs[0].confidence, c.taken_seeds_min_confidence);
  const ClaimedSurface mugs = searched.object(0).claimedSurface(rs[0]);
  ASSERT_FALSE(mugs.pixels.empty());

  // The mug first: an object whose segmented seeds lie at least taken_seeds_share on the mug's
  // answer is not searched, its reason naming the mug; any other is searched as before.
  c.taken_seeds_share = share;
  auto withObjects = [&](const std::vector<int>& order) {
    auto multi = std::make_unique<MultiObjectPoseEstimation>(model, c);
    for (int k : order)
      multi->addObject(searched.object(k).objectEmbedding(), k == 0 ? &mug.model : &others[k - 1].model);
    multi->setInputFrame(crop);
    return multi->estimate();
  };
  const std::vector<GamlPoseResult> mug_first = withObjects({0, 1, 2});
  ASSERT_TRUE(mug_first[0].found);
  EXPECT_LT((mug_first[0].pose.t - rs[0].pose.t).norm(), 1e-9);
  int skipped = 0;
  for (size_t k = 1; k < rs.size(); ++k) {
    ASSERT_FALSE(rs[k].segmented_pixels.empty());
    EXPECT_TRUE(std::is_sorted(rs[k].segmented_pixels.begin(), rs[k].segmented_pixels.end()));
    const double share = shareOn({mugs.width, 1.0, rs[k].segmented_pixels}, mugs);
    if (share >= c.taken_seeds_share) {
      ++skipped;
      EXPECT_FALSE(mug_first[k].found) << share;
      EXPECT_EQ(mug_first[k].details.search.starts, 0) << "searched although its seeds are the mug's";
      EXPECT_NE(mug_first[k].reason.find("lie on object 1's answer"), std::string::npos) << mug_first[k].reason;
    } else {
      EXPECT_EQ(mug_first[k].found, rs[k].found) << share;
      EXPECT_GT(mug_first[k].details.search.starts, 0) << share << ": " << mug_first[k].reason;
    }
  }
  EXPECT_GE(skipped, 1);  // the bench's laptop takes the mug's seeds

  // Added last, the mug still goes first: its segmentation shows it most strongly (presence),
  // and the others fare as above.
  std::vector<double> presence;
  for (int k = 0; k < 3; ++k) {
    GamlPoseEstimation est(model, c);
    est.setObjectEmbedding(searched.object(k).objectEmbedding(), k == 0 ? &mug.model : &others[k - 1].model);
    est.setInputFrame(crop);
    presence.push_back(est.presence());
    const GamlPoseResult alone = est.estimate();  // the kept pass: the same answer as without it
    EXPECT_EQ(alone.found, rs[k].found);
    // The answer tells the presence its pass gave, and the seeds that pass segmented.
    EXPECT_DOUBLE_EQ(alone.presence, presence.back());
    EXPECT_EQ(alone.segmented_seeds, rs[k].segmented_seeds);
    EXPECT_GE(alone.segmented_seeds, static_cast<int>(alone.segmented_pixels.size()));
    EXPECT_EQ(rs[k].presence, -1.0) << "estimate() without presence() first";
    if (alone.found) {
      EXPECT_LT((alone.pose.t - rs[k].pose.t).norm(), 1e-9);
    }
  }
  EXPECT_GT(presence[0], presence[1]);
  EXPECT_GT(presence[0], presence[2]);
  const std::vector<GamlPoseResult> mug_last = withObjects({1, 2, 0});
  ASSERT_TRUE(mug_last[2].found) << mug_last[2].reason;
  EXPECT_LT((mug_last[2].pose.t - rs[0].pose.t).norm(), 1e-9);
  for (size_t k = 1; k < rs.size(); ++k) {
    EXPECT_EQ(mug_last[k - 1].found, mug_first[k].found);
    EXPECT_EQ(mug_last[k - 1].details.search.starts, mug_first[k].details.search.starts);
  }

  // An object's own answer never takes its seeds.
  GamlPoseEstimation again(model, c);
  again.setObjectEmbedding(searched.object(0).objectEmbedding(), &mug.model);
  again.setInputFrame(crop);
  EXPECT_TRUE(takenSurfaces(searched.object(0), rs).empty());  // its config has the rule off
  const std::vector<TakenSurface> passed = takenSurfaces(again, {rs[0]});
  ASSERT_EQ(passed.size(), 1u);  // found, confident: passed on
  EXPECT_EQ(passed[0].object_id, searched.object(0).objectId());
  EXPECT_EQ(passed[0].surface.pixels, mugs.pixels);
  GamlPoseResult unsure = rs[0];
  unsure.confidence = 0.5 * c.taken_seeds_min_confidence;
  EXPECT_TRUE(takenSurfaces(again, {unsure}).empty());
  again.setTakenSurfaces(passed);
  const GamlPoseResult own = again.estimate();
  ASSERT_TRUE(own.found) << own.reason;
  EXPECT_LT((own.pose.t - rs[0].pose.t).norm(), 1e-9);
  // setInputFrame forgets the taken surfaces of the frame before.
  again.setTakenSurfaces({{mugs, 99, 1.0}});
  again.setInputFrame(crop);
  EXPECT_TRUE(again.estimate().found);
}

TEST_F(AbsentObjects, ALowFirstSearchWaitsAndTheConfidentAnswerSparesItsSecondPass) {
  const RgbdFrame crop = mugCrop();
  GamlPoseEstimationConfig c = reachingTheSearch();  // unless their seeds are taken
  ASSERT_GT(c.defer_search_below, 0.0);  // on by default
  std::vector<synth::SynthObject> others;
  const auto bench = benchObjects(c, others);
  auto fresh = [&](int k) {
    auto est = std::make_unique<GamlPoseEstimation>(model, c);
    est->setObjectEmbedding(bench->object(k).objectEmbedding(), k == 0 ? &mug.model : &others[k - 1].model);
    est->setInputFrame(crop);
    return est;
  };
  // Each object alone, and its first search: an estimate() after firstSearch() goes on from it
  // to the answer estimate() alone gives.
  std::vector<GamlPoseResult> alone;
  std::vector<double> first;
  for (int k = 0; k < 3; ++k) {
    alone.push_back(fresh(k)->estimate());
    auto est = fresh(k);
    first.push_back(est->firstSearch());
    ASSERT_TRUE(std::isfinite(first.back())) << k << ": " << alone.back().reason;
    EXPECT_EQ(est->firstSearch(), first.back());  // kept, not run again
    const GamlPoseResult resumed = est->estimate();
    ASSERT_EQ(resumed.found, alone.back().found) << k;
    EXPECT_EQ(resumed.details.search.score, alone.back().details.search.score) << k;
    EXPECT_LT((resumed.pose.t - alone.back().pose.t).norm(), 1e-12) << k;
    EXPECT_FALSE(resumed.deferred);
  }
  ASSERT_TRUE(alone[0].found) << alone[0].reason;
  ASSERT_GE(alone[0].confidence, c.taken_seeds_min_confidence);
  const ClaimedSurface mugs = fresh(0)->claimedSurface(alone[0]);
  // An absent object whose seeds lie on the mug's answer, and whose first search scores below
  // the mug's: it goes first here, as when the frame shows it as strongly as the mug.
  int k = -1;
  for (int j = 1; j < 3; ++j)
    if (shareOn({mugs.width, 1.0, alone[j].segmented_pixels}, mugs) >= c.taken_seeds_share && first[j] < first[0]) k = j;
  ASSERT_GE(k, 1) << "the bench's laptop takes the mug's seeds";
  const int other = 3 - k;
  auto inOrder = [&](double defer_below) {
    c.defer_search_below = defer_below;
    std::vector<std::unique_ptr<GamlPoseEstimation>> ests;
    for (int j = 0; j < 3; ++j) ests.push_back(fresh(j));
    return estimateInOrder({ests[0].get(), ests[1].get(), ests[2].get()},
                           {static_cast<size_t>(k), 0, static_cast<size_t>(other)}, 1);
  };
  // Off: the absent object first is searched to the end, and its unsure answer spares nothing.
  const auto searched = inOrder(0.0);
  EXPECT_EQ(searched[k][0].found, alone[k].found);
  EXPECT_EQ(searched[k][0].details.search.score, alone[k].details.search.score);
  EXPECT_FALSE(searched[k][0].deferred);
  // Between the two first scores: it waits, the mug is searched as alone, and the mug's
  // confident answer takes its seeds: "not here", after its first search only.
  const auto waited = inOrder(0.5 * (first[k] + first[0]));
  ASSERT_TRUE(waited[0][0].found);
  EXPECT_FALSE(waited[0][0].deferred);
  EXPECT_LT((waited[0][0].pose.t - alone[0].pose.t).norm(), 1e-12);
  EXPECT_TRUE(waited[k][0].deferred);
  EXPECT_FALSE(waited[k][0].found);
  EXPECT_GT(waited[k][0].details.search.starts, 0) << "its first search ran";
  EXPECT_NE(waited[k][0].reason.find("lie on object 1's answer"), std::string::npos) << waited[k][0].reason;
  EXPECT_FALSE(waited[k][0].resegmented);
  // The last object never waits; an order must name each object once.
  EXPECT_FALSE(waited[other][0].deferred);
  std::vector<std::unique_ptr<GamlPoseEstimation>> two;
  for (int j = 0; j < 2; ++j) two.push_back(fresh(j));
  EXPECT_THROW(estimateInOrder({two[0].get(), two[1].get()}, {0, 0}, 1), InvalidInput);
  EXPECT_THROW(estimateInOrder({two[0].get(), two[1].get()}, {1}, 1), InvalidInput);
}
