// Pose stage timings (ms). FFB6D's pose stage (MeanShift + SVD) takes 18 ms on a GPU.
#include <benchmark/benchmark.h>

#include <random>

#include <pcl/features/normal_3d.h>

#include "pcl_gaml/registration/ceres_pose_refinement.h"
#include "pcl_gaml/registration/dense_pose_search.h"
#include "pcl_gaml/registration/keypoint_pose_estimator.h"
#include "pcl_gaml/registration/keypoint_vote_clustering.h"
#include "pcl_gaml/registration/weighted_rigid_fit.h"
#include "synthetic_votes.h"

using namespace pcl_gaml;
using namespace pcl_gaml::registration;

namespace {

struct Scenario {
  test::SyntheticObject obj;
  Pose truth;
  KeypointVotes votes;
};

Scenario makeScenario(int n_votes, double outliers) {
  std::mt19937 rng(42);
  Scenario s{test::makeObject(rng, 3000), test::randomPose(rng), {}};
  s.votes = test::makeVotes(s.obj, s.truth, n_votes, 0.002, outliers, rng);
  return s;
}

// Baseline: mean of each keypoint's votes + weighted SVD (no clustering, no refinement).
void BM_MeanVotesPlusSvd(benchmark::State& state) {
  const Scenario s = makeScenario(200, 0.0);
  for (auto _ : state) {
    std::vector<Eigen::Vector3d> canonical, voted;
    for (int k = 0; k < kNumKeypoints; ++k) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (int i = 0; i < s.votes.size(); ++i) mean += s.votes.vote(i, k).cast<double>();
      voted.push_back(mean / s.votes.size());
      canonical.push_back(s.obj.keypoints[k].cast<double>());
    }
    benchmark::DoNotOptimize(fitWeightedRigid(canonical, voted, std::vector<double>(9, 1.0)));
  }
}
BENCHMARK(BM_MeanVotesPlusSvd)->Unit(benchmark::kMillisecond);

// MeanShift over 9 keypoints x N votes, centre filter on; range(1): votes shifted at most
// (MeanShiftConfig::max_starts; 0: every vote, the default before session 21).
void BM_VoteClustering(benchmark::State& state) {
  const Scenario s = makeScenario(static_cast<int>(state.range(0)), 0.3);
  KeypointVoteClustering c;
  VoteClusteringConfig cfg;
  cfg.mean_shift.max_starts = static_cast<int>(state.range(1));
  c.setConfig(cfg);
  c.setDiameter(s.obj.diameter);
  c.setVotes(s.votes);
  for (auto _ : state) benchmark::DoNotOptimize(c.compute());
}
BENCHMARK(BM_VoteClustering)->Args({200, 0})->Args({200, 32})->Args({1000, 0})->Args({1000, 32})->Unit(benchmark::kMillisecond);

// Full stage: voting + SVD (+ Ceres keypoint refinement when range(1) == 1).
void BM_VotingSvdCeres(benchmark::State& state) {
  const Scenario s = makeScenario(static_cast<int>(state.range(0)), 0.3);
  KeypointPoseEstimator est;
  KeypointPoseEstimatorConfig cfg;
  cfg.refine = state.range(1) == 1;
  est.setConfig(cfg);
  est.setCanonicalKeypoints(s.obj.keypoints);
  est.setDiameter(s.obj.diameter);
  est.setVotes(s.votes);
  for (auto _ : state) benchmark::DoNotOptimize(est.estimate());
}
BENCHMARK(BM_VotingSvdCeres)->Args({200, 0})->Args({200, 1})->Unit(benchmark::kMillisecond);

// Dense refinement: 500 model points against 2000 noisy scene points, 5 deg / 1 cm start.
// range(0): max correspondence rounds; range(1): 1 = point-to-plane (PCL normals, k = 20).
void BM_DenseRefinement(benchmark::State& state) {
  std::mt19937 rng(43);
  const auto obj = test::makeObject(rng, 2500);
  const Pose truth = test::randomPose(rng);
  std::normal_distribution<double> g(0.0, 0.002);
  CeresPoseRefinement::Cloud::Ptr scene(new CeresPoseRefinement::Cloud);
  for (int i = 500; i < 2500; ++i) {
    const Eigen::Vector3d x = truth * obj.points[i].cast<double>() +
                              Eigen::Vector3d(g(rng), g(rng), g(rng));
    scene->push_back(pcl::PointXYZ(x.x(), x.y(), x.z()));
  }
  CeresPoseRefinement::Normals::Ptr normals(new CeresPoseRefinement::Normals);
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(scene);
  ne.setKSearch(20);
  ne.compute(*normals);
  const Pose start = test::perturb(truth, 5.0 * M_PI / 180.0, 0.01, rng);
  CeresPoseRefinement refine;
  PoseRefinementConfig cfg;
  cfg.relative_max_correspondence_distance = 0.3;
  cfg.dense_outer_iterations = static_cast<int>(state.range(0));
  if (state.range(1) == 1) cfg.dense_residual = DenseResidual::PointToPlane;
  refine.setConfig(cfg);
  refine.setDiameter(obj.diameter);
  refine.setModelPoints({obj.points.begin(), obj.points.begin() + 500});
  refine.setScene(scene, normals);
  RefinementResult r;
  for (auto _ : state) r = refine.refine(start);
  state.counters["ADD_mm"] = test::add(obj.points, r.pose, truth) * 1e3;
  state.counters["rounds"] = r.dense.rounds;
  state.counters["converged"] = r.dense.converged;
  state.counters["ADD_start_mm"] = test::add(obj.points, start, truth) * 1e3;
}
BENCHMARK(BM_DenseRefinement)->Args({10, 0})->Args({30, 0})->Args({10, 1})->Args({30, 1})->Unit(benchmark::kMillisecond);

}  // namespace

// A new object's first search: the cells of the ICP's correspondence grid are filled as the
// queries reach them (one 8-nearest query per cell, about 55 000 cells for a round object).
// arg 0: one start with one ICP round; arg 1: the default search (24 cube turns and 144
// uniform rotations, 30 rounds), against BM_SearchAgain, the same search on an object whose
// grid is filled.
void BM_FirstSearchOfAnObject(benchmark::State& state) {
  std::mt19937 rng(7);
  const test::SyntheticObject obj = test::makeObject(rng, 2256);
  const std::vector<Eigen::Vector3f> model(obj.points.begin(), obj.points.begin() + 2000);
  DensePoseSearch::Cloud::Ptr scene(new DensePoseSearch::Cloud);
  for (size_t i = 2000; i < obj.points.size(); ++i)
    scene->push_back(pcl::PointXYZ(obj.points[i].x(), obj.points[i].y(), obj.points[i].z()));
  DensePoseSearchConfig config;
  if (state.range(0) == 0) {
    config.hypotheses = RotationHypotheses::kNone;
    config.uniform_rotations = 0;
    config.iterations = 1;
  }
  config.relative_cluster_tolerance = 0.0;
  const bool again = state.range(1) != 0;
  DensePoseSearch prepared;
  prepared.setConfig(config);
  prepared.setModelPoints(model);
  prepared.setScene(scene);
  prepared.setDiameter(obj.diameter);
  DensePoseSearchResult r = prepared.search(Pose());
  for (auto _ : state) {
    if (again) {
      benchmark::DoNotOptimize(r = prepared.search(Pose()));
      continue;
    }
    DensePoseSearch search;
    search.setConfig(config);
    search.setModelPoints(model);
    search.setScene(scene);
    search.setDiameter(obj.diameter);
    benchmark::DoNotOptimize(r = search.search(Pose()));
  }
}
BENCHMARK(BM_FirstSearchOfAnObject)->Args({0, 0})->Args({1, 0})->Args({1, 1})->Unit(benchmark::kMillisecond);

namespace {
// At most `count` of `obj`'s points past the first 2000 (a model's), posed by `truth`, on the
// side facing the camera (an ellipsoid: the radius faces out).
DensePoseSearch::Cloud::Ptr partialView(const test::SyntheticObject& obj, const Pose& truth, size_t count) {
  DensePoseSearch::Cloud::Ptr scene(new DensePoseSearch::Cloud);
  for (size_t i = 2000; i < obj.points.size() && scene->size() < count; ++i) {
    const Eigen::Vector3d x = truth * obj.points[i].cast<double>();
    if ((truth.R * obj.points[i].cast<double>()).dot(-x) > 0)
      scene->push_back(pcl::PointXYZ(static_cast<float>(x.x()), static_cast<float>(x.y()), static_cast<float>(x.z())));
  }
  return scene;
}
}  // namespace

// DensePoseSearch of a 2000-point model against 256 scene points (a partial view of the
// posed ellipsoid), from a start turned by 90 degrees: args = hypotheses (0 none, 1 flips,
// 2 cube), ICP correspondences (0 kd-tree, 1 voxel grid), uniform rotations, threads
// (DensePoseSearchConfig::threads: the same answer on any count). Compare with
// BM_MeanVotesPlusSvd in the same run. Real time: with threads, the wait is what counts.
void BM_DensePoseSearch(benchmark::State& state) {
  std::mt19937 rng(7);
  const test::SyntheticObject obj = test::makeObject(rng, 4000);
  const Pose truth = test::randomPose(rng);
  const std::vector<Eigen::Vector3f> model(obj.points.begin(), obj.points.begin() + 2000);
  const DensePoseSearch::Cloud::Ptr scene = partialView(obj, truth, 256);
  DensePoseSearchConfig config;
  config.hypotheses = static_cast<RotationHypotheses>(state.range(0));
  config.fast_correspondences = state.range(1) != 0;
  config.uniform_rotations = static_cast<int>(state.range(2));
  config.threads = static_cast<int>(state.range(3));
  DensePoseSearch search;
  search.setConfig(config);
  search.setModelPoints(model);
  search.setScene(scene);
  search.setDiameter(obj.diameter);
  const Pose start = test::perturb(truth, M_PI / 2, 0.01, rng);
  DensePoseSearchResult r;
  for (auto _ : state) benchmark::DoNotOptimize(r = search.search(start));
  state.counters["starts"] = r.starts;
  state.counters["abandoned"] = r.abandoned;
}
BENCHMARK(BM_DensePoseSearch)
    ->Args({0, 1, 0, 1})
    ->Args({1, 1, 0, 1})
    ->Args({2, 0, 0, 1})
    ->Args({2, 1, 0, 1})
    ->Args({2, 1, 48, 1})
    ->Args({2, 1, 144, 1})
    ->Args({2, 1, 144, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
