// RGB-D -> cloud and seed sampling cost per frame, against a plain back-projection loop
// (no normals, no PCL) measured in the same run. Arg 0 = 240x240 (MCMS), 1 = 640x480 (LineMOD).
#include <benchmark/benchmark.h>

#include "pcl_gaml/filters/rgbd_to_cloud.h"
#include "pcl_gaml/filters/seed_sampler.h"
#include "synthetic_frames.h"

using namespace pcl_gaml;
using namespace pcl_gaml::filters;

namespace {

/// A sphere in front of a wall at 1 m, so that nearly every pixel has depth.
RgbdFrame benchFrame(int which) {
  const auto cam = which == 0 ? CameraIntrinsics::mcmsDefault() : CameraIntrinsics::linemod();
  RgbdFrame frame = test::sphereFrame(cam, {0.0, 0.0, 0.6}, 0.1);
  frame.depth.setTo(1.0f, frame.depth == 0.f);
  return frame;
}

void BM_PlainBackProjection(benchmark::State& state) {
  const RgbdFrame frame = benchFrame(static_cast<int>(state.range(0)));
  const auto& cam = frame.camera;
  std::vector<Eigen::Vector3f> points(static_cast<std::size_t>(cam.width) * cam.height);
  for (auto _ : state) {
    for (int v = 0; v < cam.height; ++v) {
      const float* row = frame.depth.ptr<float>(v);
      for (int u = 0; u < cam.width; ++u) {
        const float z = row[u];
        points[pixelToIndex(u, v, cam.width)] =
            Eigen::Vector3f(static_cast<float>((u - cam.cx()) / cam.fx()) * z,
                            static_cast<float>((v - cam.cy()) / cam.fy()) * z, z);
      }
    }
    benchmark::DoNotOptimize(points.data());
    benchmark::ClobberMemory();
  }
}

void BM_RgbdToCloud(benchmark::State& state) {
  const RgbdFrame frame = benchFrame(static_cast<int>(state.range(0)));
  RgbdToCloud to_cloud;
  to_cloud.setInputFrame(frame);
  SeedCloud cloud;
  for (auto _ : state) {
    to_cloud.compute(cloud);
    benchmark::DoNotOptimize(cloud.points.data());
  }
}

void BM_RgbdToCloudAndSeeds(benchmark::State& state) {
  const RgbdFrame frame = benchFrame(static_cast<int>(state.range(0)));
  const auto method = state.range(1) == 0 ? SeedSampler::Method::kRandom
                                          : SeedSampler::Method::kFarthestPoint;
  RgbdToCloud to_cloud;
  to_cloud.setInputFrame(frame);
  auto cloud = std::make_shared<SeedCloud>();
  SeedSampler sampler;
  sampler.setNumSeeds(SeedSampler::kDefaultNumSeeds);
  sampler.setMethod(method);
  pcl::Indices seeds;
  for (auto _ : state) {
    to_cloud.compute(*cloud);
    sampler.setInputCloud(cloud);
    sampler.filter(seeds);
    benchmark::DoNotOptimize(seeds.data());
  }
}

/// The pipeline's way (no normals over the frame, then normals at the 1024 seeds), against
/// BM_RgbdToCloud's whole-frame normals. Second argument: 0 no normals, 1 normals at the
/// seeds through PCL's whole-frame integral images, 2 the same normals summed over each
/// seed's window (local_normals_at_points, the pipeline's default since session 33).
void BM_CloudThenNormalsAtSeeds(benchmark::State& state) {
  const RgbdFrame frame = benchFrame(static_cast<int>(state.range(0)));
  RgbdToCloud::Config config;
  config.estimate_normals = false;
  config.local_normals_at_points = state.range(1) == 2;
  RgbdToCloud to_cloud(config);
  to_cloud.setInputFrame(frame);
  auto cloud = std::make_shared<SeedCloud>();
  SeedSampler sampler;
  sampler.setNumSeeds(SeedSampler::kDefaultNumSeeds);
  pcl::Indices seeds;
  for (auto _ : state) {
    to_cloud.compute(*cloud);
    sampler.setInputCloud(cloud);
    sampler.filter(seeds);
    if (state.range(1) == 0) continue;
    const pcl::PointCloud<pcl::Normal> normals = to_cloud.normalsAt(*cloud, seeds);
    benchmark::DoNotOptimize(normals.points.data());
  }
}

}  // namespace

BENCHMARK(BM_CloudThenNormalsAtSeeds)
    ->Args({0, 0})->Args({1, 0})->Args({0, 1})->Args({1, 1})->Args({0, 2})->Args({1, 2})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlainBackProjection)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RgbdToCloud)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RgbdToCloudAndSeeds)
    ->Args({0, 0})->Args({1, 0})->Args({0, 1})->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
