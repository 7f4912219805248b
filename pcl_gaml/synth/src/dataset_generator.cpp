#include "pcl_gaml/synth/dataset_generator.h"

#include <algorithm>
#include <cmath>
#include <atomic>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>

#include "pcl_gaml/error.h"
#include "pcl_gaml/io/atomic_file.h"
#include "pcl_gaml/io/bop.h"
#include "pcl_gaml/parallel/partition.h"
#include "pcl_gaml/synth/user_meshes.h"

namespace pcl_gaml::synth {
namespace {

/// Runs job(i) for i in [0, n) on `threads` workers; rethrows the first failure.
void parallelFor(int n, int threads, const std::function<void(int)>& job) {
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    for (int i = next++; i < n; i = next++) {
      try {
        job(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = n;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

int threadCount(int requested) {
  if (requested > 0) return requested;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace

std::vector<SynthView> DatasetGenerator::renderSequence(const SceneGenerator& generator, const SynthObject& obj,
                                                        const std::vector<TexturedMesh::ConstPtr>& distractors,
                                                        std::uint64_t seed) const {
  const DatasetConfig& c = config_;
  std::vector<SynthView> frames;
  if (c.sequence_frames == 0) return frames;
  // A path whose every frame passes the preset's checks in the seed's first layout is
  // smooth; a few paths (each its own room and start) are tried for one.
  constexpr int kPaths = 6;
  for (int p = 0; p < kPaths; ++p) {
    const std::uint64_t path_seed = hashSeed({seed, static_cast<std::uint64_t>(p)});
    Rng path(path_seed);
    const double lo = c.scene.min_elevation_deg + 8.0, hi = std::max(lo, c.scene.max_elevation_deg - 8.0);
    const double elevation0 = path.uniform(lo, hi), azimuth0 = path.uniform(0.0, 360.0);
    frames.clear();
    bool smooth = true;
    for (int k = 0; k < c.sequence_frames && (smooth || p == kPaths - 1); ++k) {
      const double t = c.sequence_frames > 1 ? k / double(c.sequence_frames - 1) : 0.0;
      const ViewDirection direction{elevation0 + 8.0 * std::sin(2.0 * M_PI * t), azimuth0 + c.sequence_degrees * t};
      frames.push_back(generator.render(obj, distractors, path_seed, &direction));
      smooth = smooth && frames.back().attempts == 1;
    }
    if (smooth) break;
  }
  return frames;
}

std::vector<SynthObject> DatasetGenerator::buildObjects() const {
  const DatasetConfig& c = config_;
  if (c.objects_per_category < 1 || c.images_per_object < 1)
    throw InvalidInput("synth: --objects-per-category and --images-per-object must be >= 1");
  if (c.categories.empty() && c.mesh_dir.empty()) throw InvalidInput("synth: no categories and no mesh folder");
  if (c.sequence_frames < 0 || !std::isfinite(c.sequence_degrees))
    throw InvalidInput("synth: --sequence must be >= 0 and --sequence-degrees a number");
  struct Job {
    std::string category;
    int index, obj_id;
  };
  std::vector<Job> jobs;
  for (const auto& cat : c.categories) {
    if (!isProceduralCategory(cat)) throw InvalidInput("synth: unknown category '" + cat + "'");
    for (int k = 0; k < c.objects_per_category; ++k) jobs.push_back({cat, k, static_cast<int>(jobs.size()) + 1});
  }
  std::vector<SynthObject> objects(jobs.size());
  parallelFor(static_cast<int>(jobs.size()), threadCount(c.threads), [&](int i) {
    const Job& j = jobs[i];
    const std::uint64_t s = hashSeed({c.seed, hashString(j.category), static_cast<std::uint64_t>(j.index), hashString(c.split)});
    objects[i] = generateObject(j.category, s, j.obj_id);
  });
  if (!c.mesh_dir.empty()) {
    auto user = loadUserCategories(c.mesh_dir, c.mesh_scale, static_cast<int>(objects.size()) + 1, c.seed, c.mesh_options);
    objects.insert(objects.end(), user.begin(), user.end());
  }
  return objects;
}

DatasetReport DatasetGenerator::run() { return run(buildObjects()); }

DatasetReport DatasetGenerator::run(const std::vector<SynthObject>& objects) {
  const DatasetConfig& c = config_;
  if (c.out.empty()) throw InvalidInput("synth: no output folder given");
  if (c.parts < 1 || c.part < 0 || c.part >= c.parts)
    throw InvalidInput("synth: part " + std::to_string(c.part) + " of " + std::to_string(c.parts) + " does not exist");
  const io::BopWriter writer(c.out);
  // A run killed mid-write left temporaries (nothing reads them): gone before this one writes.
  // Those of incomplete scenes go when the scene is rewritten (BopWriter::writeScene). Part 0
  // alone writes the root and models/ and cleans them: another part may run on another
  // machine, where a live writer's process id means nothing.
  if (c.part == 0) {
    io::removeStaleTemporariesIn(c.out, false);
    io::removeStaleTemporariesIn((std::filesystem::path(c.out) / "models").string(), false);
  }
  std::vector<ObjectModel> models;
  std::map<int, std::string> categories;
  for (const auto& o : objects) {
    models.push_back(o.model);
    categories[o.model.id] = o.model.category;
  }
  // A scene's cost: its images, each rendering the object's triangles (and a room's worth).
  std::vector<double> costs;
  for (const auto& o : objects)
    costs.push_back((c.images_per_object + c.sequence_frames) * (1.0 + o.model.mesh.faces.size() / 20000.0));
  const std::vector<int> mine = parallel::itemsOf(parallel::partitionByCost(costs, c.parts), c.part);
  const int threads = threadCount(c.threads);
  if (c.part == 0) {
    parallelFor(static_cast<int>(models.size()), threads, [&](int i) { writer.writeModel(models[i]); });
    writer.writeModelsInfo(models);
    writer.writeCategories(categories);
  }

  DatasetReport report;
  report.objects = static_cast<int>(objects.size());
  report.scenes = static_cast<int>(mine.size());
  std::mutex report_mutex;
  int done = 0;
  const SceneGenerator generator(c.scene);
  const std::uint64_t preset_key = hashString(presetName(c.scene.preset));
  const auto& all = proceduralCategories();
  parallelFor(report.scenes, threads, [&](int k) {
    const SynthObject& obj = objects[mine[k]];
    const int scene_id = obj.model.id;
    bool skipped = writer.sceneComplete(c.split, scene_id), unrenderable = false;
    if (!skipped) {
      std::vector<TexturedMesh::ConstPtr> distractors;
      if (c.scene.preset != Preset::Toy) {
        Rng rng(hashSeed({c.seed, preset_key, static_cast<std::uint64_t>(scene_id), 0xD15u}));
        for (int k = 0; k < std::max(1, c.scene.distractors); ++k)
          distractors.push_back(std::make_shared<TexturedMesh>(
              generateMesh(all[rng.integer(0, static_cast<int>(all.size()) - 1)].name, rng.next())));
      }
      std::vector<io::BopImageRecord> records;
      std::vector<SynthView> sequence;
      try {
        sequence = renderSequence(generator, obj, distractors, hashSeed({c.seed, preset_key, static_cast<std::uint64_t>(scene_id), 0x5E9u}));
      } catch (const NotFound& e) {
        std::lock_guard<std::mutex> lock(report_mutex);
        report.unrenderable.push_back(obj.model.name + " (id " + std::to_string(scene_id) + "): " + e.what());
      }
      for (int im = 0; im < c.images_per_object + c.sequence_frames && (c.sequence_frames == 0 || !sequence.empty()); ++im) {
        const std::uint64_t s = hashSeed({c.seed, preset_key, static_cast<std::uint64_t>(scene_id), static_cast<std::uint64_t>(im)});
        SynthView view;
        try {
          if (im < c.images_per_object)
            view = generator.render(obj, distractors, s);
          else
            view = std::move(sequence[im - c.images_per_object]);
        } catch (const NotFound& e) {
          std::lock_guard<std::mutex> lock(report_mutex);
          report.unrenderable.push_back(obj.model.name + " (id " + std::to_string(scene_id) + "): " + e.what());
          records.clear();
          break;
        }
        io::BopImageRecord rec;
        rec.im_id = im;
        rec.frame = std::move(view.frame);
        rec.frame.source = c.split + "/" + std::to_string(scene_id) + "/" + std::to_string(im);
        io::GtInstance gt;
        gt.obj_id = obj.model.id;
        gt.gt_index = 0;
        gt.object_to_camera = view.object_to_camera;
        gt.visible_fraction = view.visib_fract;
        rec.gt.push_back(gt);
        rec.visible_masks.push_back(view.visible_mask);
        rec.full_masks.push_back(view.full_mask);
        for (const CopyView& copy : view.more_copies) {  // instance data: the same object again
          io::GtInstance more = gt;
          more.gt_index = static_cast<int>(rec.gt.size());
          more.object_to_camera = copy.object_to_camera;
          more.visible_fraction = copy.visib_fract;
          rec.gt.push_back(more);
          rec.visible_masks.push_back(copy.visible_mask);
          rec.full_masks.push_back(copy.full_mask);
        }
        records.push_back(std::move(rec));
      }
      if (!records.empty()) writer.writeScene(c.split, scene_id, records, c.depth_scale_mm);
      unrenderable = records.empty();
    }
    std::lock_guard<std::mutex> lock(report_mutex);
    if (!unrenderable) (skipped ? report.scenes_skipped : report.scenes_written)++;
    if (!skipped && !unrenderable) report.images += c.images_per_object + c.sequence_frames;
    ++done;
    if (progress_) progress_(done, report.scenes);
  });
  std::sort(report.unrenderable.begin(), report.unrenderable.end());
  return report;
}

}  // namespace pcl_gaml::synth
