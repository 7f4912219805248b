#pragma once
/// \file gaml_pose_estimation.h
/// The whole GAML pipeline in the PCL idiom: context (or a saved object embedding) + target
/// frame or organized cloud -> pose, confidence, segmented indices and voted keypoints.
#include <chrono>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pcl_gaml/annotated_view.h"
#include "pcl_gaml/filters/rgbd_to_cloud.h"
#include "pcl_gaml/learn/frame_seeds.h"
#include "pcl_gaml/learn/model.h"
#include "pcl_gaml/pipeline/claimed_surface.h"
#include "pcl_gaml/pipeline/frame_zoom.h"
#include "pcl_gaml/pipeline/object_regions.h"
#include "pcl_gaml/pipeline/surface_regions.h"
#include "pcl_gaml/registration/keypoint_pose_estimator.h"

namespace pcl_gaml {

struct GamlPoseEstimationConfig {
  /// Defined in the .cpp: with the members' defaults inlined into every caller, GCC 12 warns
  /// (wrongly) that a temporary config's vectors may be used uninitialized.
  GamlPoseEstimationConfig();
  /// The pipeline's seeds; `seeds.local_normals` is true here (the seeds' normals summed
  /// over each seed's own window, about 1 ms less per crop and 11 less per VGA frame in
  /// gaml bench;
  /// false: PCL's whole-frame integral images, every answer before session 33).
  learn::FrameSeedsConfig seeds;
  learn::PredictOptions predict;
  registration::KeypointPoseEstimatorConfig pose;
  /// Fewer seeds segmented as the object than this: "object not found".
  int min_object_points = 20;
  /// The constructor (and setCameraFrameModel) run the model once on a synthetic frame at
  /// these seeds and decoded points (learn::GamlModel::warmUp; once per model object), so
  /// that the first registration and the first frame do not pay the process's first touch
  /// of its buffers and oneDNN's kernels (about 80 ms of gaml bench's first crop). The cost
  /// moves, it does not go: construction takes about 125 ms longer on this project's
  /// machine (about 155 with both shipped models). The answers are the same either way. False: the first calls pay it
  /// (the better choice for a process that estimates one frame and stops).
  bool warm_up = true;
  /// With warm_up, the constructor first grows the process's heap by this many MB of pages
  /// touched now and kept (learn::reserveHeap; once per process), so that a frame whose
  /// network buffers fit nowhere in the freed heap, as the first after a registration, takes
  /// pages already in the process instead of faulting fresh ones in (gaml bench: crop frames
  /// of 15-45 ms of network time instead of about 11). Construction takes longer (105-135 ms
  /// at 128 MB on this project's machine, less where the kernel gives huge pages) and the
  /// process keeps that much more resident. The answers are the same. 0: no reserve.
  int heap_reserve_mb = 128;
  /// Model points sampled for the dense stages (pose.dense_search, pose.refinement.dense).
  /// Dense enough that a scene point on the surface is within ~1% of the diameter of one.
  int dense_model_points = 2000;
  /// setContext() also records the context views' colours on the model points (and in the
  /// embedding, so a saved one keeps them), and the dense search then checks the target's
  /// colours against them (pose.search.colour_*). Embeddings without colours: no check.
  bool colour_check = true;
  /// Appearance gate on the segmentation (with colours, not with a given mask): segmented
  /// seeds whose chromaticity is farther than this (Euclidean) from every colour the context
  /// views showed on the object are dropped, as long as `colour_gate_min_kept` of them stay.
  /// An occluder or neighbour the network took along rarely shares the object's colours.
  /// 0 turns the gate off.
  double colour_gate_tolerance = 0.05;
  double colour_gate_min_kept = 0.3;
  /// "Not here": when fewer than this share of the segmented seeds have the object's colours
  /// (GamlPoseResult::colour_match), the object is reported not found before its keypoints
  /// are decoded and its pose searched. With several objects in a frame
  /// (MultiObjectPoseEstimation), an absent one then costs little more than its
  /// segmentation. Chosen on validation (scripts/absent_objects, DESIGN.md): the right poses
  /// had at least 0.55 of their segmented seeds in colour on the PBR objects and 0.28 under
  /// occlusion (an occluder's seeds dilute them); 0.15 turned away 46% of the absent objects
  /// that reached the search (each PBR target beside 4 absent objects), 0.4 60% but lost
  /// 12 of 78 right poses under occlusion. Not applied with a given mask, in the coarse pass,
  /// or in a region zoomed from a camera frame: the segmentation is less precise there, and
  /// on VGA validation even 0.2 lost a right pose. 0: off.
  double absent_colour_below = 0.15;
  /// "Not here" after the search: a first answer whose confidence (below) is under this is
  /// reported not found. For frames that may not hold the object, e.g. several registered
  /// objects per frame: an object that is not there still gets a pose fitted to the seeds its
  /// segmentation took (mostly another object's), and with colours alike it passes
  /// absent_colour_below. `gaml eval --absent-targets 4` measured such a pose for 48% (PBR),
  /// 65% (occlusion) and 94% (VGA) of the absent objects on the test sets (seed 3). 0.09,
  /// chosen on the validation sets (at most 1% of the right answers lost: 5 of 584, and 454 of
  /// 596 absent objects' poses turned away), keeps 36 of 138, 42 of 187 and 119 of 271 of them
  /// there for 2, 3 and 0 of 288 targets' right answers lost: more than the one target per row
  /// allowed for a default, so it is an option (DESIGN.md, "Several objects"). 0: off. A
  /// dense-search score threshold alone (0.26) did worse: 54, 62 and 158 kept for 6, 4 and 2.
  double min_confidence = 0.0;
  /// The confidence of an answer the dense search scored: 1 / (1 + exp(-(confidence_bias +
  /// confidence_score_weight x score + confidence_visible_weight x visible_support))), the
  /// chance that such an answer is right (ADD < 0.1 d). Fitted by logistic regression on the
  /// validation sets (seed 2: 1454 answers on PBR, occlusion and VGA frames, the targets' and
  /// those of objects not in the image, `gaml eval --absent-targets 4`). Ranked by it, the
  /// right answers' average precision among all reported on the test sets (seed 3) is
  /// 0.779, against 0.752 from the score alone and 0.676 for the confidence before session
  /// 23 (support x inliers, which ranks an absent object's pose like a right one)
  /// (DESIGN.md, "Several objects"). confidence_score_weight 0: that older confidence.
  double confidence_bias = -9.771;
  double confidence_score_weight = 7.202;
  double confidence_visible_weight = 7.504;
  /// Several objects in one call (MultiObjectPoseEstimation): an answer of which at least
  /// this share of the confirmed surface lies on a more confident answer of another object
  /// is "not here" (shared_surface.h: one pixel's depth shows one surface). Chosen on the
  /// validation sets (seed 2; `gaml eval --absent-targets 4 --joint`: each image of another
  /// object estimated for it and for its own object in one call), the most absent objects'
  /// poses turned away for at most 1% of the own objects' right answers: 0.3 (0.5, 0.7 turn
  /// away fewer). On the test sets (seed 3) the absent objects' poses fall from 69.0% to 36.1%
  /// of such images (PBR 47.9 -> 7.6%, occlusion 64.9 -> 30.2%, VGA 94.1 -> 70.5%) for 2 of
  /// 559 right answers (DESIGN.md, "Several objects"). One object per call never uses it. 0: off.
  double taken_surface_share = 0.3;
  /// Several objects in one call, before a search: an object of which at least this share of
  /// the segmented seeds (GamlPoseResult::segmented_pixels) lies on the surface of an earlier
  /// object's answer (setTakenSurfaces; MultiObjectPoseEstimation passes those of confidence
  /// >= taken_seeds_min_confidence, and estimates the objects in order of presence()) is "not
  /// here" without its search: its seeds are that object's. In a frame at the training scale
  /// only: a camera frame's region skipped would send the search to the next region, whose
  /// pose elsewhere then stays. Chosen on the validation sets (seed 2, `gaml eval
  /// --absent-targets 4 --joint`, of {0.5, 0.7} x {0.5, 0.7, 0.9}: the most absent objects'
  /// searches skipped for at most 1% of the own objects' right answers lost in the worst
  /// order). On the test sets (seed 3), in presence order: the absent objects' searches 596 ->
  /// 467 (PBR 138 -> 51, occlusion 187 -> 145), none of 557 right answers lost (DESIGN.md,
  /// "Several objects"). One object per call never uses it. 0: off.
  double taken_seeds_share = 0.5;
  double taken_seeds_min_confidence = 0.5;
  /// Several objects in one call, in a frame at the training scale, with taken_seeds_share:
  /// an object whose first search (firstSearch()) scores below this waits for the objects
  /// after it before its second pass; when their confident answers then take its seeds it is
  /// "not here" without that pass (GamlPoseResult::deferred). Chosen on the validation sets
  /// (seed 2, PBR and occlusion, `--joint`; of 0.2 / 0.3 / 0.4 the most second passes spared
  /// for at most 1 right answer lost and 2 absent poses more: 0.2, 26 spared for 1 lost). On
  /// the test sets (seed 3) no right answer lost, 31 second passes spared; `gaml bench`'s
  /// three objects 1.70-1.75x one -> 1.64-1.69x. Deferring on the quick search instead (no
  /// uniform rotations) lost 3 right answers on validation (DESIGN.md, "Several objects").
  /// One object per call never uses it. 0: off.
  double defer_search_below = 0.2;
  /// Second pass when the dense search's score is below this: the seeds within
  /// relative_resegment_distance x diameter of the posed model (and of the object's colours)
  /// become the segmentation, and the search runs again on them from the first pose,
  /// with `resegment_hypotheses` rotation starts. 0 turns it off. The default 1 runs it
  /// for every search short of a perfect score: on validation 0.8 / 0.9 / always gave
  /// ADD-0.1d 64.9 / 65.4 / 66.2 % (PBR intra) and 44.7 / 45.2 / 45.6 (occlusion intra),
  /// for 99 / 105 / 114 ms per frame.
  double resegment_below = 1.0;
  double relative_resegment_distance = 0.05;
  /// pose.search.switch_margin for an object registered from views rendered from its mesh
  /// alone (learn::ContextSource::kMesh); negative: pose.search.switch_margin for every
  /// object. The margin keeps the keypoints' pose against another start that scores a little
  /// higher, but from rendered views the keypoints point the object the wrong way round more
  /// often: on validation, 0 gave 10 more right answers of 288 from the mesh on VGA frames
  /// (1 fewer on the crops), and on annotated objects 20 fewer of 864 (DESIGN.md).
  double mesh_switch_margin = 0.0;
  registration::RotationHypotheses resegment_hypotheses = registration::RotationHypotheses::kCube;
  /// The second pass's uniform rotation starts (pose.search.uniform_rotations is the first's).
  /// Under occlusion they matter most here: without them, occlusion validation fell from
  /// 46.5 / 60.0 % to 43.0 / 48.3.
  int resegment_uniform_rotations = 144;
  /// A camera frame's searches (its regions' first and second passes, its answer's own
  /// window) start from this many uniform rotations in both passes instead; crops keep the
  /// two above. -1: the crops' counts. Measured on VGA validation (session 32, DESIGN.md):
  /// 72 made a frame about a fifth faster and lost 10 right answers of 288 from the mesh
  /// alone, 48 lost 5 from annotated views and 9 from the mesh, so it stays an option.
  int camera_frame_uniform_rotations = -1;
  /// Second pass: then also ICP from its pose moved by these x diameter along the line of
  /// sight (DensePoseSearch::searchAlongLineOfSight). Empty: off.
  std::vector<double> line_of_sight_shifts = {-0.2, -0.1, 0.1, 0.2};
  /// Model points farther than this x diameter from every context pixel stay "unseen".
  double relative_colour_distance = 0.02;
  /// Fewer context views than this is refused (the model was meta-trained on 2..8).
  int min_context_views = 2;
  /// Seeds per context view in setContext (0: seeds.num_seeds). The backbone and the context
  /// encoder cost about in proportion: 512 instead of 1024 registers from 8 views 1.6x faster,
  /// for 5-7 points of cross-category ADD-0.1d on the PBR test sets (DESIGN.md, "Speed of
  /// the dense search, and tracking"), so the default keeps the targets' count.
  int context_seeds = 0;
  /// Threads preparing the context views' clouds and seeds in setContext (0: as many as
  /// LibTorch was given, learn::runtimeThreads()). The embedding is the same for any count.
  int context_workers = 0;
  /// Threads of the dense search, first and second pass (pose.search.threads is replaced by
  /// this). The answer is the same for any count (DensePoseSearchConfig::threads). 0: as
  /// many of LibTorch's threads as other processes leave cores free, measured as the frames
  /// go (threadsForCurrentLoad, machine_load.h). On an idle 2-core machine 2 threads took a
  /// crop's pose stage from 64-68 to 51-54 ms; beside a CPU-bound process on each core, 2
  /// threads made the frame slower (229-239 ms against 198-209: the network slowed more than
  /// the search gained), so the default takes the second core only when it is free.
  int search_threads = 0;
  /// LibTorch threads of the network passes in estimate() and setContext() (the backbone,
  /// segmentation, decoder and context encoder). 0: as many of learn::runtimeThreads() as
  /// other processes leave cores free (threadsForCurrentLoad), as search_threads: beside a
  /// CPU-bound process on each core of this 2-core machine a team of 2 waits for the core it
  /// does not get (the loaded network 74-99 ms with 2 threads always, 49-53 ms following the
  /// load, 27 idle; session 22). Unlike the search's, the network's outputs round differently
  /// on 1 and 2 threads (OpenBLAS), so with 0 an answer can differ in its last bits as the
  /// load changes (tested to agree within 1e-3 d); n > 0: n threads whatever the load, and
  /// answers the same to the bit.
  int network_threads = 0;
  /// Seed of seed sampling (and of the object-point subsample): same seed, same answer.
  unsigned seed = 0;
  /// The object's symmetries (ObjectModel::symmetry: detected from its mesh, or BOP's
  /// models_info) make the dense search treat poses equal up to a symmetry as one: starts
  /// that differ by a symmetry are merged, and the keypoint prior takes the nearest
  /// symmetric equivalent of the votes (DensePoseSearch::setSymmetries). Off by default:
  /// detected symmetries are geometric, and on textured objects the colours and the votes
  /// still tell the turns apart, which plain ADD rewards. On the PBR validation objects it
  /// gave ADD-0.1d 68.0 / 83.3 against 76.3 / 83.3 without, but MSSD-0.1d 85.1 / 88.3
  /// against 82.9 / 88.3: turn it on where only the shape counts (plain industrial parts,
  /// BOP's MSSD).
  bool use_symmetries = false;
  /// Any camera, any resolution: the training scale, and when a frame (target or context
  /// view) is zoomed to it. A frame already at it (the training crops) is used as it is.
  ViewScaleConfig view_scale;
  /// The coarse pass over a frame not at the training scale: its object seeds become up to
  /// regions.max_regions candidate regions, best first. Each gets a frame zoomed to the
  /// training scale and its own network pass; with several, a quick search (no uniform
  /// starts, no second pass) ranks them, stopping at the first that scores
  /// region_accept_score; the full search then runs on the best. None found: "not found".
  /// (0.4 since session 27, chosen on VGA validation: 0.6 before; a VGA frame in gaml bench
  /// 306-313 -> 214 ms.)
  ObjectRegionConfig regions;
  double region_accept_score = 0.4;
  /// The full search runs on this many of the regions the quick search ranked best, the next
  /// only while the best full answer scores below region_accept_score; the best full answer
  /// is kept (1: the quick ranking alone decides). On VGA validation 2 placed 4 more of 144
  /// targets at the object than 1 (ADD-0.1d 44.7 / 60.0 -> 47.4 / 66.7), for about 1.3x the
  /// pose stage's time; 3 gave the same ADD-0.1d then (DESIGN.md, "Real camera frames"), but
  /// with region_snap (session 17, 288 targets) 3 placed 246 at the object instead of 241
  /// (57.5 / 70.0 against 55.7 / 70.0) for 13% more time per frame.
  int region_full_searches = 3;
  /// A second coarse pass when the first is not convincing: when the coarse pass found no
  /// region, or the best full answer scores below coarse_retry_below, the coarse pass runs
  /// again on another sample of seeds at coarse_retry_threshold (kWholeFrame: over the whole
  /// frame, not only the object's colours; kResample: among the same pixels), its regions a
  /// diameter or more from the first's are ranked and searched the same way, and its answer
  /// replaces the first only when it scores coarse_retry_below itself and better. kOff: one
  /// coarse pass. A given region or mask never retries. On VGA validation (144 targets)
  /// kWholeFrame at 0.3 placed 2 more targets at the object (110 -> 112; ADD-0.1d 47.4 / 66.7
  /// -> 48.2 / 66.7; a pose in 141 instead of 139) and changed no other answer, for a second
  /// pass on about a fifth of the frames (32 of 144); kResample at 0.3 placed 1 more; at 0.5,
  /// with the better of the two answers kept, neither placed more (DESIGN.md, "Real camera
  /// frames").
  enum class CoarseRetry { kOff, kWholeFrame, kResample };
  CoarseRetry coarse_retry = CoarseRetry::kWholeFrame;
  double coarse_retry_below = 0.2;
  float coarse_retry_threshold = 0.3f;  ///< the retry's coarse_object_threshold
  /// "off", "whole-frame", "resample" (the CLI's and Python's names); fromName throws
  /// InvalidInput naming the value for any other.
  /// A third look, after the second coarse pass (with coarse_retry on), when the answer is
  /// still not convincing: up to this many regions from the geometry alone (the frame's
  /// dominant planes out, the clusters standing on them of the object's size, those with most
  /// of the object's colours first; surface_regions.h), a diameter or more from every region
  /// tried, each with its cluster's pixel box as where the object may be, ranked and searched
  /// the same way; kept only when convincing. The coarse network misses objects far below
  /// the training scale (on VGA validation it placed 42% of the targets under 80 px at the
  /// object, 94% of those over 160 px); the geometry does not depend on the scale. On VGA
  /// validation (288 targets, with region_box 1): ADD-0.1d 50.4 / 66.7 -> 54.0 / 68.3, at the
  /// object 227 -> 240, for 7% more time per frame (DESIGN.md, "Real camera frames"). 0: off.
  int surface_regions = 3;
  /// How the geometry is read; its max_regions and centre_depth_offset are not used here: the
  /// pipeline takes every cluster (the look searches surface_regions of them) and
  /// regions.centre_depth_offset.
  SurfaceRegionConfig surface;
  /// A coarse region's zoomed pass takes as the object only seeds in a square of this x the
  /// region's projected diameter around its centre, as with a given box (a region from the
  /// geometry has its own box). On VGA validation 1 placed 227 of 288 targets at the object
  /// instead of 218 (ADD-0.1d 46.1 / 60.0 -> 50.4 / 66.7); 0.8 gave 231 (49.1 / 68.3), 1.2
  /// 212; from 1.32 on the square holds the whole zoomed window. 0: the whole window.
  double region_box = 1.0;
  /// A region of a coarse pass that lies in a cluster of the frame's geometry
  /// (surface_regions.h: what stands off the dominant planes, of the object's size; the
  /// region's pixel inside the cluster's box, its centre within a diameter of the cluster's)
  /// takes the pixel box of that cluster and of those a diameter from the region whose boxes
  /// meet it (an object can fall apart into clusters) as where the object may be, instead of
  /// the region_box square: the object's own outline, whatever its distance. On VGA
  /// validation (288 targets): ADD-0.1d 54.0 / 68.3 -> 55.7 / 70.0 with the nearest cluster's
  /// box, and 10% less time per frame (fewer second looks); 57.9 / 70.0 merged and with 3 full
  /// searches (session 17, the first coarse pass only); 60.1 / 70.0 with the second coarse
  /// pass's regions snapped too and the clusters at surface.pixel_stride 6 (session 18).
  /// false: the square.
  bool region_snap = true;
  /// With region_snap: the second coarse pass's regions snap too (false: the first pass's
  /// only, session 17's pipeline).
  bool region_snap_retry = true;
  /// The regions of one look (a coarse pass, the geometry's) are ranked, and their full
  /// answers compared, by regionRank: the dense search's score plus this x the region's
  /// support (the object seeds that proposed it) over the look's largest support. On VGA
  /// validation (session 20, 288 targets) the answer lay at the object in 254, 256 and 250
  /// targets at 0.05, 0.1 and 0.25 (249 at 0: the scores alone); ADD-0.1d 60.1 / 70.0,
  /// 60.5 / 70.0, 58.8 / 70.0 (60.1 / 70.0).
  double region_support_weight = 0.1;
  /// A camera frame's answer looked at again in a window of its own: the frame zoomed around
  /// the answer's centre at its depth, the object's seeds only inside the answer's projected
  /// box (grown by refocus_margin x its projected diameter on each side), a network pass and
  /// the full search there. A coarse region's window is centred and scaled from the coarse
  /// seeds (or a cluster of the geometry); the answer's is the object's as a given box would
  /// be. kBetter: the new answer replaces the first when the dense search scores it higher;
  /// kAlways: whenever it is found; kOff: no second window. A given box or mask is not
  /// refocused. On VGA validation (session 20, 288 targets, ADD-0.1d intra / cross): 60.1 /
  /// 70.0 off, 61.0 / 71.7 kBetter (12 answers gained, 9 lost), 57.0 / 70.0 kAlways; with
  /// region_support_weight 0.1, 60.5 / 70.0 off and 61.8 / 73.3 kBetter (the default). It
  /// costs a network pass and a full search per found answer: about 22% per VGA frame.
  enum class Refocus { kOff, kBetter, kAlways };
  Refocus refocus = Refocus::kBetter;
  double refocus_margin = 0.1;
  /// With refocus: only an answer whose dense-search score is below this is looked at again
  /// (infinity: every answer). 0.6 (session 21): VGA val 62.3 / 71.7 against 61.8 / 73.3,
  /// VGA test 59.6 / 88.3 against 60.5 / 86.7, 3% less time per VGA frame in `gaml bench`.
  double refocus_below = std::numeric_limits<double>::infinity();
  static std::string refocusName(Refocus refocus);
  static Refocus refocusFromName(const std::string& name);
  static std::string coarseRetryName(CoarseRetry retry);
  static CoarseRetry coarseRetryFromName(const std::string& name);
  /// With a camera-frame model (GamlPoseEstimation::setCameraFrameModel): which passes over a
  /// camera frame use it (the others, and every pass over a crop, use the first model):
  /// the coarse passes over the whole frame, the zoomed passes of the regions found (and the
  /// answer's own window), and the zoomed pass of a given box or mask. On the VGA validation
  /// objects (session 22, ADD-0.1d intra / cross): the shipped camera-frame model everywhere
  /// 67.1 / 71.7, for the coarse passes only 63.2 / 71.7, the crop model everywhere 61.8 /
  /// 73.3; with the ground-truth mask the crop model 71.1 / 86.7 and the camera-frame model
  /// 68.0 / 80.0, with the ground-truth box 65.4 / 86.7 and 68.0 / 81.7. So a given box or
  /// mask, where nothing is to be found, keeps the crop model.
  struct FrameModelPasses {
    bool coarse = true, regions = true, given = false;
  };
  FrameModelPasses frame_model_passes;
  /// When a camera frame's search with the camera-frame model ends "not found", the same
  /// search runs again with the first model, and its answer is taken when it finds one
  /// (GamlPoseResult::frame_model_fallback). On the VGA validation objects (session 22) a
  /// pose in 287 of 288 targets instead of 284, ADD-0.1d 68.0 / 71.7 instead of 67.1 / 71.7
  /// (two gains, no loss); it costs a second search on the frames that found nothing.
  bool frame_model_fallback = true;
  /// "coarse,regions,given" (any of them, comma-separated) or "none"; fromName throws
  /// InvalidInput naming the value for any other word.
  static std::string frameModelPassesName(const FrameModelPasses& passes);
  static FrameModelPasses frameModelPassesFromName(const std::string& name);
  /// The coarse pass's seeds over the whole frame (0: seeds.num_seeds) and the object
  /// probability above which a seed counts for a region. 4096 seeds over 640 x 480 is about
  /// the training crops' seed density. On the VGA validation objects (DESIGN.md) the answer
  /// lay within a diameter of the object in 18% of the targets with 1024 seeds, in 67% with
  /// 4096 (both at 0.5); 0.3 found more targets but placed fewer of them right.
  int coarse_seeds = 4096;
  float coarse_object_threshold = 0.5f;
  /// The coarse pass draws its seeds among the pixels whose colour the context views showed
  /// on the object (colour_gate_tolerance; PaletteTable), so the object gets more of them.
  /// Falls back to the whole frame when fewer than coarse_colour_min_pixels pixels match, or
  /// without context colours. A frame with fewer matching pixels than coarse_seeds gets one
  /// seed per matching pixel. On VGA validation: ADD-0.1d 43.9 / 46.7 -> 44.7 / 60.0, object
  /// found 129 -> 139 of 144 targets (DESIGN.md, "Real camera frames").
  bool coarse_colour_seeds = true;
  int coarse_colour_min_pixels = 512;
  /// Several instances of the object (estimateInstances): after each instance the seeds
  /// within instance_exclusion x diameter of its posed model are taken out, and the object is
  /// looked for again among the remaining object seeds (in a camera frame also in the coarse
  /// pass's other regions). A further instance counts when its dense search scores at least
  /// instance_min_score and its centre lies half a diameter or more from every earlier one.
  /// On the PBR validation objects (one instance each) the dense search scored 0.4 or more
  /// for 95% of the right poses (ADD < 0.1 d), and 0.30 and 0.34 for the only two answers a
  /// diameter or more from the object: so 0.4 (DESIGN.md, "Several objects and instances").
  double instance_exclusion = 0.1;
  double instance_min_score = 0.4;
};

/// Where one estimate's time went, milliseconds.
struct StageTimes {
  double cloud_and_seeds = 0, network = 0, voting_and_pose = 0, total = 0;
};

/// A pose the dense stage never checked against the object's surface (no model points: an
/// embedding from before session 7 without its mesh, or the dense stages turned off) has its
/// confidence scaled by this, so that it never reports full confidence.
constexpr double kUnverifiedConfidence = 0.5;

struct GamlPoseResult {
  bool found = false;
  std::string reason;  ///< why not found (empty when found)
  Pose pose;           ///< object -> camera
  /// In [0, 1]: after the dense search, the chance that a pose of its score and visible
  /// support is right (config confidence_*); otherwise the voted keypoints' support
  /// times the dense stage's inlier ratio, at most kUnverifiedConfidence x support without
  /// the dense stage.
  double confidence = 0.0;
  /// The dense stage (search and/or dense refinement against the object's points) ran.
  bool dense_stage = false;
  /// Found with the object's points: of the posed model's points facing the camera, the
  /// share the frame's depth confirms (DensePoseSearch::visibleSupport; -1: not measured).
  double visible_support = -1;
  pcl::Indices object_indices;  ///< segmented seeds, indices into the organized cloud
  pcl::Indices seed_indices;    ///< all sampled seeds, indices into the organized cloud
  /// The network's object seeds of the pass that gave the answer, before any second pass, as
  /// the input frame's pixels (v x width + u; sorted, each once; empty without a frame camera).
  std::vector<int> segmented_pixels;
  /// How many seeds that pass segmented (after the colour gate; object_indices may be a
  /// second pass's).
  int segmented_seeds = 0;
  /// GamlPoseEstimation::presence() of this input when it ran before estimate() (-1 otherwise).
  double presence = -1;
  /// In one call with other objects: its second pass waited for the later objects' answers
  /// (config defer_search_below).
  bool deferred = false;
  std::array<Eigen::Vector3f, kNumKeypoints> voted_keypoints{};  ///< camera frame
  registration::KeypointPoseResult details;
  StageTimes times;
  /// The second pass (segmentation from the first pose, search again) gave the answer;
  /// object_indices are then its segmentation.
  bool resegmented = false;
  /// The estimate came from a frame zoomed to the training scale (object_indices and
  /// seed_indices are still pixels of the input); `window` is what it showed (input pixels,
  /// may extend beyond the frame), `zoom` its virtual pixels per input pixel.
  bool zoomed = false;
  cv::Rect2d window;
  double zoom = 1.0;
  /// Candidate regions of the coarse pass, and how many were estimated (0: none zoomed).
  int regions_found = 0;
  int regions_tried = 0;
  /// The answer came from a second window around the first answer (config refocus).
  bool refocused = false;
  /// The camera-frame model found nothing and the first model's search gave the answer
  /// (config frame_model_fallback).
  bool frame_model_fallback = false;
  /// What each estimated region gave, in the order tried.
  struct RegionAttempt {
    ObjectRegion region;
    bool found = false;
    double score = 0;       ///< the dense search's (0 when not found)
    int object_seeds = 0;   ///< segmented in the zoomed frame
    double mean_probability = 0;  ///< the network's object probability over those seeds
  };
  std::vector<RegionAttempt> region_attempts;
  int chosen_region = -1;  ///< index into region_attempts of the answer's region (-1: none)
  /// A second coarse pass ran (config coarse_retry); its regions follow the first's in
  /// region_attempts.
  bool coarse_retried = false;
  /// The look at the frame's geometry ran and proposed regions (config surface_regions); those
  /// searched follow the coarse passes' in region_attempts.
  bool surface_regions_looked = false;
  /// The network's mean object probability over the segmented seeds (0: none).
  double mean_object_probability = 0;
  /// The share of the segmented seeds whose colour the context views showed on the object
  /// (config colour_gate_tolerance; -1: no colour check ran, or no seed was segmented), before
  /// the gate dropped the rest.
  double colour_match = -1;
};

/// Work on one target that does not depend on the object: the input's cloud and, per pass
/// over it, the seeds, backbone input and backbone features. Estimators of several objects
/// given the same frame share it (MultiObjectPoseEstimation does), so that the cloud and the
/// backbone are computed once per frame. Used only for the frame it was made for.
struct SharedFrameWork {
  const void* frame_key = nullptr;  ///< the input frame's depth data
  filters::SeedCloud::ConstPtr cloud;
  bool cloud_has_normals = false;  ///< (otherwise each pass estimates them at its seeds)
  struct Pass {
    const void* model = nullptr;  ///< the network that computed `features`
    int num_seeds = 0;
    unsigned seed = 0;
    pcl::Indices seeds;
    learn::SeedInput input;
    learn::FeatureMatrix features;
  };
  std::vector<Pass> passes;
};

/// Usage:
///
///   auto model = std::make_shared<learn::GamlModel>(learn::GamlModel::load("gaml.model"));
///   GamlPoseEstimation est(model);
///   est.setContext(views, object);          // or est.setObjectEmbedding("mug.emb", &object)
///   est.setInputFrame(frame);               // or est.setInputCloud(organized_cloud)
///   GamlPoseResult r = est.estimate();      // r.found, r.pose, r.confidence
class ColourPalette;    // model_colours.h
class PaletteTable;

class GamlPoseEstimation {
 public:
  using Ptr = std::shared_ptr<GamlPoseEstimation>;
  explicit GamlPoseEstimation(std::shared_ptr<const learn::GamlModel> model,
                              const GamlPoseEstimationConfig& config = {});

  /// seeds.fpfh_features follows the model's backbone type whatever `config` says.
  void setConfig(const GamlPoseEstimationConfig& config);
  const GamlPoseEstimationConfig& config() const { return config_; }
  const std::shared_ptr<const learn::GamlModel>& model() const { return model_; }

  /// A second model for camera frames: every network pass of a target that is not at the
  /// training scale (the coarse pass over the frame, the regions zoomed to the training scale,
  /// the answer's own window) uses it, and crops keep the first. The shipped one
  /// (share/models/gaml_pbr_gnn_frames.model, session 22) was trained on the crops and, for a
  /// sixth of each object's images, on VGA frames zoomed the way the pipeline zooms them: on
  /// the VGA validation objects ADD-0.1d 67.1 / 71.7 against 61.8 / 73.3 with the crop model,
  /// while on crops it is worse than the crop model (DESIGN.md, "Real camera frames"). The
  /// object's context is encoded with it on first use (a camera frame, or objectEmbedding()),
  /// so registering an object costs no more until a camera frame comes; an embedding set by
  /// setObjectEmbedding without its camera-frame latents makes camera frames use the first
  /// model. Null (the default): the first model for every frame. Throws InvalidInput when
  /// its backbone differs from the first model's.
  ///
  ///   auto frames = std::make_shared<learn::GamlModel>(learn::GamlModel::load("gaml_pbr_gnn_frames.model"));
  ///   est.setCameraFrameModel(frames);
  void setCameraFrameModel(std::shared_ptr<const learn::GamlModel> model);
  const std::shared_ptr<const learn::GamlModel>& cameraFrameModel() const { return frame_model_; }

  /// Registers the object from annotated views (no fine-tuning): seeds, labels, CNP encoding.
  /// Throws InvalidInput naming the view when there are too few views, a mask is empty, or
  /// a pose does not fit its view (most object seeds farther than 0.75 diameter from the
  /// posed centre: a wrong pose, mask or object).
  void setContext(const std::vector<AnnotatedView>& views, const ObjectModel& object);
  /// Uses a saved embedding. The dense stages use `object`'s mesh when given, else the
  /// embedding's model points (every embedding written since session 7 has them); with
  /// neither, the answer is the keypoint pose (GamlPoseResult::dense_stage false).
  void setObjectEmbedding(const learn::ObjectEmbedding& embedding, const ObjectModel* object = nullptr);
  void setObjectEmbedding(const std::string& path, const ObjectModel* object = nullptr);
  /// The registered object; with a camera-frame model, its latents from that model too
  /// (ObjectEmbedding::camera_frames, encoded now if setContext's views are still to encode).
  learn::ObjectEmbedding objectEmbedding() const;
  /// The registered object's id (its embedding's).
  int objectId() const { return embedding_.object_id; }

  /// The target as an RGB-D frame...
  void setInputFrame(const RgbdFrame& frame);
  /// ...or as an organized cloud (e.g. from filters::RgbdToCloud); its colours are the image.
  /// Its pinhole intrinsics are fitted to the points (for the see-through check).
  void setInputCloud(const filters::SeedCloud::ConstPtr& cloud);
  /// A given segmentation (LineMOD protocol, or a detector's instance mask): object seeds
  /// are those inside `mask` (CV_8UC1, the target's size, non-zero on the object), and the
  /// object is looked for around it. An empty mat clears it. Checked by estimate().
  void setSegmentationMask(const cv::Mat& mask) {
    gt_mask_ = mask;
    dropEarlierPasses();
  }
  /// A given region (a detector's box, LineMOD's ROI), target pixels: the object is looked
  /// for there, at the training scale, and only seeds inside it can be the object. An empty
  /// rect clears it. estimate() throws InvalidInput when it is not inside the target.
  void setRegionOfInterest(const cv::Rect& roi) {
    roi_ = roi;
    dropEarlierPasses();
  }

  /// Shares the object-independent work on the input (SharedFrameWork) with other estimators
  /// of the same model and seed settings. Set it after setInputFrame, with a fresh one per
  /// frame; null stops sharing.
  void shareFrameWork(std::shared_ptr<SharedFrameWork> work) { shared_ = std::move(work); }
  /// Earlier answers of other objects in this frame (MultiObjectPoseEstimation sets them):
  /// when at least config taken_seeds_share of a pass's segmented seeds lie on one's surface,
  /// the pass is "not here" before its search. Set after setInputFrame; empty clears.
  ///
  ///   laptop_est.setTakenSurfaces({{mug_est.claimedSurface(mug), mug_est.objectId(), mug.confidence}});
  void setTakenSurfaces(std::vector<TakenSurface> taken) { taken_ = std::move(taken); }

  /// Before estimate(), to choose which of several objects goes first (MultiObjectPoseEstimation,
  /// with config taken_seeds_share): how strongly the input's segmentation shows the object,
  /// its object seeds x their mean object probability x their share in the object's colours
  /// (0 when the colours say "not here"). The pass is kept, and estimate() does not repeat it.
  /// A camera frame, or a given mask or box: -1, and nothing is computed (the coarse pass
  /// decides where to look).
  ///
  ///   if (laptop_est.presence() > mug_est.presence()) ...  // then estimate the laptop first
  double presence();
  /// Before estimate(), for several objects in one call (MultiObjectPoseEstimation, with
  /// config defer_search_below): presence()'s pass (run now unless it ran), its keypoints and
  /// the first dense search, without the second pass. Returns that search's score, or
  /// -infinity when it found no pose or did not run (too few seeds, colours absent, its seeds
  /// on a taken surface; a camera frame, a given mask or box: nothing is computed). estimate() goes on
  /// from it: when the surfaces set by setTakenSurfaces since then take its seeds, the answer
  /// is "not here" without the second pass; otherwise the second pass runs, and the answer is
  /// the one estimate() alone gives.
  ///
  ///   if (laptop_est.firstSearch() < 0.3) ...  // estimate the mug first, then the laptop
  double firstSearch();

  /// Runs the pipeline. "Not found" is an answer (found == false, reason set); bad input throws.
  /// A target not at the training scale (a VGA camera frame, a close-up) is searched in two
  /// steps: a coarse pass over the whole frame finds candidate regions (object seeds of the
  /// context's colours, grouped at the object's size), then each is estimated in a frame
  /// zoomed to the training scale (frame_zoom.h), best first.
  GamlPoseResult estimate();
  /// Up to `max_instances` instances of the object: the first is estimate()'s answer (found
  /// or not), then every further one found (config instance_*), in the order found. A given
  /// mask holds one instance. Throws InvalidInput when max_instances < 1.
  ///
  ///   for (const GamlPoseResult& r : est.estimateInstances(4)) if (r.found) use(r.pose);
  std::vector<GamlPoseResult> estimateInstances(int max_instances);

  /// Explains an estimate of the current target: the dense search's robust ICP from `pose`
  /// (the ground truth, say) on `result`'s segmentation, and that pose's score. A failure
  /// whose ground truth scores higher than the answer is the search's fault (it never got
  /// there); one whose ground truth scores lower is the score's. Throws InvalidInput without
  /// an object model (no dense stage) or a segmentation.
  ///
  ///   GamlPoseResult r = est.estimate();
  ///   registration::DensePoseSearchResult at_truth = est.scorePose(r, gt_pose);
  registration::DensePoseSearchResult scorePose(const GamlPoseResult& result, const Pose& pose) const;

  /// Where the input frame's depth confirms a found answer's posed model: its pixels, in
  /// cells of 0.05 diameter at its centre's depth (shared_surface.h). Empty pixels when the
  /// answer is not found, the object has no points or the input no depth image.
  ///
  ///   const ClaimedSurface mine = est.claimedSurface(r);
  ClaimedSurface claimedSurface(const GamlPoseResult& result) const;

  /// The dense search of the registered object (its model points, the context's colours on
  /// them, centre, diameter, symmetries), with `config` and no keypoint prior, for a caller
  /// refining a pose it already has (PoseTracker). Throws InvalidInput without an object model.
  ///
  ///   registration::DensePoseSearch search = estimator.objectSearch(config);
  ///   search.setScene(points_near_the_object);
  ///   registration::DensePoseSearchResult r = search.search(last_pose);
  registration::DensePoseSearch objectSearch(const registration::DensePoseSearchConfig& config) const;
  /// The dense stage's model points (object coordinates; empty without an object model) and
  /// their context chromaticity (NaN: unseen; empty when the colour check is off).
  const std::vector<Eigen::Vector3f>& denseModelPoints() const { return model_points_; }
  const std::vector<Eigen::Vector3f>& denseModelChroma() const { return model_chroma_; }

 private:
  /// One frame the pipeline runs on: the input, or a zoomed view of it.
  struct Target {
    filters::SeedCloud::ConstPtr cloud;
    cv::Mat image;
    CameraIntrinsics camera;    ///< (fitted to the cloud when given one; width 0: unknown)
    std::vector<float> depth;   ///< z per pixel, row-major (0: none)
    cv::Mat mask;               ///< given segmentation, or empty
    cv::Rect2d roi;             ///< only seeds inside can be the object; empty: anywhere
    bool zoomed = false;        ///< a region of the input zoomed to the training scale
    /// The cloud carries its normals (a given cloud); otherwise they are estimated at the
    /// seeds of each pass (RgbdToCloud::normalsAt).
    bool normals_in_cloud = false;
  };
  /// The input as a Target (its cloud computed on first use).
  const Target& inputTarget() const;
  /// The network's part of a pass: seeds, backbone input and prediction.
  struct Segmentation {
    pcl::Indices seeds;  ///< into the target's cloud
    learn::SeedInput input;
    learn::FeatureMatrix features;  ///< the backbone's, per seed
    learn::Prediction prediction;
    StageTimes times;
    /// The colour gate's share of segmented seeds with the object's colours (-1: no gate),
    /// and whether it was below config absent_colour_below (then nothing was decoded).
    double colour_match = -1;
    bool colours_absent = false;
    /// The keypoint decoder ran on the object seeds (false: the segmentation only, decodeIfSearched).
    bool decoded = true;
  };
  struct Candidate;
  /// The model and embedding of the current input's network passes: the camera-frame model's
  /// for a camera frame (when set and the object has its latents), otherwise the first's.
  struct Network {
    const learn::GamlModel* model;
    const learn::ObjectEmbedding* embedding;
  };
  /// `coarse`: a coarse pass over the whole input; otherwise a pass over `t`.
  Network network(const Target& t, bool coarse) const;
  /// GamlPoseEstimationConfig::warm_up on `model`.
  void warmUp(const learn::GamlModel& model) const;
  /// The input is a camera frame: larger than the training crops, with a camera (estimate()
  /// searches it by regions at the training scale).
  bool cameraFrame() const;
  /// The object's embedding for the camera-frame model, encoded from context_ on first use;
  /// null when there are no latents for it (an embedding from a file without them).
  const learn::ObjectEmbedding* cameraFrameEmbedding() const;
  /// config refocus: `r` (found in a camera frame) looked at again in its own window; the
  /// time spent is added to r.times.
  void refocus(GamlPoseResult& r) const;
  /// Where to look in a camera frame: the given box or mask as one region, else the coarse
  /// pass's regions (its times in `coarse`). None: `none` says why.
  /// `attempt` > 0: the coarse pass of a retry (config coarse_retry).
  std::vector<ObjectRegion> regionsToSearch(StageTimes& coarse, GamlPoseResult& none, int attempt = 0) const;
  /// The regions at the training scale: each one's network pass, the quick ranking, the full
  /// search on the best (and the second while the best is not convincing), further instances.
  /// A camera frame's search: the coarse pass's regions (or the given box or mask), the
  /// second coarse pass and the geometry's regions while not convincing, the second window.
  std::vector<GamlPoseResult> searchCameraFrame(int max_instances, std::chrono::steady_clock::time_point start) const;
  std::vector<GamlPoseResult> searchRegions(const std::vector<ObjectRegion>& regions, const StageTimes& coarse,
                                            int max_instances, std::chrono::steady_clock::time_point start) const;
  /// Further instances in one segmentation of `t`: appends to `found` (which holds the first)
  /// while they count (config instance_*), up to `max_instances` in all.
  void moreInstances(const Target& t, const Segmentation& segmentation, int max_instances,
                     std::vector<GamlPoseResult>& found) const;
  /// Config min_confidence: a found answer of lower confidence becomes "not here" (true).
  bool belowMinConfidence(GamlPoseResult& r) const;
  /// The input frame's pixels of `seeds` (indices into `input`), sorted, each once.
  std::vector<int> framePixels(const learn::SeedInput& input, const std::vector<int>& seeds) const;
  /// The first taken surface (setTakenSurfaces) of another object holding at least config
  /// taken_seeds_share of `pixels`, or null (off, or none).
  const TakenSurface* seedsTaken(const std::vector<int>& pixels) const;
  /// Each found answer gets its visible support, and, when the dense search scored it, the
  /// confidence of its score and visible support (config confidence_*).
  void scoreConfidences(std::vector<GamlPoseResult>& found) const;
  /// The object has points and the input frame a depth image (for frameDepthSearch).
  bool hasFrameDepth() const;
  /// The object's colours (model_chroma_) as a palette, and as a table at config
  /// colour_gate_tolerance: made once, not per pass.
  const ColourPalette& palette() const;
  std::shared_ptr<const PaletteTable> paletteTable() const;
  /// objectSearch() with the input frame's depth image.
  registration::DensePoseSearch frameDepthSearch() const;
  /// True when `r` is a new instance: found, scoring instance_min_score, half a diameter from
  /// every result of `found`.
  bool isNewInstance(const GamlPoseResult& r, const std::vector<GamlPoseResult>& found) const;
  /// Seeds and segmentation (and decoding) of `t`. With `zoom_regions` this is the coarse
  /// pass: it stops after the segmentation and returns the candidate regions there;
  /// `coarse_attempt` > 0 makes it a retry's (another seed sample, config coarse_retry).
  Segmentation segmentPass(const Target& t, std::vector<ObjectRegion>* zoom_regions, int coarse_attempt = 0,
                           bool decode = true) const;
  /// Decodes a pass segmented without decoding (presence()), unless posePass would not use the
  /// offsets: too few object seeds, or seeds on a taken surface (then it stays undecoded).
  void decodeIfSearched(const Target& t, Segmentation& seg) const;
  /// A pass's votes and their clusters, for a later pass on the same segmentation (a region's
  /// quick search, then its full search): the same votes are not clustered twice.
  struct VoteCache {
    registration::KeypointVotes votes;
    registration::VoteClusteringResult clustering;
    bool valid = false;
  };
  /// Votes, pose and dense search (and the second pass) on a segmentation of `t`. `quick`:
  /// the search without its uniform starts and without the second pass (to rank regions).
  /// `cache`: clusters from an earlier pass on the same votes are taken from it, or it gets
  /// this pass's.
  GamlPoseResult posePass(const Target& t, const Segmentation& segmentation, bool quick,
                          VoteCache* cache = nullptr) const;
  /// posePass up to its first search, and the second pass after it (when that search
  /// found a pose, searchedFirst).
  GamlPoseResult firstPosePass(const Target& t, const Segmentation& segmentation, bool quick, VoteCache* cache) const;
  void secondPosePass(const Target& t, const Segmentation& segmentation, GamlPoseResult& r) const;
  static bool searchedFirst(const GamlPoseResult& r);
  /// `r` made "not here": its segmented seeds lie on `on` (config taken_seeds_share).
  void takenSeedsAnswer(GamlPoseResult& r, const TakenSurface& on) const;
  /// The passes made before estimate() (presence(), firstSearch()) dropped: the input, the
  /// object or the config changed.
  void dropEarlierPasses() {
    presegmented_.reset();
    first_searched_.reset();
  }
  /// `region` of the input at the training scale; `zoom` gets the map back.
  Target zoomedTarget(const ObjectRegion& region, ZoomedFrame& zoom) const;
  /// The context view as the network should see it (zoomed when not at the training scale).
  AnnotatedView contextViewAtScale(const AnnotatedView& view, const ObjectModel& object) const;
  /// The coarse pass's seed candidates: finite pixels of the object's colours, or null (the
  /// whole frame; config coarse_colour_*).
  pcl::IndicesConstPtr colourCandidates(const filters::SeedCloud& cloud) const;
  /// Every region of the input from its geometry, best first (config surface;
  /// findSurfaceRegions). Adds its time.
  std::vector<ObjectRegion> surfaceRegions(StageTimes& times) const;
  /// Each region without a box that lies in one of `clusters` (its pixel inside the cluster's
  /// box, its centre within a diameter of the cluster's) takes the box around those clusters
  /// and the ones within a diameter whose boxes meet theirs.
  void snapToClusters(std::vector<ObjectRegion>& regions, const std::vector<ObjectRegion>& clusters) const;
  /// Drops segmented seeds whose colour the object never showed (config colour_gate_*);
  /// returns the share of them that had one it showed.
  double gateByColour(const learn::SeedInput& input, std::vector<int>& object_indices) const;
  /// config().search_threads resolved (0: by the machine's load, up to LibTorch's threads).
  int searchThreads() const;
  /// config().network_threads resolved the same way.
  int networkThreads() const;
  /// `config` as this object is searched with: mesh_switch_margin for one registered from
  /// its mesh alone.
  registration::DensePoseSearchConfig searchConfigForObject(registration::DensePoseSearchConfig config) const;
  /// A copy of model_search_ with `config` (searchConfigForObject), the object's centre and diameter, and the keypoint
  /// prior of `result`'s voted keypoints (the scene and its evidence still to set).
  registration::DensePoseSearch preparedSearch(const registration::DensePoseSearchConfig& config,
                                               const GamlPoseResult& result) const;
  /// The scene cloud of `scene_indices` (into the target cloud); sets the search's colours
  /// and depth evidence.
  registration::DensePoseSearch::Cloud::Ptr setSearchEvidence(const Target& t, const pcl::Indices& scene_indices,
                                                              registration::DensePoseSearch& search) const;
  /// Votes -> keypoint pose -> dense search for the object points of `p` (r.object_indices
  /// set); false with r.reason on degenerate votes.
  bool poseFromPrediction(const Target& t, const learn::SeedInput& input, const learn::Prediction& p,
                          const registration::KeypointPoseEstimatorConfig& config, GamlPoseResult& r,
                          VoteCache* cache) const;

  std::shared_ptr<const learn::GamlModel> model_;
  std::shared_ptr<const learn::GamlModel> frame_model_;  ///< null: model_ for every frame
  GamlPoseEstimationConfig config_;
  learn::ObjectEmbedding embedding_;
  /// setContext's labeled views, kept to encode with frame_model_ when first needed.
  std::vector<learn::LabeledFrame> context_;
  mutable learn::ObjectEmbedding frame_embedding_;  ///< embedding_ with frame_model_'s latents
  mutable bool frame_embedding_ready_ = false;
  bool first_model_only_ = false;  ///< config frame_model_fallback: the second search runs
  bool has_embedding_ = false;
  std::vector<Eigen::Vector3f> model_points_;
  /// A search with the object's model points set: copies share its model index, built once
  /// per object rather than once per frame.
  registration::DensePoseSearch model_search_;
  std::vector<Eigen::Vector3f> model_chroma_;  ///< per model point (NaN: unseen); empty: no check
  /// model_chroma_'s colours as a palette, and as a table at config colour_gate_tolerance,
  /// made on first use (palette(), paletteTable()) and dropped when model_chroma_ (or, for
  /// the table, the config) changes.
  mutable std::shared_ptr<const ColourPalette> palette_;
  mutable std::shared_ptr<const PaletteTable> palette_table_;
  RgbdFrame frame_;           ///< the input as a frame (rebuilt from a cloud input), for zooming
  bool has_input_ = false;
  mutable Target input_;      ///< input_.cloud is null until first needed (inputTarget)
  cv::Mat gt_mask_;
  cv::Rect roi_;
  std::shared_ptr<SharedFrameWork> shared_;
  std::vector<TakenSurface> taken_;
  /// presence()'s pass on the input, and the time its cloud took, for estimate().
  std::optional<Segmentation> presegmented_;
  double presegmented_cloud_ms_ = 0;
  double presence_ = -1;  ///< presence()'s answer for presegmented_
  /// firstSearch()'s answer (presegmented_ keeps its pass, decoded, for the second search) and
  /// the time its search took (the decoding's is in the pass's times).
  std::optional<GamlPoseResult> first_searched_;
  double first_search_ms_ = 0;
};

}  // namespace pcl_gaml
