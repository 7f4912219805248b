// gaml track: an object followed through a BOP scene in image order (PoseTracker): a full
// estimate on the first frame and whenever the object is lost, a local search from the last
// pose otherwise (a BOP scene in image order, or a folder of frames with --frames). With the
// dataset's ground truth it reports ADD-0.1d; --compare estimates every frame on its own too.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <cmath>
#include <limits>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "cli.h"
#include "commands.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/eval/metrics.h"
#include "pcl_gaml/io/atomic_file.h"
#include "pcl_gaml/io/dataset.h"
#include "pcl_gaml/pipeline/dataset_evaluation.h"
#include "pcl_gaml/pipeline/pose_tracker.h"
#include "plot.h"
#include "pipeline_args.h"
#include "progress.h"

namespace gaml_cli {

namespace {
namespace fs = std::filesystem;

/// One object's sequence: from a dataset (the images of one scene that show the object,
/// context views left out, in image order), or a folder of frames (DIR/rgb, DIR/depth).
struct Sequence {
  int obj_id = 0;
  std::vector<pcl_gaml::io::ImageKey> context, frames;
  std::vector<std::pair<std::string, std::string>> files;  ///< folder mode: (rgb, depth) per frame
  size_t size() const { return files.empty() ? frames.size() : files.size(); }
};

Sequence sequenceOf(const pcl_gaml::io::PoseDataset& data, int obj, int context_views, int scene, int from) {
  Sequence s;
  s.obj_id = obj;
  const std::vector<pcl_gaml::io::ImageKey> all = data.imagesOf(obj);
  if (all.empty()) throw pcl_gaml::NotFound("object " + std::to_string(obj) + " has no image in the dataset");
  for (int i = 0; i < context_views && i < static_cast<int>(all.size()); ++i) s.context.push_back(all[i]);
  if (scene < 0) scene = all[std::min(all.size() - 1, s.context.size())].scene_id;
  for (const auto& key : all)
    if (key.scene_id == scene && key.im_id >= from &&
        std::find(s.context.begin(), s.context.end(), key) == s.context.end())
      s.frames.push_back(key);
  std::sort(s.frames.begin(), s.frames.end(),
            [](const pcl_gaml::io::ImageKey& a, const pcl_gaml::io::ImageKey& b) { return a.im_id < b.im_id; });
  if (s.frames.empty())
    throw pcl_gaml::NotFound("object " + std::to_string(obj) + ": no frame to track in scene " + std::to_string(scene) +
                             " from image " + std::to_string(from));
  return s;
}

/// DIR/rgb/NAME.{png,jpg,jpeg} paired with DIR/depth/NAME.png, in name order.
Sequence sequenceOfFolder(const std::string& dir, int obj) {
  Sequence s;
  s.obj_id = obj;
  const fs::path rgb = fs::path(dir) / "rgb", depth = fs::path(dir) / "depth";
  for (const fs::path& p : {rgb, depth})
    if (!fs::is_directory(p)) throw pcl_gaml::InvalidInput(p.string() + ": not a folder (--frames needs rgb/ and depth/)");
  std::vector<fs::path> images;
  for (const auto& e : fs::directory_iterator(rgb)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (e.is_regular_file() && (ext == ".png" || ext == ".jpg" || ext == ".jpeg")) images.push_back(e.path());
  }
  std::sort(images.begin(), images.end());
  for (const fs::path& image : images) {
    const fs::path d = depth / (image.stem().string() + ".png");
    if (!fs::exists(d)) throw pcl_gaml::InvalidInput(d.string() + ": missing (the depth of " + image.string() + ")");
    s.files.emplace_back(image.string(), d.string());
  }
  if (s.files.empty()) throw pcl_gaml::InvalidInput(rgb.string() + ": no .png or .jpg image");
  return s;
}

struct Totals {
  int frames = 0, tracked = 0, found = 0, correct = 0, estimates = 0;
  double ms = 0, tracked_ms = 0;
  int compare_found = 0, compare_correct = 0;
  double compare_ms = 0;
};

std::string poseFields(const pcl_gaml::Pose& p) {
  std::ostringstream os;
  os.precision(9);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) os << p.R(r, c) << ",";
  os << p.t.x() << "," << p.t.y() << "," << p.t.z();
  return os.str();
}
}  // namespace

int runTrack(const std::vector<std::string>& argv) {
  Args args("track",
            "Follow an object through a sequence of frames (a BOP scene in image order, or a folder of frames):\n"
            "a full estimate on the first frame and whenever the object is lost, a local search from the last pose\n"
            "otherwise. Writes one CSV row per frame; with the dataset's ground truth, prints ADD-0.1d.");
  args.option("data", "", "BOP dataset root holding the sequence (and the context views, without --embedding)")
      .option("split", "test", "split folder")
      .option("object", "", "object id, or all: every object of the dataset, each in its own scene (required with --data)")
      .option("embedding", "", "the object's embedding (gaml register); default: register it from its first "
                               "--context-views images of --data")
      .option("context-views", "8", "annotated views that register the object (left out of the sequence)")
      .option("scene", "", "scene id of the sequence (default: the scene of the object's first image after its "
                           "context views)")
      .option("from", "0", "first image id of the sequence")
      .option("frames", "", "instead of --data: a folder of frames, DIR/rgb/NAME.png|jpg and DIR/depth/NAME.png "
                            "(16-bit), tracked in name order (needs --embedding and --K)")
      .option("K", "", "with --frames: fx,fy,cx,cy")
      .option("depth-scale", "1", "with --frames: depth unit in mm")
      .option("lost-below", "0.3", "a tracked pose scoring below this counts as lost: the frame gets a full estimate")
      .option("lost-drop", "0.15", "... and so does one scoring this much below the local score of the last full "
                                   "estimate on its frame")
      .flag("compare", "also estimate every frame on its own, and print its accuracy and time beside the tracker's")
      .option("out", "track.csv", "per-frame CSV")
      .option("plot", "", "PNG: the share of sequences right (ADD < 0.1 d) at each frame of the sequence, tracker "
                          "against per-frame estimates with --compare (default: --out with .png)");
  declarePipelineArgs(args);
  if (!args.parse(argv)) return kExitOk;
  const bool folder = !args.str("frames").empty();
  if (folder == !args.str("data").empty()) throw UsageError("gaml track: give --data or --frames (one of them)");
  const bool embedded = !args.str("embedding").empty();
  if (folder && (!embedded || args.str("K").empty()))
    throw UsageError("gaml track: --frames needs --embedding and --K");
  pcl_gaml::io::PoseDataset::Ptr dataset;
  std::vector<int> objects;
  if (!folder) {
    dataset = pcl_gaml::io::openDataset(args.str("data"), args.str("split"));
    if (args.str("object") == "all") {
      objects = dataset->objectIds();
    } else if (!args.str("object").empty()) {
      objects = {args.integer("object")};
    } else {
      throw UsageError("gaml track: --object is required (an id, or all)");
    }
    if (objects.size() > 1 && (embedded || !args.str("scene").empty()))
      throw UsageError("gaml track: --embedding and --scene need one --object");
  }
  const int context_views = args.integer("context-views");
  if (context_views < 0) throw UsageError("gaml track: --context-views must be >= 0");
  pcl_gaml::PoseTrackerConfig tc;
  tc.lost_below = args.real("lost-below");
  tc.lost_drop = args.real("lost-drop");
  if (!std::isfinite(tc.lost_below) || !std::isfinite(tc.lost_drop))
    throw UsageError("gaml track: --lost-below and --lost-drop must be numbers");
  const int scene = args.str("scene").empty() ? -1 : args.integer("scene");
  const bool compare = args.on("compare");

  std::shared_ptr<pcl_gaml::GamlPoseEstimation> estimator = makeEstimator(args);
  pcl_gaml::learn::ObjectEmbedding embedding;
  if (embedded) {
    const std::string& path = args.str("embedding");
    embedding = pcl_gaml::learn::ObjectEmbedding::load(path);
    if (embedding.model_id != estimator->model()->modelId())
      throw pcl_gaml::FormatError(path, "model_id", "made by model " + embedding.model_id + ", but the model in use is " +
                                                        estimator->model()->modelId() + "; register the object again with it");
    if (!folder && embedding.object_id != objects.front())
      throw pcl_gaml::FormatError(path, "object_id", "object " + std::to_string(embedding.object_id) +
                                                         ", but --object is " + std::to_string(objects.front()));
  }
  std::vector<Sequence> sequences;
  if (folder) {
    sequences.push_back(sequenceOfFolder(args.str("frames"), embedding.object_id));
  } else {
    for (int obj : objects)
      sequences.push_back(sequenceOf(*dataset, obj, embedded ? 0 : context_views, scene, args.integer("from")));
  }
  std::ostringstream csv;
  csv << "scene_id,im_id,obj_id,mode,found,score,lost_score,scene_points,ms,add_d";
  if (compare) csv << ",frame_found,frame_add_d,frame_ms";
  csv << ",r11,r12,r13,r21,r22,r23,r31,r32,r33,tx,ty,tz,source\n";
  Totals total;
  // Per position in the sequence: sequences reaching it, and right there (tracker, per frame).
  std::vector<int> at_index, right_tracked, right_alone;
  int all_frames = 0;
  for (const auto& s : sequences) all_frames += static_cast<int>(s.size());
  ProgressPrinter progress("track", "frames");
  for (const Sequence& s : sequences) {
    pcl_gaml::ObjectModel model;
    const bool have_model = dataset != nullptr;
    if (have_model) model = dataset->loadModel(s.obj_id);
    if (embedded) {
      estimator->setObjectEmbedding(embedding, have_model ? &model : nullptr);
    } else {
      if (static_cast<int>(s.context.size()) < 1)
        throw UsageError("gaml track: --context-views must be >= 1 without --embedding");
      std::vector<pcl_gaml::AnnotatedView> views;
      for (const auto& key : s.context) views.push_back(dataset->loadView(key, s.obj_id));
      estimator->setContext(views, model);
    }
    const std::vector<Eigen::Vector3f> metric_points =
        have_model ? pcl_gaml::evaluationPoints(model.mesh) : std::vector<Eigen::Vector3f>();
    pcl_gaml::PoseTracker tracker(estimator, tc);
    for (size_t index = 0; index < s.size(); ++index) {
      pcl_gaml::RgbdFrame frame;
      const pcl_gaml::Pose* truth = nullptr;
      std::vector<pcl_gaml::io::GtInstance> gt;
      int scene_id = 0, im_id = static_cast<int>(index);
      if (folder) {
        frame = loadFramePair("track", s.files[index].first, s.files[index].second, args.str("K"), args.real("depth-scale"));
      } else {
        const pcl_gaml::io::ImageKey& key = s.frames[index];
        frame = dataset->loadFrame(key);
        scene_id = key.scene_id;
        im_id = key.im_id;
        gt = dataset->groundTruth(key);
        for (const auto& g : gt)
          if (g.obj_id == s.obj_id) {
            truth = &g.object_to_camera;
            break;
          }
      }
      if (at_index.size() <= index) at_index.resize(index + 1), right_tracked.resize(index + 1), right_alone.resize(index + 1);
      ++at_index[index];
      const pcl_gaml::TrackResult r = tracker.track(frame);
      double add_d = std::numeric_limits<double>::quiet_NaN();
      if (truth && r.found) add_d = pcl_gaml::eval::add(metric_points, r.pose, *truth) / model.diameter;
      ++total.frames;
      total.tracked += r.tracked && !r.kept_over_estimate;
      total.estimates += !r.tracked || r.kept_over_estimate;
      total.found += r.found;
      total.correct += r.found && add_d < 0.1;
      right_tracked[index] += r.found && add_d < 0.1;
      total.ms += r.ms;
      if (r.tracked && !r.kept_over_estimate) total.tracked_ms += r.ms;
      csv << scene_id << "," << im_id << "," << s.obj_id << ","
          << (r.kept_over_estimate ? "kept" : r.tracked ? "tracked" : "estimated") << "," << r.found << "," << r.score
          << "," << r.lost_score << "," << r.scene_points << "," << r.ms << "," << add_d;
      if (compare) {
        estimator->setInputFrame(frame);
        const pcl_gaml::GamlPoseResult f = estimator->estimate();
        double f_add = std::numeric_limits<double>::quiet_NaN();
        if (truth && f.found) f_add = pcl_gaml::eval::add(metric_points, f.pose, *truth) / model.diameter;
        total.compare_found += f.found;
        total.compare_correct += f.found && f_add < 0.1;
        right_alone[index] += f.found && f_add < 0.1;
        total.compare_ms += f.times.total;
        csv << "," << f.found << "," << f_add << "," << f.times.total;
      }
      csv << "," << poseFields(r.pose) << "," << frame.source << "\n";
      progress(total.frames, all_frames);
    }
  }
  pcl_gaml::io::writeFileAtomically(args.str("out"), csv.str());
  std::string plot = args.str("plot");
  if (plot.empty()) {
    plot = args.str("out");
    const size_t dot = plot.rfind('.'), slash = plot.rfind('/');
    if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) plot.resize(dot);
    plot += ".png";
  }
  Series tracked{"tracker", {}, {}}, alone{"per frame", {}, {}};
  for (size_t i = 0; i < at_index.size(); ++i) {
    tracked.x.push_back(static_cast<double>(i));
    tracked.y.push_back(100.0 * right_tracked[i] / std::max(1, at_index[i]));
    if (compare) {
      alone.x.push_back(static_cast<double>(i));
      alone.y.push_back(100.0 * right_alone[i] / std::max(1, at_index[i]));
    }
  }
  if (!folder) writeLinePlot(plot, "ADD-0.1d % of the sequences, by frame", "frame of the sequence", {tracked, alone});
  const double n = std::max(1, total.frames);
  std::printf("track: %d frames of %zu object(s): %d tracked, %d full estimates (first frames and lost ones), %d "
              "with a pose\n",
              total.frames, sequences.size(), total.tracked, total.estimates, total.found);
  if (folder)
    std::printf("  tracker: %.1f ms per frame (%.1f ms per tracked frame); no ground truth\n", total.ms / n,
                total.tracked_ms / std::max(1, total.tracked));
  else
    std::printf("  tracker: ADD-0.1d %.1f%%, %.1f ms per frame (%.1f ms per tracked frame)\n",
                100.0 * total.correct / n, total.ms / n, total.tracked_ms / std::max(1, total.tracked));
  if (compare)
    std::printf("  every frame estimated on its own: ADD-0.1d %.1f%%, %.1f ms per frame, %d with a pose\n",
                100.0 * total.compare_correct / n, total.compare_ms / n, total.compare_found);
  std::printf("  per-frame rows: %s%s%s\n", args.str("out").c_str(), folder ? "" : "; plot: ", folder ? "" : plot.c_str());
  return kExitOk;
}

}  // namespace gaml_cli
