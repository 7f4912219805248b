// gaml synth: generate an MCMS-style synthetic BOP dataset, or a contact sheet of it.
#include <algorithm>
#include <cmath>
#include <iostream>

#include "cli.h"
#include "commands.h"
#include "progress.h"
#include "pcl_gaml/parallel/archive.h"
#include "pcl_gaml/parallel/job_progress.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/image.h"
#include "pcl_gaml/synth/contact_sheet.h"
#include "pcl_gaml/synth/dataset_generator.h"

namespace gaml_cli {
namespace {

using namespace pcl_gaml::synth;

/// Expands the "train" / "novel" / "all" keywords of --categories.
std::vector<std::string> resolveCategories(const std::vector<std::string>& given, const std::string& preset) {
  std::vector<std::string> out;
  for (const auto& c : given) {
    std::vector<std::string> add = {c};
    if (c == "train" || c == "novel") add = categorySplit(preset, c == "novel");
    if (c == "all") {
      add.clear();
      for (const auto& info : proceduralCategories()) add.push_back(info.name);
    }
    for (const auto& a : add) {
      if (!isProceduralCategory(a)) throw UsageError("gaml synth: --categories: unknown category '" + a + "'");
      if (std::find(out.begin(), out.end(), a) == out.end()) out.push_back(a);
    }
  }
  return out;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

int runSynth(const std::vector<std::string>& argv) {
  Args args("synth",
            "Generate an MCMS-style synthetic BOP dataset: one scene per object, procedural categories\n"
            "(or your own meshes), rendered on the CPU. Re-running skips complete scenes.");
  args.option("preset", "pbr", "toy | pbr | occlusion")
      .option("categories", "train", "comma list of categories; keywords: train, novel (the preset's paper split), all")
      .option("objects-per-category", "30", "objects generated per category")
      .option("images-per-object", "50", "images per object (= per scene)")
      .option("split", "train", "BOP split folder (train | test); test objects differ from train objects")
      .option("seed", "0", "dataset seed; same seed -> identical files")
      .option("threads", "0", "worker threads (0 = all cores)")
      .option("mesh-dir", "", "folder of your meshes (any format Assimp reads: .obj+.mtl, .ply, .stl, .off, .dae, "
                              ".glb, ...): a flat folder is one more category named after it; a folder with "
                              "sub-folders gives one category per sub-folder (its meshes found recursively). "
                              "Meshes only: --categories ''")
      .option("mesh-unit", "m", "unit of the --mesh-dir meshes: m | mm")
      .option("mesh-textures", "mapped", "how the --mesh-dir meshes' textures colour them: mapped (by their texture coordinates) | mean (each texture's mean colour, as before session 28)")
      .flag("mesh-grey-models", "the --mesh-dir objects' models (models/*.ply) in plain grey, as every such dataset had them before session 28 (a bug): only to reproduce those datasets")
      .option("near-distractors", "0", "pbr/occlusion: distractors (of 4) standing right beside the object, "
                                       "scaled to its size (training data for segmentation among look-alikes)")
      .option("camera", "crop", "crop (240x240, fx = fy = 375: the training crops) | linemod (640x480, LineMOD's "
                                "Kinect) | fx,fy,cx,cy,width,height")
      .option("object-size", "", "MIN,MAX: the object's diameter in the image, pixels (f x diameter / z); the "
                                 "object lands anywhere in the frame (default: 60,200 for a camera other than "
                                 "crop; none for crop: 1.5-2.8 diameters away, centred)")
      .option("distractors", "4", "pbr/occlusion: other objects in the room")
      .option("copies", "1", "pbr/occlusion: copies of the object per image, N or MIN,MAX (instance data: each copy "
                             "stands beside another and has its own ground truth; use a camera frame, e.g. --camera "
                             "linemod, so that they fit)")
      .option("sequence", "0", "tracking data: this many more images per scene after --images-per-object, a camera "
                               "moving smoothly around the object in one room (see gaml track)")
      .option("sequence-degrees", "90", "azimuth the --sequence camera sweeps from its first frame to its last")
      .option("depth-model", "auto", "simple (noise ~ z^2, edge holes) | sensor (also holes on dark and shiny "
                                     "parts, disparity quantisation) | auto (simple for crop, sensor otherwise)")
      .flag("no-noise", "disable the depth sensor noise")
      .flag("preview", "also write a contact sheet (one image per category) to OUT/preview.png; "
                       "with an --out ending in .png write only that sheet")
      .required("out", "output dataset folder (or .png file with --preview)");
  if (!args.parse(argv)) return kExitOk;
  DatasetConfig config;
  config.out = args.str("out");
  const std::string preset = args.str("preset");
  if (preset != "toy" && preset != "pbr" && preset != "occlusion")
    throw UsageError("gaml synth: --preset must be toy, pbr or occlusion, got '" + preset + "'");
  config.scene.preset = parsePreset(preset);
  config.scene.noise.enabled = !args.on("no-noise");
  config.scene.camera = cameraFromSpec(args.str("camera"), "camera");
  const bool crop = args.str("camera") == "crop";
  std::vector<double> size = args.reals("object-size");
  if (size.empty() && !crop) size = {60, 200};
  if (!size.empty()) {
    if (size.size() != 2) throw UsageError("gaml synth: --object-size must be MIN,MAX pixels");
    config.scene.min_object_pixels = static_cast<float>(size[0]);
    config.scene.max_object_pixels = static_cast<float>(size[1]);
    if (!(config.scene.min_object_pixels >= 8 && config.scene.min_object_pixels <= config.scene.max_object_pixels))
      throw UsageError("gaml synth: --object-size must be MIN,MAX pixels with 8 <= MIN <= MAX");
  }
  const std::string depth_model = args.str("depth-model");
  if (depth_model != "auto" && depth_model != "simple" && depth_model != "sensor")
    throw UsageError("gaml synth: --depth-model must be simple, sensor or auto, got '" + depth_model + "'");
  config.scene.noise.sensor = depth_model == "sensor" || (depth_model == "auto" && !crop);
  // Camera frames reach farther than crops: depth in mm, as LineMOD's (crops keep 0.1 mm).
  if (!crop) config.depth_scale_mm = 1.0;
  config.scene.distractors = args.integer("distractors");
  if (config.scene.distractors < 0) throw UsageError("gaml synth: --distractors must be >= 0");
  const std::vector<int> copies = args.integers("copies");
  if (copies.empty() || copies.size() > 2 || copies[0] < 1 || copies.back() < copies[0] || copies.back() > 8)
    throw UsageError("gaml synth: --copies must be N or MIN,MAX with 1 <= MIN <= MAX <= 8");
  config.scene.min_copies = copies[0];
  config.scene.max_copies = copies.back();
  if (config.scene.max_copies > 1 && config.scene.preset == Preset::Toy)
    throw UsageError("gaml synth: --copies needs --preset pbr or occlusion");
  config.scene.near_distractors = args.integer("near-distractors");
  if (config.scene.near_distractors < 0 || config.scene.near_distractors > config.scene.distractors)
    throw UsageError("gaml synth: --near-distractors must be in [0, " + std::to_string(config.scene.distractors) + "]");
  config.categories = resolveCategories(args.list("categories"), args.str("preset"));
  config.objects_per_category = args.integer("objects-per-category");
  config.images_per_object = args.integer("images-per-object");
  config.sequence_frames = args.integer("sequence");
  config.sequence_degrees = args.real("sequence-degrees");
  if (config.sequence_frames < 0 || config.sequence_frames > 100000 || !std::isfinite(config.sequence_degrees))
    throw UsageError("gaml synth: --sequence must be in [0, 100000] and --sequence-degrees a number");
  config.split = args.str("split");
  config.seed = static_cast<std::uint64_t>(args.integer("seed"));
  config.threads = args.integer("threads");
  config.mesh_dir = args.str("mesh-dir");
  const std::string unit = args.str("mesh-unit");
  if (unit != "m" && unit != "mm") throw UsageError("gaml synth: --mesh-unit must be m or mm, got '" + unit + "'");
  config.mesh_scale = unit == "mm" ? 0.001f : 1.f;
  const std::string textures = args.str("mesh-textures");
  try {
    config.mesh_options.textures = pcl_gaml::synth::meshTexturesFromName(textures);
  } catch (const pcl_gaml::InvalidInput&) {
    throw UsageError("gaml synth: --mesh-textures must be mapped or mean, got '" + textures + "'");
  }
  config.mesh_options.grey_models = args.on("mesh-grey-models");
  if (config.objects_per_category < 1 || config.images_per_object < 1)
    throw UsageError("gaml synth: --objects-per-category and --images-per-object must be >= 1");

  const bool sheet_only = args.on("preview") && endsWith(config.out, ".png");
  const pcl_gaml::parallel::Communicator& world = pcl_gaml::parallel::Communicator::world();
  if (!sheet_only) {
    // Under mpirun each rank makes its share of the scenes; rank 0 shows the job's progress
    // and sums the reports.
    config.part = world.rank();
    config.parts = world.size();
    config.threads = threadsPerProcess(config.threads);
    DatasetGenerator generator(config);
    ProgressPrinter progress("synth", "scenes");
    const std::vector<SynthObject> objects = generator.buildObjects();
    pcl_gaml::parallel::JobProgress job(world, static_cast<int>(objects.size()),
                                        [&](int done, int total) { progress(done, total); });
    generator.setProgressCallback([&](int, int) { job.add(); });
    DatasetReport r = generator.run(objects);
    job.finish();
    pcl_gaml::parallel::ByteWriter mine;
    mine(r.scenes_written, r.scenes_skipped, r.images, r.unrenderable);
    const std::vector<std::string> parts = world.gather(mine.bytes());
    if (!world.root()) return kExitOk;
    r = DatasetReport{};
    for (const std::string& part : parts) {
      pcl_gaml::parallel::ByteReader in(part, "synth report");
      DatasetReport p;
      in(p.scenes_written, p.scenes_skipped, p.images, p.unrenderable);
      r.scenes_written += p.scenes_written;
      r.scenes_skipped += p.scenes_skipped;
      r.images += p.images;
      r.unrenderable.insert(r.unrenderable.end(), p.unrenderable.begin(), p.unrenderable.end());
    }
    std::sort(r.unrenderable.begin(), r.unrenderable.end());
    r.objects = static_cast<int>(objects.size());
    std::cout << "synth: " << r.objects << " objects, " << r.scenes_written << " scenes written ("
              << r.images << " images), " << r.scenes_skipped << " already complete -> " << config.out << "\n";
    // An object no valid view can be made of (a flat two-triangle mesh, say) is left out,
    // named here, rather than failing the whole dataset.
    for (const std::string& u : r.unrenderable) std::cerr << "synth: warning: left out " << u << "\n";
    if (!r.unrenderable.empty())
      std::cout << "synth: " << r.unrenderable.size() << " object(s) left out: no valid view (listed on stderr)\n";
  }
  if (!world.root()) return kExitOk;  // the contact sheet: rank 0's
  if (args.on("preview")) {
    DatasetConfig one = config;
    one.objects_per_category = 1;
    const std::vector<SynthObject> objects = DatasetGenerator(one).buildObjects();
    const std::string path = sheet_only ? config.out : config.out + "/preview.png";
    pcl_gaml::io::writeImage(path, renderContactSheet(objects, 160, 7));
    std::cout << "synth: contact sheet of " << objects.size() << " categories -> " << path << "\n";
  }
  return kExitOk;
}

}  // namespace gaml_cli
