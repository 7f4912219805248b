#include "pcl_gaml/pipeline/gaml_pose_estimation.h"
#include "pcl_gaml/pipeline/shared_surface.h"
#include "pcl_gaml/pipeline/machine_load.h"

#include <algorithm>
#include <exception>
#include <thread>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>

#include <opencv2/imgproc.hpp>

#include "pcl_gaml/error.h"
#include "pcl_gaml/keypoints.h"
#include "pcl_gaml/learn/runtime.h"
#include "pcl_gaml/pipeline/model_colours.h"
#include "stopwatch.h"

namespace pcl_gaml {

namespace {
using detail::Clock;
using detail::msSince;

/// Whether the pipeline's own clouds need the whole frame's normals (the FPFH backbone reads
/// them); otherwise each pass estimates them at its seeds, the same values at a tenth of the
/// cost.
bool cloudsNeedNormals(const GamlPoseEstimationConfig& config) {
  return !learn::FrameSeeds(config.seeds).normalsAtSeeds();
}

/// A search's uniform rotation starts: `crops` (the pass's own count), or on a camera frame
/// camera_frame_uniform_rotations when it is set.
int uniformRotations(const GamlPoseEstimationConfig& config, int crops, bool camera_frame) {
  return camera_frame && config.camera_frame_uniform_rotations >= 0 ? config.camera_frame_uniform_rotations : crops;
}

/// The frame's cloud, with its normals only when `with_normals`.
filters::SeedCloud::Ptr cloudOf(const RgbdFrame& frame, bool with_normals) {
  filters::SeedCloud::Ptr cloud(new filters::SeedCloud);
  filters::RgbdToCloud::Config config;
  config.estimate_normals = with_normals;
  filters::RgbdToCloud to_cloud(config);
  to_cloud.setInputFrame(frame);
  to_cloud.compute(*cloud);
  return cloud;
}

std::vector<float> depthOf(const filters::SeedCloud& cloud) {
  std::vector<float> depth(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) depth[i] = std::isfinite(cloud[i].z) ? cloud[i].z : 0.f;
  return depth;
}

// Least squares of u = fx x/z + cx and v = fy y/z + cy over the valid points; an unfit
// camera (width 0: fewer than two distinct columns or rows) turns the see-through check off.
CameraIntrinsics fitIntrinsics(const filters::SeedCloud& cloud) {
  Eigen::Matrix2d au = Eigen::Matrix2d::Zero(), av = Eigen::Matrix2d::Zero();
  Eigen::Vector2d bu = Eigen::Vector2d::Zero(), bv = Eigen::Vector2d::Zero();
  for (std::uint32_t v = 0; v < cloud.height; ++v)
    for (std::uint32_t u = 0; u < cloud.width; ++u) {
      const auto& p = cloud.at(u, v);
      if (!std::isfinite(p.z) || !(p.z > 0.f)) continue;
      const Eigen::Vector2d xu(p.x / p.z, 1.0), xv(p.y / p.z, 1.0);
      au += xu * xu.transpose();
      bu += xu * u;
      av += xv * xv.transpose();
      bv += xv * v;
    }
  CameraIntrinsics camera;
  if (std::abs(au.determinant()) < 1e-12 || std::abs(av.determinant()) < 1e-12) return camera;
  const Eigen::Vector2d fu = au.ldlt().solve(bu), fv = av.ldlt().solve(bv);
  return CameraIntrinsics::fromFocal(fu[0], fv[0], fu[1], fv[1], static_cast<int>(cloud.width),
                                     static_cast<int>(cloud.height));
}

}  // namespace

GamlPoseEstimationConfig::GamlPoseEstimationConfig() { seeds.local_normals = true; }

GamlPoseEstimation::GamlPoseEstimation(std::shared_ptr<const learn::GamlModel> model,
                                       const GamlPoseEstimationConfig& config)
    : model_(std::move(model)), config_(config) {
  if (!model_) throw InvalidInput("GamlPoseEstimation: no model");
  setConfig(config);
  warmUp(*model_);
}

void GamlPoseEstimation::warmUp(const learn::GamlModel& model) const {
  if (!config_.warm_up) return;
  if (config_.heap_reserve_mb > 0) learn::reserveHeap(static_cast<std::size_t>(config_.heap_reserve_mb) << 20);
  model.warmUp(config_.seeds.num_seeds,
               config_.predict.max_decoded_points > 0 ? config_.predict.max_decoded_points : config_.predict.max_object_points);
}

void GamlPoseEstimation::setConfig(const GamlPoseEstimationConfig& config) {
  if (config.heap_reserve_mb < 0)
    throw InvalidInput("heap_reserve_mb must be >= 0 (0: no reserve), got " + std::to_string(config.heap_reserve_mb));
  if (config.context_seeds != 0 && config.context_seeds < 16)
    throw InvalidInput("context_seeds must be 0 (the targets' seeds) or at least 16, got " +
                       std::to_string(config.context_seeds));
  config_ = config;
  palette_table_.reset();  // made at the config's colour_gate_tolerance
  dropEarlierPasses();
  // The seeds must carry what the model's backbone eats.
  config_.seeds.fpfh_features = model_->config().backbone.type == learn::BackboneType::kPrecomputed;
}

void GamlPoseEstimation::setContext(const std::vector<AnnotatedView>& views, const ObjectModel& object) {
  if (static_cast<int>(views.size()) < config_.min_context_views)
    throw InvalidInput("setContext: " + std::to_string(views.size()) + " context view(s) of object " +
                       std::to_string(object.id) + "; at least " + std::to_string(config_.min_context_views) +
                       " are needed");
  if (!(object.diameter > 0)) throw InvalidInput("setContext: object " + std::to_string(object.id) + " has no diameter");
  learn::FrameSeedsConfig context_seeds = config_.seeds;
  if (config_.context_seeds > 0) context_seeds.num_seeds = config_.context_seeds;
  const learn::FrameSeeds seeder(context_seeds);
  auto which = [&](size_t i) { return "setContext: view " + std::to_string(i) + " (" + views[i].frame.source + ")"; };
  for (size_t i = 0; i < views.size(); ++i) {
    if (views[i].visible_mask.empty() || cv::countNonZero(views[i].visible_mask) == 0)
      throw InvalidInput(which(i) + " has an empty visible mask");
    if (views[i].visible_mask.type() != CV_8UC1 || views[i].visible_mask.size() != views[i].frame.depth.size())
      throw InvalidInput(which(i) + ": the visible mask is not a CV_8UC1 image of the frame's size");
  }
  // Each view's cloud, seeds and labels depend on it alone (its own seed): context_workers
  // threads share them, with the same results in any order.
  std::vector<AnnotatedView> scaled(views.size());
  std::vector<learn::LabeledFrame> labeled(views.size());
  std::vector<std::exception_ptr> failed(views.size());
  auto prepare = [&](size_t first, size_t step) {
    for (size_t i = first; i < views.size(); i += step) try {
        scaled[i] = contextViewAtScale(views[i], object);
        labeled[i] = seeder.computeLabeled(scaled[i], object.keypoints, config_.seed + static_cast<unsigned>(i));
      } catch (...) {
        failed[i] = std::current_exception();
      }
  };
  const int threads = config_.context_workers > 0 ? config_.context_workers : learn::runtimeThreads();
  const size_t workers = std::min(views.size(), static_cast<size_t>(std::max(1, threads)));
  std::vector<std::thread> pool;
  for (size_t w = 1; w < workers; ++w) pool.emplace_back(prepare, w, workers);
  prepare(0, workers);
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);  // the first view's error, as one worker would have met it
  std::vector<learn::LabeledFrame> context;
  for (size_t i = 0; i < views.size(); ++i) {
    learn::LabeledFrame& f = labeled[i];
    int on = 0, far = 0;
    for (int j = 0; j < f.input.size(); ++j) {
      if (!f.targets.is_object[j]) continue;
      ++on;
      far += f.targets.offsets.block<1, 3>(j, 3 * kCenterKeypoint).norm() > 0.75 * object.diameter;
    }
    if (on == 0) throw InvalidInput(which(i) + ": no seed fell on the visible mask");
    if (far * 2 > on)
      throw InvalidInput(which(i) + ": the pose does not fit the view (" + std::to_string(far) + " of " +
                         std::to_string(on) + " object seeds lie farther than 0.75 diameter from the posed centre)");
    context.push_back(std::move(f));
  }
  learn::ObjectEmbedding e = [&] {
    const learn::IntraOpThreads network(networkThreads());
    return model_->encode(context, object.keypoints);
  }();
  e.object_id = object.id;
  e.diameter = object.diameter;
  const size_t rendered = static_cast<size_t>(
      std::count_if(views.begin(), views.end(), [](const AnnotatedView& v) { return v.rendered_from_mesh; }));
  e.context_source = rendered == 0               ? learn::ContextSource::kViews
                     : rendered == views.size()  ? learn::ContextSource::kMesh
                                                 : learn::ContextSource::kMeshAndViews;
  setObjectEmbedding(e, &object);
  context_ = std::move(context);  // for the camera-frame model, when one is needed
  if (model_points_.empty()) return;
  // The appearance goes into the embedding too, so a saved one checks colours as well.
  const std::vector<Eigen::Vector3f> chroma =
      modelChromaticity(model_points_, scaled, config_.relative_colour_distance * object.diameter);
  for (size_t i = 0; i < chroma.size(); ++i) {
    if (!chroma[i].allFinite()) continue;
    embedding_.appearance_points.push_back(model_points_[i]);
    embedding_.appearance_chroma.push_back(chroma[i]);
  }
  if (config_.colour_check) model_chroma_ = chroma;
  palette_.reset();
  palette_table_.reset();
}

void GamlPoseEstimation::setObjectEmbedding(const learn::ObjectEmbedding& embedding, const ObjectModel* object) {
  if (!(embedding.diameter > 0)) throw InvalidInput("object embedding has no diameter");
  dropEarlierPasses();
  embedding_ = embedding;
  has_embedding_ = true;
  context_.clear();
  frame_embedding_ready_ = false;
  model_points_.clear();
  model_chroma_.clear();
  palette_.reset();
  palette_table_.reset();
  model_search_ = registration::DensePoseSearch();
  if (object != nullptr && !object->mesh.faces.empty()) {
    model_points_ = sampleSurface(object->mesh, config_.dense_model_points, config_.seed);
    if (config_.use_symmetries && !object->symmetry.empty()) model_search_.setSymmetries(object->symmetry.expand(36));
    // Carried by the embedding, so that a saved one gives the dense stage without the mesh.
    embedding_.model_points = model_points_;
  } else {
    model_points_ = embedding.model_points;
  }
  if (!model_points_.empty()) model_search_.setModelPoints(model_points_);
  if (config_.colour_check && !model_points_.empty() && !embedding.appearance_points.empty())
    model_chroma_ = transferChromaticity(embedding.appearance_points, embedding.appearance_chroma, model_points_,
                                         config_.relative_colour_distance * embedding.diameter);
}

void GamlPoseEstimation::setObjectEmbedding(const std::string& path, const ObjectModel* object) {
  setObjectEmbedding(learn::ObjectEmbedding::load(path), object);
}

void GamlPoseEstimation::setCameraFrameModel(std::shared_ptr<const learn::GamlModel> model) {
  if (model && model->config().backbone.type != model_->config().backbone.type)
    throw InvalidInput("setCameraFrameModel: its backbone differs from the first model's; the seeds carry one kind");
  if (model && model->modelId() == model_->modelId()) model = nullptr;  // one model for all
  dropEarlierPasses();
  frame_model_ = std::move(model);
  frame_embedding_ready_ = false;
  if (frame_model_) warmUp(*frame_model_);
}

bool GamlPoseEstimation::cameraFrame() const {
  return has_input_ && !atTrainingScale(frame_.rgb.cols, frame_.rgb.rows, config_.view_scale) && frame_.camera.valid();
}

const learn::ObjectEmbedding* GamlPoseEstimation::cameraFrameEmbedding() const {
  if (!frame_model_ || !has_embedding_) return nullptr;
  if (frame_embedding_ready_) return &frame_embedding_;
  const std::string& id = embedding_.camera_frames.model_id;
  if (id == frame_model_->modelId()) {
    frame_embedding_ = embedding_.forCameraFrames();
  } else if (!id.empty()) {
    throw InvalidInput("the embedding of object " + std::to_string(embedding_.object_id) +
                       " has camera-frame latents of model " + id + ", the camera-frame model is " +
                       frame_model_->modelId() + "; register the object again with these models");
  } else if (!context_.empty()) {
    const learn::IntraOpThreads network(networkThreads());
    learn::ObjectEmbedding e = frame_model_->encode(context_, embedding_.keypoints);
    frame_embedding_ = embedding_;
    frame_embedding_.z_kp = std::move(e.z_kp);
    frame_embedding_.z_seg = std::move(e.z_seg);
    frame_embedding_.model_id = e.model_id;
  } else {
    return nullptr;  // an embedding without them: camera frames use the first model
  }
  frame_embedding_ready_ = true;
  return &frame_embedding_;
}

GamlPoseEstimation::Network GamlPoseEstimation::network(const Target& t, bool coarse) const {
  const GamlPoseEstimationConfig::FrameModelPasses& use = config_.frame_model_passes;
  const bool given = !roi_.empty() || !gt_mask_.empty();
  if (frame_model_ && !first_model_only_ && cameraFrame() &&
      (coarse ? use.coarse : t.zoomed && (given ? use.given : use.regions)))
    if (const learn::ObjectEmbedding* e = cameraFrameEmbedding()) return {frame_model_.get(), e};
  return {model_.get(), &embedding_};
}

std::string GamlPoseEstimationConfig::frameModelPassesName(const FrameModelPasses& passes) {
  std::string out;
  for (const auto& [on, name] : {std::make_pair(passes.coarse, "coarse"), std::make_pair(passes.regions, "regions"),
                                 std::make_pair(passes.given, "given")})
    if (on) out += (out.empty() ? "" : ",") + std::string(name);
  return out.empty() ? "none" : out;
}

GamlPoseEstimationConfig::FrameModelPasses GamlPoseEstimationConfig::frameModelPassesFromName(const std::string& name) {
  FrameModelPasses passes{false, false, false};
  if (name == "none") return passes;
  size_t start = 0;
  while (start <= name.size()) {
    const size_t end = std::min(name.find(',', start), name.size());
    const std::string word = name.substr(start, end - start);
    if (word == "coarse") passes.coarse = true;
    else if (word == "regions") passes.regions = true;
    else if (word == "given") passes.given = true;
    else
      throw InvalidInput("camera-frame model passes must be none or a comma list of coarse, regions and given, got '" +
                         name + "'");
    start = end + 1;
  }
  return passes;
}

learn::ObjectEmbedding GamlPoseEstimation::objectEmbedding() const {
  learn::ObjectEmbedding e = embedding_;
  if (e.camera_frames.model_id.empty())
    if (const learn::ObjectEmbedding* f = cameraFrameEmbedding()) e.camera_frames = {f->z_kp, f->z_seg, f->model_id};
  return e;
}

AnnotatedView GamlPoseEstimation::contextViewAtScale(const AnnotatedView& view, const ObjectModel& object) const {
  const Eigen::Vector3d centre = view.object_to_camera * object.keypoints[kCenterKeypoint].cast<double>();
  if (atTrainingScale(view.frame.rgb.cols, view.frame.rgb.rows, config_.view_scale) || !(centre.z() > 0)) return view;
  const ObjectRegion region = regionOfCentre(centre, view.frame.camera, object.diameter);
  return zoomView(view, region.u, region.v, zoomWindow(region, config_.view_scale), config_.view_scale.size);
}

void GamlPoseEstimation::setInputFrame(const RgbdFrame& frame) {
  frame.validate();
  frame_ = frame;
  has_input_ = true;
  taken_.clear();
  dropEarlierPasses();
  input_ = Target();
  input_.image = frame.rgb;
  input_.camera = frame.camera;
}

void GamlPoseEstimation::setInputCloud(const filters::SeedCloud::ConstPtr& cloud) {
  if (!cloud || cloud->empty()) throw InvalidInput("setInputCloud: empty cloud");
  if (!cloud->isOrganized()) throw InvalidInput("setInputCloud: the cloud must be organized (one point per pixel)");
  input_ = Target();
  taken_.clear();
  dropEarlierPasses();
  input_.cloud = cloud;
  input_.normals_in_cloud = true;
  input_.image = learn::FrameSeeds::imageOf(*cloud);
  input_.camera = fitIntrinsics(*cloud);
  input_.depth = depthOf(*cloud);
  // The same input as a frame, so that it can be zoomed (when its camera could be fitted).
  frame_ = RgbdFrame();
  frame_.rgb = input_.image;
  frame_.depth = cv::Mat(static_cast<int>(cloud->height), static_cast<int>(cloud->width), CV_32FC1, input_.depth.data()).clone();
  frame_.camera = input_.camera;
  frame_.source = "input cloud";
  has_input_ = true;
}

const GamlPoseEstimation::Target& GamlPoseEstimation::inputTarget() const {
  if (!input_.cloud) {
    const bool share = shared_ && shared_->frame_key == static_cast<const void*>(frame_.depth.data);
    const bool with_normals = cloudsNeedNormals(config_);
    if (share && shared_->cloud && (shared_->cloud_has_normals || !with_normals)) {
      input_.cloud = shared_->cloud;
      input_.normals_in_cloud = shared_->cloud_has_normals;
    } else {
      input_.cloud = cloudOf(frame_, with_normals);
      input_.normals_in_cloud = with_normals;
      if (share) {
        shared_->cloud = input_.cloud;
        shared_->cloud_has_normals = with_normals;
      }
    }
    input_.depth = depthOf(*input_.cloud);
  }
  input_.mask = gt_mask_;
  input_.roi = roi_.empty() ? cv::Rect2d() : cv::Rect2d(roi_.x - 0.5, roi_.y - 0.5, roi_.width, roi_.height);
  return input_;
}

GamlPoseEstimation::Target GamlPoseEstimation::zoomedTarget(const ObjectRegion& region, ZoomedFrame& zoom) const {
  zoom = zoomFrame(frame_, region.u, region.v, zoomWindow(region, config_.view_scale), config_.view_scale.size);
  Target t;
  t.normals_in_cloud = cloudsNeedNormals(config_);
  t.cloud = cloudOf(zoom.frame, t.normals_in_cloud);
  t.image = zoom.frame.rgb;
  t.camera = zoom.frame.camera;
  t.depth = depthOf(*t.cloud);
  t.zoomed = true;
  if (!gt_mask_.empty()) t.mask = zoomMask(gt_mask_, zoom);
  if (!roi_.empty()) {
    // The region's corners (pixel edges) in virtual pixel coordinates.
    const double u0 = (roi_.x - 0.5 - zoom.origin_u) * zoom.scale, v0 = (roi_.y - 0.5 - zoom.origin_v) * zoom.scale;
    t.roi = cv::Rect2d(u0, v0, roi_.width * zoom.scale, roi_.height * zoom.scale);
  } else if (gt_mask_.empty() && !region.box.empty()) {
    // A region that knows its pixels: only seeds among them may be the object.
    t.roi = cv::Rect2d((region.box.x - zoom.origin_u) * zoom.scale, (region.box.y - zoom.origin_v) * zoom.scale,
                       region.box.width * zoom.scale, region.box.height * zoom.scale);
  } else if (gt_mask_.empty() && config_.region_box > 0) {
    // A coarse region: only seeds within region_box x its projected diameter of its centre.
    const double side = config_.region_box * region.projected_diameter;
    t.roi = cv::Rect2d((region.u - 0.5 * side - zoom.origin_u) * zoom.scale,
                       (region.v - 0.5 * side - zoom.origin_v) * zoom.scale, side * zoom.scale, side * zoom.scale);
  }
  return t;
}

const ColourPalette& GamlPoseEstimation::palette() const {
  if (!palette_) palette_ = std::make_shared<const ColourPalette>(model_chroma_);
  return *palette_;
}

std::shared_ptr<const PaletteTable> GamlPoseEstimation::paletteTable() const {
  if (!palette_table_) palette_table_ = std::make_shared<const PaletteTable>(palette(), config_.colour_gate_tolerance);
  return palette_table_;
}

double GamlPoseEstimation::gateByColour(const learn::SeedInput& input, std::vector<int>& object_indices) const {
  std::vector<Eigen::Vector3f> chroma;
  for (int i : object_indices)
    chroma.push_back(registration::DensePoseSearch::chromaticity(input.rgb(i, 0), input.rgb(i, 1), input.rgb(i, 2)));
  return keepPaletteColours(palette(), chroma, config_.colour_gate_tolerance,
                            config_.min_object_points, config_.colour_gate_min_kept, object_indices);
}

pcl::IndicesConstPtr GamlPoseEstimation::colourCandidates(const filters::SeedCloud& cloud) const {
  if (!config_.coarse_colour_seeds || model_chroma_.empty() || !(config_.colour_gate_tolerance > 0)) return nullptr;
  const std::shared_ptr<const PaletteTable> table = paletteTable();
  auto out = std::make_shared<pcl::Indices>();
  for (size_t i = 0; i < cloud.size(); ++i) {
    const filters::SeedPoint& p = cloud[i];
    if (std::isfinite(p.z) && table->matches(p.r, p.g, p.b)) out->push_back(static_cast<pcl::index_t>(i));
  }
  if (static_cast<int>(out->size()) < config_.coarse_colour_min_pixels) return nullptr;
  return out;
}

registration::DensePoseSearchConfig GamlPoseEstimation::searchConfigForObject(
    registration::DensePoseSearchConfig config) const {
  if (embedding_.context_source == learn::ContextSource::kMesh && config_.mesh_switch_margin >= 0.0)
    config.switch_margin = config_.mesh_switch_margin;
  return config;
}

registration::DensePoseSearch GamlPoseEstimation::preparedSearch(const registration::DensePoseSearchConfig& config,
                                                                 const GamlPoseResult& result) const {
  registration::DensePoseSearch search = model_search_;
  search.setConfig(searchConfigForObject(config));
  search.setCenter(embedding_.keypoints[kCenterKeypoint].cast<double>());
  search.setDiameter(embedding_.diameter);
  // Without votes (no estimate yet) every support is 0, and so is the term.
  std::vector<Eigen::Vector3d> canonical, voted;
  std::vector<double> weights;
  for (int k = 0; k < kNumKeypoints; ++k) {
    canonical.push_back(embedding_.keypoints[k].cast<double>());
    voted.push_back(result.details.clustering.keypoints[k].position.cast<double>());
    weights.push_back(result.details.clustering.keypoints[k].support);
  }
  search.setKeypointPrior(std::move(canonical), std::move(voted), std::move(weights));
  return search;
}

int GamlPoseEstimation::searchThreads() const {
  return config_.search_threads > 0 ? config_.search_threads : threadsForCurrentLoad(learn::runtimeThreads());
}

int GamlPoseEstimation::networkThreads() const {
  return config_.network_threads > 0 ? config_.network_threads : threadsForCurrentLoad(learn::runtimeThreads());
}

registration::DensePoseSearch GamlPoseEstimation::objectSearch(const registration::DensePoseSearchConfig& config) const {
  if (model_points_.empty()) throw InvalidInput("objectSearch: no object model (register the object with its mesh or a full embedding)");
  return preparedSearch(config, GamlPoseResult());
}

registration::DensePoseSearch::Cloud::Ptr GamlPoseEstimation::setSearchEvidence(
    const Target& t, const pcl::Indices& scene_indices, registration::DensePoseSearch& search) const {
  registration::DensePoseSearch::Cloud::Ptr scene(new registration::DensePoseSearch::Cloud);
  for (int i : scene_indices) scene->push_back(pcl::PointXYZ((*t.cloud)[i].x, (*t.cloud)[i].y, (*t.cloud)[i].z));
  if (t.camera.width > 0) search.setDepthImage(t.camera, t.depth);
  if (!model_chroma_.empty()) {
    std::vector<Eigen::Vector3f> scene_chroma;
    for (int i : scene_indices) {
      const auto& q = (*t.cloud)[i];
      scene_chroma.push_back(registration::DensePoseSearch::chromaticity(q.r / 255.f, q.g / 255.f, q.b / 255.f));
    }
    search.setColours(model_chroma_, std::move(scene_chroma));
  }
  return scene;
}

bool GamlPoseEstimation::poseFromPrediction(const Target& t, const learn::SeedInput& input,
                                            const learn::Prediction& p,
                                            const registration::KeypointPoseEstimatorConfig& config,
                                            GamlPoseResult& r, VoteCache* cache) const {
  registration::KeypointVotes votes;
  votes.resize(static_cast<int>(p.decoded_indices.size()));
  for (size_t j = 0; j < p.decoded_indices.size(); ++j) {
    votes.points.row(j) = input.xyz.row(p.decoded_indices[j]);
    votes.offsets.row(j) = p.offsets.row(j);
  }
  registration::KeypointPoseEstimator pose;
  registration::KeypointPoseEstimatorConfig object_config = config;
  object_config.search = searchConfigForObject(config.search);
  pose.setConfig(object_config);
  pose.setCanonicalKeypoints(embedding_.keypoints);
  pose.setDiameter(embedding_.diameter);
  pose.setVotes(votes);
  const bool reuse = cache != nullptr && cache->valid && cache->votes.size() == votes.size() &&
                     cache->votes.points == votes.points && cache->votes.offsets == votes.offsets;
  if (reuse) pose.setClustering(cache->clustering);
  const bool dense = (config.refinement.dense || config.dense_search) && !model_points_.empty() && !r.object_indices.empty();
  if (dense) {
    pose.setModelPoints(model_points_);
    pose.denseSearch() = model_search_;
    pose.setScene(setSearchEvidence(t, r.object_indices, pose.denseSearch()));
  }
  try {
    r.details = pose.estimate();
  } catch (const InvalidInput& e) {
    // Degenerate votes from a real frame (all on one line, collapsed) mean no object here.
    r.reason = std::string("votes are degenerate: ") + e.what();
    return false;
  }
  // Fewer votes than min_points are not clustered: nothing to keep.
  if (cache != nullptr && !reuse && votes.size() >= config.min_points) {
    cache->votes = std::move(votes);
    cache->clustering = r.details.clustering;
    cache->valid = true;
  }
  r.found = r.details.found;
  r.reason = r.details.reason;
  r.pose = r.details.pose;
  r.confidence = r.details.confidence;
  r.dense_stage = dense;
  // The keypoint pose alone was never checked against the object's surface.
  if (!r.dense_stage) r.confidence *= kUnverifiedConfidence;
  for (int k = 0; k < kNumKeypoints && k < static_cast<int>(r.details.clustering.keypoints.size()); ++k)
    r.voted_keypoints[k] = r.details.clustering.keypoints[k].position;
  return true;
}

registration::DensePoseSearchResult GamlPoseEstimation::scorePose(const GamlPoseResult& result,
                                                                   const Pose& pose) const {
  if (model_points_.empty()) throw InvalidInput("scorePose: no object model (the dense stage is off)");
  if (!has_input_ || result.object_indices.empty()) throw InvalidInput("scorePose: no target or no segmentation");
  registration::DensePoseSearch search = preparedSearch(config_.pose.search, result);
  search.setScene(setSearchEvidence(inputTarget(), result.object_indices, search));
  registration::DensePoseSearchResult out;
  out.pose = search.icp(pose);
  out.terms = search.score(out.pose);
  out.score = out.terms.value(search.config());
  return out;
}

GamlPoseEstimation::Segmentation GamlPoseEstimation::segmentPass(const Target& t, std::vector<ObjectRegion>* zoom_regions,
                                                                int coarse_attempt, bool decode) const {
  const auto start = Clock::now();
  Segmentation seg;

  learn::FrameSeedsConfig seeds_config = config_.seeds;
  if (zoom_regions != nullptr && config_.coarse_seeds > 0) seeds_config.num_seeds = config_.coarse_seeds;
  // The coarse pass may look only where the object's colours are; such a pass is this
  // object's own, not shared with another's estimator.
  const bool whole_frame_retry =
      coarse_attempt > 0 && config_.coarse_retry == GamlPoseEstimationConfig::CoarseRetry::kWholeFrame;
  const pcl::IndicesConstPtr candidates =
      zoom_regions != nullptr && !whole_frame_retry ? colourCandidates(*t.cloud) : nullptr;
  // A retry's coarse pass draws another sample of seeds.
  const unsigned sample_seed = config_.seed + static_cast<unsigned>(std::max(0, coarse_attempt));
  if (candidates)
    seeds_config.num_seeds = std::min(seeds_config.num_seeds, static_cast<int>(candidates->size()));
  const learn::FrameSeeds seeder(seeds_config);
  // (A camera-frame model encodes the object's context on first use: network time.)
  const auto encode_start = Clock::now();
  const Network net = network(t, zoom_regions != nullptr);
  const double encode_ms = msSince(encode_start);
  // Another object's estimator may have done this pass on the same input already.
  const bool share = shared_ && shared_->cloud && t.cloud == shared_->cloud && !candidates;
  const SharedFrameWork::Pass* done = nullptr;
  if (share)
    for (const auto& pass : shared_->passes)
      if (pass.model == net.model && pass.num_seeds == seeds_config.num_seeds && pass.seed == sample_seed) done = &pass;
  if (done != nullptr) {
    seg.seeds = done->seeds;
    seg.input = done->input;
  } else {
    seg.seeds = seeder.sampleSeeds(t.cloud, sample_seed, candidates);
    if (t.normals_in_cloud || !seeder.normalsAtSeeds()) {
      seg.input = seeder.fromCloud(*t.cloud, seg.seeds, t.image);
    } else {
      const pcl::PointCloud<pcl::Normal> normals = seeder.normalsAt(*t.cloud, seg.seeds);
      seg.input = seeder.fromCloud(*t.cloud, seg.seeds, t.image, &normals);
    }
  }
  const learn::SeedInput& input = seg.input;
  seg.times.cloud_and_seeds = msSince(start) - encode_ms;

  const auto net_start = Clock::now();
  if (done != nullptr) {
    seg.features = done->features;
  } else {
    seg.features = net.model->features(input);
    if (share)
      shared_->passes.push_back({net.model, seeds_config.num_seeds, sample_seed, seg.seeds, seg.input, seg.features});
  }
  learn::PredictOptions opt = config_.predict;
  opt.seed = config_.seed;
  opt.decode = decode;
  seg.decoded = decode;
  if (zoom_regions != nullptr)
    opt.object_threshold = coarse_attempt > 0 ? config_.coarse_retry_threshold : config_.coarse_object_threshold;
  if (!t.mask.empty()) {
    for (int i = 0; i < input.size(); ++i)
      if (t.mask.at<uchar>(input.pixels(i, 1), input.pixels(i, 0)) != 0) opt.given_object_indices.push_back(i);
    if (opt.given_object_indices.empty()) opt.given_object_indices.push_back(-1);  // -> "not found" below
  }
  const bool gate_colours = t.mask.empty() && !model_chroma_.empty() && config_.colour_gate_tolerance > 0;
  const bool restrict = !t.roi.empty() && t.mask.empty();
  // Between the segmentation and the decoder: the region of interest, the colour gate, and
  // (in the coarse pass, with zoom_regions) the candidate regions instead of decoding.
  learn::ObjectIndicesRefiner refine;
  if (gate_colours || restrict || zoom_regions != nullptr)
    refine = [&](std::vector<int>& indices) {
      if (restrict)
        indices.erase(std::remove_if(indices.begin(), indices.end(),
                                     [&](int i) { return !t.roi.contains(cv::Point2d(input.pixels(i, 0), input.pixels(i, 1))); }),
                      indices.end());
      if (gate_colours && !indices.empty()) {  // no seeds: "segmentation found 0" says why
        seg.colour_match = gateByColour(input, indices);
        if (zoom_regions == nullptr && !t.zoomed && seg.colour_match < config_.absent_colour_below) {
          seg.colours_absent = true;
          indices.clear();  // not decoded: the object is not here
        }
      }
      if (zoom_regions == nullptr) return;
      std::vector<Eigen::Vector3f> xyz;
      for (int i : indices) xyz.push_back(input.xyz.row(i).transpose());
      *zoom_regions = findObjectRegions(xyz, t.camera, embedding_.diameter, config_.regions);
      indices.clear();  // no decoding here: the regions are estimated at the training scale
    };
  if (opt.given_object_indices != std::vector<int>{-1})
    seg.prediction = net.model->predict(input, seg.features, *net.embedding, opt, refine);
  seg.times.network = msSince(net_start) + encode_ms;
  seg.times.total = msSince(start);
  return seg;
}

void GamlPoseEstimation::decodeIfSearched(const Target& t, Segmentation& seg) const {
  if (seg.decoded) return;
  const std::vector<int>& indices = seg.prediction.object_indices;
  if (static_cast<int>(indices.size()) < config_.min_object_points) return;
  if (!t.zoomed && seedsTaken(framePixels(seg.input, indices)) != nullptr) return;
  const auto start = Clock::now();
  learn::PredictOptions opt = config_.predict;
  opt.seed = config_.seed;
  opt.given_object_indices = indices;  // already chosen and subsampled: the same decoding
  const Network net = network(t, false);
  learn::Prediction p = net.model->predict(seg.input, seg.features, *net.embedding, opt);
  p.object_probability = std::move(seg.prediction.object_probability);
  seg.prediction = std::move(p);
  seg.decoded = true;
  const double ms = msSince(start);
  seg.times.network += ms;
  seg.times.total += ms;
}

std::vector<int> GamlPoseEstimation::framePixels(const learn::SeedInput& input, const std::vector<int>& seeds) const {
  std::vector<int> out;
  const int width = frame_.rgb.cols, height = frame_.rgb.rows;
  if (!frame_.camera.valid() || width <= 0) return out;
  for (int i : seeds) {
    const Eigen::Vector3d x = input.xyz.row(i).transpose().cast<double>();
    if (!(x.z() > 0)) continue;
    const Eigen::Vector2d uv = frame_.camera.project(x);
    const long u = std::lround(uv.x()), v = std::lround(uv.y());
    if (u >= 0 && v >= 0 && u < width && v < height) out.push_back(static_cast<int>(v * width + u));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

const TakenSurface* GamlPoseEstimation::seedsTaken(const std::vector<int>& pixels) const {
  if (!(config_.taken_seeds_share > 0) || pixels.empty()) return nullptr;
  for (const TakenSurface& t : taken_) {
    if (t.object_id == objectId() || t.surface.pixels.empty() || t.surface.width != frame_.rgb.cols) continue;
    if (shareOn(ClaimedSurface{t.surface.width, 1.0, pixels}, t.surface) >= config_.taken_seeds_share) return &t;
  }
  return nullptr;
}

GamlPoseResult GamlPoseEstimation::posePass(const Target& t, const Segmentation& seg, bool quick,
                                            VoteCache* cache) const {
  const auto start = Clock::now();
  GamlPoseResult r = firstPosePass(t, seg, quick, cache);
  if (!quick && searchedFirst(r)) secondPosePass(t, seg, r);
  r.times.total = seg.times.total + msSince(start);
  return r;
}

bool GamlPoseEstimation::searchedFirst(const GamlPoseResult& r) { return r.found && r.details.search.starts > 0; }

void GamlPoseEstimation::takenSeedsAnswer(GamlPoseResult& r, const TakenSurface& on) const {
  char why[200];
  std::snprintf(why, sizeof(why),
                "not here: %.0f%% of the %d segmented seeds lie on object %d's answer (confidence %.3f; "
                "taken_seeds_share %.2f)",
                100.0 * shareOn(ClaimedSurface{on.surface.width, 1.0, r.segmented_pixels}, on.surface),
                r.segmented_seeds, on.object_id, on.confidence, config_.taken_seeds_share);
  r.found = false;
  r.reason = why;
}

GamlPoseResult GamlPoseEstimation::firstPosePass(const Target& t, const Segmentation& seg, bool quick,
                                                 VoteCache* cache) const {
  const auto start = Clock::now();
  GamlPoseResult r;
  r.times = seg.times;
  r.seed_indices = seg.seeds;
  const pcl::Indices& seeds = seg.seeds;
  const learn::SeedInput& input = seg.input;
  const learn::Prediction& p = seg.prediction;
  auto finish = [&] { r.times.total = seg.times.total + msSince(start); };
  for (int i : p.object_indices) {
    r.object_indices.push_back(seeds[i]);
    r.mean_object_probability += p.object_probability[i] / p.object_indices.size();
  }
  r.segmented_seeds = static_cast<int>(p.object_indices.size());
  r.colour_match = seg.colour_match;
  if (seg.colours_absent) {
    r.reason = "not here: " + std::to_string(static_cast<int>(std::lround(100 * seg.colour_match))) +
               "% of the segmented seeds have the object's colours (absent_colour_below " +
               std::to_string(config_.absent_colour_below) + ")";
    finish();
    return r;
  }
  if (static_cast<int>(p.object_indices.size()) < config_.min_object_points) {
    r.reason = "segmentation found " + std::to_string(p.object_indices.size()) + " object seeds (need " +
               std::to_string(config_.min_object_points) + ")";
    finish();
    return r;
  }

  r.segmented_pixels = framePixels(input, p.object_indices);
  // Not in a region zoomed from a camera frame: there the next region would be searched
  // instead, and its pose, off every other answer, kept (measured: more absent objects' poses).
  if (const TakenSurface* on = t.zoomed ? nullptr : seedsTaken(r.segmented_pixels)) {
    takenSeedsAnswer(r, *on);
    finish();
    return r;
  }
  // The quick pass that compares candidate regions: the search without its uniform starts
  // and without the second pass.
  registration::KeypointPoseEstimatorConfig pose_config = config_.pose;
  pose_config.search.uniform_rotations =
      quick ? 0 : uniformRotations(config_, config_.pose.search.uniform_rotations, cameraFrame());
  pose_config.search.threads = searchThreads();
  poseFromPrediction(t, input, p, pose_config, r, cache);
  r.times.voting_and_pose = msSince(start);
  finish();
  return r;
}

void GamlPoseEstimation::secondPosePass(const Target& t, const Segmentation& seg, GamlPoseResult& r) const {
  // Second pass: the seeds on the posed model are a cleaner segmentation than the network's
  // (an occluder or a neighbour it took pulls the fit), so the search runs again from the
  // first pose on them. Decoding again from them and searching from those keypoints was
  // tried: slower, and no better (DESIGN.md).
  if (!(t.mask.empty() && config_.resegment_below > 0 && r.details.search.score < config_.resegment_below)) return;
  const auto start = Clock::now();
  const pcl::Indices& seeds = seg.seeds;
  const learn::SeedInput& input = seg.input;
  std::vector<Eigen::Vector3f> xyz;
  for (int i = 0; i < input.size(); ++i) xyz.push_back(input.xyz.row(i).transpose());
  std::vector<int> near = pointsNearPosedModel(xyz, model_points_, r.pose,
                                               config_.relative_resegment_distance * embedding_.diameter);
  if (!model_chroma_.empty() && config_.colour_gate_tolerance > 0) gateByColour(input, near);
  if (static_cast<int>(near.size()) >= config_.min_object_points) {
    registration::DensePoseSearchConfig search_config = config_.pose.search;
    search_config.threads = searchThreads();
    search_config.hypotheses = config_.resegment_hypotheses;
    search_config.uniform_rotations = uniformRotations(config_, config_.resegment_uniform_rotations, cameraFrame());
    registration::DensePoseSearch search = preparedSearch(search_config, r);
    pcl::Indices scene_indices;
    for (int i : near) scene_indices.push_back(seeds[i]);
    search.setScene(setSearchEvidence(t, scene_indices, search));
    const registration::DensePoseSearchResult second =
        search.searchAlongLineOfSight(search.search(r.pose), config_.line_of_sight_shifts);
    r.confidence *= second.terms.inlier_ratio / std::max(1e-9, r.details.search.terms.inlier_ratio);
    r.details.search = second;
    r.pose = r.details.pose = second.pose;
    r.object_indices = std::move(scene_indices);
    r.resegmented = true;
  }
  const double ms = msSince(start);
  r.times.voting_and_pose += ms;
  r.times.total += ms;
}

}  // namespace pcl_gaml
