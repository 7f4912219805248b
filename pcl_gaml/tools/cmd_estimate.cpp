// gaml estimate: poses of a registered object in one RGB-D frame or in every image of a split.
#include <cmath>
#include <filesystem>
#include <iostream>

#include "cli.h"
#include "commands.h"
#include "pcl_gaml/eval/bop_results.h"
#include "pcl_gaml/io/dataset.h"
#include "pcl_gaml/io/image.h"
#include "pcl_gaml/pipeline/overlay.h"
#include "pcl_gaml/error.h"
#include "pipeline_args.h"
#include "progress.h"

namespace gaml_cli {

namespace {
pcl_gaml::CameraIntrinsics parseCamera(const Args& args, const cv::Mat& rgb) {
  std::vector<double> k;
  for (const auto& s : args.list("K")) {
    try {
      k.push_back(std::stod(s));
    } catch (const std::exception&) {
      throw UsageError("gaml estimate: --K: '" + s + "' is not a number");
    }
  }
  if (k.size() != 4) throw UsageError("gaml estimate: --K needs fx,fy,cx,cy");
  // Intrinsics of another resolution (a 640x480 calibration on a 320x240 image or the
  // reverse) put the principal point far from the image centre: every point would be wrong.
  // Real cameras have it within a few percent of the centre.
  if (!(k[0] > 0 && k[1] > 0) || std::abs(k[2] - 0.5 * rgb.cols) > 0.2 * rgb.cols ||
      std::abs(k[3] - 0.5 * rgb.rows) > 0.2 * rgb.rows)
    throw pcl_gaml::InvalidInput("--K " + args.str("K") + ": focal lengths must be positive and the principal point "
                                 "within 20% of the centre of the " + std::to_string(rgb.cols) + "x" +
                                 std::to_string(rgb.rows) + " image " + args.str("rgb") +
                                 " (intrinsics of another resolution?)");
  return pcl_gaml::CameraIntrinsics::fromFocal(k[0], k[1], k[2], k[3], rgb.cols, rgb.rows, args.real("depth-scale"));
}

void printPose(const pcl_gaml::GamlPoseResult& r) {
  std::cout << "found, confidence " << r.confidence << "\nR =\n" << r.pose.R << "\nt (m) = " << r.pose.t.transpose()
            << "\n";
}
}  // namespace

int runEstimate(const std::vector<std::string>& argv) {
  Args args("estimate",
            "Estimate the pose of a registered object (see gaml register) in one frame (--rgb --depth --K)\n"
            "or in every image of a dataset split (--data), writing a BOP results CSV.");
  args.required("embedding", "object embedding file")
      .option("rgb", "", "single frame: colour image")
      .option("depth", "", "single frame: 16-bit depth PNG")
      .option("K", "", "single frame: fx,fy,cx,cy")
      .option("depth-scale", "1", "single frame: depth unit in mm")
      .option("roi", "", "single frame: x,y,w,h, the region (pixels) that holds the object, e.g. a detector's box")
      .option("mask", "", "single frame: PNG, non-zero on the object (a given segmentation, e.g. an instance mask)")
      .option("data", "", "batch: BOP dataset root")
      .option("split", "test", "batch: split folder")
      .option("out", "results_bop.csv", "batch: BOP results CSV")
      .option("overlays", "", "folder for overlay PNGs (empty: none)");
  declarePipelineArgs(args);
  if (!args.parse(argv)) return kExitOk;
  auto est = makeEstimator(args);
  const pcl_gaml::learn::ObjectEmbedding embedding = pcl_gaml::learn::ObjectEmbedding::load(args.str("embedding"));
  const int obj = embedding.object_id;
  pcl_gaml::ObjectModel object;
  object.keypoints = embedding.keypoints;

  if (args.str("data").empty()) {
    if (args.str("rgb").empty() || args.str("depth").empty()) throw UsageError("gaml estimate: give --data, or --rgb and --depth");
    est->setObjectEmbedding(embedding);
    pcl_gaml::RgbdFrame frame;
    frame.rgb = pcl_gaml::io::readColor(args.str("rgb"));
    frame.camera = parseCamera(args, frame.rgb);
    frame.depth = pcl_gaml::io::readDepth(args.str("depth"), frame.camera.depth_scale);
    frame.source = args.str("depth");
    if (frame.depth.size() != frame.rgb.size())
      throw pcl_gaml::InvalidInput(args.str("depth") + ": depth is " + std::to_string(frame.depth.cols) + "x" +
                                   std::to_string(frame.depth.rows) + " but " + args.str("rgb") + " is " +
                                   std::to_string(frame.rgb.cols) + "x" + std::to_string(frame.rgb.rows));
    est->setInputFrame(frame);
    if (!args.str("roi").empty()) {
      const std::vector<int> roi = args.integers("roi");
      if (roi.size() != 4 || roi[2] <= 0 || roi[3] <= 0)
        throw UsageError("gaml estimate: --roi must be x,y,w,h with w and h > 0");
      est->setRegionOfInterest(cv::Rect(roi[0], roi[1], roi[2], roi[3]));
    }
    if (!args.str("mask").empty()) {
      const cv::Mat mask = pcl_gaml::io::readMask(args.str("mask"));
      if (mask.size() != frame.rgb.size())
        throw pcl_gaml::InvalidInput(args.str("mask") + ": the mask is " + std::to_string(mask.cols) + "x" +
                                     std::to_string(mask.rows) + " but the frame is " + std::to_string(frame.rgb.cols) +
                                     "x" + std::to_string(frame.rgb.rows));
      est->setSegmentationMask(mask);
    }
    const pcl_gaml::GamlPoseResult r = est->estimate();
    if (!r.found) throw pcl_gaml::NotFound("object " + std::to_string(obj) + " in " + args.str("rgb") + ": " + r.reason);
    printPose(r);
    return kExitOk;
  }
  const auto dataset = pcl_gaml::io::openDataset(args.str("data"), args.str("split"));
  const std::vector<int> ids = dataset->objectIds();  // by value: one copy for begin and end
  const bool have_model = std::count(ids.begin(), ids.end(), obj) > 0;
  if (have_model) object = dataset->loadModel(obj);
  // The object's model enables the dense search (DensePoseSearch) after the keypoint pose.
  est->setObjectEmbedding(embedding, have_model ? &object : nullptr);
  std::vector<pcl_gaml::eval::BopResult> results;
  const auto images = dataset->images();
  ProgressPrinter progress("estimate", "images");
  int found = 0, done = 0;
  for (const auto& key : images) {
    const pcl_gaml::RgbdFrame frame = dataset->loadFrame(key);
    est->setInputFrame(frame);
    const pcl_gaml::GamlPoseResult r = est->estimate();
    if (r.found) {
      ++found;
      results.push_back({key.scene_id, key.im_id, obj, r.confidence, r.pose, r.times.total / 1000.0});
    }
    if (!args.str("overlays").empty() && have_model) {
      const auto path = std::filesystem::path(args.str("overlays")) /
                        ("scene_" + std::to_string(key.scene_id) + "_im_" + std::to_string(key.im_id) + ".png");
      pcl_gaml::io::writeImage(path.string(), pcl_gaml::drawPoseOverlay(frame.rgb, frame.camera, object,
                                                                       r.found ? &r.pose : nullptr,
                                                                       r.found ? &r.voted_keypoints : nullptr, nullptr));
    }
    progress(++done, static_cast<int>(images.size()));
  }
  pcl_gaml::eval::writeBopResults(args.str("out"), results);
  std::cout << "object " << obj << " found in " << found << " of " << images.size() << " images -> " << args.str("out")
            << "\n";
  return kExitOk;
}

}  // namespace gaml_cli
