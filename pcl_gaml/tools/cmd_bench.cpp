// gaml bench: end-to-end speed per target frame by stage, and registration from 8 views, on
// a generated set; with the RGB-D -> cloud conversion of the same frames as the baseline
// measured in the same run (the machine is noisy; ratios travel better than milliseconds).
#include <chrono>
#include <cstdio>
#include <iostream>

#include "cli.h"
#include "commands.h"
#include "pcl_gaml/io/dataset.h"
#include "pcl_gaml/synth/dataset_generator.h"
#include "pipeline_args.h"

namespace gaml_cli {

int runBench(const std::vector<std::string>& argv) {
  Args args("bench", "Prints the speed of the pipeline by stage at the default settings.");
  args.option("out", "out/bench", "scratch folder for the generated frames")
      .option("frames", "20", "target frames to time")
      .option("views", "8", "context views for the registration timing");
  declarePipelineArgs(args);
  if (!args.parse(argv)) return kExitOk;
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); };

  auto est = makeEstimator(args);
  const int views = args.integer("views"), frames = args.integer("frames");
  pcl_gaml::synth::DatasetConfig dc;
  dc.out = args.str("out");
  dc.categories = {"mug", "laptop"};
  dc.objects_per_category = 1;
  dc.images_per_object = views + (frames + 1) / 2;
  dc.split = "test";
  dc.seed = 7;
  pcl_gaml::synth::DatasetGenerator(dc).run();
  const auto data = pcl_gaml::io::openDataset(dc.out, dc.split);

  double register_ms = 0, baseline_ms = 0;
  pcl_gaml::StageTimes sum;
  int timed = 0, found = 0, registrations = 0;
  for (int obj : data->objectIds()) {
    const auto keys = data->imagesOf(obj);
    const auto model = data->loadModel(obj);
    std::vector<pcl_gaml::AnnotatedView> context;
    for (int i = 0; i < views; ++i) context.push_back(data->loadView(keys[i], obj));
    const auto t0 = Clock::now();
    est->setContext(context, model);
    register_ms += ms(t0);
    ++registrations;
    for (size_t i = views; i < keys.size() && timed < frames; ++i, ++timed) {
      const pcl_gaml::RgbdFrame frame = data->loadFrame(keys[i]);
      const auto t1 = Clock::now();
      pcl_gaml::filters::SeedCloud cloud;
      pcl_gaml::filters::RgbdToCloud to_cloud;
      to_cloud.setInputFrame(frame);
      to_cloud.compute(cloud);
      baseline_ms += ms(t1);
      const auto t2 = Clock::now();
      est->setInputFrame(frame);
      const double convert = ms(t2);
      pcl_gaml::GamlPoseResult r = est->estimate();
      r.times.cloud_and_seeds += convert;
      r.times.total += convert;
      found += r.found;
      sum.cloud_and_seeds += r.times.cloud_and_seeds;
      sum.network += r.times.network;
      sum.voting_and_pose += r.times.voting_and_pose;
      sum.total += r.times.total;
    }
  }
  const double n = std::max(1, timed), base = baseline_ms / n;
  std::printf("gaml bench: %d target frames (240x240, %d seeds), %d found; %d threads\n", timed,
              args.integer("seeds"), found, args.integer("threads"));
  std::printf("%-34s %10s %10s\n", "stage", "ms/frame", "x baseline");
  auto row = [&](const char* name, double v) { std::printf("%-34s %10.1f %10.1f\n", name, v, v / base); };
  row("baseline: RGB-D -> cloud + normals", base);
  row("cloud + normals + seeds + kNN", sum.cloud_and_seeds / n);
  row("network (backbone + seg + decoder)", sum.network / n);
  row("voting + SVD + Ceres + search", sum.voting_and_pose / n);
  row("end to end", sum.total / n);
  std::printf("%-34s %10.1f ms per object (%d views)\n", "registration", register_ms / std::max(1, registrations), views);
  return kExitOk;
}

}  // namespace gaml_cli
