#pragma once
// Flags shared by the commands that run the pipeline (register, estimate, eval, demo, bench).
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <memory>
#include <string>

#include "cli.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/learn/runtime.h"
#include "pcl_gaml/pipeline/gaml_pose_estimation.h"

namespace gaml_cli {

/// share/models/`file`, found beside the binary's share/ (build tree or install prefix).
std::string shippedModelPath(const std::string& file);
/// The shipped model (share/models/gaml_pbr_gnn.model)...
std::string defaultModelPath();
/// ...and the shipped model for camera frames (share/models/gaml_pbr_gnn_frames.model).
std::string defaultCameraFrameModelPath();

/// The camera of --K "fx,fy,cx,cy" for images of `rgb`'s size (file `rgb_path`) with depth in
/// units of `depth_scale` mm: UsageError naming `command` on a malformed --K, InvalidInput on
/// intrinsics that cannot belong to that image.
pcl_gaml::CameraIntrinsics cameraFromK(const std::string& command, const std::string& k, double depth_scale,
                                       const cv::Mat& rgb, const std::string& rgb_path);
/// A frame from a colour image and a 16-bit depth PNG: InvalidInput naming the file on a bad
/// one, or when their sizes disagree.
pcl_gaml::RgbdFrame loadFramePair(const std::string& command, const std::string& rgb, const std::string& depth,
                                  const std::string& k, double depth_scale);

inline void declarePipelineArgs(Args& args) {
  args.option("model", "", "model file (default: the shipped share/models/gaml_pbr_gnn.model)")
      .option("frame-model", "", "model file for camera frames (frames larger than the training crops), or none: "
                                 "--model for every frame (default: the shipped share/models/gaml_pbr_gnn_frames.model "
                                 "when --model is not given, else none)")
      .option("frame-model-passes", "coarse,regions",
              "camera frames, with a --frame-model: the passes that use it (coarse: over the whole frame; regions: "
              "the regions found, zoomed; given: a given box or mask, zoomed), a comma list or none")
      .option("frame-model-fallback", "on",
              "camera frames, with a --frame-model: on: when its search finds nothing, the same search with --model; off")
      .option("seeds", "1024", "seed points per frame")
      .option("context-seeds", "0", "seed points per context view when registering an object (0: --seeds)")
      .option("seed-normals", "local", "the seeds' normals: local (each seed's window summed directly) | pcl (PCL's "
                                       "whole-frame integral images, as before session 33; the same windows and values "
                                       "to the last bit of a component)")
      .option("k", "", "keypoint graph neighbours besides itself (default: the model's)")
      .flag("no-refine", "skip the Ceres refinement (report the SVD pose)")
      .flag("dense", "add the dense Ceres stage (model points against the segmented scene)")
      .option("search", "cube", "multi-start ICP of the model against the scene: none|flips|cube|off")
      .option("uniform-rotations", "144", "the search also starts from this many rotations spread over SO(3)")
      .option("refined-starts", "", "refine only this many of each position's rotated starts, the best after a short ICP (default: all)")
      .option("icp-iterations", "30", "rounds of each of the search's ICP refinements")
      .option("icp-points", "256", "scene points each of the search's ICP refinements uses at most")
      .option("icp-early-points", "0", "of those, the rounds before --abandon-round use at most this many (0: all of them; 64 was 26% faster but lost accuracy on validation)")
      .option("vote-starts", "32", "votes shifted to a mode by each keypoint's MeanShift, strided over all (0: every vote)")
      .option("decoded-points", "256", "of the object seeds (at most 400), the keypoint decoder and the votes take "
                                       "this many, drawn at random (256 was chosen on validation; 0: all)")
      .option("search-threads", "0", "threads of the dense search, the same answer on any count (0: up to --threads, "
                                     "as many as other processes leave cores free)")
      .option("network-threads", "0", "LibTorch threads of the network passes (0: up to --threads, as many as other "
                                      "processes leave cores free; answers then agree to rounding, not to the bit, as "
                                      "the load changes)")
      .flag("exact-correspondences", "the search's ICP uses the kd-tree, not the voxel grid (slower)")
      .flag("no-warm-up", "do not run the network once on a synthetic frame at start-up (the first frame then pays "
                          "the process's first touch of its buffers, about 80 ms; the answers are the same; gaml register and a "
                          "single-frame gaml estimate never warm up, since there it only adds time)")
      .option("heap-reserve", "128", "MB of heap touched at start-up and kept, with the warm-up, so that later frames "
                                     "take their network buffers from pages already in the process (0: none; the "
                                     "answers are the same)")
      .option("colour-weight", "1", "weight of the context colours in the search's score (0: geometry only)")
      .option("colour-tolerance", "0.12", "chromaticity difference (L1) counted as a colour mismatch")
      .option("see-through", "1", "weight of the see-through check (model over farther depth) in the search's score (0: off)")
      .option("colour-gate", "0.05", "drop segmented seeds whose colour is this far from all the object showed (0: off)")
      .option("absent-colour-below", "0.15", "'not here' when fewer than this share of the segmented seeds have the object's colours, in a frame at the training scale (0: off)")
      .option("min-confidence", "0", "'not here' when the answer's confidence is below this, for frames that may not hold the object (0.09 was chosen on validation; 0: off)")
      .option("taken-surface-share", "0.3", "several objects per call: 'not here' when this share of an answer's depth-confirmed surface lies on a more confident other object's answer (0.3 was chosen on validation; 0: off)")
      .option("taken-seeds-share", "0.5", "several objects per call: 'not here' without a search when this share of an object's segmented seeds lies on an earlier object's answer of confidence --taken-seeds-confidence or more, in frames at the training scale (0.5 was chosen on validation; 0: off)")
      .option("taken-seeds-confidence", "0.5", "the least confidence of an earlier answer whose surface --taken-seeds-share looks at")
      .option("defer-search-below", "0.2", "several objects per call, with --taken-seeds-share: an object whose first search scores below this waits for the later objects before its second pass, which their confident answers on its seeds spare (0.2 was chosen on validation; 0: off)")
      .option("resegment-below", "1", "search again on the seeds near the first pose when it scored below this (0: off; 1: all but perfect scores)")
      .option("resegment-distance", "0.05", "second pass: seeds within this x diameter of the posed model become the segmentation")
      .option("resegment-search", "cube", "rotation starts of the second pass's search: none|flips|cube")
      .option("resegment-uniform-rotations", "144", "the second pass's search also starts from this many rotations spread over SO(3)")
      .option("camera-frame-uniform-rotations", "-1", "a camera frame's searches start from this many rotations spread over SO(3) in both passes (-1: --uniform-rotations and --resegment-uniform-rotations, as crops; 72 made a VGA validation frame about a fifth faster but lost 10 right answers of 288 from the mesh)")
      .option("keypoint-weight", "0.8", "weight of the voted keypoints' disagreement with a pose (in diameters) in the search's score (0: off)")
      .option("switch-margin", "0.03", "another start must beat the refined start pose by this much score to replace it")
      .option("mesh-switch-margin", "0", "--switch-margin for an object registered from its mesh alone (gaml register --mesh, "
                                         "eval --context-from-mesh; 0 was chosen on validation); negative: --switch-margin for every object")
      .option("abandon-margin", "0.35", "the search stops a start whose inliers trail the best's by this much after 10 ICP rounds (0: off)")
      .option("abandon-round", "10", "ICP round at which --abandon-margin is checked")
      .option("accept-score", "inf", "the search stops trying rotations at the start's position once a pose scores this much (inf: never)")
      .flag("uniform-at-clusters", "the uniform rotations also start at each scene cluster's position")
      .option("line-of-sight", "-0.2,-0.1,0.1,0.2",
              "second pass: also ICP from its pose moved by these x diameter along the line of sight (comma list; none: off)")
      .option("zoom", "on", "on: frames larger than the training crops are searched at the training scale (coarse pass, "
                            "candidate regions, zoomed frames); off: every frame as it is")
      .option("coarse-seeds", "4096", "camera frames: seeds of the coarse pass over the whole frame (0: --seeds)")
      .option("coarse-threshold", "0.5", "camera frames: object probability for a coarse seed to count towards a region")
      .option("coarse-colours", "on", "camera frames: on: the coarse pass's seeds are drawn among the object's colours; off: anywhere")
      .option("regions", "3", "camera frames: candidate regions estimated at most")
      .option("region-accept", "0.4", "camera frames: a region whose dense-search score reaches this ends the search "
                                     "(0.4 was chosen on validation; 0.6 before session 27)")
      .option("region-full-searches", "3", "camera frames: the full search runs on this many of the best-ranked regions, the next while the best scores below --region-accept")
      .option("coarse-retry", "whole-frame", "camera frames: when the coarse pass finds no region or the best answer scores below "
                                     "--coarse-retry-below, a second coarse pass on other seeds: whole-frame (not only the "
                                     "object's colours) | resample (the same pixels) | off")
      .option("coarse-retry-below", "0.2", "camera frames: the score below which --coarse-retry runs")
      .option("coarse-retry-threshold", "0.3", "camera frames: --coarse-threshold of the second coarse pass")
      .option("surface-regions", "3", "camera frames, with --coarse-retry on: when the answer still scores below "
                                      "--coarse-retry-below, up to this many more regions from the geometry (the dominant "
                                      "planes out, clusters of the object's size on them; 0: off)")
      .option("region-box", "1", "camera frames: a coarse region's object seeds lie in a square of this x its projected "
                                 "diameter (0: the whole zoomed window)")
      .option("region-snap", "on", "camera frames: on: a coarse region lying in a cluster of the frame's geometry "
                                    "(off the dominant planes, of the object's size) takes the cluster's box; first: "
                                    "the first coarse pass's regions only; off")
      .option("surface-stride", "6", "camera frames: the clusters of the frame's geometry (--region-snap, "
                                     "--surface-regions) use every this-many-th pixel in both directions")
      .option("refocus", "better", "camera frames: the answer looked at again in a window of its own (zoomed on its "
                                 "centre, seeds inside its projected box): better (kept when it scores higher) | always "
                                 "(kept when found) | off")
      .option("region-support-weight", "0.1", "camera frames: regions are ranked by their answers' scores plus this x "
                                            "their share of the largest support (object seeds that proposed them); 0: "
                                            "the scores alone")
      .option("refocus-margin", "0.1", "camera frames, --refocus: the answer's box grows by this x its projected diameter "
                                       "on each side")
      .option("refocus-below", "inf", "camera frames, --refocus: only an answer scoring below this is looked at "
                                      "again (inf: every answer)")
      .option("region-radius", "0.5", "camera frames: coarse object seeds within this x diameter form a region")
      .option("symmetries", "off", "on: the dense search treats poses equal up to the object's symmetries as one "
                                   "(better MSSD, worse plain ADD on textured objects); off")
      .option("network-math", "onednn", "the network passes' products: onednn (float32 through oneDNN) | float32 "
                                        "(LibTorch's BLAS, as before session 29) | mixed (the keypoint decoder in "
                                        "bfloat16, the rest onednn) | bfloat16 (every MLP in bfloat16 through oneDNN)")
      .option("threads", "2", "LibTorch threads (under mpirun at most the cores / ranks on this machine)")
      .option("seed", "0", "seed of seed sampling");
}

inline pcl_gaml::registration::RotationHypotheses hypotheses(const std::string& name) {
  using pcl_gaml::registration::RotationHypotheses;
  if (name == "cube") return RotationHypotheses::kCube;
  if (name == "flips") return RotationHypotheses::kFlips;
  if (name == "none") return RotationHypotheses::kNone;
  throw UsageError("rotation starts must be none, flips or cube (or off for --search), got '" + name + "'");
}

/// Loads the model (exit 1 with the file named when it is bad) and builds the estimator.
/// `frames_follow` false: the command estimates one frame at most (gaml register, a single-frame
/// gaml estimate), so the start-up warm-up could only add time (about 90 ms on this machine)
/// and is skipped.
inline std::shared_ptr<pcl_gaml::GamlPoseEstimation> makeEstimator(const Args& args, bool frames_follow = true) {
  pcl_gaml::learn::configureRuntime(threadsPerProcess(args.integer("threads")));
  {
    using pcl_gaml::learn::NetworkMath;
    NetworkMath math;
    try {
      math = pcl_gaml::learn::networkMathFromName(args.str("network-math"));
    } catch (const pcl_gaml::InvalidInput& e) {
      throw UsageError(std::string("--network-math: ") + e.what());
    }
    if ((math == NetworkMath::kMixed || math == NetworkMath::kBFloat16) && !pcl_gaml::learn::hasNativeBFloat16())
      std::cerr << "gaml: warning: --network-math " << args.str("network-math")
                << ": this CPU has no AVX-512 BF16, so bfloat16 products may be slower than onednn's\n";
    pcl_gaml::learn::setNetworkMath(math);
  }
  const std::string path = args.str("model").empty() ? defaultModelPath() : args.str("model");
  auto model = std::make_shared<pcl_gaml::learn::GamlModel>(pcl_gaml::learn::GamlModel::load(path));
  if (!args.str("k").empty()) model->setGraphNeighbours(args.integer("k"));
  pcl_gaml::GamlPoseEstimationConfig c;
  c.seeds.num_seeds = args.integer("seeds");
  c.context_seeds = args.integer("context-seeds");
  if (args.str("seed-normals") != "local" && args.str("seed-normals") != "pcl")
    throw UsageError("--seed-normals must be local or pcl, not '" + args.str("seed-normals") + "'");
  c.seeds.local_normals = args.str("seed-normals") == "local";
  if (c.seeds.num_seeds < 16 || c.context_seeds < 0 || (c.context_seeds > 0 && c.context_seeds < 16))
    throw UsageError("--seeds must be at least 16 and --context-seeds 0 or at least 16");
  c.pose.refine = !args.on("no-refine");
  c.pose.refinement.dense = args.on("dense");
  const std::string search = args.str("search");
  c.pose.dense_search = search != "off";
  c.pose.search.hypotheses = hypotheses(search == "off" ? "none" : search);
  c.resegment_hypotheses = hypotheses(args.str("resegment-search"));
  c.pose.search.uniform_rotations = args.integer("uniform-rotations");
  c.resegment_uniform_rotations = args.integer("resegment-uniform-rotations");
  if (c.pose.search.uniform_rotations < 0 || c.resegment_uniform_rotations < 0)
    throw UsageError("--uniform-rotations and --resegment-uniform-rotations must be >= 0");
  c.camera_frame_uniform_rotations = args.integer("camera-frame-uniform-rotations");
  if (c.camera_frame_uniform_rotations < -1) throw UsageError("--camera-frame-uniform-rotations must be -1 or >= 0");
  c.pose.search.uniform_rotations_at_clusters = args.on("uniform-at-clusters");
  c.pose.search.abandon_margin = args.real("abandon-margin");
  c.pose.search.switch_margin = args.real("switch-margin");
  c.mesh_switch_margin = args.real("mesh-switch-margin");
  if (!std::isfinite(c.mesh_switch_margin)) throw UsageError("--mesh-switch-margin must be a finite number");
  c.pose.search.abandon_check_round = args.integer("abandon-round");
  c.pose.search.accept_score = args.str("accept-score") == "inf" ? std::numeric_limits<double>::infinity()
                                                                 : args.real("accept-score");
  if (c.pose.search.abandon_check_round < 0 || std::isnan(c.pose.search.accept_score))
    throw UsageError("--abandon-round must be >= 0 and --accept-score a number or inf");
  c.pose.search.fast_correspondences = !args.on("exact-correspondences");
  c.warm_up = frames_follow && !args.on("no-warm-up");
  c.heap_reserve_mb = args.integer("heap-reserve");
  if (c.heap_reserve_mb < 0 || c.heap_reserve_mb > (1 << 20))
    throw UsageError("--heap-reserve must be between 0 and 1048576 MB, got " + args.str("heap-reserve"));

  c.pose.search.iterations = args.integer("icp-iterations");
  c.pose.search.max_scene_points = args.integer("icp-points");
  c.pose.search.early_scene_points = args.integer("icp-early-points");
  if (c.pose.search.early_scene_points < 0) throw UsageError("--icp-early-points must be >= 0 (0: all)");
  c.pose.clustering.mean_shift.max_starts = args.integer("vote-starts");
  if (c.pose.clustering.mean_shift.max_starts < 0) throw UsageError("--vote-starts must be >= 0 (0: every vote)");
  c.predict.max_decoded_points = args.integer("decoded-points");
  if (c.predict.max_decoded_points < 0) throw UsageError("--decoded-points must be >= 0 (0: all object seeds)");
  if (c.pose.search.iterations < 1 || c.pose.search.max_scene_points < 3)
    throw UsageError("--icp-iterations must be >= 1 and --icp-points >= 3");
  c.search_threads = args.integer("search-threads");
  if (c.search_threads < 0) throw UsageError("--search-threads must be >= 0");
  c.network_threads = args.integer("network-threads");
  if (c.network_threads < 0) throw UsageError("--network-threads must be >= 0");
  if (!args.str("refined-starts").empty()) c.pose.search.refined_starts = args.integer("refined-starts");
  c.line_of_sight_shifts.clear();
  if (args.str("line-of-sight") != "none")
    for (const std::string& f : args.list("line-of-sight")) {
      char* end = nullptr;
      const double v = std::strtod(f.c_str(), &end);
      if (f.empty() || *end != '\0' || !std::isfinite(v))
        throw UsageError("--line-of-sight: '" + f + "' is not a number (a comma list of diameters, or none)");
      c.line_of_sight_shifts.push_back(v);
    }
  c.pose.search.colour_weight = args.real("colour-weight");
  c.pose.search.colour_tolerance = args.real("colour-tolerance");
  if (!(c.pose.search.colour_weight >= 0) || !(c.pose.search.colour_tolerance > 0))
    throw UsageError("--colour-weight must be >= 0 and --colour-tolerance > 0");
  c.pose.search.see_through_weight = args.real("see-through");
  c.pose.search.keypoint_weight = args.real("keypoint-weight");
  if (!(c.pose.search.keypoint_weight >= 0)) throw UsageError("--keypoint-weight must be >= 0");
  if (!(c.pose.search.see_through_weight >= 0)) throw UsageError("--see-through must be >= 0");
  c.colour_gate_tolerance = args.real("colour-gate");
  if (!(c.colour_gate_tolerance >= 0)) throw UsageError("--colour-gate must be >= 0");
  c.resegment_below = args.real("resegment-below");
  c.absent_colour_below = args.real("absent-colour-below");
  if (!(c.absent_colour_below >= 0 && c.absent_colour_below <= 1))
    throw UsageError("--absent-colour-below must be in [0, 1]");
  c.min_confidence = args.real("min-confidence");
  if (!(c.min_confidence >= 0 && c.min_confidence <= 1)) throw UsageError("--min-confidence must be in [0, 1]");
  c.taken_surface_share = args.real("taken-surface-share");
  if (!(c.taken_surface_share >= 0 && c.taken_surface_share <= 1))
    throw UsageError("--taken-surface-share must be in [0, 1]");
  c.taken_seeds_share = args.real("taken-seeds-share");
  if (!(c.taken_seeds_share >= 0 && c.taken_seeds_share <= 1)) throw UsageError("--taken-seeds-share must be in [0, 1]");
  c.taken_seeds_min_confidence = args.real("taken-seeds-confidence");
  if (!(c.taken_seeds_min_confidence >= 0 && c.taken_seeds_min_confidence <= 1))
    throw UsageError("--taken-seeds-confidence must be in [0, 1]");
  c.defer_search_below = args.real("defer-search-below");
  if (!(c.defer_search_below >= 0 && c.defer_search_below <= 1))
    throw UsageError("--defer-search-below must be in [0, 1]");
  c.relative_resegment_distance = args.real("resegment-distance");
  if (!(c.relative_resegment_distance > 0)) throw UsageError("--resegment-distance must be > 0");
  c.colour_check = c.pose.search.colour_weight > 0 || c.colour_gate_tolerance > 0;
  auto onOff = [&args](const std::string& name) {
    const std::string v = args.str(name);
    if (v != "on" && v != "off") throw UsageError("--" + name + " must be on or off, got '" + v + "'");
    return v == "on";
  };
  c.use_symmetries = onOff("symmetries");
  c.view_scale.enabled = onOff("zoom");
  c.coarse_seeds = args.integer("coarse-seeds");
  c.coarse_object_threshold = static_cast<float>(args.real("coarse-threshold"));
  c.coarse_colour_seeds = onOff("coarse-colours");
  c.regions.max_regions = args.integer("regions");
  c.region_accept_score = args.real("region-accept");
  c.region_full_searches = args.integer("region-full-searches");
  if (c.region_full_searches < 1)
    throw UsageError("--region-full-searches must be at least 1, got " + std::to_string(c.region_full_searches));
  try {
    c.coarse_retry = pcl_gaml::GamlPoseEstimationConfig::coarseRetryFromName(args.str("coarse-retry"));
  } catch (const pcl_gaml::InvalidInput& e) {
    throw UsageError(std::string("--coarse-retry: ") + e.what());
  }
  c.coarse_retry_below = args.real("coarse-retry-below");
  c.coarse_retry_threshold = static_cast<float>(args.real("coarse-retry-threshold"));
  c.surface_regions = args.integer("surface-regions");
  if (c.surface_regions < 0) throw UsageError("--surface-regions must be >= 0, got " + std::to_string(c.surface_regions));
  c.region_box = args.real("region-box");
  if (!(c.region_box >= 0)) throw UsageError("--region-box must be >= 0");
  const std::string snap = args.str("region-snap");
  if (snap != "on" && snap != "first" && snap != "off")
    throw UsageError("--region-snap must be on, first or off, got '" + snap + "'");
  c.region_snap = snap != "off";
  c.region_snap_retry = snap == "on";
  try {
    c.refocus = pcl_gaml::GamlPoseEstimationConfig::refocusFromName(args.str("refocus"));
  } catch (const pcl_gaml::InvalidInput& e) {
    throw UsageError(std::string("--refocus: ") + e.what());
  }
  c.refocus_margin = args.real("refocus-margin");
  c.region_support_weight = args.real("region-support-weight");
  if (!(c.region_support_weight >= 0)) throw UsageError("--region-support-weight must be >= 0");
  if (!(c.refocus_margin >= 0)) throw UsageError("--refocus-margin must be >= 0");
  c.refocus_below = args.str("refocus-below") == "inf" ? std::numeric_limits<double>::infinity()
                                                       : args.real("refocus-below");
  if (std::isnan(c.refocus_below)) throw UsageError("--refocus-below must be a number or inf");
  c.surface.pixel_stride = args.integer("surface-stride");
  if (c.surface.pixel_stride < 1) throw UsageError("--surface-stride must be at least 1");
  c.regions.radius = args.real("region-radius");
  if (c.coarse_seeds < 0 || c.regions.max_regions < 1 || !(c.regions.radius > 0))
    throw UsageError("--coarse-seeds must be >= 0, --regions >= 1 and --region-radius > 0");
  try {
    c.frame_model_passes = pcl_gaml::GamlPoseEstimationConfig::frameModelPassesFromName(args.str("frame-model-passes"));
  } catch (const pcl_gaml::InvalidInput& e) {
    throw UsageError(std::string("--frame-model-passes: ") + e.what());
  }
  c.frame_model_fallback = onOff("frame-model-fallback");
  c.seed = static_cast<unsigned>(args.integer("seed"));
  auto estimator = std::make_shared<pcl_gaml::GamlPoseEstimation>(model, c);
  std::string frames = args.str("frame-model");
  if (frames.empty()) frames = args.str("model").empty() ? defaultCameraFrameModelPath() : "none";
  if (frames != "none") {
    auto frame_model = std::make_shared<pcl_gaml::learn::GamlModel>(pcl_gaml::learn::GamlModel::load(frames));
    if (!args.str("k").empty()) frame_model->setGraphNeighbours(args.integer("k"));
    try {
      estimator->setCameraFrameModel(frame_model);
    } catch (const pcl_gaml::InvalidInput& e) {
      throw pcl_gaml::InvalidInput(frames + ": " + e.what());
    }
  }
  return estimator;
}

}  // namespace gaml_cli
