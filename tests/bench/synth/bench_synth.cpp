// Images per second of the scene presets at 240x240, against a depth-only render of the
// same kind of scene (the rasteriser's floor), to report the cost of shading + checks.
#include <benchmark/benchmark.h>

#include "pcl_gaml/synth/renderer.h"
#include "pcl_gaml/synth/categories.h"
#include "pcl_gaml/synth/scene.h"
#include "pcl_gaml/symmetry.h"

namespace {
using namespace pcl_gaml::synth;

struct Fixture {
  SynthObject query = generateObject("chair", 3, 1, false);
  std::vector<TexturedMesh::ConstPtr> pool;
  Fixture() {
    for (const char* c : {"table", "mug", "car", "bag"}) pool.push_back(std::make_shared<TexturedMesh>(generateMesh(c, 9)));
  }
};
const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void presetImages(benchmark::State& state, Preset preset) {
  SceneConfig config;
  config.preset = preset;
  const SceneGenerator generator(config);
  std::uint64_t seed = static_cast<std::uint64_t>(state.thread_index()) << 32;
  for (auto _ : state) benchmark::DoNotOptimize(generator.render(fixture().query, fixture().pool, seed++));
  state.counters["images/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_ToyImage(benchmark::State& s) { presetImages(s, Preset::Toy); }
void BM_PbrImage(benchmark::State& s) { presetImages(s, Preset::Pbr); }
void BM_OcclusionImage(benchmark::State& s) { presetImages(s, Preset::Occlusion); }

// Baseline: one depth-only pass over the query and the four distractors in a row.
void BM_DepthOnlyFiveObjects(benchmark::State& state) {
  const Renderer renderer;
  std::vector<RenderItem> items;
  items.push_back({fixture().query.render_mesh, pcl_gaml::Pose(Eigen::Matrix3d::Identity(), {0, 0, 1.2})});
  for (size_t i = 0; i < fixture().pool.size(); ++i)
    items.push_back({fixture().pool[i], pcl_gaml::Pose(Eigen::Matrix3d::Identity(), {-0.3 + 0.2 * i, 0.2, 1.5})});
  for (auto _ : state) benchmark::DoNotOptimize(renderer.render(items, false));
  state.counters["images/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_ToyImage)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PbrImage)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PbrImage)->Threads(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OcclusionImage)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DepthOnlyFiveObjects)->Unit(benchmark::kMillisecond);
}  // namespace

namespace {
// What generateObject pays for detectSymmetries: 3 instances of every procedural category.
void BM_DetectSymmetriesProcedural(benchmark::State& state) {
  std::vector<SynthObject> objects;
  for (const CategoryInfo& c : proceduralCategories())
    for (std::uint64_t seed = 1; seed <= 3; ++seed) objects.push_back(generateObject(c.name, seed, 1, false));
  for (auto _ : state)
    for (const SynthObject& o : objects) benchmark::DoNotOptimize(pcl_gaml::detectSymmetries(o.model.mesh, o.model.diameter));
  state.SetLabel(std::to_string(objects.size()) + " objects per iteration");
}
BENCHMARK(BM_DetectSymmetriesProcedural)->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();
