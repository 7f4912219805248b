// gaml bench: end-to-end speed per target frame by stage, and registration from 8 views, on
// a generated set; with the RGB-D -> cloud conversion of the same frames as the baseline
// measured in the same run (the machine is noisy; ratios travel better than milliseconds).
// With --camera, the same is measured on frames of that camera too, in the same run, and
// their end-to-end time is reported against the crops'. With --load, the crops are timed
// again beside a CPU-bound competitor on every core, and each stage's loaded time is reported
// against its idle time of the same run. Then several objects per frame, and tracking.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "cli.h"
#include "commands.h"
#include "cpu_load.h"
#include "pcl_gaml/io/dataset.h"
#include "pcl_gaml/pipeline/multi_object_estimation.h"
#include "pcl_gaml/pipeline/pose_tracker.h"
#include "pcl_gaml/synth/dataset_generator.h"
#include "pcl_gaml/synth/mesh_views.h"
#include "pipeline_args.h"

namespace gaml_cli {

namespace {
using Clock = std::chrono::steady_clock;
double ms(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

/// The baseline: the RGB-D -> organized cloud + normals conversion of `frame`, in ms.
double baselineMs(const pcl_gaml::RgbdFrame& frame) {
  const auto t = Clock::now();
  pcl_gaml::filters::SeedCloud cloud;
  pcl_gaml::filters::RgbdToCloud to_cloud;
  to_cloud.setInputFrame(frame);
  to_cloud.compute(cloud);
  return ms(t);
}

struct BenchSet {
  std::string name;
  int width = 0, height = 0;
  double register_ms = 0, mesh_register_ms = 0, baseline_ms = 0;
  double first_ms = 0;  ///< the set's first frame, end to end (for the crops: the process's first)
  pcl_gaml::StageTimes sum;
  int timed = 0, found = 0, registrations = 0, zoomed = 0;
};

/// One object of each category, `views` context images and their share of `frames` targets
/// each, generated (or kept from an earlier run) under `out` and opened.
pcl_gaml::io::PoseDataset::Ptr benchSet(const std::string& out, const pcl_gaml::synth::SceneConfig& scene,
                                        const std::vector<std::string>& categories, int views, int frames,
                                        std::uint64_t seed) {
  pcl_gaml::synth::DatasetConfig dc;
  dc.out = out;
  dc.scene = scene;
  dc.categories = categories;
  dc.objects_per_category = 1;
  const int n = static_cast<int>(categories.size());
  dc.images_per_object = views + (frames + n - 1) / n;
  dc.split = "test";
  dc.seed = seed;
  pcl_gaml::synth::DatasetGenerator(dc).run();
  return pcl_gaml::io::openDataset(dc.out, dc.split);
}

/// Generates a small set (a mug and a laptop) with `scene`'s camera and times it.
BenchSet timeSet(pcl_gaml::GamlPoseEstimation& est, const std::string& out, const pcl_gaml::synth::SceneConfig& scene,
                 int views, int frames) {
  const auto data = benchSet(out, scene, {"mug", "laptop"}, views, frames, 7);
  BenchSet b;
  b.width = scene.camera.width;
  b.height = scene.camera.height;
  for (int obj : data->objectIds()) {
    const auto keys = data->imagesOf(obj);
    const auto model = data->loadModel(obj);
    std::vector<pcl_gaml::AnnotatedView> context;
    for (int i = 0; i < views; ++i) context.push_back(data->loadView(keys[i], obj));
    // From the mesh alone first (rendering included), then from the annotated views, which
    // the targets below use.
    pcl_gaml::synth::MeshViewsConfig mesh_views;
    mesh_views.views = views;
    mesh_views.camera = scene.camera;
    mesh_views.noise = scene.noise;
    const auto tm = Clock::now();
    est.setContext(pcl_gaml::synth::renderMeshViews(model, mesh_views), model);
    b.mesh_register_ms += ms(tm);
    const auto t0 = Clock::now();
    est.setContext(context, model);
    b.register_ms += ms(t0);
    ++b.registrations;
    for (size_t i = views; i < keys.size() && b.timed < frames; ++i, ++b.timed) {
      const pcl_gaml::RgbdFrame frame = data->loadFrame(keys[i]);
      b.baseline_ms += baselineMs(frame);
      const auto t2 = Clock::now();
      est.setInputFrame(frame);
      const double convert = ms(t2);
      pcl_gaml::GamlPoseResult r = est.estimate();
      r.times.cloud_and_seeds += convert;
      r.times.total += convert;
      b.found += r.found;
      b.zoomed += r.zoomed;
      b.sum.cloud_and_seeds += r.times.cloud_and_seeds;
      b.sum.network += r.times.network;
      b.sum.voting_and_pose += r.times.voting_and_pose;
      b.sum.total += r.times.total;
      if (b.timed == 0) b.first_ms = r.times.total;
    }
  }
  return b;
}

void print(const BenchSet& b, int seeds, int views) {
  const double n = std::max(1, b.timed), base = b.baseline_ms / n;
  std::printf("%s: %d target frames (%dx%d, %d seeds), %d found, %d zoomed to the training scale\n", b.name.c_str(),
              b.timed, b.width, b.height, seeds, b.found, b.zoomed);
  std::printf("%-34s %10s %10s\n", "stage", "ms/frame", "x baseline");
  auto row = [&](const char* name, double v) { std::printf("%-34s %10.1f %10.1f\n", name, v, v / base); };
  row("baseline: RGB-D -> cloud + normals", base);
  row("cloud + normals + seeds + kNN", b.sum.cloud_and_seeds / n);
  row("network (backbone + seg + decoder)", b.sum.network / n);
  row("voting + SVD + Ceres + search", b.sum.voting_and_pose / n);
  row("end to end", b.sum.total / n);
  row("  its first frame (a new object)", b.first_ms);
  std::printf("%-34s %10.1f ms per object (%d views)\n", "registration", b.register_ms / std::max(1, b.registrations),
              views);
  std::printf("%-34s %10.1f ms per object (%d views rendered)\n", "registration from the mesh",
              b.mesh_register_ms / std::max(1, b.registrations), views);
}

/// Each stage with the competitor running over the same stage idle, same run.
void printLoaded(const BenchSet& idle, const BenchSet& loaded, int competitors, Competitor kind) {
  const double ni = std::max(1, idle.timed), nl = std::max(1, loaded.timed);
  std::printf("under load (%d busy processes, one per core, %s), against idle in this run:\n", competitors,
              kind == Competitor::kForked ? "copies of this one" : "fresh");
  std::printf("%-34s %10s %10s %10s\n", "stage", "idle ms", "loaded ms", "x idle");
  auto row = [&](const char* name, double i, double l) {
    std::printf("%-34s %10.1f %10.1f %10.2f\n", name, i, l, l / std::max(1e-9, i));
  };
  row("baseline: RGB-D -> cloud + normals", idle.baseline_ms / ni, loaded.baseline_ms / nl);
  row("cloud + normals + seeds + kNN", idle.sum.cloud_and_seeds / ni, loaded.sum.cloud_and_seeds / nl);
  row("network (backbone + seg + decoder)", idle.sum.network / ni, loaded.sum.network / nl);
  row("voting + SVD + Ceres + search", idle.sum.voting_and_pose / ni, loaded.sum.voting_and_pose / nl);
  row("end to end", idle.sum.total / ni, loaded.sum.total / nl);
  const double ri = std::max(1, idle.registrations), rl = std::max(1, loaded.registrations);
  row("registration (ms per object)", idle.register_ms / ri, loaded.register_ms / rl);
}

/// Three objects registered, every target frame of a set estimated for all three at once
/// against for its own object alone, in the same run.
void benchSeveralObjects(const pcl_gaml::GamlPoseEstimation& prototype, const std::string& out, int views, int frames) {
  const auto data = benchSet(out, {}, {"mug", "laptop", "camera"}, views, frames, 8);
  pcl_gaml::MultiObjectPoseEstimation multi(prototype.model(), prototype.config());
  multi.setCameraFrameModel(prototype.cameraFrameModel());
  std::vector<std::unique_ptr<pcl_gaml::GamlPoseEstimation>> alone;
  std::vector<pcl_gaml::ObjectModel> models;
  const std::vector<int> ids = data->objectIds();
  for (int obj : ids) models.push_back(data->loadModel(obj));
  for (size_t k = 0; k < ids.size(); ++k) {
    const auto keys = data->imagesOf(ids[k]);
    std::vector<pcl_gaml::AnnotatedView> context;
    for (int i = 0; i < views; ++i) context.push_back(data->loadView(keys[static_cast<size_t>(i)], ids[k]));
    alone.push_back(std::make_unique<pcl_gaml::GamlPoseEstimation>(prototype.model(), prototype.config()));
    alone.back()->setCameraFrameModel(prototype.cameraFrameModel());
    alone.back()->setContext(context, models[k]);
    multi.addObject(alone.back()->objectEmbedding(), &models[k]);
  }
  double one_ms = 0, three_ms = 0;
  pcl_gaml::StageTimes first, later;  // the object that computes the shared work, and the others
  int timed = 0, found_one = 0, found_three = 0, absent = 0, absent_found = 0, absent_searched = 0, deferred = 0,
      deferred_own = 0;
  for (size_t k = 0; k < ids.size(); ++k) {
    const auto keys = data->imagesOf(ids[k]);
    for (size_t i = views; i < keys.size() && timed < frames; ++i, ++timed) {
      const pcl_gaml::RgbdFrame frame = data->loadFrame(keys[i]);
      const auto t1 = Clock::now();
      alone[k]->setInputFrame(frame);
      found_one += alone[k]->estimate().found;
      one_ms += ms(t1);
      const auto t3 = Clock::now();
      multi.setInputFrame(frame);
      const std::vector<pcl_gaml::GamlPoseResult> rs = multi.estimate();
      three_ms += ms(t3);
      found_three += rs[k].found;
      deferred_own += rs[k].deferred;
      for (size_t j = 0; j < rs.size(); ++j) {
        if (j != k) {  // each frame shows one of the three
          ++absent;
          absent_found += rs[j].found;
          absent_searched += rs[j].details.search.starts > 0;
          deferred += rs[j].deferred;
        }
        (j == 0 ? first : later).cloud_and_seeds += rs[j].times.cloud_and_seeds;
        (j == 0 ? first : later).network += rs[j].times.network;
        (j == 0 ? first : later).voting_and_pose += rs[j].times.voting_and_pose;
      }
    }
  }
  const double n = std::max(1, timed);
  std::printf("three objects per frame: %d frames, the frame's object found %d times alone, %d among three; "
              "a pose reported for %d of the %d absent ones (--taken-surface-share, --min-confidence), %d of them "
              "searched (--taken-seeds-share), %d waited for the others (--defer-search-below; and %d of the frames' own)\n",
              timed, found_one, found_three, absent_found, absent, absent_searched, deferred, deferred_own);
  std::printf("%-34s %10.1f\n%-34s %10.1f   %.2f x one\n", "one object, ms/frame", one_ms / n,
              "three objects, ms/frame", three_ms / n, three_ms / std::max(1e-9, one_ms));
  const double m = n * std::max<size_t>(1, ids.size() - 1);
  std::printf("  first object: cloud + seeds %.1f, network %.1f, pose %.1f; each further one: %.1f, %.1f, %.1f\n",
              first.cloud_and_seeds / n, first.network / n, first.voting_and_pose / n, later.cloud_and_seeds / m,
              later.network / m, later.voting_and_pose / m);
}
/// A sequence per object (a mug and a laptop: `views` context images, then `frames` / 2 frames
/// of a camera sweeping 45 degrees), tracked (PoseTracker): ms per tracked frame and per full
/// estimate, against the RGB-D -> cloud baseline of the same frames.
void benchTracking(const std::shared_ptr<pcl_gaml::GamlPoseEstimation>& est, const std::string& out, int views,
                   int frames) {
  pcl_gaml::synth::DatasetConfig dc;
  dc.out = out;
  dc.categories = {"mug", "laptop"};
  dc.objects_per_category = 1;
  dc.images_per_object = views;
  dc.sequence_frames = std::max(2, (frames + 1) / 2);
  dc.sequence_degrees = 45.0;
  dc.split = "test";
  dc.seed = 7;
  pcl_gaml::synth::DatasetGenerator(dc).run();
  const auto data = pcl_gaml::io::openDataset(dc.out, dc.split);
  double baseline_ms = 0, tracked_ms = 0, estimated_ms = 0;
  int timed = 0, tracked = 0, estimated = 0;
  for (int obj : data->objectIds()) {
    const auto keys = data->imagesOf(obj);
    std::vector<pcl_gaml::AnnotatedView> context;
    for (int i = 0; i < views; ++i) context.push_back(data->loadView(keys[static_cast<size_t>(i)], obj));
    est->setContext(context, data->loadModel(obj));
    pcl_gaml::PoseTracker tracker(est);
    for (size_t i = views; i < keys.size(); ++i, ++timed) {
      const pcl_gaml::RgbdFrame frame = data->loadFrame(keys[i]);
      baseline_ms += baselineMs(frame);
      const pcl_gaml::TrackResult r = tracker.track(frame);
      (r.tracked && !r.kept_over_estimate ? tracked_ms : estimated_ms) += r.ms;
      ++(r.tracked && !r.kept_over_estimate ? tracked : estimated);
    }
  }
  const double base = baseline_ms / std::max(1, timed);
  std::printf("tracking: %d frames of 2 sequences (%dx%d), %d tracked, %d full estimates\n", timed,
              data->loadFrame(data->images().front()).rgb.cols, data->loadFrame(data->images().front()).rgb.rows,
              tracked, estimated);
  std::printf("%-34s %10s %10s\n", "stage", "ms/frame", "x baseline");
  auto row = [&](const char* name, double v) { std::printf("%-34s %10.1f %10.1f\n", name, v, v / base); };
  row("baseline: RGB-D -> cloud + normals", base);
  row("tracked frame (local search)", tracked_ms / std::max(1, tracked));
  row("full estimate (first / lost)", estimated_ms / std::max(1, estimated));
  row("every frame, on average", (tracked_ms + estimated_ms) / std::max(1, timed));
}
}  // namespace

int runBench(const std::vector<std::string>& argv) {
  Args args("bench", "Prints the speed of the pipeline by stage at the default settings.");
  args.option("out", "out/bench", "scratch folder for the generated frames")
      .option("frames", "20", "target frames to time")
      .option("views", "8", "context views for the registration timing")
      .option("camera", "crop", "also time frames of this camera (linemod | fx,fy,cx,cy,width,height; objects of "
                                "60-200 px anywhere in the frame) against the crops, in the same run")
      .flag("load", "also time the crops beside a CPU-bound competitor (one busy process per core) and report "
                    "each stage loaded against idle, in the same run")
      .option("load-competitor", "fresh",
              "--load's busy processes: fresh (shell loops, sharing no memory with this one) | fork (copies of "
              "this process, as before session 35: its every first write to a page then faults, and the loaded "
              "frames were slower for it)");
  declarePipelineArgs(args);
  if (!args.parse(argv)) return kExitOk;
  const std::string competitor_name = args.str("load-competitor");
  if (competitor_name != "fresh" && competitor_name != "fork")
    throw UsageError("gaml bench: --load-competitor must be fresh or fork, got '" + competitor_name + "'");
  const Competitor competitor = competitor_name == "fork" ? Competitor::kForked : Competitor::kFresh;
  const auto made = Clock::now();
  auto est = makeEstimator(args);
  const double start_up_ms = ms(made);
  const int views = args.integer("views"), frames = args.integer("frames"), seeds = args.integer("seeds");

  const char* policy = std::getenv("OMP_WAIT_POLICY");
  const char* spin = std::getenv("GOMP_SPINCOUNT");
  std::printf("gaml bench: %d threads, OpenMP wait policy %s%s%s, network math %s\n", args.integer("threads"),
              policy ? policy : "unset", spin ? ", GOMP_SPINCOUNT " : "", spin ? spin : "",
              pcl_gaml::learn::networkMathName(pcl_gaml::learn::networkMath()));
  std::printf("start-up: models loaded%s in %.1f ms\n", args.on("no-warm-up") ? "" : " and warmed up", start_up_ms);
  BenchSet crop = timeSet(*est, args.str("out"), {}, views, frames);
  crop.name = "crops";
  print(crop, seeds, views);
  if (args.on("load")) {
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    BenchSet loaded;
    {
      const CpuLoad load(cores, competitor);
      loaded = timeSet(*est, args.str("out"), {}, views, frames);
    }
    printLoaded(crop, loaded, cores, competitor);
  }
  benchSeveralObjects(*est, args.str("out") + "_three", views, frames);
  benchTracking(est, args.str("out") + "_track", views, frames);
  if (args.str("camera") == "crop") return kExitOk;
  pcl_gaml::synth::SceneConfig scene;
  scene.camera = cameraFromSpec(args.str("camera"), "camera");
  scene.min_object_pixels = 60;
  scene.max_object_pixels = 200;
  scene.noise.sensor = true;
  BenchSet cam = timeSet(*est, args.str("out") + "_" + std::to_string(scene.camera.width) + "x" +
                                   std::to_string(scene.camera.height), scene, views, frames);
  cam.name = "camera " + args.str("camera");
  print(cam, seeds, views);
  const double crop_ms = crop.sum.total / std::max(1, crop.timed), cam_ms = cam.sum.total / std::max(1, cam.timed);
  std::printf("end to end, camera frames over crops: %.2f (%.1f ms against %.1f)\n", cam_ms / crop_ms, cam_ms, crop_ms);
  return kExitOk;
}

}  // namespace gaml_cli
