// gaml crops: training-scale crops cut from camera frames, the way the pipeline zooms a found
// region (frame_zoom.h), so that a model can be trained on what it sees in a VGA frame: an
// object of 60-200 px resampled to 240 x 240, its blur and its sensor depth.
#include <filesystem>
#include <iostream>

#include "cli.h"
#include "commands.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/atomic_file.h"
#include "pcl_gaml/io/bop.h"
#include "pcl_gaml/io/dataset.h"
#include "pcl_gaml/object_model.h"
#include "pcl_gaml/pipeline/frame_zoom.h"
#include "pcl_gaml/pipeline/object_regions.h"
#include "pcl_gaml/synth/rng.h"
#include "progress.h"

namespace gaml_cli {

namespace {
namespace fs = std::filesystem;

/// models/ and categories.json, file by file (each written atomically).
void copyModels(const fs::path& from, const fs::path& to) {
  for (const auto& entry : fs::directory_iterator(from / "models"))
    if (entry.is_regular_file())
      pcl_gaml::io::writeFileAtomically((to / "models" / entry.path().filename()).string(),
                                        pcl_gaml::io::readFile(entry.path().string()));
  if (fs::is_regular_file(from / "categories.json"))
    pcl_gaml::io::writeFileAtomically((to / "categories.json").string(),
                                      pcl_gaml::io::readFile((from / "categories.json").string()));
}
}  // namespace

int runCrops(const std::vector<std::string>& argv) {
  Args args("crops",
            "Cuts a training-scale crop out of every annotated view of a BOP dataset, as the pipeline\n"
            "zooms a region it found in a camera frame: a square window of side projected diameter /\n"
            "fill around the object's centre, resampled to SIZE x SIZE (colour bilinear, depth bilinear\n"
            "only where it is smooth), the camera's intrinsics scaled with it. The window's centre and\n"
            "side are jittered like a coarse pass's region. Writes a BOP dataset (the same models; each\n"
            "crop keeps its view's pose and visible fraction, and its images are numbered from 0 in\n"
            "each scene); its scenes can join a crop dataset's for training (--scene-offset).");
  args.required("data", "BOP dataset root of camera frames (e.g. gaml synth --camera linemod)")
      .option("split", "train", "split folder to read")
      .required("out", "output dataset root")
      .option("out-split", "", "split folder to write (empty: --split)")
      .option("scene-offset", "0", "added to each scene id")
      .option("centre-jitter", "0.1", "standard deviation of the window centre's shift, x the projected diameter")
      .option("scale-jitter", "0.1", "standard deviation of the log of the window side's factor")
      .option("size", "240", "side of the crops, pixels (the training scale)")
      .option("fill", "0.76", "the object's projected diameter over the side (ViewScaleConfig::fill)")
      .option("seed", "0", "seed of the jitter (same seed, same files)");
  if (!args.parse(argv)) return kExitOk;
  const std::string split = args.str("split");
  const std::string out_split = args.str("out-split").empty() ? split : args.str("out-split");
  const int offset = args.integer("scene-offset");
  const double centre_jitter = args.real("centre-jitter"), scale_jitter = args.real("scale-jitter");
  const int size = args.integer("size");
  const double fill = args.real("fill");
  const auto seed = static_cast<std::uint64_t>(args.integer("seed"));
  if (offset < 0) throw UsageError("--scene-offset must be >= 0");
  if (!(centre_jitter >= 0) || !(scale_jitter >= 0)) throw UsageError("--centre-jitter and --scale-jitter must be >= 0");
  if (size < 8) throw UsageError("--size must be at least 8");
  if (!(fill > 0 && fill <= 2)) throw UsageError("--fill must be in (0, 2]");
  const pcl_gaml::io::PoseDataset::Ptr data = pcl_gaml::io::openDataset(args.str("data"), split);
  const fs::path out(args.str("out"));
  fs::create_directories(out / "models");
  copyModels(args.str("data"), out);
  const pcl_gaml::io::BopWriter writer(out.string());
  pcl_gaml::ViewScaleConfig scale;
  scale.size = size;
  scale.fill = fill;

  std::map<int, std::vector<pcl_gaml::io::ImageKey>> scenes;
  for (const auto& key : data->images()) scenes[key.scene_id].push_back(key);
  std::map<int, pcl_gaml::ObjectModel> models;
  ProgressPrinter progress("crops", "scenes");
  int done = 0, written = 0, skipped = 0, crops = 0;
  for (const auto& [scene_id, keys] : scenes) {
    const int out_id = scene_id + offset;
    if (writer.sceneComplete(out_split, out_id)) {
      ++skipped;
      progress(++done, static_cast<int>(scenes.size()));
      continue;
    }
    pcl_gaml::synth::Rng rng(pcl_gaml::synth::hashSeed({seed, static_cast<std::uint64_t>(scene_id)}));
    std::vector<pcl_gaml::io::BopImageRecord> records;
    for (const auto& key : keys) {
      for (const auto& gt : data->groundTruth(key)) {
        if (!models.count(gt.obj_id)) models.emplace(gt.obj_id, data->loadModel(gt.obj_id));
        const pcl_gaml::ObjectModel& model = models.at(gt.obj_id);
        const pcl_gaml::AnnotatedView view = data->loadView(key, gt.obj_id);
        // Drawn for every view, so each view's jitter depends on its scene's seed and order only.
        const double ju = rng.normal(), jv = rng.normal(), js = rng.normal();
        const Eigen::Vector3d centre =
            view.object_to_camera * model.keypoints[pcl_gaml::kCenterKeypoint].cast<double>();
        if (!(centre.z() > 0)) continue;  // behind the camera: nothing to crop
        const pcl_gaml::ObjectRegion region = pcl_gaml::regionOfCentre(centre, view.frame.camera, model.diameter);
        const double du = ju * centre_jitter * region.projected_diameter;
        const double dv = jv * centre_jitter * region.projected_diameter;
        const double side = pcl_gaml::zoomWindow(region, scale) * std::exp(js * scale_jitter);
        const pcl_gaml::AnnotatedView crop = pcl_gaml::zoomView(view, region.u + du, region.v + dv, side, size);
        pcl_gaml::io::BopImageRecord r;
        r.im_id = static_cast<int>(records.size());
        r.frame = crop.frame;
        pcl_gaml::io::GtInstance g = gt;
        g.gt_index = 0;
        r.gt = {g};
        r.visible_masks = {crop.visible_mask};
        records.push_back(std::move(r));
      }
    }
    crops += static_cast<int>(records.size());
    writer.writeScene(out_split, out_id, records);
    ++written;
    progress(++done, static_cast<int>(scenes.size()));
  }
  std::cout << "crops: " << crops << " crops in " << written << " scenes written, " << skipped
            << " already complete -> " << (out / out_split).string() << "\n";
  return kExitOk;
}

}  // namespace gaml_cli
