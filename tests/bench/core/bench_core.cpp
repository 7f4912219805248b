// Core timings (ms): symmetry detection on the most expensive shape of its tests.
#include <benchmark/benchmark.h>

#include "pcl_gaml/symmetry.h"
#include "test_meshes.h"

namespace {

// A cube: 23 accepted transforms and the group closure (test_symmetry.cpp's costliest shape).
void BM_DetectSymmetriesCube(benchmark::State& state) {
  const pcl_gaml::TriangleMesh cube = gaml_test::makeBox({-0.05f, -0.05f, -0.05f}, {0.05f, 0.05f, 0.05f});
  for (auto _ : state) benchmark::DoNotOptimize(pcl_gaml::detectSymmetries(cube, cube.diameter()));
  state.SetLabel("23 discrete symmetries");
}
BENCHMARK(BM_DetectSymmetriesCube)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
