#include "pcl_gaml/io/bop.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <Eigen/SVD>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "io_util.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/atomic_file.h"
#include "pcl_gaml/io/image.h"
#include "pcl_gaml/io/ply.h"
#include "pcl_gaml/keypoints.h"

namespace fs = std::filesystem;

namespace pcl_gaml::io {

using detail::padded;
using json = nlohmann::json;
using ordered_json = nlohmann::ordered_json;

namespace {

// ---------------------------------------------------------------- JSON reading helpers

json parseJsonFile(const std::string& path) {
  const std::string text = readFile(path);
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw FormatError(path, "json", std::string("malformed JSON: ") + e.what());
  }
}

std::string fieldOf(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "/" + key;
}

void requireObject(const json& v, const std::string& path, const std::string& field) {
  if (!v.is_object())
    throw FormatError(path, field.empty() ? "(top level)" : field,
                      std::string("expected a JSON object, got ") + v.type_name());
}

const json& member(const json& obj, const std::string& key, const std::string& path,
                   const std::string& parent) {
  requireObject(obj, path, parent);
  const auto it = obj.find(key);
  if (it == obj.end()) throw FormatError(path, fieldOf(parent, key), "missing key");
  return *it;
}

double number(const json& v, const std::string& path, const std::string& field) {
  if (!v.is_number()) throw FormatError(path, field, std::string("expected a number, got ") + v.type_name());
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw FormatError(path, field, "number is not finite");
  return d;
}

int integer(const json& v, const std::string& path, const std::string& field) {
  if (!v.is_number_integer())
    throw FormatError(path, field, std::string("expected an integer, got ") + v.type_name());
  const auto i = v.get<int64_t>();
  if (i < INT32_MIN || i > INT32_MAX) throw FormatError(path, field, "integer out of range");
  return static_cast<int>(i);
}

std::vector<double> numbers(const json& v, size_t n, const std::string& path, const std::string& field) {
  if (!v.is_array())
    throw FormatError(path, field, "expected " + std::to_string(n) + " numbers, got " + v.type_name());
  if (v.size() != n)
    throw FormatError(path, field,
                      "expected " + std::to_string(n) + " numbers, got " + std::to_string(v.size()));
  std::vector<double> out(n);
  for (size_t i = 0; i < n; ++i) out[i] = number(v[i], path, field + "/" + std::to_string(i));
  return out;
}

/// The integer a top-level key names (an obj_id or im_id).
int idOf(const std::string& key, const std::string& path) {
  int id = 0;
  if (!detail::parseInt(key, id) || id < 0)
    throw FormatError(path, key, "key is not a non-negative integer id");
  return id;
}

// ---------------------------------------------------------------- models_info.json

struct ModelInfo {
  double diameter_m = 0.0;
  Eigen::AlignedBox3f bbox;
  bool has_keypoints = false;
  Keypoints keypoints{};
  ObjectSymmetry symmetry;
};

/// The nearest rotation matrix (SVD projection): BOP files give rotations to about 6 digits.
Eigen::Matrix3d orthonormalised(const Eigen::Matrix3d& r) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

/// BOP's symmetries: "symmetries_discrete", a list of 4x4 row-major matrices (16 numbers,
/// translation in mm), and "symmetries_continuous", a list of {"axis": [3], "offset": [3 mm]}.
ObjectSymmetry parseSymmetries(const json& m, const std::string& path, const std::string& id_field) {
  ObjectSymmetry out;
  for (const char* key : {"symmetries_discrete", "symmetries_continuous"}) {
    const auto s = m.find(key);
    if (s == m.end()) continue;
    const std::string list_field = id_field + "/" + key;
    if (!s->is_array()) throw FormatError(path, list_field, std::string("expected a list, got ") + s->type_name());
    for (size_t i = 0; i < s->size(); ++i) {
      const std::string field = list_field + "/" + std::to_string(i);
      if (std::string(key) == "symmetries_discrete") {
        const std::vector<double> v = numbers((*s)[i], 16, path, field);
        Eigen::Matrix4d t;
        for (int k = 0; k < 16; ++k) t(k / 4, k % 4) = v[k];
        if ((t.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6)
          throw FormatError(path, field, "the last row of a 4x4 rigid transform must be 0 0 0 1");
        if (!detail::isRotation(t.topLeftCorner<3, 3>()))
          throw FormatError(path, field, "not a rigid transform (row-major 4x4, rotation with det +1)");
        Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
        iso.linear() = orthonormalised(t.topLeftCorner<3, 3>());
        iso.translation() = t.topRightCorner<3, 1>() / 1000.0;
        out.discrete.push_back(iso);
      } else {
        const std::vector<double> axis = numbers(member((*s)[i], "axis", path, field), 3, path, field + "/axis");
        const std::vector<double> offset =
            numbers(member((*s)[i], "offset", path, field), 3, path, field + "/offset");
        ContinuousSymmetry c;
        c.axis = Eigen::Vector3d(axis[0], axis[1], axis[2]);
        if (!(c.axis.norm() > 1e-9)) throw FormatError(path, field + "/axis", "axis must not be zero");
        c.axis.normalize();
        c.offset = Eigen::Vector3d(offset[0], offset[1], offset[2]) / 1000.0;
        out.continuous.push_back(c);
      }
    }
  }
  return out;
}

std::map<int, ModelInfo> parseModelsInfo(const std::string& path) {
  const json j = parseJsonFile(path);
  requireObject(j, path, "");
  std::map<int, ModelInfo> out;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string id_field = it.key();
    const int id = idOf(id_field, path);
    const json& m = it.value();
    ModelInfo info;
    info.diameter_m = number(member(m, "diameter", path, id_field), path, id_field + "/diameter") / 1000.0;
    if (!(info.diameter_m > 0.0))
      throw FormatError(path, id_field + "/diameter", "diameter must be positive");
    Eigen::Vector3f lo, size;
    const char* axes[] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      const std::string min_key = std::string("min_") + axes[k], size_key = std::string("size_") + axes[k];
      lo[k] = static_cast<float>(number(member(m, min_key, path, id_field), path, id_field + "/" + min_key) /
                                 1000.0);
      size[k] = static_cast<float>(
          number(member(m, size_key, path, id_field), path, id_field + "/" + size_key) / 1000.0);
      if (size[k] < 0.f) throw FormatError(path, id_field + "/" + size_key, "size must not be negative");
    }
    info.bbox = Eigen::AlignedBox3f(lo, lo + size);
    info.symmetry = parseSymmetries(m, path, id_field);
    const auto kp = m.find("keypoints");
    if (kp != m.end()) {
      const std::string field = id_field + "/keypoints";
      if (!kp->is_array() || kp->size() != static_cast<size_t>(kNumKeypoints))
        throw FormatError(path, field, "expected " + std::to_string(kNumKeypoints) + " [x, y, z] points");
      for (int k = 0; k < kNumKeypoints; ++k) {
        const std::vector<double> p = numbers((*kp)[k], 3, path, field + "/" + std::to_string(k));
        info.keypoints[k] = Eigen::Vector3d(p[0], p[1], p[2]).cast<float>() / 1000.f;
      }
      info.has_keypoints = true;
    }
    out[id] = info;
  }
  return out;
}

std::map<int, std::string> parseCategories(const std::string& path) {
  std::map<int, std::string> out;
  if (!fs::exists(path)) return out;
  const json j = parseJsonFile(path);
  requireObject(j, path, "");
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!it.value().is_string())
      throw FormatError(path, it.key(),
                        std::string("expected a category name, got ") + it.value().type_name());
    out[idOf(it.key(), path)] = it.value().get<std::string>();
  }
  return out;
}

/// Image size from BOP's dataset-level camera file: camera_<sensor>.json for a split named
/// "<type>_<sensor>" (T-LESS's test_primesense), else camera.json. {0, 0} when there is none.
std::pair<int, int> parseCameraSize(const std::string& root, const std::string& split) {
  std::vector<std::string> candidates;
  const size_t underscore = split.rfind('_');
  if (underscore != std::string::npos)
    candidates.push_back("camera_" + split.substr(underscore + 1) + ".json");
  candidates.push_back("camera.json");
  for (const std::string& name : candidates) {
    const std::string path = (fs::path(root) / name).string();
    if (!fs::exists(path)) continue;
    const json j = parseJsonFile(path);
    const int w = integer(member(j, "width", path, ""), path, "width");
    const int h = integer(member(j, "height", path, ""), path, "height");
    if (w <= 0 || h <= 0) throw FormatError(path, "width", "image size must be positive");
    return {w, h};
  }
  return {0, 0};
}

Pose parsePose(const json& entry, const std::string& path, const std::string& field) {
  const std::vector<double> r =
      numbers(member(entry, "cam_R_m2c", path, field), 9, path, field + "/cam_R_m2c");
  const std::vector<double> t =
      numbers(member(entry, "cam_t_m2c", path, field), 3, path, field + "/cam_t_m2c");
  Pose pose;
  for (int i = 0; i < 9; ++i) pose.R(i / 3, i % 3) = r[i];
  pose.t = Eigen::Vector3d(t[0], t[1], t[2]) / 1000.0;
  if (!detail::isRotation(pose.R))
    throw FormatError(path, field + "/cam_R_m2c", "not a rotation matrix (row-major, 9 numbers)");
  return pose;
}

// ---------------------------------------------------------------- JSON writing helpers

/// BOP-toolkit style: one top-level key per line, each value compact. Deterministic.
std::string dumpByLine(const ordered_json& j) {
  std::string s = "{";
  bool first = true;
  for (auto it = j.begin(); it != j.end(); ++it) {
    s += first ? "\n  " : ",\n  ";
    s += json(it.key()).dump() + ": " + it.value().dump();
    first = false;
  }
  s += first ? "}\n" : "\n}\n";
  return s;
}

/// Metres to millimetres, rounded to 1e-5 mm (10 nm, about float precision at object scale) so
/// that float-derived values print short: 50.0, not 50.00000074505806.
double toMm(double metres) { return std::round(metres * 1e8) / 1e5; }
/// Rotation entries and axes to 1e-9 (so 6e-17 is written 0); + 0.0 turns -0 into 0.
double unitless(double v) { return std::round(v * 1e9) / 1e9 + 0.0; }

ordered_json bboxJson(const cv::Mat& mask) {
  std::vector<cv::Point> points;
  cv::findNonZero(mask, points);
  if (points.empty()) return ordered_json::array({-1, -1, -1, -1});
  const cv::Rect r = cv::boundingRect(points);
  return ordered_json::array({r.x, r.y, r.width, r.height});
}

void checkMask(const cv::Mat& mask, const RgbdFrame& frame, const std::string& what) {
  if (mask.empty() || mask.type() != CV_8UC1 || mask.cols != frame.camera.width ||
      mask.rows != frame.camera.height)
    throw InvalidInput(what + ": must be CV_8UC1 " + std::to_string(frame.camera.width) + "x" +
                       std::to_string(frame.camera.height));
}

}  // namespace

// ================================================================= BopDataset

struct BopDataset::Impl {
  struct Image {
    std::string scene_dir;
    std::vector<GtInstance> gt;
    /// width/height are 0 when neither scene_camera.json nor camera.json gives them.
    CameraIntrinsics camera;
  };
  std::string models_dir;
  std::map<int, ModelInfo> models;
  std::map<int, std::string> categories;
  std::map<ImageKey, Image> images;

  const Image& at(const ImageKey& key) const {
    const auto it = images.find(key);
    if (it == images.end())
      throw InvalidInput("BOP dataset: no image " + std::to_string(key.im_id) + " in scene " +
                         std::to_string(key.scene_id));
    return it->second;
  }
  static std::string rgbPath(const Image& img, int im_id) {
    const fs::path dir = fs::path(img.scene_dir) / "rgb";
    const std::string png = (dir / (padded(im_id, 6) + ".png")).string();
    if (fs::exists(png)) return png;
    const std::string jpg = (dir / (padded(im_id, 6) + ".jpg")).string();
    if (fs::exists(jpg)) return jpg;
    throw IoError(png, "rgb image not found (nor " + padded(im_id, 6) + ".jpg)");
  }
  /// The image's camera with its size, taken from the rgb image when no file gives it.
  CameraIntrinsics sizedCamera(const Image& img, int im_id) const {
    CameraIntrinsics camera = img.camera;
    if (camera.width <= 0) {
      const cv::Mat rgb = readColor(rgbPath(img, im_id));
      camera.width = rgb.cols;
      camera.height = rgb.rows;
    }
    return camera;
  }
};

BopDataset::BopDataset(const std::string& root, const std::string& split) : root_(root), split_(split) {
  auto impl = std::make_shared<Impl>();
  const fs::path root_dir(root);
  if (!fs::is_directory(root_dir)) throw IoError(root, "BOP dataset root not found");
  impl->models_dir = (root_dir / "models").string();
  impl->models = parseModelsInfo((root_dir / "models" / "models_info.json").string());
  impl->categories = parseCategories((root_dir / "categories.json").string());
  const auto [default_w, default_h] = parseCameraSize(root, split);

  const fs::path split_dir = root_dir / split;
  if (!fs::is_directory(split_dir)) throw IoError(split_dir.string(), "split folder not found");
  std::vector<std::pair<int, fs::path>> scenes;
  for (const auto& entry : fs::directory_iterator(split_dir)) {
    int scene_id = 0;
    if (entry.is_directory() && detail::parseInt(entry.path().filename().string(), scene_id) && scene_id >= 0)
      scenes.emplace_back(scene_id, entry.path());
  }
  std::sort(scenes.begin(), scenes.end());

  for (const auto& [scene_id, dir] : scenes) {
    // A scene without scene_gt.json is incomplete (BopWriter writes it last): skip it.
    const std::string gt_path = (dir / "scene_gt.json").string();
    if (!fs::exists(gt_path)) continue;
    const std::string cam_path = (dir / "scene_camera.json").string();
    const std::string info_path = (dir / "scene_gt_info.json").string();
    const json gt_json = parseJsonFile(gt_path);
    const json cam_json = parseJsonFile(cam_path);
    const json info_json = fs::exists(info_path) ? parseJsonFile(info_path) : json();
    requireObject(gt_json, gt_path, "");
    requireObject(cam_json, cam_path, "");
    if (!info_json.is_null()) requireObject(info_json, info_path, "");

    for (auto it = gt_json.begin(); it != gt_json.end(); ++it) {
      const std::string im_field = it.key();
      const ImageKey key{scene_id, idOf(im_field, gt_path)};
      Impl::Image img;
      img.scene_dir = dir.string();

      const json& cam = member(cam_json, im_field, cam_path, "");
      const std::vector<double> k =
          numbers(member(cam, "cam_K", cam_path, im_field), 9, cam_path, im_field + "/cam_K");
      for (int i = 0; i < 9; ++i) img.camera.K(i / 3, i % 3) = k[i];
      if (!(img.camera.fx() > 0.0 && img.camera.fy() > 0.0))
        throw FormatError(cam_path, im_field + "/cam_K", "focal lengths must be positive");
      img.camera.depth_scale =
          number(member(cam, "depth_scale", cam_path, im_field), cam_path, im_field + "/depth_scale");
      if (!(img.camera.depth_scale > 0.0))
        throw FormatError(cam_path, im_field + "/depth_scale", "depth_scale must be positive");
      // "width"/"height" per image is a pcl_gaml extension (BopWriter writes it).
      img.camera.width = default_w;
      img.camera.height = default_h;
      if (cam.contains("width") || cam.contains("height")) {
        img.camera.width = integer(member(cam, "width", cam_path, im_field), cam_path, im_field + "/width");
        img.camera.height =
            integer(member(cam, "height", cam_path, im_field), cam_path, im_field + "/height");
        if (img.camera.width <= 0 || img.camera.height <= 0)
          throw FormatError(cam_path, im_field + "/width", "image size must be positive");
      }

      const json& list = it.value();
      if (!list.is_array())
        throw FormatError(gt_path, im_field,
                          std::string("expected a list of instances, got ") + list.type_name());
      const json* info_list = nullptr;
      if (!info_json.is_null()) {
        info_list = &member(info_json, im_field, info_path, "");
        if (!info_list->is_array() || info_list->size() != list.size())
          throw FormatError(
              info_path, im_field,
              "expected a list of " + std::to_string(list.size()) + " entries, as in scene_gt.json");
      }
      for (size_t g = 0; g < list.size(); ++g) {
        const std::string field = im_field + "/" + std::to_string(g);
        GtInstance inst;
        inst.gt_index = static_cast<int>(g);
        inst.object_to_camera = parsePose(list[g], gt_path, field);
        inst.obj_id = integer(member(list[g], "obj_id", gt_path, field), gt_path, field + "/obj_id");
        if (info_list) {
          const double v = number(member((*info_list)[g], "visib_fract", info_path, field), info_path,
                                  field + "/visib_fract");
          inst.visible_fraction = v < 0.0 ? -1.0 : v;  // BopWriter writes -1 for "unknown"
        }
        img.gt.push_back(inst);
      }
      impl->images.emplace(key, std::move(img));
    }
  }
  impl_ = std::move(impl);
}

std::vector<int> BopDataset::objectIds() const {
  std::vector<int> ids;
  for (const auto& [id, info] : impl_->models) ids.push_back(id);
  return ids;
}

ObjectModel BopDataset::loadModel(int obj_id) const {
  const auto it = impl_->models.find(obj_id);
  if (it == impl_->models.end())
    throw InvalidInput(root_ + ": no model with obj_id " + std::to_string(obj_id) + " in models_info.json");
  const ModelInfo& info = it->second;
  ObjectModel model;
  model.id = obj_id;
  model.name = "obj_" + padded(obj_id, 6);
  const auto cat = impl_->categories.find(obj_id);
  if (cat != impl_->categories.end()) model.category = cat->second;
  const std::string ply = (fs::path(impl_->models_dir) / (model.name + ".ply")).string();
  model.mesh = readPly(ply);
  model.mesh.scale(0.001f);
  if (model.mesh.faces.empty()) throw FormatError(ply, "face", "the model has no faces");
  model.diameter = info.diameter_m;
  model.bbox = info.bbox;
  model.setSymmetry(info.symmetry);
  model.keypoints = info.has_keypoints ? info.keypoints : computeKeypoints(model.mesh, 0);
  return model;
}

std::vector<ImageKey> BopDataset::images() const {
  std::vector<ImageKey> keys;
  keys.reserve(impl_->images.size());
  for (const auto& [key, img] : impl_->images) keys.push_back(key);
  return keys;
}

std::vector<GtInstance> BopDataset::groundTruth(const ImageKey& key) const { return impl_->at(key).gt; }

RgbdFrame BopDataset::loadFrame(const ImageKey& key) const {
  const Impl::Image& img = impl_->at(key);
  const std::string rgb_path = Impl::rgbPath(img, key.im_id);
  const std::string depth_path =
      (fs::path(img.scene_dir) / "depth" / (padded(key.im_id, 6) + ".png")).string();
  RgbdFrame frame;
  frame.rgb = readColor(rgb_path);
  frame.camera = img.camera;
  if (frame.camera.width <= 0) {
    frame.camera.width = frame.rgb.cols;
    frame.camera.height = frame.rgb.rows;
  }
  detail::checkImageSize(frame.rgb, frame.camera, rgb_path);
  frame.depth = readDepth(depth_path, frame.camera.depth_scale);
  detail::checkImageSize(frame.depth, frame.camera, depth_path);
  frame.source = depth_path;
  frame.validate();
  return frame;
}

cv::Mat BopDataset::loadVisibleMask(const ImageKey& key, int gt_index) const {
  const Impl::Image& img = impl_->at(key);
  if (gt_index < 0 || gt_index >= static_cast<int>(img.gt.size()))
    throw InvalidInput("BOP dataset: scene " + std::to_string(key.scene_id) + " image " +
                       std::to_string(key.im_id) + " has no gt_index " + std::to_string(gt_index));
  const std::string path =
      (fs::path(img.scene_dir) / "mask_visib" / (padded(key.im_id, 6) + "_" + padded(gt_index, 6) + ".png"))
          .string();
  cv::Mat mask = readMask(path);
  detail::checkImageSize(mask, impl_->sizedCamera(img, key.im_id), path);
  return mask;
}

std::map<int, std::string> BopDataset::categories() const { return impl_->categories; }

// ================================================================= BopWriter

BopWriter::BopWriter(std::string root) : root_(std::move(root)) {}

void BopWriter::writeModel(const ObjectModel& model) const {
  if (model.id < 0) throw InvalidInput("BopWriter::writeModel: negative obj_id " + std::to_string(model.id));
  TriangleMesh mm = model.mesh;
  mm.scale(1000.f);
  writePly((fs::path(root_) / "models" / ("obj_" + padded(model.id, 6) + ".ply")).string(), mm);
}

void BopWriter::writeModelsInfo(const std::vector<ObjectModel>& models) const {
  std::vector<const ObjectModel*> sorted;
  for (const auto& m : models) sorted.push_back(&m);
  std::sort(sorted.begin(), sorted.end(), [](auto* a, auto* b) { return a->id < b->id; });
  ordered_json j = ordered_json::object();
  for (size_t i = 0; i < sorted.size(); ++i) {
    const ObjectModel& m = *sorted[i];
    const std::string what = "BopWriter::writeModelsInfo: object " + std::to_string(m.id);
    if (m.id < 0) throw InvalidInput(what + ": negative obj_id");
    if (i > 0 && sorted[i - 1]->id == m.id) throw InvalidInput(what + ": obj_id given twice");
    if (!(m.diameter > 0.0) || m.bbox.isEmpty())
      throw InvalidInput(what + ": diameter/bbox not set (call updateFromMesh first)");
    ordered_json e;
    e["diameter"] = toMm(m.diameter);
    const char* axes[] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) e[std::string("min_") + axes[k]] = toMm(m.bbox.min()[k]);
    for (int k = 0; k < 3; ++k) e[std::string("size_") + axes[k]] = toMm(m.bbox.max()[k] - m.bbox.min()[k]);
    if (m.symmetric && m.symmetry.empty())
      throw InvalidInput(what + ": symmetric but its symmetry is empty; BOP stores the transforms "
                         "(set ObjectModel::symmetry, e.g. with detectSymmetry())");
    m.symmetry.validate(what);
    if (!m.symmetry.discrete.empty()) {
      ordered_json list = ordered_json::array();
      for (const Eigen::Isometry3d& t : m.symmetry.discrete) {
        ordered_json v = ordered_json::array();
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c)
            v.push_back(r < 3 && c == 3 ? toMm(t.matrix()(r, c)) : unitless(t.matrix()(r, c)));
        list.push_back(v);
      }
      e["symmetries_discrete"] = list;
    }
    if (!m.symmetry.continuous.empty()) {
      ordered_json list = ordered_json::array();
      for (const ContinuousSymmetry& c : m.symmetry.continuous) {
        ordered_json entry;
        entry["axis"] = {unitless(c.axis.x()), unitless(c.axis.y()), unitless(c.axis.z())};
        entry["offset"] = {toMm(c.offset.x()), toMm(c.offset.y()), toMm(c.offset.z())};
        list.push_back(entry);
      }
      e["symmetries_continuous"] = list;
    }
    ordered_json kp = ordered_json::array();
    for (const auto& p : m.keypoints) kp.push_back({toMm(p.x()), toMm(p.y()), toMm(p.z())});
    e["keypoints"] = kp;
    j[std::to_string(m.id)] = e;
  }
  writeFileAtomically((fs::path(root_) / "models" / "models_info.json").string(), dumpByLine(j));
}

void BopWriter::writeCategories(const std::map<int, std::string>& categories) const {
  ordered_json j = ordered_json::object();
  for (const auto& [id, name] : categories) j[std::to_string(id)] = name;
  writeFileAtomically((fs::path(root_) / "categories.json").string(), dumpByLine(j));
}

void BopWriter::writeCamera(const CameraIntrinsics& camera, double depth_scale_mm) const {
  if (!camera.valid()) throw InvalidInput("BopWriter::writeCamera: camera intrinsics are not set");
  if (!(depth_scale_mm > 0.0)) throw InvalidInput("BopWriter::writeCamera: depth_scale_mm must be positive");
  ordered_json cam;  // BOP's key order
  cam["cx"] = camera.cx();
  cam["cy"] = camera.cy();
  cam["depth_scale"] = depth_scale_mm;
  cam["fx"] = camera.fx();
  cam["fy"] = camera.fy();
  cam["height"] = camera.height;
  cam["width"] = camera.width;
  writeFileAtomically((fs::path(root_) / "camera.json").string(), cam.dump(2) + "\n");
}

void BopWriter::writeScene(const std::string& split, int scene_id, const std::vector<BopImageRecord>& images,
                           double depth_scale_mm) const {
  if (scene_id < 0) throw InvalidInput("BopWriter::writeScene: negative scene_id");
  if (!(depth_scale_mm > 0.0)) throw InvalidInput("BopWriter::writeScene: depth_scale_mm must be positive");
  const fs::path dir = fs::path(root_) / split / padded(scene_id, 6);
  const std::string where = dir.string();

  std::vector<const BopImageRecord*> sorted;
  for (const auto& r : images) sorted.push_back(&r);
  std::stable_sort(sorted.begin(), sorted.end(), [](auto* a, auto* b) { return a->im_id < b->im_id; });
  for (size_t i = 0; i < sorted.size(); ++i) {
    const BopImageRecord& r = *sorted[i];
    const std::string what = where + " image " + std::to_string(r.im_id);
    if (r.im_id < 0) throw InvalidInput(what + ": negative im_id");
    if (i > 0 && sorted[i - 1]->im_id == r.im_id) throw InvalidInput(what + ": im_id given twice");
    RgbdFrame frame = r.frame;
    if (frame.source.empty()) frame.source = what;
    frame.validate();
    if (r.visible_masks.size() != r.gt.size())
      throw InvalidInput(what + ": " + std::to_string(r.visible_masks.size()) + " visible masks for " +
                         std::to_string(r.gt.size()) + " instances");
    if (!r.full_masks.empty() && r.full_masks.size() != r.gt.size())
      throw InvalidInput(what + ": " + std::to_string(r.full_masks.size()) + " full masks for " +
                         std::to_string(r.gt.size()) + " instances");
    for (size_t g = 0; g < r.gt.size(); ++g) {
      checkMask(r.visible_masks[g], frame, what + " visible mask " + std::to_string(g));
      if (!r.full_masks.empty()) checkMask(r.full_masks[g], frame, what + " full mask " + std::to_string(g));
    }
  }

  // A rewrite must not look complete while it is under way.
  std::error_code ec;
  fs::remove(dir / "scene_gt.json", ec);
  // What a writer killed in an earlier attempt at this scene left half-written.
  removeStaleTemporariesIn(dir.string(), true);

  ordered_json scene_gt = ordered_json::object(), scene_info = ordered_json::object(),
               scene_camera = ordered_json::object();
  for (const BopImageRecord* rp : sorted) {
    const BopImageRecord& r = *rp;
    const std::string im = padded(r.im_id, 6);
    writeImage((dir / "rgb" / (im + ".png")).string(), r.frame.rgb);
    writeDepth((dir / "depth" / (im + ".png")).string(), r.frame.depth, depth_scale_mm);
    ordered_json gts = ordered_json::array(), infos = ordered_json::array();
    for (size_t g = 0; g < r.gt.size(); ++g) {
      const std::string name = im + "_" + padded(static_cast<int>(g), 6) + ".png";
      const cv::Mat visible = r.visible_masks[g] != 0;
      writeImage((dir / "mask_visib" / name).string(), visible);
      const Pose& pose = r.gt[g].object_to_camera;
      ordered_json gt;
      gt["cam_R_m2c"] = ordered_json::array();
      for (int i = 0; i < 9; ++i) gt["cam_R_m2c"].push_back(pose.R(i / 3, i % 3));
      gt["cam_t_m2c"] = {pose.t.x() * 1000.0, pose.t.y() * 1000.0, pose.t.z() * 1000.0};
      gt["obj_id"] = r.gt[g].obj_id;
      gts.push_back(gt);

      const int px_visib = cv::countNonZero(visible);
      const int px_valid = cv::countNonZero(visible & (r.frame.depth > 0.f));
      double visib_fract = r.gt[g].visible_fraction >= 0.0 ? r.gt[g].visible_fraction : -1.0;
      ordered_json info;
      if (!r.full_masks.empty()) {
        const cv::Mat full = r.full_masks[g] != 0;
        writeImage((dir / "mask" / name).string(), full);
        const int px_all = cv::countNonZero(full);
        if (visib_fract < 0.0) visib_fract = px_all > 0 ? static_cast<double>(px_visib) / px_all : 0.0;
        info["bbox_obj"] = bboxJson(full);
        info["bbox_visib"] = bboxJson(visible);
        info["px_count_all"] = px_all;
      } else {
        info["bbox_visib"] = bboxJson(visible);
      }
      info["px_count_valid"] = px_valid;
      info["px_count_visib"] = px_visib;
      info["visib_fract"] = visib_fract;
      infos.push_back(info);
    }
    const CameraIntrinsics& c = r.frame.camera;
    ordered_json cam;
    cam["cam_K"] = ordered_json::array();
    for (int i = 0; i < 9; ++i) cam["cam_K"].push_back(c.K(i / 3, i % 3));
    cam["depth_scale"] = depth_scale_mm;
    cam["width"] = c.width;
    cam["height"] = c.height;
    const std::string id = std::to_string(r.im_id);
    scene_gt[id] = gts;
    scene_info[id] = infos;
    scene_camera[id] = cam;
  }
  writeFileAtomically((dir / "scene_camera.json").string(), dumpByLine(scene_camera));
  writeFileAtomically((dir / "scene_gt_info.json").string(), dumpByLine(scene_info));
  writeFileAtomically((dir / "scene_gt.json").string(), dumpByLine(scene_gt));  // last: marks completion
}

bool BopWriter::sceneComplete(const std::string& split, int scene_id) const {
  return fs::exists(fs::path(root_) / split / padded(scene_id, 6) / "scene_gt.json");
}

}  // namespace pcl_gaml::io
