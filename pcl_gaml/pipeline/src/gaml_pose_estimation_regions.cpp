// GamlPoseEstimation over a whole frame: where to look (a given box or mask, or the coarse
// pass over a camera frame), the candidate regions at the training scale ranked and searched,
// and further instances of the object. The passes themselves (segmentation, pose) are in
// gaml_pose_estimation.cpp.
#include <algorithm>
#include <cstdio>
#include <limits>
#include <optional>
#include <opencv2/imgproc.hpp>

#include "pcl_gaml/error.h"
#include "pcl_gaml/keypoints.h"
#include "pcl_gaml/learn/runtime.h"
#include "pcl_gaml/pipeline/gaml_pose_estimation.h"
#include "pcl_gaml/pipeline/model_colours.h"
#include "pcl_gaml/pipeline/object_regions.h"
#include "pcl_gaml/pipeline/shared_surface.h"
#include "pcl_gaml/pipeline/surface_regions.h"
#include "stopwatch.h"

namespace pcl_gaml {

namespace {
using detail::Clock;
using detail::msSince;

void addTimes(StageTimes& sum, const StageTimes& t) {
  sum.cloud_and_seeds += t.cloud_and_seeds;
  sum.network += t.network;
  sum.voting_and_pose += t.voting_and_pose;
  sum.total += t.total;
}

/// Input pixels of a zoomed pass's seeds (none lies beyond the input: those pixels have no depth).
void toInputPixels(const ZoomedFrame& zoom, pcl::Indices& indices) {
  pcl::Indices out;
  for (int i : indices) {
    const int s = zoom.toSource(i);
    if (s >= 0) out.push_back(s);
  }
  indices = std::move(out);
}

/// A result estimated in `zoom` told in the input's pixels, with the window it came from.
void toInputFrame(const ZoomedFrame& zoom, GamlPoseResult& x) {
  toInputPixels(zoom, x.object_indices);
  toInputPixels(zoom, x.seed_indices);
  x.zoomed = true;
  x.window = zoom.window();
  x.zoom = zoom.scale;
}

/// A box, or a mask with a pixel set, says where to look (an empty mask runs the plain pass,
/// which reports "segmentation found 0").
bool givenRegion(const cv::Rect& roi, const cv::Mat& mask) {
  return !roi.empty() || (!mask.empty() && cv::countNonZero(mask) > 0);
}

/// Found by the dense search with a score of at least `score`.
bool convincing(const GamlPoseResult& r, double score) {
  return r.found && r.details.search.starts > 0 && r.details.search.score >= score;
}

/// Better answer of two region passes: found beats not found, then the dense search's score.
bool better(const GamlPoseResult& a, const GamlPoseResult& b) {
  if (a.found != b.found) return a.found;
  return a.found && a.details.search.score > b.details.search.score;
}
}  // namespace

/// A region of the input at the training scale: its network pass and (with several regions)
/// the quick search that ranks it.
struct GamlPoseEstimation::Candidate {
  ZoomedFrame zoom;
  Target target;
  Segmentation segmentation;
  GamlPoseResult quick;
  VoteCache votes;  ///< the quick search's clustered votes, for the full search
};

std::string GamlPoseEstimationConfig::coarseRetryName(CoarseRetry retry) {
  switch (retry) {
    case CoarseRetry::kWholeFrame:
      return "whole-frame";
    case CoarseRetry::kResample:
      return "resample";
    case CoarseRetry::kOff:
      break;
  }
  return "off";
}

GamlPoseEstimationConfig::CoarseRetry GamlPoseEstimationConfig::coarseRetryFromName(const std::string& name) {
  for (CoarseRetry r : {CoarseRetry::kOff, CoarseRetry::kWholeFrame, CoarseRetry::kResample})
    if (coarseRetryName(r) == name) return r;
  throw InvalidInput("coarse retry must be off, whole-frame or resample, got '" + name + "'");
}

bool GamlPoseEstimation::isNewInstance(const GamlPoseResult& r,
                                       const std::vector<GamlPoseResult>& found) const {
  if (!r.found || r.details.search.starts == 0 || r.details.search.score < config_.instance_min_score)
    return false;
  const Eigen::Vector3d c = embedding_.keypoints[kCenterKeypoint].cast<double>();
  for (const auto& f : found)
    if (f.found && ((r.pose * c) - (f.pose * c)).norm() < 0.5 * embedding_.diameter) return false;
  return true;
}

void GamlPoseEstimation::moreInstances(const Target& t, const Segmentation& seg, int max_instances,
                                       std::vector<GamlPoseResult>& found) const {
  if (!t.mask.empty() || model_points_.empty()) return;  // a given mask is one instance
  const learn::SeedInput& input = seg.input;
  std::vector<Eigen::Vector3f> xyz;
  for (int i = 0; i < input.size(); ++i) xyz.push_back(input.xyz.row(i).transpose());
  std::vector<bool> taken(xyz.size(), false);
  auto take = [&](const Pose& pose) {
    for (int i :
         pointsNearPosedModel(xyz, model_points_, pose, config_.instance_exclusion * embedding_.diameter))
      taken[static_cast<size_t>(i)] = true;
  };
  for (const auto& f : found)
    if (f.found) take(f.pose);
  while (static_cast<int>(found.size()) < max_instances) {
    // The object seeds as the pass chose them (threshold, region, colours), less those taken.
    std::vector<int> rest;
    for (int i = 0; i < input.size(); ++i)
      if (!taken[static_cast<size_t>(i)] &&
          seg.prediction.object_probability[i] > config_.predict.object_threshold &&
          (t.roi.empty() || t.roi.contains(cv::Point2d(input.pixels(i, 0), input.pixels(i, 1)))))
        rest.push_back(i);
    if (!model_chroma_.empty() && config_.colour_gate_tolerance > 0) gateByColour(input, rest);
    if (static_cast<int>(rest.size()) < config_.min_object_points) return;
    Segmentation next = seg;
    learn::PredictOptions opt = config_.predict;
    opt.seed = config_.seed;
    opt.given_object_indices = rest;
    const Network net = network(t, false);
    next.prediction = net.model->predict(input, seg.features, *net.embedding, opt);
    next.prediction.object_probability = seg.prediction.object_probability;
    GamlPoseResult r = posePass(t, next, false);
    if (!isNewInstance(r, found)) return;
    take(r.pose);
    found.push_back(std::move(r));
  }
}

bool GamlPoseEstimation::belowMinConfidence(GamlPoseResult& r) const {
  if (!r.found || !(r.confidence < config_.min_confidence)) return false;
  char why[160];
  std::snprintf(why, sizeof(why), "not here: confidence %.3f (min_confidence %.3f; the best pose scores %.3f)",
                r.confidence, config_.min_confidence, r.details.search.score);
  r.found = false;
  r.reason = why;
  return true;
}

void GamlPoseEstimation::scoreConfidences(std::vector<GamlPoseResult>& found) const {
  if (hasFrameDepth()) {
    const registration::DensePoseSearch search = frameDepthSearch();
    for (GamlPoseResult& r : found)
      if (r.found) r.visible_support = search.visibleSupport(r.pose);
  }
  if (config_.confidence_score_weight == 0) return;
  for (GamlPoseResult& r : found)
    if (r.found && r.dense_stage && r.details.search.starts > 0)
      r.confidence = 1.0 / (1.0 + std::exp(-(config_.confidence_bias + config_.confidence_score_weight * r.details.search.score +
                                             config_.confidence_visible_weight * std::max(0.0, r.visible_support))));
}

bool GamlPoseEstimation::hasFrameDepth() const {
  return !model_points_.empty() && frame_.depth.type() == CV_32FC1 && frame_.camera.valid();
}

registration::DensePoseSearch GamlPoseEstimation::frameDepthSearch() const {
  registration::DensePoseSearch search = objectSearch(config_.pose.search);
  const cv::Mat depth = frame_.depth.isContinuous() ? frame_.depth : frame_.depth.clone();
  search.setDepthImage(frame_.camera, std::vector<float>(depth.ptr<float>(), depth.ptr<float>() + depth.total()));
  return search;
}

ClaimedSurface GamlPoseEstimation::claimedSurface(const GamlPoseResult& r) const {
  ClaimedSurface out;
  out.width = frame_.rgb.cols;
  if (!r.found || !hasFrameDepth()) return out;
  out.pixels = frameDepthSearch().confirmedPixels(r.pose);
  const double z = (r.pose * embedding_.keypoints[kCenterKeypoint].cast<double>()).z();
  const double f = 0.5 * (frame_.camera.fx() + frame_.camera.fy());
  out.cell = z > 1e-6 ? std::max(1.0, f * 0.05 * embedding_.diameter / z) : 1.0;
  return out;
}

GamlPoseResult GamlPoseEstimation::estimate() { return estimateInstances(1).front(); }

double GamlPoseEstimation::presence() {
  if (!has_embedding_) throw InvalidInput("presence: no object (call setContext or setObjectEmbedding)");
  if (!has_input_) throw InvalidInput("presence: no target (call setInputFrame or setInputCloud)");
  if (cameraFrame() || !gt_mask_.empty() || !roi_.empty()) return -1.0;
  const learn::IntraOpThreads network_threads(networkThreads());
  const auto t0 = Clock::now();
  const Target& input = inputTarget();
  presegmented_cloud_ms_ = msSince(t0);
  first_searched_.reset();
  presegmented_ = segmentPass(input, nullptr, 0, /*decode=*/false);
  const Segmentation& seg = *presegmented_;
  presence_ = 0.0;
  if (seg.colours_absent) return presence_;
  const learn::Prediction& p = seg.prediction;
  double probability = 0;
  for (int i : p.object_indices) probability += p.object_probability[i];
  presence_ = probability * (seg.colour_match >= 0 ? seg.colour_match : 1.0);
  return presence_;
}

double GamlPoseEstimation::firstSearch() {
  constexpr double kNone = -std::numeric_limits<double>::infinity();
  if (first_searched_) return searchedFirst(*first_searched_) ? first_searched_->details.search.score : kNone;
  if (!presegmented_ && presence() < 0) return kNone;  // a camera frame, a given mask or box
  const learn::IntraOpThreads network_threads(networkThreads());
  const Target& input = inputTarget();
  decodeIfSearched(input, *presegmented_);  // (its time joins the pass's)
  const auto start = Clock::now();
  first_searched_ = firstPosePass(input, *presegmented_, false, nullptr);
  first_search_ms_ = msSince(start);
  return searchedFirst(*first_searched_) ? first_searched_->details.search.score : kNone;
}

std::vector<GamlPoseResult> GamlPoseEstimation::estimateInstances(int max_instances) {
  if (max_instances < 1) throw InvalidInput("estimateInstances: max_instances must be at least 1");
  if (!has_embedding_) throw InvalidInput("estimate: no object (call setContext or setObjectEmbedding)");
  if (!has_input_) throw InvalidInput("estimate: no target (call setInputFrame or setInputCloud)");
  const auto start = Clock::now();
  const int width = frame_.rgb.cols, height = frame_.rgb.rows;
  if (!gt_mask_.empty() && (gt_mask_.cols != width || gt_mask_.rows != height || gt_mask_.type() != CV_8UC1))
    throw InvalidInput("segmentation mask: " + std::to_string(gt_mask_.cols) + "x" +
                       std::to_string(gt_mask_.rows) + " (type " + std::to_string(gt_mask_.type()) +
                       ") but the target is a " + std::to_string(width) + "x" + std::to_string(height) +
                       " frame; the mask must be CV_8UC1 of the target's size");
  if (!roi_.empty() &&
      (roi_.x < 0 || roi_.y < 0 || roi_.x + roi_.width > width || roi_.y + roi_.height > height))
    throw InvalidInput("region of interest " + std::to_string(roi_.x) + "," + std::to_string(roi_.y) + "," +
                       std::to_string(roi_.width) + "," + std::to_string(roi_.height) +
                       " is not inside the " + std::to_string(width) + "x" + std::to_string(height) +
                       " target");
  if (roi_.width < 0 || roi_.height < 0 || (roi_.empty() && (roi_.width != 0 || roi_.height != 0)))
    throw InvalidInput("region of interest: its width and height must both be positive");
  // The network's threads for this frame (config network_threads).
  const learn::IntraOpThreads network_threads(networkThreads());
  // A camera frame (larger than the training crops) is searched at the training scale.
  if (!cameraFrame()) {
    const auto t0 = Clock::now();
    const Target& input = inputTarget();
    double cloud_ms = msSince(t0), earlier_ms = 0;  // presence() did the pass: its time
    Segmentation seg;
    double presence = -1;
    if (presegmented_) {
      presence = presence_;
      seg = std::move(*presegmented_);
      presegmented_.reset();
      cloud_ms = presegmented_cloud_ms_;
      earlier_ms = cloud_ms + seg.times.total;  // presence()'s (the decoding below is timed now)
      decodeIfSearched(input, seg);
    } else {
      seg = segmentPass(input, nullptr);
    }
    std::vector<GamlPoseResult> found;
    if (first_searched_) {  // firstSearch() began it: the surfaces taken since then, then the second pass
      found.push_back(std::move(*first_searched_));
      first_searched_.reset();
      earlier_ms += first_search_ms_;
      if (searchedFirst(found[0])) {
        if (const TakenSurface* on = seedsTaken(found[0].segmented_pixels))
          takenSeedsAnswer(found[0], *on);
        else
          secondPosePass(input, seg, found[0]);
      }
    } else {
      found.push_back(posePass(input, seg, false));
    }
    found[0].presence = presence;
    found[0].times.cloud_and_seeds += cloud_ms;
    found[0].times.total = msSince(start) + earlier_ms;
    scoreConfidences(found);
    belowMinConfidence(found[0]);
    if (found[0].found && max_instances > 1) {
      moreInstances(input, seg, max_instances, found);
      scoreConfidences(found);
    }
    return found;
  }
  std::vector<GamlPoseResult> found = searchCameraFrame(max_instances, start);
  scoreConfidences(found);
  belowMinConfidence(found[0]);
  // Nothing found with the camera-frame model: the same search with the first model.
  const GamlPoseEstimationConfig::FrameModelPasses& use = config_.frame_model_passes;
  if (!found[0].found && config_.frame_model_fallback && !givenRegion(roi_, gt_mask_) && (use.coarse || use.regions) &&
      cameraFrameEmbedding() != nullptr) {
    struct FirstModel {
      bool& flag;
      ~FirstModel() { flag = false; }
    } first{first_model_only_};
    first_model_only_ = true;
    std::vector<GamlPoseResult> again = searchCameraFrame(max_instances, start);
    scoreConfidences(again);
    belowMinConfidence(again[0]);
    if (again[0].found) {
      again[0].frame_model_fallback = true;
      return again;
    }
    found[0].reason += "; with the first model too: " + again[0].reason;
    found[0].times.total = msSince(start);
  }
  return found;
}

std::vector<GamlPoseResult> GamlPoseEstimation::searchCameraFrame(int max_instances, Clock::time_point start) const {
  StageTimes coarse;
  GamlPoseResult none;
  std::vector<ObjectRegion> regions = regionsToSearch(coarse, none);
  // The frame's clusters off its planes, found once: for the coarse regions' boxes
  // (region_snap) and for the look at the geometry.
  std::optional<std::vector<ObjectRegion>> clusters;
  auto surfaceClusters = [&](StageTimes& times) -> const std::vector<ObjectRegion>& {
    if (!clusters) clusters = surfaceRegions(times);
    return *clusters;
  };
  if (config_.region_snap && !givenRegion(roi_, gt_mask_) && !regions.empty())
    snapToClusters(regions, surfaceClusters(coarse));
  std::vector<GamlPoseResult> found;
  if (!regions.empty()) found = searchRegions(regions, coarse, max_instances, start);
  // The answers, each looked at again in its own window (config refocus); a further instance
  // that moved onto an earlier one is dropped.
  auto refocused = [&](std::vector<GamlPoseResult>& answers) {
    if (config_.refocus != GamlPoseEstimationConfig::Refocus::kOff && !givenRegion(roi_, gt_mask_)) {
      std::vector<GamlPoseResult> kept;
      for (GamlPoseResult& a : answers) {
        refocus(a);
        if (kept.empty() || isNewInstance(a, kept)) kept.push_back(std::move(a));
      }
      answers = std::move(kept);
    }
    for (GamlPoseResult& a : answers) a.times.total = msSince(start);
    return std::move(answers);
  };
  if (givenRegion(roi_, gt_mask_) || (!found.empty() && convincing(found[0], config_.coarse_retry_below)) ||
      config_.coarse_retry == GamlPoseEstimationConfig::CoarseRetry::kOff) {
    if (found.empty()) {
      none.times.total = msSince(start);
      found.push_back(none);
    }
    return refocused(found);
  }
  // Not convincing: look again, first with a second coarse pass, then (surface_regions) at the
  // clusters standing off the frame's planes; each look's regions lie a diameter or more from
  // those tried before, and its answer replaces the kept one only when it convinces.
  if (found.empty()) {  // the first coarse pass found no region: "not found" unless a look convinces
    none.times = coarse;
    found.push_back(none);
  }
  std::vector<ObjectRegion> tried = regions;
  StageTimes times = found[0].times;
  std::vector<GamlPoseResult::RegionAttempt> attempts = found[0].region_attempts;
  int regions_found = found[0].regions_found, regions_tried = found[0].regions_tried;
  auto lookAgain = [&](const std::vector<ObjectRegion>& proposed, const StageTimes& look_times, int max_new,
                       const std::string& what) {
    std::vector<ObjectRegion> more;
    for (const ObjectRegion& x : proposed) {
      bool near = false;
      for (const ObjectRegion& y : tried) near = near || (x.centre - y.centre).norm() < embedding_.diameter;
      if (!near && static_cast<int>(more.size()) < max_new) more.push_back(x);
    }
    tried.insert(tried.end(), more.begin(), more.end());
    std::vector<GamlPoseResult> retried;
    if (!more.empty()) retried = searchRegions(more, look_times, max_instances, start);
    addTimes(times, retried.empty() ? look_times : retried[0].times);
    if (retried.empty()) return;
    const GamlPoseResult& second = retried[0];
    const int tried_before = static_cast<int>(attempts.size());
    attempts.insert(attempts.end(), second.region_attempts.begin(), second.region_attempts.end());
    regions_found += second.regions_found;
    regions_tried += second.regions_tried;
    // A look's answer replaces the kept one only when it is convincing itself: on VGA
    // validation, taking the better of two unconvincing answers moved as many right ones
    // away as it brought (DESIGN.md, "Real camera frames").
    if (convincing(second, config_.coarse_retry_below) && better(second, found[0])) {
      found = std::move(retried);
      found[0].chosen_region += tried_before;
    } else if (!found[0].found) {
      // Not found either way: the reason says what this look's regions gave too.
      char score[160];
      std::snprintf(score, sizeof(score), "its best pose scored %.3f, below coarse_retry_below %.2f",
                    second.details.search.score, config_.coarse_retry_below);
      found[0].reason += "; " + what + ": " + std::to_string(second.regions_tried) + " region(s), " +
                         (second.found ? std::string(score) : second.reason);
    }
  };
  StageTimes again;
  GamlPoseResult none_again;
  std::vector<ObjectRegion> second = regionsToSearch(again, none_again, 1);
  if (config_.region_snap && config_.region_snap_retry && !second.empty()) snapToClusters(second, surfaceClusters(again));
  lookAgain(second, again, config_.regions.max_regions, "second coarse pass");
  bool surface_looked = false;
  if (config_.surface_regions > 0 && !convincing(found[0], config_.coarse_retry_below)) {
    StageTimes surface_times;
    const std::vector<ObjectRegion>& all = surfaceClusters(surface_times);
    const std::vector<ObjectRegion> best(
        all.begin(), all.begin() + std::min(all.size(), static_cast<size_t>(config_.surface_regions) + tried.size()));
    surface_looked = !best.empty();
    lookAgain(best, surface_times, config_.surface_regions, "surface regions");
  }
  GamlPoseResult& kept = found[0];
  kept.coarse_retried = true;
  kept.surface_regions_looked = surface_looked;
  kept.region_attempts = std::move(attempts);
  kept.regions_found = regions_found;
  kept.regions_tried = regions_tried;
  kept.times = times;
  return refocused(found);
}

std::string GamlPoseEstimationConfig::refocusName(Refocus refocus) {
  switch (refocus) {
    case Refocus::kBetter:
      return "better";
    case Refocus::kAlways:
      return "always";
    case Refocus::kOff:
      break;
  }
  return "off";
}

GamlPoseEstimationConfig::Refocus GamlPoseEstimationConfig::refocusFromName(const std::string& name) {
  for (Refocus r : {Refocus::kOff, Refocus::kBetter, Refocus::kAlways})
    if (refocusName(r) == name) return r;
  throw InvalidInput("refocus must be off, better or always, got '" + name + "'");
}

void GamlPoseEstimation::refocus(GamlPoseResult& r) const {
  if (!r.found || !r.zoomed || r.details.search.starts == 0 || model_points_.empty() ||
      r.details.search.score >= config_.refocus_below)
    return;
  const CameraIntrinsics& camera = frame_.camera;
  const Eigen::Vector3d centre = r.pose * embedding_.keypoints[kCenterKeypoint].cast<double>();
  if (!(centre.z() > 0) || !centre.allFinite()) return;
  ObjectRegion region = regionOfCentre(centre, camera, embedding_.diameter);
  // The posed model's pixels (centres), then their box in pixel edges, grown and kept in the frame.
  double u0 = std::numeric_limits<double>::infinity(), v0 = u0, u1 = -u0, v1 = -u0;
  for (const Eigen::Vector3f& p : model_points_) {
    const Eigen::Vector3d q = r.pose * p.cast<double>();
    if (!(q.z() > 0)) continue;
    const Eigen::Vector2d uv = camera.project(q);
    u0 = std::min(u0, uv.x()), u1 = std::max(u1, uv.x());
    v0 = std::min(v0, uv.y()), v1 = std::max(v1, uv.y());
  }
  if (!(u1 >= u0 && v1 >= v0)) return;
  const double grow = config_.refocus_margin * region.projected_diameter;
  const cv::Rect2d frame_box(-0.5, -0.5, frame_.rgb.cols, frame_.rgb.rows);
  region.box = cv::Rect2d(u0 - 0.5 - grow, v0 - 0.5 - grow, u1 - u0 + 1 + 2 * grow, v1 - v0 + 1 + 2 * grow) & frame_box;
  if (region.box.empty()) return;
  const auto t0 = Clock::now();
  Candidate c;
  c.target = zoomedTarget(region, c.zoom);
  const double zoom_ms = msSince(t0);
  c.segmentation = segmentPass(c.target, nullptr);
  GamlPoseResult x = posePass(c.target, c.segmentation, false);
  StageTimes spent = c.segmentation.times;
  spent.cloud_and_seeds += zoom_ms;
  spent.voting_and_pose += x.times.voting_and_pose;
  const bool take = x.found && x.details.search.starts > 0 &&
                    (config_.refocus == GamlPoseEstimationConfig::Refocus::kAlways || better(x, r));
  if (take) {
    toInputFrame(c.zoom, x);
    x.refocused = true;
    // Where the first answer came from stays told.
    x.regions_found = r.regions_found;
    x.regions_tried = r.regions_tried;
    x.region_attempts = std::move(r.region_attempts);
    x.chosen_region = r.chosen_region;
    x.coarse_retried = r.coarse_retried;
    x.surface_regions_looked = r.surface_regions_looked;
    x.times = r.times;
    r = std::move(x);
  }
  addTimes(r.times, spent);
}

std::vector<ObjectRegion> GamlPoseEstimation::surfaceRegions(StageTimes& times) const {
  const auto t0 = Clock::now();
  const Target& input = inputTarget();
  std::function<bool(const filters::SeedPoint&)> coloured;
  std::shared_ptr<const PaletteTable> table;
  if (!model_chroma_.empty() && config_.colour_gate_tolerance > 0) {
    table = paletteTable();
    coloured = [&table](const filters::SeedPoint& p) { return table->matches(p.r, p.g, p.b); };
  }
  SurfaceRegionConfig sc = config_.surface;
  sc.max_regions = std::numeric_limits<int>::max();
  sc.centre_depth_offset = config_.regions.centre_depth_offset;
  std::vector<ObjectRegion> out = findSurfaceRegions(*input.cloud, input.camera, embedding_.diameter, coloured, sc);
  times.cloud_and_seeds += msSince(t0);
  times.total += msSince(t0);
  return out;
}

void GamlPoseEstimation::snapToClusters(std::vector<ObjectRegion>& regions,
                                        const std::vector<ObjectRegion>& clusters) const {
  const double d = embedding_.diameter;
  for (ObjectRegion& r : regions) {
    if (!r.box.empty()) continue;
    // The clusters it lies in, with those a diameter from it whose boxes meet theirs: an
    // object can fall apart into clusters (a band without depth, a handle).
    auto near = [&](const ObjectRegion& c) { return (c.centre - r.centre).norm() < d; };
    cv::Rect2d in;
    for (const ObjectRegion& c : clusters)
      if (near(c) && c.box.contains(cv::Point2d(r.u, r.v))) in = in.empty() ? c.box : (in | c.box);
    if (in.empty()) continue;
    r.box = in;
    for (const ObjectRegion& c : clusters)
      if (near(c) && (c.box & in).area() > 0) r.box |= c.box;
  }
}

std::vector<ObjectRegion> GamlPoseEstimation::regionsToSearch(StageTimes& coarse, GamlPoseResult& none,
                                                              int attempt) const {
  if (givenRegion(roi_, gt_mask_)) {
    const cv::Rect box = roi_.empty() ? cv::boundingRect(gt_mask_) : roi_;
    cv::Mat depth = frame_.depth;
    if (!gt_mask_.empty() && roi_.empty()) {  // the mask's own depth, not its box's background
      depth = cv::Mat(frame_.depth.size(), CV_32FC1, cv::Scalar(0.f));
      frame_.depth.copyTo(depth, gt_mask_);
    }
    // The box is inside the frame (checked by the caller); without depth in it there is
    // nothing to find there: an answer, not an error.
    if (cv::countNonZero(depth(box) > 0.f) == 0) {
      none.reason = "the given region holds no depth";
      return {};
    }
    return {regionOfBox(box, depth, frame_.camera, embedding_.diameter, config_.regions)};
  }
  // Otherwise the coarse pass over the whole frame.
  std::vector<ObjectRegion> regions;
  const auto t0 = Clock::now();
  const Target& input = inputTarget();
  const double cloud_ms = msSince(t0);
  const Segmentation seg = segmentPass(input, &regions, attempt);
  coarse = seg.times;
  coarse.cloud_and_seeds += cloud_ms;
  if (regions.empty()) {
    none.reason = "the coarse pass over the whole frame found no region of the object";
    none.seed_indices = seg.seeds;
    none.times = coarse;
  }
  return regions;
}

std::vector<GamlPoseResult> GamlPoseEstimation::searchRegions(
    const std::vector<ObjectRegion>& regions, const StageTimes& coarse, int max_instances,
    std::chrono::steady_clock::time_point start) const {
  // Each region at the training scale: its network pass, and (with several regions) a quick
  // search to rank them.
  std::vector<Candidate> candidates;
  StageTimes sum = coarse;
  // Regions are compared by their answers' scores, plus (region_support_weight) their share of
  // the object seeds that proposed them.
  int most_support = 1;
  for (const ObjectRegion& region : regions) most_support = std::max(most_support, region.support);
  auto rankBetter = [&](const GamlPoseResult& a, int ia, const GamlPoseResult& b, int ib) {
    if (a.found != b.found) return a.found;
    if (!a.found) return false;
    auto rank = [&](const GamlPoseResult& x, int i) {
      return regionRank(x.details.search.score, std::max(0, regions[static_cast<size_t>(i)].support), most_support,
                        config_.region_support_weight);
    };
    return rank(a, ia) > rank(b, ib);
  };
  std::vector<GamlPoseResult::RegionAttempt> attempts;
  int best = -1;
  for (const ObjectRegion& region : regions) {
    const auto t0 = Clock::now();
    Candidate c;
    c.target = zoomedTarget(region, c.zoom);
    const double zoom_ms = msSince(t0);
    c.segmentation = segmentPass(c.target, nullptr);
    c.segmentation.times.cloud_and_seeds += zoom_ms;
    c.segmentation.times.total += zoom_ms;
    addTimes(sum, c.segmentation.times);
    if (regions.size() > 1) {
      c.quick = posePass(c.target, c.segmentation, true, &c.votes);
      sum.voting_and_pose += c.quick.times.voting_and_pose;
    }
    const GamlPoseResult& q = c.quick;
    attempts.push_back({region, q.found, q.found ? q.details.search.score : 0.0,
                        static_cast<int>(q.object_indices.size()), q.mean_object_probability});
    candidates.push_back(std::move(c));
    const int i = static_cast<int>(candidates.size()) - 1;
    if (best < 0 || rankBetter(candidates[i].quick, i, candidates[best].quick, best)) best = i;
    if (candidates[best].quick.found &&
        candidates[best].quick.details.search.score >= config_.region_accept_score)
      break;
  }
  // The full search on the best of the quick ranking, or on several of them.
  std::vector<int> order(candidates.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return rankBetter(candidates[a].quick, a, candidates[b].quick, b); });
  std::swap(*std::find(order.begin(), order.end(), best), order.front());  // ties: the first best
  const size_t full = std::min(order.size(), static_cast<size_t>(std::max(1, config_.region_full_searches)));
  GamlPoseResult r;
  for (size_t k = 0; k < full; ++k) {
    Candidate& c = candidates[order[k]];
    // A further region only while the best full answer is not convincing.
    if (k > 0 && (!c.quick.found || (r.found && r.details.search.score >= config_.region_accept_score)))
      break;
    GamlPoseResult x = posePass(c.target, c.segmentation, false, &c.votes);
    sum.voting_and_pose += x.times.voting_and_pose;
    if (k == 0 || rankBetter(x, order[k], r, best)) {
      r = std::move(x);
      best = order[k];
    }
  }
  Candidate& chosen = candidates[best];
  auto inInput = [&](const Candidate& c, GamlPoseResult& x) {
    toInputFrame(c.zoom, x);
    x.regions_found = static_cast<int>(regions.size());
  };
  inInput(chosen, r);
  r.regions_tried = static_cast<int>(candidates.size());
  r.region_attempts = std::move(attempts);
  r.chosen_region = best;
  r.times = sum;
  r.times.total = msSince(start);
  std::vector<GamlPoseResult> found{r};
  if (!r.found || max_instances < 2) return found;
  // Further instances: beside the first in its own window, then in the other regions.
  std::vector<GamlPoseResult> in_window{found[0]};
  moreInstances(chosen.target, chosen.segmentation, max_instances, in_window);
  for (size_t k = 1; k < in_window.size(); ++k) {
    inInput(chosen, in_window[k]);
    found.push_back(std::move(in_window[k]));
  }
  for (size_t k = 0; k < regions.size() && static_cast<int>(found.size()) < max_instances; ++k) {
    if (static_cast<int>(k) == best) continue;
    bool seen = false;
    for (const auto& f : found)
      seen =
          seen || (f.pose * embedding_.keypoints[kCenterKeypoint].cast<double>() - regions[k].centre).norm() <
                      embedding_.diameter;
    if (seen) continue;
    Candidate fresh;
    if (k >= candidates.size()) {  // not tried by the ranking: its own network pass now
      fresh.target = zoomedTarget(regions[k], fresh.zoom);
      fresh.segmentation = segmentPass(fresh.target, nullptr);
    }
    Candidate& c = k < candidates.size() ? candidates[k] : fresh;
    GamlPoseResult x = posePass(c.target, c.segmentation, false, &c.votes);
    if (!isNewInstance(x, found)) continue;
    inInput(c, x);
    found.push_back(std::move(x));
  }
  return found;
}

}  // namespace pcl_gaml
