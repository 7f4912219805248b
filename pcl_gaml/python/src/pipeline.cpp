// Model, Embedding, Estimator and Result for Python: GamlPoseEstimation with NumPy frames.
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>

#include "bindings.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/pipeline/gaml_pose_estimation.h"
#include "pcl_gaml/pipeline/multi_object_estimation.h"
#include "pcl_gaml/pipeline/pose_tracker.h"
#include "pcl_gaml/synth/mesh_views.h"

namespace pcl_gaml::python {

namespace {

/// A loaded model and the file it came from.
struct Model {
  std::shared_ptr<const learn::GamlModel> model;
  std::string path;
  /// The shipped model's camera-frame model (GamlPoseEstimation::setCameraFrameModel), loaded
  /// with it; null for a model of one's own.
  std::shared_ptr<const learn::GamlModel> frame_model;
  std::string frame_path;
};

registration::RotationHypotheses hypothesesFrom(const std::string& name, const std::string& key) {
  using registration::RotationHypotheses;
  if (name == "cube") return RotationHypotheses::kCube;
  if (name == "flips") return RotationHypotheses::kFlips;
  if (name == "none") return RotationHypotheses::kNone;
  throw InvalidInput("Estimator: " + key + " must be 'cube', 'flips' or 'none', got '" + name + "'");
}
std::string hypothesesName(registration::RotationHypotheses h) {
  using registration::RotationHypotheses;
  return h == RotationHypotheses::kCube ? "cube" : h == RotationHypotheses::kFlips ? "flips" : "none";
}

// ---- Estimator(**config): one keyword per option of the gaml tool's pipeline flags ----

struct Option {
  const char* name;
  const char* doc;
  std::function<py::object(const GamlPoseEstimationConfig&)> get;
  std::function<void(GamlPoseEstimationConfig&, py::handle)> set;
};

template <typename T>
T valueOf(py::handle v, const char* key, const char* expected) {
  // bool is an int in Python; refuse it where a number is meant, and numbers where a bool is.
  const bool is_bool = py::isinstance<py::bool_>(v);
  if constexpr (std::is_same_v<T, bool>) {
    if (!is_bool) badArgument(std::string("Estimator: ") + key, expected, v);
  } else if constexpr (std::is_arithmetic_v<T>) {
    // Python and NumPy integers (__index__); floats too where a real number is meant.
    const bool integral = PyIndex_Check(v.ptr()) != 0;
    const bool real = PyFloat_Check(v.ptr()) || py::hasattr(v, "__float__");
    if (is_bool || !(integral || (std::is_floating_point_v<T> && real)))
      badArgument(std::string("Estimator: ") + key, expected, v);
  }
  try {
    return v.cast<T>();
  } catch (const py::cast_error&) {
    badArgument(std::string("Estimator: ") + key, expected, v);
  }
}

/// The vote clusters of a result as a dict (Result.votes).
py::dict votesDict(const registration::VoteClusteringResult& c) {
  double support = 0, spread = 0;
  for (const auto& k : c.keypoints) {
    support += k.support;
    if (c.bandwidth > 0) spread += k.spread / c.bandwidth;
  }
  py::dict d;
  d["centre_support"] = c.keypoints[kCenterKeypoint].support;
  d["mean_support"] = support / kNumKeypoints;
  d["mean_spread"] = spread / kNumKeypoints;
  return d;
}

template <typename T>
void atLeast(T value, T min, const char* key) {
  if (!(value >= min))
    throw InvalidInput(std::string("Estimator: ") + key + " must be >= " + std::to_string(min) + ", got " +
                       std::to_string(value));
}

#define GAML_INT_OPTION(key, field, min, doc)                                                         \
  Option{key, doc, [](const GamlPoseEstimationConfig& c) { return py::object(py::int_(c.field)); }, \
         [](GamlPoseEstimationConfig& c, py::handle v) {                                            \
           const int x = valueOf<int>(v, key, "an int");                                            \
           atLeast(x, min, key);                                                                    \
           c.field = x;                                                                             \
         }}
#define GAML_REAL_OPTION(key, field, min, doc)                                                          \
  Option{key, doc, [](const GamlPoseEstimationConfig& c) { return py::object(py::float_(c.field)); }, \
         [](GamlPoseEstimationConfig& c, py::handle v) {                                              \
           const double x = valueOf<double>(v, key, "a number");                                      \
           atLeast(x, static_cast<double>(min), key);                                                 \
           c.field = static_cast<decltype(c.field)>(x);                                               \
         }}
#define GAML_BOOL_OPTION(key, field, doc)                                                               \
  Option{key, doc, [](const GamlPoseEstimationConfig& c) { return py::object(py::bool_(c.field)); }, \
         [](GamlPoseEstimationConfig& c, py::handle v) { c.field = valueOf<bool>(v, key, "True or False"); }}

const std::vector<Option>& options() {
  static const std::vector<Option> list = {
      GAML_INT_OPTION("seeds", seeds.num_seeds, 16, "seed points per frame (1024)"),
      GAML_INT_OPTION("context_seeds", context_seeds, 0, "seed points per context view; 0 = seeds (0)"),
      GAML_INT_OPTION("search_threads", search_threads, 0,
                      "threads of the dense search, the same answer on any count; 0 = up to LibTorch's threads, "
                      "as many as other processes leave cores free (0)"),
      GAML_INT_OPTION("network_threads", network_threads, 0,
                      "LibTorch threads of the network passes; 0 = up to LibTorch's threads, as many as other "
                      "processes leave cores free (answers then agree to rounding as the load changes) (0)"),
      GAML_INT_OPTION("seed", seed, 0, "seed of seed sampling: same seed, same answer (0)"),
      GAML_BOOL_OPTION("refine", pose.refine, "Ceres refinement after the SVD fit (True)"),
      GAML_BOOL_OPTION("dense", pose.refinement.dense, "add the dense Ceres stage (False)"),
      Option{"search", "dense multi-start ICP search: 'cube' | 'flips' | 'none' | 'off' (the keypoint pose) ('cube')",
             [](const GamlPoseEstimationConfig& c) {
               return py::object(py::str(c.pose.dense_search ? hypothesesName(c.pose.search.hypotheses) : "off"));
             },
             [](GamlPoseEstimationConfig& c, py::handle v) {
               const std::string s = valueOf<std::string>(v, "search", "a str");
               c.pose.dense_search = s != "off";
               c.pose.search.hypotheses = hypothesesFrom(s == "off" ? "none" : s, "search");
             }},
      GAML_INT_OPTION("uniform_rotations", pose.search.uniform_rotations, 0,
                      "the search's extra starts spread over SO(3) (144)"),
      GAML_INT_OPTION("refined_starts", pose.search.refined_starts, 1,
                      "refine only this many rotated starts per position (all)"),
      GAML_INT_OPTION("icp_iterations", pose.search.iterations, 1, "rounds of each ICP refinement (30)"),
      GAML_INT_OPTION("icp_points", pose.search.max_scene_points, 3, "scene points per ICP refinement (256)"),
      GAML_INT_OPTION("icp_early_points", pose.search.early_scene_points, 0,
                      "of those, the rounds before the abandon check use at most this many; 0: all (0)"),
      GAML_INT_OPTION("vote_starts", pose.clustering.mean_shift.max_starts, 0,
                      "votes shifted to a mode by each keypoint's MeanShift, strided over all; 0: every vote (32)"),
      Option{"exact_correspondences", "the search's ICP uses the kd-tree, not the voxel grid (False)",
             [](const GamlPoseEstimationConfig& c) { return py::object(py::bool_(!c.pose.search.fast_correspondences)); },
             [](GamlPoseEstimationConfig& c, py::handle v) {
               c.pose.search.fast_correspondences = !valueOf<bool>(v, "exact_correspondences", "True or False");
             }},
      GAML_REAL_OPTION("colour_weight", pose.search.colour_weight, 0,
                       "weight of the context colours in the search's score (1.0)"),
      GAML_REAL_OPTION("colour_tolerance", pose.search.colour_tolerance, 1e-9,
                       "chromaticity difference (L1) counted as a colour mismatch (0.12)"),
      GAML_REAL_OPTION("see_through", pose.search.see_through_weight, 0, "weight of the see-through check (1.0)"),
      GAML_REAL_OPTION("colour_gate", colour_gate_tolerance, 0,
                       "drop segmented seeds this far in colour from all the object showed; 0 off (0.05)"),
      GAML_REAL_OPTION("keypoint_weight", pose.search.keypoint_weight, 0,
                       "weight of the voted keypoints in the search's score (0.8)"),
      GAML_REAL_OPTION("switch_margin", pose.search.switch_margin, 0,
                       "score another start must gain to replace the refined pose (0.03)"),
      Option{"mesh_switch_margin", "switch_margin of an object registered from its mesh alone; negative: switch_margin (0)",
             [](const GamlPoseEstimationConfig& c) { return py::object(py::float_(c.mesh_switch_margin)); },
             [](GamlPoseEstimationConfig& c, py::handle v) {
               const double x = valueOf<double>(v, "mesh_switch_margin", "a number");
               if (!std::isfinite(x)) throw InvalidInput("Estimator: mesh_switch_margin must be a finite number");
               c.mesh_switch_margin = x;
             }},
      GAML_REAL_OPTION("abandon_margin", pose.search.abandon_margin, 0,
                       "stop a start trailing the best by this much after 10 rounds; 0 off (0.35)"),
      GAML_BOOL_OPTION("uniform_at_clusters", pose.search.uniform_rotations_at_clusters,
                       "uniform rotations also at each scene cluster (False)"),
      GAML_REAL_OPTION("resegment_below", resegment_below, 0,
                       "second pass when the search scored below this; 0 off (1.0)"),
      GAML_REAL_OPTION("absent_colour_below", absent_colour_below, 0,
                       "'not here' when fewer segmented seeds than this share have the object's colours; 0 off (0.15)"),
      GAML_REAL_OPTION("min_confidence", min_confidence, 0,
                       "'not here' when the answer's confidence is below this (0.09 chosen on validation); 0 off (0)"),
      GAML_REAL_OPTION("taken_surface_share", taken_surface_share, 0,
                       "several objects per call: 'not here' when this share of an answer's confirmed surface lies on a more confident other object's; 0 off (0.3)"),
      GAML_REAL_OPTION("taken_seeds_share", taken_seeds_share, 0,
                       "several objects per call: 'not here' before the search when this share of the seeds lies on an earlier confident answer; 0 off (0.5)"),
      GAML_REAL_OPTION("taken_seeds_confidence", taken_seeds_min_confidence, 0,
                       "the least confidence of an earlier answer taken_seeds_share looks at (0.5)"),
      GAML_REAL_OPTION("defer_search_below", defer_search_below, 0,
                       "several objects per call: an object whose first search scores below this waits for the later ones before its second pass; 0 off (0.2)"),
      GAML_REAL_OPTION("resegment_distance", relative_resegment_distance, 1e-9,
                       "second pass: seeds within this x diameter of the pose (0.05)"),
      Option{"resegment_search", "rotation starts of the second pass: 'cube' | 'flips' | 'none' ('cube')",
             [](const GamlPoseEstimationConfig& c) { return py::object(py::str(hypothesesName(c.resegment_hypotheses))); },
             [](GamlPoseEstimationConfig& c, py::handle v) {
               c.resegment_hypotheses =
                   hypothesesFrom(valueOf<std::string>(v, "resegment_search", "a str"), "resegment_search");
             }},
      GAML_INT_OPTION("resegment_uniform_rotations", resegment_uniform_rotations, 0,
                      "the second pass's uniform starts (144)"),
      GAML_INT_OPTION("camera_frame_uniform_rotations", camera_frame_uniform_rotations, -1,
                      "a camera frame's uniform starts in both passes; -1 the crops' (-1)"),
      Option{"line_of_sight", "second pass: ICP also from the pose moved by these x diameter along the line of "
                              "sight; [] off ([-0.2, -0.1, 0.1, 0.2])",
             [](const GamlPoseEstimationConfig& c) { return py::object(py::cast(c.line_of_sight_shifts)); },
             [](GamlPoseEstimationConfig& c, py::handle v) {
               c.line_of_sight_shifts = valueOf<std::vector<double>>(v, "line_of_sight", "a list of numbers");
             }},
      GAML_BOOL_OPTION("zoom", view_scale.enabled,
                       "frames larger than the training crops: coarse pass, regions, zoomed frames (True)"),
      GAML_INT_OPTION("coarse_seeds", coarse_seeds, 0, "camera frames: seeds of the coarse pass; 0 = seeds (4096)"),
      GAML_REAL_OPTION("coarse_threshold", coarse_object_threshold, 0,
                       "camera frames: object probability of a coarse seed (0.5)"),
      GAML_BOOL_OPTION("coarse_colours", coarse_colour_seeds,
                       "camera frames: the coarse pass's seeds are drawn among the object's colours (True)"),
      GAML_INT_OPTION("regions", regions.max_regions, 1, "camera frames: candidate regions estimated at most (3)"),
      GAML_INT_OPTION("region_full_searches", region_full_searches, 1,
                      "camera frames: the full search runs on this many of the best-ranked regions (3)"),
      Option{"coarse_retry", "camera frames: a second coarse pass when the answer is not convincing: 'whole-frame', "
                             "'resample' or 'off' ('whole-frame')",
             [](const GamlPoseEstimationConfig& c) {
               return py::object(py::str(GamlPoseEstimationConfig::coarseRetryName(c.coarse_retry)));
             },
             [](GamlPoseEstimationConfig& c, py::handle v) {
               c.coarse_retry =
                   GamlPoseEstimationConfig::coarseRetryFromName(valueOf<std::string>(v, "coarse_retry", "a str"));
             }},
      GAML_REAL_OPTION("coarse_retry_below", coarse_retry_below, 0,
                       "camera frames: the score below which coarse_retry runs (0.2)"),
      GAML_REAL_OPTION("coarse_retry_threshold", coarse_retry_threshold, 0,
                       "camera frames: object probability of a seed in the second coarse pass (0.3)"),
      GAML_INT_OPTION("surface_regions", surface_regions, 0,
                      "camera frames, with coarse_retry on: regions from the geometry (clusters standing off the "
                      "dominant planes) when the answer is still not convincing; 0 = off (3)"),
      GAML_REAL_OPTION("region_box", region_box, 0,
                       "camera frames: a coarse region's object seeds lie in a square of this x its projected "
                       "diameter; 0 = the whole zoomed window (1)"),
      GAML_BOOL_OPTION("region_snap", region_snap,
                       "camera frames: a coarse region lying in a cluster of the frame's geometry takes the "
                       "cluster's box (True)"),
      GAML_BOOL_OPTION("region_snap_retry", region_snap_retry,
                       "camera frames, with region_snap: the second coarse pass's regions snap too (True)"),
      Option{"refocus", "camera frames: the answer looked at again in a window of its own: 'better' (kept when it "
                        "scores higher), 'always' (kept when found) or 'off' ('better')",
             [](const GamlPoseEstimationConfig& c) {
               return py::object(py::str(GamlPoseEstimationConfig::refocusName(c.refocus)));
             },
             [](GamlPoseEstimationConfig& c, py::handle v) {
               c.refocus = GamlPoseEstimationConfig::refocusFromName(valueOf<std::string>(v, "refocus", "a str"));
             }},
      Option{"frame_model_passes",
             "camera frames, with the shipped model's camera-frame model: the passes that use it, a comma list of "
             "'coarse', 'regions' and 'given' (a given box or mask), or 'none' ('coarse,regions')",
             [](const GamlPoseEstimationConfig& c) {
               return py::object(py::str(GamlPoseEstimationConfig::frameModelPassesName(c.frame_model_passes)));
             },
             [](GamlPoseEstimationConfig& c, py::handle v) {
               c.frame_model_passes = GamlPoseEstimationConfig::frameModelPassesFromName(
                   valueOf<std::string>(v, "frame_model_passes", "a str"));
             }},
      GAML_BOOL_OPTION("frame_model_fallback", frame_model_fallback,
                       "camera frames, with the camera-frame model: when its search finds nothing, the same search "
                       "with the first model (True)"),
      GAML_REAL_OPTION("region_support_weight", region_support_weight, 0,
                       "camera frames: regions rank by their answers' scores plus this x their support share (0.1)"),
      GAML_REAL_OPTION("refocus_margin", refocus_margin, 0,
                       "camera frames, with refocus: the answer's box grows by this x its projected diameter (0.1)"),
      GAML_REAL_OPTION("refocus_below", refocus_below, -std::numeric_limits<double>::infinity(),
                       "camera frames, with refocus: only an answer scoring below this is looked at again (inf)"),
      GAML_INT_OPTION("surface_stride", surface.pixel_stride, 1,
                      "camera frames: the clusters of the frame's geometry use every this-many-th pixel (6)"),
      GAML_REAL_OPTION("region_accept", region_accept_score, 0,
                       "camera frames: a region scoring this ends the search (0.4)"),
      GAML_REAL_OPTION("region_radius", regions.radius, 1e-9,
                       "camera frames: coarse seeds within this x diameter form a region (0.5)"),
      GAML_BOOL_OPTION("symmetries", use_symmetries, "treat poses equal up to the object's symmetries as one (False)"),
      GAML_REAL_OPTION("object_threshold", predict.object_threshold, 0,
                       "object probability above which a seed is the object (0.5)"),
      GAML_INT_OPTION("decoded_points", predict.max_decoded_points, 0,
                      "object seeds the keypoint decoder and the votes take, at random; 0: all (256)"),
      GAML_INT_OPTION("min_object_points", min_object_points, 1, "fewer object seeds: not found (20)"),
      GAML_BOOL_OPTION("warm_up", warm_up,
                       "run the network once on a synthetic frame when the estimator is made, so that the first "
                       "frame is as fast as the rest; the answers are the same (True)"),
      GAML_INT_OPTION("heap_reserve_mb", heap_reserve_mb, 0,
                      "with warm_up: MB of heap touched when the estimator is made and kept, so that later frames "
                      "take their network buffers from pages already in the process; the answers are the same (128)"),
      GAML_INT_OPTION("min_context_views", min_context_views, 1, "fewer context views are refused (2)"),
      GAML_BOOL_OPTION("local_seed_normals", seeds.local_normals,
                       "the seeds' normals summed over each seed's window, not through PCL's whole-frame integral "
                       "images; the same windows, values to the last bit (True)"),
  };
  return list;
}

#undef GAML_INT_OPTION
#undef GAML_REAL_OPTION
#undef GAML_BOOL_OPTION

std::string optionsDoc() {
  std::string doc;
  for (const Option& o : options()) doc += std::string("  ") + o.name + ": " + o.doc + "\n";
  return doc;
}

GamlPoseEstimationConfig configFrom(const py::kwargs& kwargs) {
  GamlPoseEstimationConfig c;
  c.colour_check = true;
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key);
    const auto& list = options();
    const auto it = std::find_if(list.begin(), list.end(), [&](const Option& o) { return name == o.name; });
    if (it == list.end()) {
      std::string known;
      for (const Option& o : list) known += (known.empty() ? "" : ", ") + std::string(o.name);
      throw py::type_error("Estimator() got an unexpected keyword argument '" + name + "'; options: " + known);
    }
    it->set(c, value);
  }
  // As the gaml tool: the context colours are recorded when something uses them.
  c.colour_check = c.pose.search.colour_weight > 0 || c.colour_gate_tolerance > 0;
  return c;
}

py::dict configDict(const GamlPoseEstimationConfig& c) {
  py::dict d;
  for (const Option& o : options()) d[o.name] = o.get(c);
  return d;
}

/// The pipeline with the state Python needs around it: the model kept alive, one call at a
/// time (the GIL is released while it runs), and the arrays a frame views kept alive for as
/// long as the C++ estimator may refer to them.
/// (rgb, depth, K) arrays or a Frame, for the estimate methods; `keep` holds the arrays the
/// frame views in place.
RgbdFrame targetFrame(py::handle rgb, py::handle depth, py::handle K, double depth_scale, const std::string& where,
                      py::object* keep) {
  if (py::isinstance<RgbdFrame>(rgb)) {
    if (!depth.is_none() || !K.is_none())
      throw InvalidInput(where + ": with a Frame, leave depth and K out (the frame has them)");
    return rgb.cast<RgbdFrame>();
  }
  if (depth.is_none() || K.is_none()) throw InvalidInput(where + ": expected (rgb, depth, K) arrays or a Frame");
  return frameFrom(rgb, depth, K, depth_scale, where, keep);
}

/// A sequence of ints (a tuple, list or array), or empty when it is not one.
std::vector<int> intsFrom(py::handle value) {
  try {
    return value.cast<std::vector<int>>();
  } catch (const py::cast_error&) {
    return {};
  }
}

class Estimator {
 public:
  Estimator(std::shared_ptr<Model> model, const GamlPoseEstimationConfig& config)
      : model_(std::move(model)), est_(model_->model, config) {
    est_.setCameraFrameModel(model_->frame_model);
  }
  ~Estimator() { Py_XDECREF(kept_); }  // pybind11 deallocates with the GIL held
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;

  /// Runs `body` with the GIL released and the estimator locked. `keep` (a new reference or
  /// null) replaces the arrays kept alive for the C++ estimator's input.
  void run(const std::function<void(GamlPoseEstimation&)>& body, PyObject* keep = nullptr, bool replace_keep = false) {
    std::exception_ptr error;
    PyObject* dropped = nullptr;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mutex_);
      try {
        body(est_);
      } catch (...) {
        error = std::current_exception();
      }
      if (replace_keep) {
        dropped = kept_;
        kept_ = keep;
      }
    }
    if (!replace_keep) Py_XDECREF(keep);
    Py_XDECREF(dropped);
    if (error) std::rethrow_exception(error);
  }

  const std::shared_ptr<Model>& model() const { return model_; }
  GamlPoseEstimationConfig config() {
    std::lock_guard<std::mutex> lock(mutex_);
    return est_.config();
  }
  bool has_object = false;   ///< register or load_embedding succeeded
  bool has_mesh = false;     ///< ...with the object's mesh (dense search)

  /// The tracker over this estimator (made on first use; call inside run()), and forgetting
  /// its last poses (a new object, or reset_track()).
  PoseTracker& tracker() {
    // Not owning: the tracker lives and dies with this Estimator.
    if (!tracker_) tracker_ = std::make_unique<PoseTracker>(std::shared_ptr<GamlPoseEstimation>(std::shared_ptr<void>(), &est_));
    return *tracker_;
  }
  void resetTrack() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (tracker_) tracker_->reset();
  }

 private:
  std::shared_ptr<Model> model_;
  GamlPoseEstimation est_;
  std::unique_ptr<PoseTracker> tracker_;
  std::mutex mutex_;
  PyObject* kept_ = nullptr;
};

py::dict timesDict(const StageTimes& t) {
  py::dict d;
  d["cloud_and_seeds"] = t.cloud_and_seeds;
  d["network"] = t.network;
  d["voting_and_pose"] = t.voting_and_pose;
  d["total"] = t.total;
  return d;
}

py::array indicesArray(const pcl::Indices& indices) {
  std::vector<std::int32_t> v(indices.begin(), indices.end());
  return ownedArray(std::move(v), {static_cast<py::ssize_t>(indices.size())});
}

std::shared_ptr<Model> loadModel(py::handle path, py::handle frame_model) {
  auto m = std::make_shared<Model>();
  m->path = path.is_none() ? defaultModelPath() : pathFrom(path, "Model.load: path");
  if (!frame_model.is_none())
    m->frame_path = pathFrom(frame_model, "Model.load: frame_model");
  else if (path.is_none())
    m->frame_path = (std::filesystem::path(m->path).parent_path() / "gaml_pbr_gnn_frames.model").string();
  py::gil_scoped_release release;
  m->model = std::make_shared<learn::GamlModel>(learn::GamlModel::load(m->path));
  if (!m->frame_path.empty()) m->frame_model = std::make_shared<learn::GamlModel>(learn::GamlModel::load(m->frame_path));
  return m;
}

}  // namespace

/// Several registered objects in one frame (MultiObjectPoseEstimation) behind a lock; the
/// GIL is released while it runs.
class MultiEstimator {
 public:
  MultiEstimator(std::shared_ptr<Model> model, const GamlPoseEstimationConfig& config)
      : model_(std::move(model)), multi_(model_->model, config) {
    multi_.setCameraFrameModel(model_->frame_model);
  }
  template <typename F>
  auto run(F&& body) {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(mutex_);
    return body(multi_);
  }
  const std::shared_ptr<Model>& model() const { return model_; }

 private:
  std::shared_ptr<Model> model_;
  MultiObjectPoseEstimation multi_;
  std::mutex mutex_;
};

void bindPipeline(py::module_& m) {
  py::class_<Model, std::shared_ptr<Model>>(m, "Model",
                                            "A trained GAML model (backbone, CNP encoder, decoders). Load it once\n"
                                            "and share it between Estimators.")
      .def_static("load", &loadModel, py::arg("path") = py::none(), py::arg("frame_model") = py::none(),
                  "load(path=None, frame_model=None) -> Model\n\n"
                  "Reads a model file; None loads the shipped share/models/gaml_pbr_gnn.model\n"
                  "(default_model_path()) with its model for camera frames (frames larger than the\n"
                  "training crops), share/models/gaml_pbr_gnn_frames.model; a file of one's own serves\n"
                  "every frame unless frame_model names its camera-frame model (the same backbone).\n"
                  "Raises IoError when missing, FormatError on a wrong magic,\n"
                  "version, checksum or shape, naming the file.")
      .def_readonly("path", &Model::path, "The file it was loaded from.")
      .def_property_readonly(
          "frame_model_path", [](const Model& mo) { return mo.frame_model ? py::object(py::str(mo.frame_path)) : py::object(py::none()); },
          "The camera-frame model's file (the shipped model's), or None: this model serves every frame.")
      .def_property_readonly(
          "model_id", [](const Model& mo) { return mo.model->modelId(); },
          "A hash of config and weights; embeddings made with another model are refused.")
      .def_property_readonly(
          "name", [](const Model& mo) { return mo.model->config().name; }, "The model's name, e.g. 'gaml'.")
      .def("__repr__", [](const Model& mo) { return "<pcl_gaml.Model '" + mo.path + "'>"; });

  py::class_<learn::ObjectEmbedding>(m, "Embedding",
                                     "A registered object: the CNP encoding of its context views, its keypoints and\n"
                                     "diameter, and the colours the views showed. Reusable without the views.")
      .def_static(
          "load", [](py::handle path) { return learn::ObjectEmbedding::load(pathFrom(path, "Embedding.load: path")); },
          py::arg("path"),
          "load(path) -> Embedding. Raises IoError, or FormatError on a bad magic, version, size or checksum.")
      .def(
          "save", [](const learn::ObjectEmbedding& e, py::handle path) { e.save(pathFrom(path, "Embedding.save: path")); },
          py::arg("path"), "save(path) -> None. Writes atomically.")
      .def_readonly("object_id", &learn::ObjectEmbedding::object_id)
      .def_readonly("diameter", &learn::ObjectEmbedding::diameter, "Metres.")
      .def_readonly("model_id", &learn::ObjectEmbedding::model_id, "The model that made it.")
      .def_property_readonly(
          "context_source", [](const learn::ObjectEmbedding& e) { return learn::contextSourceName(e.context_source); },
          "Where its context views came from: 'views' (captured), 'mesh' (rendered from the mesh alone) or\n"
          "'mesh+views'. An object from its mesh alone is searched with mesh_switch_margin.")
      .def_property_readonly(
          "keypoints", [](const learn::ObjectEmbedding& e) { return pointsArray(e.keypoints); },
          "(9, 3) float32, object coordinates, metres.")
      .def_property_readonly(
          "has_colours", [](const learn::ObjectEmbedding& e) { return !e.appearance_points.empty(); },
          "It holds the context views' colours (the dense search's colour check).")
      .def("__repr__", [](const learn::ObjectEmbedding& e) {
        return "<pcl_gaml.Embedding of object " + std::to_string(e.object_id) + ", diameter " +
               std::to_string(e.diameter) + " m>";
      });

  py::class_<GamlPoseResult>(m, "Result",
                             "What Estimator.estimate found. 'Not found' is an answer: found is False and reason\n"
                             "says why; pose is then meaningless.")
      .def_readonly("found", &GamlPoseResult::found)
      .def_readonly("reason", &GamlPoseResult::reason, "Why not found ('' when found).")
      .def_property_readonly(
          "pose", [](const GamlPoseResult& r) { return poseArray(r.pose); },
          "(4, 4) float64 object-to-camera transform, metres: x_cam = R x_obj + t.")
      .def_readonly("confidence", &GamlPoseResult::confidence,
                    "In [0, 1]: after the dense search, the chance that a pose of its score and visible support is right.")
      .def_readonly("visible_support", &GamlPoseResult::visible_support,
                    "Of the posed model's camera-facing points, the share the frame's depth confirms (-1: not measured).")
      .def_property_readonly(
          "object_indices", [](const GamlPoseResult& r) { return indicesArray(r.object_indices); },
          "int32 pixel indices (v * width + u) of the seeds segmented as the object.")
      .def_property_readonly(
          "seed_indices", [](const GamlPoseResult& r) { return indicesArray(r.seed_indices); },
          "int32 pixel indices of every sampled seed.")
      .def_property_readonly(
          "keypoints", [](const GamlPoseResult& r) { return pointsArray(r.voted_keypoints); },
          "(9, 3) float32 voted keypoints, camera frame, metres.")
      .def_property_readonly(
          "times", [](const GamlPoseResult& r) { return timesDict(r.times); },
          "Milliseconds by stage: cloud_and_seeds, network, voting_and_pose, total.")
      .def_readonly("zoomed", &GamlPoseResult::zoomed, "Estimated in a frame zoomed to the training scale.")
      .def_readonly("resegmented", &GamlPoseResult::resegmented, "The second pass gave the answer.")
      .def_readonly("regions_found", &GamlPoseResult::regions_found, "Candidate regions of the coarse pass.")
      .def_readonly("mean_object_probability", &GamlPoseResult::mean_object_probability)
      .def_readonly("colour_match", &GamlPoseResult::colour_match,
                    "Share of the segmented seeds with the object's colours (-1: no colour check).")
      .def_readonly("segmented_seeds", &GamlPoseResult::segmented_seeds,
                    "Seeds the segmentation found, before any second pass (object_indices may be that pass's).")
      .def_readonly("presence", &GamlPoseResult::presence,
                    "How strongly the segmentation showed the object, when several objects were ordered by it\n"
                    "(MultiEstimator; -1: not measured).")
      .def_readonly("deferred", &GamlPoseResult::deferred,
                    "MultiEstimator: its first search scored below defer_search_below, so it waited for the\n"
                    "other objects before its second pass.")
      .def_property_readonly(
          "votes", [](const GamlPoseResult& r) { return votesDict(r.details.clustering); },
          "The keypoint votes' clusters: centre_support and mean_support (inlier shares, in [0, 1]),\n"
          "mean_spread (RMS distance of the inliers to their mode, in bandwidths); zeros when\n"
          "no vote was clustered.")
      .def("__repr__", [](const GamlPoseResult& r) {
        if (!r.found) return "<pcl_gaml.Result not found: " + r.reason + ">";
        return "<pcl_gaml.Result found, confidence " + std::to_string(r.confidence) + ", t = [" +
               std::to_string(r.pose.t.x()) + ", " + std::to_string(r.pose.t.y()) + ", " +
               std::to_string(r.pose.t.z()) + "] m>";
      });

  py::class_<TrackResult>(m, "Track",
                          "What Estimator.track found in one frame of a sequence.")
      .def_readonly("found", &TrackResult::found)
      .def_readonly("tracked", &TrackResult::tracked,
                    "True: the local search from the last pose; False: a full estimate (first frame, or lost).")
      .def_property_readonly(
          "pose", [](const TrackResult& r) { return poseArray(r.pose); },
          "(4, 4) float64 object-to-camera transform, metres.")
      .def_readonly("score", &TrackResult::score, "The local search's score, or the full estimate's.")
      .def_readonly("ms", &TrackResult::ms, "Milliseconds for this frame, full estimate included.")
      .def_readonly("kept_over_estimate", &TrackResult::kept_over_estimate,
                    "The track looked lost, but its pose scored better than the full estimate's.")
      .def("__repr__", [](const TrackResult& r) {
        return std::string("<pcl_gaml.Track ") + (r.found ? (r.tracked ? "tracked" : "estimated") : "not found") +
               ", score " + std::to_string(r.score) + ", " + std::to_string(r.ms) + " ms>";
      });

  const std::string estimator_doc =
      "Estimator(model=None, **config)\n\n"
      "Few-shot 6D pose of one object at a time: register it from a few annotated views (or load its\n"
      "embedding), then estimate its pose in RGB-D frames. model: a Model (None: Model.load()).\n"
      "One call runs at a time per Estimator; the GIL is released while it runs.\n\n"
      "Config keywords (the gaml tool's pipeline flags; default in brackets):\n" +
      optionsDoc() +
      "\nImages: rgb (H, W, 3) uint8 in RGB order (converted to OpenCV's BGR inside); depth (H, W)\n"
      "float32 metres (0 = no data; used in place when its rows are contiguous) or uint16 raw with\n"
      "depth_scale millimetres per unit (BOP's convention); K 3x3; poses 4x4 object-to-camera.";
  py::class_<Estimator>(m, "Estimator", estimator_doc.c_str())
      .def(py::init([](py::handle model, const py::kwargs& kwargs) {
             const GamlPoseEstimationConfig config = configFrom(kwargs);
             if (!model.is_none() && !py::isinstance<Model>(model))
               badArgument("Estimator: model", "a pcl_gaml.Model or None (the shipped model)", model);
             std::shared_ptr<Model> mo = model.is_none() ? loadModel(py::none(), py::none()) : model.cast<std::shared_ptr<Model>>();
             return std::make_unique<Estimator>(mo, config);
           }),
           py::arg("model") = py::none(),
           "Estimator(model=None, **config)\n\nmodel: a Model, None for the shipped one; config: the keywords\n"
           "listed in help(pcl_gaml.Estimator). Raises TypeError on an unknown keyword, InvalidInput on a bad value.")
      .def_property_readonly(
          "config", [](Estimator& e) { return configDict(e.config()); },
          "The configuration as a dict of the keywords Estimator() takes.")
      .def_property_readonly(
          "model", [](const Estimator& e) { return e.model(); }, "The Model.")
      .def(
          "register",
          [](Estimator& e, py::handle views, py::handle mesh) {
            if (!py::isinstance<py::sequence>(views) || py::isinstance<py::str>(views))
              badArgument("register: views", "a list of pcl_gaml.View or (rgb, depth, K, pose, mask) tuples", views);
            std::vector<AnnotatedView> context;
            const auto seq = py::reinterpret_borrow<py::sequence>(views);
            for (size_t i = 0; i < seq.size(); ++i)
              context.push_back(viewFrom(seq[i], "register: views[" + std::to_string(i) + "]"));
            const ObjectModel object = objectFrom(mesh, "register: mesh");
            for (auto& v : context) v.object_id = object.id;
            learn::ObjectEmbedding embedding;
            e.run([&](GamlPoseEstimation& est) {
              est.setContext(context, object);
              embedding = est.objectEmbedding();
            });
            e.has_object = e.has_mesh = true;
            e.resetTrack();
            return embedding;
          },
          py::arg("views"), py::arg("mesh"),
          "register(views, mesh) -> Embedding\n\n"
          "Registers the object from annotated views (no fine-tuning). views: a list (2..8 work best)\n"
          "of View or tuples (rgb, depth, K, pose, mask[, depth_scale]); mesh: the object's Object (or\n"
          "the path of its mesh file, metres), used for its keypoints and the dense pose search.\n"
          "Raises InvalidInput naming the view when there are too few, a mask is empty, or a pose does\n"
          "not fit its view. Releases the GIL.")
      .def(
          "register_mesh",
          [](Estimator& e, py::handle mesh, int views, py::handle K, py::handle size, std::pair<double, double> elevation,
             const std::string& depth_model, int distractors, std::uint64_t seed, std::array<float, 3> up) {
            const ObjectModel object = objectFrom(mesh, "register_mesh: mesh");
            synth::MeshViewsConfig c;
            c.views = views;
            c.up = Eigen::Vector3f(up[0], up[1], up[2]);
            if (!K.is_none()) {
              const std::vector<int> wh = intsFrom(size);
              if (wh.size() != 2 || wh[0] < 1 || wh[1] < 1)
                badArgument("register_mesh: size", "(width, height) pixels of the camera K belongs to", size);
              c.camera = intrinsics(K, "register_mesh: K", wh[0], wh[1], 1.0);
            }
            c.min_elevation_deg = static_cast<float>(elevation.first);
            c.max_elevation_deg = static_cast<float>(elevation.second);
            if (depth_model != "auto" && depth_model != "simple" && depth_model != "sensor")
              throw InvalidInput("register_mesh: depth_model must be 'auto', 'simple' or 'sensor', got '" + depth_model + "'");
            c.noise.sensor = depth_model == "sensor" || (depth_model == "auto" && !K.is_none());
            c.distractors = distractors;
            c.seed = seed;
            learn::ObjectEmbedding embedding;
            e.run([&](GamlPoseEstimation& est) {
              est.setContext(synth::renderMeshViews(object, c), object);
              embedding = est.objectEmbedding();
            });
            e.has_object = e.has_mesh = true;
            e.resetTrack();
            return embedding;
          },
          py::arg("mesh"), py::kw_only(), py::arg("views") = 8, py::arg("K") = py::none(), py::arg("size") = py::none(),
          py::arg("elevation") = std::pair<double, double>(15.0, 70.0), py::arg("depth_model") = "auto",
          py::arg("distractors") = 4, py::arg("seed") = 0, py::arg("up") = std::array<float, 3>{0.f, 0.f, 1.f},
          "register_mesh(mesh, *, views=8, K=None, size=None, elevation=(15, 70), depth_model='auto',\n"
          "              distractors=4, seed=0, up=(0, 0, 1)) -> Embedding\n\n"
          "Registers the object from its mesh alone (a CAD model or a scan, no annotated views): the\n"
          "synth renderer draws `views` context views of it in the training data's room (exact poses,\n"
          "masks and depth; the mesh's vertex colours, plain grey without), from directions spread over\n"
          "`elevation` degrees above its base plane (`up`: the mesh's up direction, z by default; glTF\n"
          "and many OBJ files are y-up: up=(0, 1, 0)), then registers from them.\n"
          "mesh: an Object or a mesh path (metres; Object.load(path, unit='mm') for millimetres).\n"
          "K (3x3) and size (width, height): the expected targets' camera (None: the training crops'\n"
          "240x240); depth_model 'auto' is 'simple' for the crops, 'sensor' for a given camera.\n"
          "Deterministic in seed. Releases the GIL.")
      .def(
          "save_embedding",
          [](Estimator& e, py::handle path) {
            if (!e.has_object) throw InvalidInput("save_embedding: no object (call register or load_embedding first)");
            const std::string p = pathFrom(path, "save_embedding: path");
            e.run([&](GamlPoseEstimation& est) { est.objectEmbedding().save(p); });
          },
          py::arg("path"), "save_embedding(path) -> None: the registered object's Embedding, written atomically.")
      .def(
          "load_embedding",
          [](Estimator& e, py::handle embedding, py::handle mesh) {
            learn::ObjectEmbedding emb = py::isinstance<learn::ObjectEmbedding>(embedding)
                                             ? embedding.cast<learn::ObjectEmbedding>()
                                             : learn::ObjectEmbedding::load(pathFrom(embedding, "load_embedding: path"));
            std::optional<ObjectModel> object;
            if (!mesh.is_none()) object = objectFrom(mesh, "load_embedding: mesh");
            e.run([&](GamlPoseEstimation& est) { est.setObjectEmbedding(emb, object ? &*object : nullptr); });
            e.has_object = true;
            e.resetTrack();
            e.has_mesh = object.has_value();
          },
          py::arg("embedding"), py::arg("mesh") = py::none(),
          "load_embedding(embedding, mesh=None) -> None\n\n"
          "Uses a saved embedding (a path, or an Embedding). Embeddings carry the object's surface\n"
          "points, so the dense pose search runs without a mesh; mesh (an Object or a mesh path) is\n"
          "needed only for embeddings written before session 7 (else the pose comes from the keypoints).\n"
          "Raises IoError / FormatError naming the file.")
      .def_property_readonly(
          "embedding",
          [](Estimator& e) -> py::object {
            if (!e.has_object) return py::none();
            learn::ObjectEmbedding emb;
            e.run([&](GamlPoseEstimation& est) { emb = est.objectEmbedding(); });
            return py::cast(emb);
          },
          "The registered object's Embedding, or None.")
      .def(
          "estimate",
          [](Estimator& e, py::handle rgb, py::handle depth, py::handle K, double depth_scale, py::handle roi,
             py::handle mask) {
            py::object keep_depth, keep_mask;
            const RgbdFrame frame = targetFrame(rgb, depth, K, depth_scale, "estimate", &keep_depth);
            cv::Rect box;
            if (!roi.is_none()) {
              const std::vector<int> r = intsFrom(roi);
              if (r.size() != 4 || r[2] < 1 || r[3] < 1)
                badArgument("estimate: roi", "(x, y, width, height) pixels, width and height >= 1", roi);
              box = cv::Rect(r[0], r[1], r[2], r[3]);
            }
            cv::Mat given;
            if (!mask.is_none()) given = maskImage(mask, "estimate: mask", frame.rgb.rows, frame.rgb.cols, &keep_mask);
            if (!e.has_object) throw InvalidInput("estimate: no object (call register or load_embedding first)");
            GamlPoseResult result;
            for (py::object* k : {&keep_depth, &keep_mask})
              if (!*k) *k = py::none();
            PyObject* keep = py::make_tuple(keep_depth, keep_mask).release().ptr();
            e.run(
                [&](GamlPoseEstimation& est) {
                  est.setInputFrame(frame);
                  est.setRegionOfInterest(box);
                  est.setSegmentationMask(given);
                  result = est.estimate();
                },
                keep, true);
            return result;
          },
          py::arg("rgb"), py::arg("depth") = py::none(), py::arg("K") = py::none(), py::kw_only(),
          py::arg("depth_scale") = 1.0, py::arg("roi") = py::none(), py::arg("mask") = py::none(),
          "estimate(rgb, depth, K, *, depth_scale=1.0, roi=None, mask=None) -> Result\n"
          "estimate(frame, *, roi=None, mask=None) -> Result\n\n"
          "The registered object's pose in one RGB-D frame. rgb (H, W, 3) uint8 RGB; depth (H, W)\n"
          "float32 metres or uint16 raw (depth_scale mm per unit); K 3x3. Any camera and resolution:\n"
          "frames larger than the training crops are searched at the training scale (config zoom).\n"
          "roi: (x, y, width, height), a detector's box: the object is looked for there only\n"
          "(setRegionOfInterest). mask: (H, W) bool, a given segmentation (LineMOD protocol, an\n"
          "instance mask; setSegmentationMask). Both apply to this call only.\n"
          "Not finding the object is an answer (found False, reason set); bad input raises\n"
          "InvalidInput. Releases the GIL.")
      .def(
          "track",
          [](Estimator& e, py::handle rgb, py::handle depth, py::handle K, double depth_scale) {
            py::object keep_depth;
            const RgbdFrame frame = targetFrame(rgb, depth, K, depth_scale, "track", &keep_depth);
            if (!e.has_object) throw InvalidInput("track: no object (call register or load_embedding first)");
            TrackResult result;
            e.run([&](GamlPoseEstimation&) { result = e.tracker().track(frame); });
            return result;
          },
          py::arg("rgb"), py::arg("depth") = py::none(), py::arg("K") = py::none(), py::kw_only(),
          py::arg("depth_scale") = 1.0,
          "track(rgb, depth, K, *, depth_scale=1.0) -> Track\n"
          "track(frame) -> Track\n\n"
          "The next frame of a sequence (PoseTracker): the first frame, and any frame where the object\n"
          "is lost, gets a full estimate; the others a local search from the last pose (no network,\n"
          "about 2 ms). Needs the object's model points (register with a mesh, or an embedding that\n"
          "carries them). reset_track() starts a new sequence. Releases the GIL.")
      .def(
          "reset_track", [](Estimator& e) { e.resetTrack(); },
          "reset_track() -> None\n\nForget the last poses: the next track() makes a full estimate.")
      .def(
          "estimate_instances",
          [](Estimator& e, py::handle rgb, py::handle depth, py::handle K, int max_instances, double depth_scale) {
            py::object keep_depth;
            const RgbdFrame frame = targetFrame(rgb, depth, K, depth_scale, "estimate_instances", &keep_depth);
            if (!e.has_object) throw InvalidInput("estimate_instances: no object (call register or load_embedding first)");
            if (!keep_depth) keep_depth = py::none();
            std::vector<GamlPoseResult> results;
            e.run(
                [&](GamlPoseEstimation& est) {
                  est.setInputFrame(frame);
                  est.setRegionOfInterest(cv::Rect());
                  est.setSegmentationMask(cv::Mat());
                  results = est.estimateInstances(max_instances);
                },
                py::make_tuple(keep_depth).release().ptr(), true);
            return results;
          },
          py::arg("rgb"), py::arg("depth") = py::none(), py::arg("K") = py::none(), py::kw_only(),
          py::arg("max_instances") = 2, py::arg("depth_scale") = 1.0,
          "estimate_instances(rgb, depth, K, *, max_instances=2, depth_scale=1.0) -> list[Result]\n"
          "estimate_instances(frame, *, max_instances=2) -> list[Result]\n\n"
          "Up to max_instances copies of the registered object in one frame: the first Result is\n"
          "estimate()'s answer (found or not), then one per further copy found (config\n"
          "instance_min_score, instance_exclusion). Releases the GIL.")
      .def("__repr__", [](Estimator& e) {
        return "<pcl_gaml.Estimator model='" + e.model()->path + "'" + (e.has_object ? ", object registered" : "") + ">";
      });

  py::class_<MultiEstimator>(m, "MultiEstimator",
                             "MultiEstimator(model=None, **config)\n\n"
                             "Several registered objects in one frame: the frame's cloud, seeds and backbone are\n"
                             "computed once, then each object gets its own segmentation, keypoints and pose, the\n"
                             "same answer as an Estimator of it alone. Config keywords as Estimator's. Releases the\n"
                             "GIL while it runs.")
      .def(py::init([](py::handle model, const py::kwargs& kwargs) {
             const GamlPoseEstimationConfig config = configFrom(kwargs);
             if (!model.is_none() && !py::isinstance<Model>(model))
               badArgument("MultiEstimator: model", "a pcl_gaml.Model or None (the shipped model)", model);
             std::shared_ptr<Model> mo = model.is_none() ? loadModel(py::none(), py::none()) : model.cast<std::shared_ptr<Model>>();
             return std::make_unique<MultiEstimator>(mo, config);
           }),
           py::arg("model") = py::none())
      .def(
          "add",
          [](MultiEstimator& e, py::handle embedding, py::handle mesh) {
            learn::ObjectEmbedding emb = py::isinstance<learn::ObjectEmbedding>(embedding)
                                             ? embedding.cast<learn::ObjectEmbedding>()
                                             : learn::ObjectEmbedding::load(pathFrom(embedding, "add: embedding"));
            std::optional<ObjectModel> object;
            if (!mesh.is_none()) object = objectFrom(mesh, "add: mesh");
            return e.run([&](MultiObjectPoseEstimation& multi) { return multi.addObject(emb, object ? &*object : nullptr); });
          },
          py::arg("embedding"), py::arg("mesh") = py::none(),
          "add(embedding, mesh=None) -> int\n\n"
          "Adds a registered object (an Embedding, e.g. Estimator.register(...), or a path); returns its\n"
          "index, the position of its results.")
      .def("__len__", [](MultiEstimator& e) { return e.run([](MultiObjectPoseEstimation& multi) { return multi.size(); }); })
      .def(
          "estimate",
          [](MultiEstimator& e, py::handle rgb, py::handle depth, py::handle K, double depth_scale) {
            py::object keep;
            const RgbdFrame frame = targetFrame(rgb, depth, K, depth_scale, "MultiEstimator.estimate", &keep);
            return e.run([&](MultiObjectPoseEstimation& multi) {
              multi.setInputFrame(frame);
              return multi.estimate();
            });
          },
          py::arg("rgb"), py::arg("depth") = py::none(), py::arg("K") = py::none(), py::kw_only(),
          py::arg("depth_scale") = 1.0,
          "estimate(rgb, depth, K, *, depth_scale=1.0) -> list[Result]\n"
          "estimate(frame) -> list[Result]\n\n"
          "One Result per object, in the order added (found or not).")
      .def(
          "estimate_instances",
          [](MultiEstimator& e, py::handle rgb, py::handle depth, py::handle K, int max_instances, double depth_scale) {
            py::object keep;
            const RgbdFrame frame = targetFrame(rgb, depth, K, depth_scale, "MultiEstimator.estimate_instances", &keep);
            return e.run([&](MultiObjectPoseEstimation& multi) {
              multi.setInputFrame(frame);
              return multi.estimateInstances(max_instances);
            });
          },
          py::arg("rgb"), py::arg("depth") = py::none(), py::arg("K") = py::none(), py::kw_only(),
          py::arg("max_instances") = 2, py::arg("depth_scale") = 1.0,
          "estimate_instances(rgb, depth, K, *, max_instances=2, depth_scale=1.0) -> list[list[Result]]\n\n"
          "Per object, up to max_instances copies: the first Result found or not, the others found.")
      .def("__repr__", [](MultiEstimator& e) {
        return "<pcl_gaml.MultiEstimator model='" + e.model()->path + "', " +
               std::to_string(e.run([](MultiObjectPoseEstimation& multi) { return multi.size(); })) + " objects>";
      });
}

}  // namespace pcl_gaml::python
