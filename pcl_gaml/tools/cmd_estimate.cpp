// gaml estimate: poses of a registered object in one RGB-D frame or in every image of a split.
#include <cmath>
#include <filesystem>
#include <map>
#include <iostream>

#include "cli.h"
#include "commands.h"
#include "pcl_gaml/eval/bop_results.h"
#include "pcl_gaml/io/dataset.h"
#include "pcl_gaml/io/image.h"
#include "pcl_gaml/pipeline/multi_object_estimation.h"
#include "pcl_gaml/pipeline/overlay.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/parallel/archive.h"
#include "pcl_gaml/parallel/job_progress.h"
#include "pcl_gaml/parallel/partition.h"
#include "pipeline_args.h"
#include "progress.h"

namespace gaml_cli {

namespace {
void printPose(const pcl_gaml::GamlPoseResult& r) {
  std::cout << "found, confidence " << r.confidence
            << (r.dense_stage ? "" : " (keypoint pose only: not checked against the object's surface)") << "\nR =\n"
            << r.pose.R << "\nt (m) = " << r.pose.t.transpose() << "\n";
}

// A results row, both directions of a parallel archive.
template <class A>
void bopFields(A& a, pcl_gaml::eval::BopResult& b) {
  a(b.scene_id, b.im_id, b.obj_id, b.score, b.object_to_camera.R, b.object_to_camera.t, b.time);
}

void warnWithoutModelPoints(const pcl_gaml::learn::ObjectEmbedding& e, const std::string& path) {
  if (e.model_points.empty())
    std::cerr << "estimate: " << path << " carries no model points (written before session 7) and no mesh is at hand: "
              << "the dense stage is off and poses are coarse; register the object again\n";
}
}  // namespace

int runEstimate(const std::vector<std::string>& argv) {
  Args args("estimate",
            "Estimate the poses of registered objects (see gaml register) in one frame (--rgb --depth --K)\n"
            "or in every image of a dataset split (--data), writing a BOP results CSV. Several objects\n"
            "(--embedding a.emb,b.emb) share the frame's cloud, seeds and backbone.");
  args.required("embedding", "object embedding file, or a comma list of them (several objects per frame)")
      .option("rgb", "", "single frame: colour image")
      .option("depth", "", "single frame: 16-bit depth PNG")
      .option("K", "", "single frame: fx,fy,cx,cy")
      .option("depth-scale", "1", "single frame: depth unit in mm")
      .option("roi", "", "single frame: x,y,w,h, the region (pixels) that holds the object, e.g. a detector's box")
      .option("mask", "", "single frame: PNG, non-zero on the object (a given segmentation, e.g. an instance mask)")
      .option("data", "", "batch: BOP dataset root")
      .option("split", "test", "batch: split folder")
      .option("out", "results_bop.csv", "batch: BOP results CSV")
      .option("overlays", "", "folder for overlay PNGs (empty: none)")
      .option("instances", "1", "up to this many instances of each object per frame (copies of one object)");
  declarePipelineArgs(args);
  if (!args.parse(argv)) return kExitOk;
  auto est = makeEstimator(args, /*frames_follow=*/!args.str("data").empty());
  const std::vector<std::string> paths = args.list("embedding");
  if (paths.empty()) throw UsageError("gaml estimate: --embedding names no file");
  std::vector<pcl_gaml::learn::ObjectEmbedding> embeddings;
  for (const auto& p : paths) {
    embeddings.push_back(pcl_gaml::learn::ObjectEmbedding::load(p));
    const pcl_gaml::learn::ObjectEmbedding& e = embeddings.back();
    // Checked here, where the files are known, so that the message names them.
    if (e.model_id != est->model()->modelId())
      throw pcl_gaml::FormatError(p, "model_id", "made by model " + e.model_id + ", but the model in use is " +
                                                     est->model()->modelId() + "; register the object again with it");
    // A results CSV names an object by its id alone: two embeddings of one id could not be
    // told apart there. (One frame's printout names each file, so there both may be compared.)
    for (size_t i = 0; i + 1 < embeddings.size() && !args.str("data").empty(); ++i)
      if (embeddings[i].object_id == e.object_id)
        throw pcl_gaml::FormatError(p, "object_id", "object " + std::to_string(e.object_id) + " again (also in " +
                                                        paths[i] + "): the results CSV could not tell them apart");
  }
  if ((!args.str("roi").empty() || !args.str("mask").empty()) && embeddings.size() > 1)
    throw UsageError("gaml estimate: --roi and --mask hold one object: give one --embedding with them");
  pcl_gaml::MultiObjectPoseEstimation multi(est->model(), est->config());
  multi.setCameraFrameModel(est->cameraFrameModel());
  const int instances = args.integer("instances");
  if (instances < 1) throw UsageError("gaml estimate: --instances must be at least 1");

  if (args.str("data").empty()) {
    // One frame is one process's work: under mpirun rank 0 does it, the others end here.
    if (!pcl_gaml::parallel::Communicator::world().root()) return kExitOk;
    if (args.str("rgb").empty() || args.str("depth").empty()) throw UsageError("gaml estimate: give --data, or --rgb and --depth");
    for (size_t i = 0; i < embeddings.size(); ++i) {
      multi.addObject(embeddings[i]);
      warnWithoutModelPoints(embeddings[i], paths[i]);
    }
    const pcl_gaml::RgbdFrame frame =
        loadFramePair("estimate", args.str("rgb"), args.str("depth"), args.str("K"), args.real("depth-scale"));
    if (!args.str("roi").empty()) {
      const std::vector<int> roi = args.integers("roi");
      if (roi.size() != 4 || roi[2] <= 0 || roi[3] <= 0)
        throw UsageError("gaml estimate: --roi must be x,y,w,h with w and h > 0");
      multi.object(0).setRegionOfInterest(cv::Rect(roi[0], roi[1], roi[2], roi[3]));
    }
    if (!args.str("mask").empty()) {
      const cv::Mat mask = pcl_gaml::io::readMask(args.str("mask"));
      if (mask.size() != frame.rgb.size())
        throw pcl_gaml::InvalidInput(args.str("mask") + ": the mask is " + std::to_string(mask.cols) + "x" +
                                     std::to_string(mask.rows) + " but the frame is " + std::to_string(frame.rgb.cols) +
                                     "x" + std::to_string(frame.rgb.rows));
      multi.object(0).setSegmentationMask(mask);
    }
    multi.setInputFrame(frame);
    const std::vector<std::vector<pcl_gaml::GamlPoseResult>> results = multi.estimateInstances(instances);
    if (results.size() == 1 && results[0].size() == 1) {  // one object, one instance: the pose, or exit 3
      const pcl_gaml::GamlPoseResult& r = results[0][0];
      if (!r.found)
        throw pcl_gaml::NotFound("object " + std::to_string(embeddings[0].object_id) + " in " + args.str("rgb") + ": " +
                                 r.reason);
      printPose(r);
      return kExitOk;
    }
    int found = 0;
    for (size_t i = 0; i < results.size(); ++i)
      for (size_t k = 0; k < results[i].size(); ++k) {
        std::cout << "object " << embeddings[i].object_id << " (" << paths[i] << ")";
        if (results[i].size() > 1) std::cout << " instance " << k + 1;
        std::cout << ": ";
        if (results[i][k].found) {
          ++found;
          printPose(results[i][k]);
        } else {
          std::cout << "not found: " << results[i][k].reason << "\n";
        }
      }
    if (found == 0) throw pcl_gaml::NotFound("none of the " + std::to_string(results.size()) + " objects in " + args.str("rgb"));
    return kExitOk;
  }
  const auto dataset = pcl_gaml::io::openDataset(args.str("data"), args.str("split"));
  const std::vector<int> ids = dataset->objectIds();  // by value: one copy for begin and end
  // The dataset's model of an object (when it has it) gives the overlays and the dense stage.
  std::vector<pcl_gaml::ObjectModel> models(embeddings.size());
  std::vector<bool> have_model(embeddings.size(), false);
  for (size_t i = 0; i < embeddings.size(); ++i) {
    const int obj = embeddings[i].object_id;
    have_model[i] = std::count(ids.begin(), ids.end(), obj) > 0;
    if (have_model[i]) models[i] = dataset->loadModel(obj);
    multi.addObject(embeddings[i], have_model[i] ? &models[i] : nullptr);
    if (!have_model[i]) warnWithoutModelPoints(embeddings[i], paths[i]);
  }
  // Under mpirun the images are split over the ranks (each image one unit of cost); rank 0
  // gathers the rows and writes them in image order, as one process would.
  const pcl_gaml::parallel::Communicator& world = pcl_gaml::parallel::Communicator::world();
  const auto images = dataset->images();
  const std::vector<int> owner = pcl_gaml::parallel::partitionByCost(std::vector<double>(images.size(), 1.0), world.size());
  ProgressPrinter progress("estimate", "images");
  pcl_gaml::parallel::JobProgress job(world, static_cast<int>(images.size()),
                                      [&](int done, int total) { progress(done, total); });
  pcl_gaml::parallel::ByteWriter mine;  // per image of ours: its index, rows, and found flags
  for (int index : pcl_gaml::parallel::itemsOf(owner, world.rank())) {
    const pcl_gaml::io::ImageKey& key = images[static_cast<size_t>(index)];
    const pcl_gaml::RgbdFrame frame = dataset->loadFrame(key);
    multi.setInputFrame(frame);
    const std::vector<std::vector<pcl_gaml::GamlPoseResult>> rs = multi.estimateInstances(instances);
    cv::Mat overlay = frame.rgb;
    std::vector<pcl_gaml::eval::BopResult> rows;
    std::vector<std::uint8_t> found_here;
    for (size_t i = 0; i < rs.size(); ++i) {
      found_here.push_back(rs[i][0].found);
      for (const pcl_gaml::GamlPoseResult& r : rs[i]) {
        if (r.found) rows.push_back({key.scene_id, key.im_id, embeddings[i].object_id, r.confidence, r.pose, r.times.total / 1000.0});
        if (!args.str("overlays").empty() && have_model[i])
          overlay = pcl_gaml::drawPoseOverlay(overlay, frame.camera, models[i], r.found ? &r.pose : nullptr,
                                              r.found ? &r.voted_keypoints : nullptr, nullptr);
      }
    }
    if (!args.str("overlays").empty()) {
      const auto path = std::filesystem::path(args.str("overlays")) /
                        ("scene_" + std::to_string(key.scene_id) + "_im_" + std::to_string(key.im_id) + ".png");
      pcl_gaml::io::writeImage(path.string(), overlay);
    }
    mine(index, static_cast<std::uint64_t>(rows.size()));
    for (pcl_gaml::eval::BopResult& b : rows) bopFields(mine, b);
    mine(found_here);
    job.add();
  }
  job.finish();
  const std::vector<std::string> parts = world.gather(mine.bytes());
  if (!world.root()) return kExitOk;
  std::map<int, std::vector<pcl_gaml::eval::BopResult>> by_image;
  std::vector<int> found(embeddings.size(), 0);
  for (const std::string& part : parts) {
    pcl_gaml::parallel::ByteReader in(part, "estimate results");
    while (!in.atEnd()) {
      int index = 0;
      std::uint64_t n = 0;
      in(index, n);
      std::vector<pcl_gaml::eval::BopResult>& rows = by_image[index];
      rows.resize(static_cast<size_t>(std::min<std::uint64_t>(n, part.size())));
      for (pcl_gaml::eval::BopResult& b : rows) bopFields(in, b);
      std::vector<std::uint8_t> found_here;
      in(found_here);
      for (size_t i = 0; i < found.size() && i < found_here.size(); ++i) found[i] += found_here[i];
    }
  }
  std::vector<pcl_gaml::eval::BopResult> results;
  for (const auto& [index, rows] : by_image) results.insert(results.end(), rows.begin(), rows.end());
  pcl_gaml::eval::writeBopResults(args.str("out"), results);
  for (size_t i = 0; i < embeddings.size(); ++i)
    std::cout << "object " << embeddings[i].object_id << " found in " << found[i] << " of " << images.size()
              << " images" << (i + 1 == embeddings.size() ? " -> " + args.str("out") : "") << "\n";
  return kExitOk;
}

}  // namespace gaml_cli
