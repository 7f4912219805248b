// The job layer on one process: cost-balanced splits, byte archives, job progress, and the
// evaluation outcomes that ranks gather (tests/parallel/test_mpi_*.cpp run it on two).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <numeric>

#include "pcl_gaml/parallel/archive.h"
#include "pcl_gaml/parallel/job_progress.h"
#include "pcl_gaml/parallel/partition.h"
#include "pcl_gaml/pipeline/distributed_evaluation.h"

using namespace pcl_gaml;
using namespace pcl_gaml::parallel;

TEST(Partition, BalancesCostsAndIsAFunctionOfThemAlone) {
  EXPECT_EQ(partitionByCost({5, 1, 1, 3}, 2), (std::vector<int>{0, 1, 1, 1}));
  // Equal costs: alternate, so consecutive items (images of one scene) spread over the ranks.
  EXPECT_EQ(partitionByCost({1, 1, 1, 1, 1}, 2), (std::vector<int>{0, 1, 0, 1, 0}));
  EXPECT_EQ(partitionByCost({2, 2}, 1), (std::vector<int>{0, 0}));
  EXPECT_EQ(partitionByCost({}, 3), std::vector<int>{});
  EXPECT_THROW(partitionByCost({1}, 0), std::invalid_argument);
  // Uneven costs over 3 parts: no part carries more than the average plus the largest item.
  const std::vector<double> costs = {9, 1, 4, 4, 2, 7, 3, 3, 8, 1, 5, 2};
  const std::vector<int> owner = partitionByCost(costs, 3);
  std::vector<double> load(3, 0);
  for (size_t i = 0; i < costs.size(); ++i) load[owner[i]] += costs[i];
  const double mean = std::accumulate(costs.begin(), costs.end(), 0.0) / 3;
  for (double l : load) EXPECT_LE(l, mean + 9) << l;
  EXPECT_LT(*std::max_element(load.begin(), load.end()) - *std::min_element(load.begin(), load.end()), 3.0);
  EXPECT_EQ(itemsOf({0, 1, 1, 0}, 1), (std::vector<int>{1, 2}));
  EXPECT_EQ(itemsOf({0, 1, 1, 0}, 2), std::vector<int>{});
}

TEST(Archive, RoundTripsValuesStringsMatricesAndVectors) {
  ByteWriter w;
  Eigen::Matrix3d R;
  R << 1, 2, 3, 4, 5, 6, 7, 8, 9.5;
  const Eigen::Vector3d t(-1, 0.25, 1e-300);
  const std::string text("a\0b", 3);
  const std::vector<std::string> names = {"", "x", "yz"};
  w(42, 2.5, true, text, R, t, names, std::vector<float>{1.f, -2.f});
  int i = 0;
  double d = 0;
  bool b = false;
  std::string s;
  Eigen::Matrix3d R2;
  Eigen::Vector3d t2;
  std::vector<std::string> names2;
  std::vector<float> f;
  ByteReader r(w.bytes(), "test");
  r(i, d, b, s, R2, t2, names2, f);
  EXPECT_TRUE(r.atEnd());
  EXPECT_EQ(i, 42);
  EXPECT_EQ(d, 2.5);
  EXPECT_TRUE(b);
  EXPECT_EQ(s, text);
  EXPECT_EQ(R2, R);
  EXPECT_EQ(t2, t);
  EXPECT_EQ(names2, names);
  EXPECT_EQ(f, (std::vector<float>{1.f, -2.f}));
}

TEST(Archive, AShortOrCorruptArchiveIsRefusedNotOverread) {
  ByteWriter w;
  w(std::string("hello"), 7);
  for (size_t cut = 0; cut < w.bytes().size(); ++cut) {
    const std::string part = w.bytes().substr(0, cut);
    ByteReader r(part, "outcomes of rank 1");
    std::string s;
    int x = 0;
    try {
      r(s, x);
      FAIL() << "read " << cut << " bytes as a whole archive";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("outcomes of rank 1"), std::string::npos);
    }
  }
  // A count that claims more than the bytes hold.
  ByteWriter huge;
  huge(std::uint64_t{1} << 40);
  ByteReader r(huge.bytes(), "x");
  std::vector<double> v;
  EXPECT_THROW(r(v), std::runtime_error);
}

TEST(JobProgress, AloneShowsItsOwnCount) {
  std::vector<std::pair<int, int>> shown;
  JobProgress p(Communicator::self(), 3, [&](int done, int total) { shown.push_back({done, total}); });
  p.add();
  p.add(2);
  p.finish();
  EXPECT_EQ(shown, (std::vector<std::pair<int, int>>{{1, 3}, {3, 3}}));
}

TEST(Communicator, AloneEveryCollectiveIsACopy) {
  const Communicator& c = Communicator::self();
  EXPECT_EQ(c.rank(), 0);
  EXPECT_EQ(c.size(), 1);
  EXPECT_FALSE(c.distributed());
  EXPECT_EQ(c.gather("abc"), std::vector<std::string>{"abc"});
  EXPECT_EQ(c.broadcast("xyz"), "xyz");
  std::vector<float> v = {1.5f, 2.f};
  c.sum(v);
  EXPECT_EQ(v, (std::vector<float>{1.5f, 2.f}));
  int from = 0, tag = 0;
  long value = 0;
  EXPECT_FALSE(c.poll(from, tag, value));
  // Not started by mpirun (ctest runs this binary directly).
  EXPECT_FALSE(launchedByMpi());
  EXPECT_EQ(localProcesses(), 1);
}

TEST(DistributedEvaluation, OutcomesRoundTripThroughTheirBytes) {
  ObjectOutcome o;
  o.obj_id = 7;
  o.register_ms = 12.5;
  o.overlays = {"/tmp/obj_7_im_3.png"};
  for (int k = 0; k < 2; ++k) {
    TargetOutcome t;
    t.scored.obj_id = 7;
    t.scored.category = "mug";
    t.scored.novel_category = k == 1;
    t.scored.add = 0.01 * (k + 1);
    t.scored.adds = 0.005;
    t.scored.diameter = 0.1;
    t.scored.found = k == 0;
    t.record.key = {3, 10 + k};
    t.record.obj_id = 7;
    t.record.add = 0.1 + k;
    t.record.search.pose.t = Eigen::Vector3d(1, 2, 3 + k);
    t.record.search.terms.colour_mismatch_ratio = 0.25;
    t.record.search.keypoint_symmetry = 2;
    t.record.reason = k == 1 ? "segmentation found 3 object seeds (need 20)" : "";
    t.record.has_ground_truth_score = k == 1;
    t.record.ground_truth_search.score = -0.5;
    t.times.network = 21.5;
    t.has_bop = k == 0;
    t.bop.score = 0.9;
    t.bop.object_to_camera.R = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
    t.record.region_tried = k == 1;
    t.record.chosen_region_on_object = k == 1;
    o.targets.push_back(t);
  }
  FrameRecord absent;
  absent.key = {5, 2};
  absent.obj_id = 7;
  absent.found = true;
  absent.confidence = 0.75;
  absent.object_seeds = 40;
  absent.colour_match = 0.5;
  absent.visible_support = 0.875;
  absent.surface_share = 0.625;
  absent.seeds_share = 0.4375;
  absent.segmented_seeds = 38;
  absent.presence = 20.25;
  absent.deferred = true;
  absent.surface_taken = true;
  o.absent.push_back(absent);
  FrameRecord own = absent;
  own.obj_id = 3;
  own.add = 0.0625;
  own.surface_taken = false;
  o.joint.push_back(own);
  o.joint_right = 1;
  const std::string bytes = serializeOutcomes({o, ObjectOutcome{}});
  const std::vector<ObjectOutcome> back = deserializeOutcomes(bytes);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(serializeOutcomes(back), bytes);  // every field came back
  const TargetOutcome& t = back[0].targets[1];
  EXPECT_EQ(back[0].overlays, o.overlays);
  EXPECT_EQ(t.scored.category, "mug");
  EXPECT_TRUE(t.scored.novel_category);
  EXPECT_EQ(t.record.key.im_id, 11);
  EXPECT_EQ(t.record.search.pose.t, Eigen::Vector3d(1, 2, 4));
  EXPECT_EQ(t.record.search.keypoint_symmetry, 2);
  EXPECT_EQ(t.record.reason, "segmentation found 3 object seeds (need 20)");
  EXPECT_TRUE(t.record.chosen_region_on_object);
  EXPECT_EQ(back[0].targets[0].bop.object_to_camera.R, o.targets[0].bop.object_to_camera.R);
  EXPECT_TRUE(back[1].targets.empty());
  ASSERT_EQ(back[0].absent.size(), 1u);
  EXPECT_EQ(back[0].absent[0].key.scene_id, 5);
  EXPECT_DOUBLE_EQ(back[0].absent[0].confidence, 0.75);
  EXPECT_EQ(back[0].absent[0].object_seeds, 40);
  EXPECT_DOUBLE_EQ(back[0].absent[0].visible_support, 0.875);
  EXPECT_DOUBLE_EQ(back[0].absent[0].surface_share, 0.625);
  EXPECT_DOUBLE_EQ(back[0].absent[0].seeds_share, 0.4375);
  EXPECT_EQ(back[0].absent[0].segmented_seeds, 38);
  EXPECT_DOUBLE_EQ(back[0].absent[0].presence, 20.25);
  EXPECT_TRUE(back[0].absent[0].deferred);
  EXPECT_TRUE(back[0].absent[0].surface_taken);
  ASSERT_EQ(back[0].joint.size(), 1u);
  EXPECT_EQ(back[0].joint[0].obj_id, 3);
  EXPECT_DOUBLE_EQ(back[0].joint[0].add, 0.0625);
  EXPECT_FALSE(back[0].joint[0].surface_taken);
  EXPECT_EQ(back[0].joint_right, 1);
  EXPECT_TRUE(back[1].absent.empty());
  EXPECT_TRUE(back[1].joint.empty());
  EXPECT_THROW(deserializeOutcomes(bytes.substr(0, bytes.size() - 1)), std::runtime_error);
  EXPECT_THROW(deserializeOutcomes(bytes + "x"), std::runtime_error);
}

TEST(DistributedEvaluation, CombiningPartsInPlanOrderGivesTheSumsOfTheWhole) {
  auto target = [](int obj, double add, double precision, bool found) {
    TargetOutcome t;
    t.scored.obj_id = obj;
    t.scored.category = "c";
    t.scored.add = t.scored.adds = add;
    t.scored.diameter = 1;
    t.scored.found = found;
    t.record.found = found;
    t.record.segmentation_precision = precision;
    t.times.total = 10 * obj;
    return t;
  };
  ObjectOutcome a{1, 100, {target(1, 0.05, 1.0, true), target(1, 0.5, 0.5, true)}, {}, {}, {}, 0};
  ObjectOutcome b{2, 300, {target(2, 0.0, 0.0, false)}, {}, {}, {}, 0};
  const DatasetEvaluation e = combineOutcomes({a, b});
  EXPECT_EQ(e.targets, 3);
  EXPECT_DOUBLE_EQ(e.mean_register_ms, 200);
  EXPECT_DOUBLE_EQ(e.mean_segmentation_precision, 0.5);
  EXPECT_DOUBLE_EQ(e.mean_times.total, 40.0 / 3);
  ASSERT_EQ(e.frames.size(), 3u);
  EXPECT_EQ(e.frames[2].found, false);
  EXPECT_NEAR(e.summary.overall().add_s_01d, 100.0 / 3, 1e-9);  // one of three within 0.1 d
  EXPECT_TRUE(e.absent.empty());
  FrameRecord wrong, right;
  wrong.found = true;
  a.absent = {wrong, right};
  b.absent = {wrong};
  const DatasetEvaluation with_absent = combineOutcomes({a, b});
  EXPECT_EQ(with_absent.absent.size(), 3u);
  EXPECT_EQ(with_absent.absent_reported, 2);
  EXPECT_EQ(with_absent.targets, 3);  // absent images are not targets
}
