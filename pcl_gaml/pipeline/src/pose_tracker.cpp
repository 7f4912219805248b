#include "pcl_gaml/pipeline/pose_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "pcl_gaml/error.h"
#include "pcl_gaml/pipeline/model_colours.h"
#include "stopwatch.h"

namespace pcl_gaml {

namespace {
using detail::Clock;
using detail::msSince;

/// The frame's depth pixels inside a window, back-projected at an even stride.
struct WindowPoints {
  std::vector<Eigen::Vector3f> xyz;
  std::vector<Eigen::Vector3f> chroma;
};

/// The pixel box of `points` (object coordinates) posed by `poses`, grown by `margin` x its
/// size on each side and clipped to the frame; empty when nothing lies in front of the camera.
cv::Rect projectedWindow(const std::vector<Eigen::Vector3f>& points, const std::vector<Pose>& poses,
                         const CameraIntrinsics& camera, double margin) {
  double u0 = std::numeric_limits<double>::infinity(), v0 = u0, u1 = -u0, v1 = -u0;
  const size_t stride = std::max<size_t>(1, points.size() / 200);
  for (const Pose& pose : poses)
    for (size_t i = 0; i < points.size(); i += stride) {
      const Eigen::Vector3d x = pose * points[i].cast<double>();
      if (!(x.z() > 1e-6)) continue;
      const Eigen::Vector2d uv = camera.project(x);
      u0 = std::min(u0, uv.x()), u1 = std::max(u1, uv.x());
      v0 = std::min(v0, uv.y()), v1 = std::max(v1, uv.y());
    }
  if (!(u1 >= u0)) return {};
  const double mu = margin * (u1 - u0), mv = margin * (v1 - v0);
  const int x0 = std::max(0, static_cast<int>(std::floor(u0 - mu))), y0 = std::max(0, static_cast<int>(std::floor(v0 - mv)));
  const int x1 = std::min(camera.width, static_cast<int>(std::ceil(u1 + mu)) + 1);
  const int y1 = std::min(camera.height, static_cast<int>(std::ceil(v1 + mv)) + 1);
  if (x1 <= x0 || y1 <= y0) return {};
  return {x0, y0, x1 - x0, y1 - y0};
}

WindowPoints backProject(const RgbdFrame& frame, const cv::Rect& window, int max_points) {
  WindowPoints out;
  const double area = static_cast<double>(window.width) * window.height;
  const int stride = std::max(1, static_cast<int>(std::ceil(std::sqrt(area / std::max(1, max_points)))));
  const CameraIntrinsics& k = frame.camera;
  for (int v = window.y; v < window.y + window.height; v += stride) {
    const float* depth = frame.depth.ptr<float>(v);
    const cv::Vec3b* bgr = frame.rgb.ptr<cv::Vec3b>(v);
    for (int u = window.x; u < window.x + window.width; u += stride) {
      const float z = depth[u];
      if (!(z > 0.f)) continue;
      out.xyz.emplace_back(static_cast<float>((u - k.cx()) * z / k.fx()), static_cast<float>((v - k.cy()) * z / k.fy()), z);
      out.chroma.push_back(
          registration::DensePoseSearch::chromaticity(bgr[u][2] / 255.f, bgr[u][1] / 255.f, bgr[u][0] / 255.f));
    }
  }
  return out;
}

/// The points of `indices` whose colour the object showed in its context views, as the
/// pipeline gates its segmentation (GamlPoseEstimationConfig::colour_gate_tolerance): the
/// floor and a neighbour next to the object fall away. Kept as they are when the gate would
/// leave too few.
void gateByColour(const WindowPoints& w, const ColourPalette& palette, const GamlPoseEstimationConfig& c,
                  std::vector<int>& indices) {
  if (!(c.colour_gate_tolerance > 0)) return;
  std::vector<Eigen::Vector3f> chroma;
  for (int i : indices) chroma.push_back(w.chroma[i]);
  keepPaletteColours(palette, chroma, c.colour_gate_tolerance, c.min_object_points, c.colour_gate_min_kept, indices);
}

/// The search's scene and colours: the window points of `keep`.
void setScene(registration::DensePoseSearch& search, const WindowPoints& w, const std::vector<int>& keep,
              const std::vector<Eigen::Vector3f>& model_chroma) {
  registration::DensePoseSearch::Cloud::Ptr scene(new registration::DensePoseSearch::Cloud);
  std::vector<Eigen::Vector3f> chroma;
  for (int i : keep) {
    scene->push_back(pcl::PointXYZ(w.xyz[i].x(), w.xyz[i].y(), w.xyz[i].z()));
    chroma.push_back(w.chroma[i]);
  }
  search.setScene(scene);
  if (!model_chroma.empty()) search.setColours(model_chroma, std::move(chroma));
}
}  // namespace

PoseTracker::PoseTracker(GamlPoseEstimation::Ptr estimator, const PoseTrackerConfig& config)
    : estimator_(std::move(estimator)), config_(config) {
  if (!estimator_) throw InvalidInput("PoseTracker: field 'estimator': null");
}

const ColourPalette& PoseTracker::palette() const {
  const std::vector<Eigen::Vector3f>& chroma = estimator_->denseModelChroma();
  auto same = [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    return (a.array() == b.array() || (a.array().isNaN() && b.array().isNaN())).all();
  };
  if (!palette_ || palette_of_.size() != chroma.size() ||
      !std::equal(chroma.begin(), chroma.end(), palette_of_.begin(), same)) {
    palette_ = std::make_shared<const ColourPalette>(chroma);
    palette_of_ = chroma;
  }
  return *palette_;
}

TrackResult PoseTracker::localSearch(const RgbdFrame& frame, const Pose& start, const Pose* previous) const {
  const auto t0 = Clock::now();
  TrackResult out;
  out.tracked = true;
  out.lost_score = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Eigen::Vector3f>& model = estimator_->denseModelPoints();
  if (model.empty())
    throw InvalidInput("PoseTracker: the registered object has no object model (register it with its mesh, or "
                       "load an embedding that carries its model points)");
  const double diameter = estimator_->objectEmbedding().diameter;
  std::vector<Pose> starts = {start};
  if (previous != nullptr && config_.constant_velocity) {
    // The camera-frame motion of the last frame, applied once more.
    const Pose motion = start * previous->inverse();
    starts.push_back(motion * start);
  }
  const cv::Rect window = projectedWindow(model, starts, frame.camera, config_.relative_window_margin);
  auto finish = [&](double score) {
    out.score = score;
    out.found = score >= config_.lost_below;
    out.ms = msSince(t0);
    return out;
  };
  if (window.empty()) return finish(-std::numeric_limits<double>::infinity());
  const WindowPoints points = backProject(frame, window, config_.max_window_points);

  registration::DensePoseSearchConfig c = estimator_->config().pose.search;
  c.hypotheses = registration::RotationHypotheses::kNone;
  c.uniform_rotations = 0;
  c.relative_cluster_tolerance = 0.0;
  c.iterations = config_.icp_iterations;
  c.max_scene_points = config_.max_scene_points;
  registration::DensePoseSearch search = estimator_->objectSearch(c);
  std::vector<float> depth(frame.depth.begin<float>(), frame.depth.end<float>());
  search.setDepthImage(frame.camera, std::move(depth));

  // Each start: ICP on the pixels near it, then on those near its answer, and the score there.
  registration::DensePoseSearchResult best;
  best.score = -std::numeric_limits<double>::infinity();
  for (const Pose& s : starts) {
    std::vector<int> near = search.pointsNear(s, points.xyz, config_.relative_gate * diameter);
    gateByColour(points, palette(), estimator_->config(), near);
    if (static_cast<int>(near.size()) < config_.min_points) continue;
    setScene(search, points, near, estimator_->denseModelChroma());
    const Pose first = search.icp(s);
    std::vector<int> on = search.pointsNear(first, points.xyz, config_.relative_final_gate * diameter);
    gateByColour(points, palette(), estimator_->config(), on);
    if (static_cast<int>(on.size()) < config_.min_points) continue;
    setScene(search, points, on, estimator_->denseModelChroma());
    registration::DensePoseSearchResult r = search.search(first);
    if (r.score > best.score) {
      best = r;
      out.scene_points = static_cast<int>(on.size());
    }
  }
  out.pose = best.pose;
  return finish(best.score);
}

TrackResult PoseTracker::track(const RgbdFrame& frame) {
  frame.validate();
  const auto t0 = Clock::now();
  TrackResult local;
  bool have_local = false;
  if (poses_ > 0) {
    local = localSearch(frame, last_, poses_ > 1 ? &before_ : nullptr);
    have_local = local.score > -std::numeric_limits<double>::infinity();
    if (local.found && local.score >= reference_ - config_.lost_drop) {
      before_ = last_;
      last_ = local.pose;
      poses_ = 2;
      local.ms = msSince(t0);
      return local;
    }
  }
  TrackResult out;
  out.tracked = false;
  out.lost_score = have_local ? local.score : std::numeric_limits<double>::quiet_NaN();
  estimator_->setInputFrame(frame);
  out.estimate = estimator_->estimate();
  out.found = out.estimate.found;
  out.pose = out.estimate.pose;
  out.score = out.estimate.details.search.score;
  double score_here = out.found ? localSearch(frame, out.pose).score : -std::numeric_limits<double>::infinity();
  // The full estimate can be wrong where the track was right (a near-symmetric turn): it
  // replaces the tracked pose only when the local score prefers it.
  if (have_local && local.found && local.score >= score_here) {
    local.kept_over_estimate = true;
    local.estimate = std::move(out.estimate);
    out = std::move(local);
    score_here = out.score;
  }
  // A new start unless the track was kept: no motion is known across a lost frame.
  poses_ = !out.found ? 0 : out.kept_over_estimate ? 2 : 1;
  if (out.kept_over_estimate) before_ = last_;
  last_ = out.pose;
  if (out.found) reference_ = score_here;
  out.ms = msSince(t0);
  return out;
}

}  // namespace pcl_gaml
