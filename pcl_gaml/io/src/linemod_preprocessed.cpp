#include "pcl_gaml/io/linemod_preprocessed.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "io_util.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/atomic_file.h"
#include "pcl_gaml/io/image.h"
#include "pcl_gaml/io/ply.h"
#include "pcl_gaml/keypoints.h"
#include "pcl_gaml/symmetry.h"

namespace fs = std::filesystem;

namespace pcl_gaml::io {

using detail::padded;

namespace {

const char* const kNames[] = {"ape",  "benchvise", "bowl", "camera",      "can",  "cat",  "cup",  "driller",
                              "duck", "eggbox",    "glue", "holepuncher", "iron", "lamp", "phone"};

// ---------------------------------------------------------------- YAML reading helpers

YAML::Node loadYaml(const std::string& path) {
  const std::string text = readFile(path);
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FormatError(path, "yaml", std::string("malformed YAML: ") + e.what());
  }
}

void requireMap(const YAML::Node& n, const std::string& path, const std::string& field) {
  if (!n.IsMap()) throw FormatError(path, field.empty() ? "(top level)" : field, "expected a YAML mapping");
}

YAML::Node member(const YAML::Node& map, const std::string& key, const std::string& path,
                  const std::string& parent) {
  requireMap(map, path, parent);
  const YAML::Node v = map[key];
  if (!v) throw FormatError(path, parent.empty() ? key : parent + "/" + key, "missing key");
  return v;
}

double number(const YAML::Node& n, const std::string& path, const std::string& field) {
  if (!n.IsScalar()) throw FormatError(path, field, "expected a number");
  double d = 0.0;
  try {
    d = n.as<double>();
  } catch (const YAML::Exception&) {
    throw FormatError(path, field, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(d)) throw FormatError(path, field, "number is not finite");
  return d;
}

int integer(const YAML::Node& n, const std::string& path, const std::string& field) {
  const double d = number(n, path, field);
  if (d != std::floor(d) || std::abs(d) > 2e9) throw FormatError(path, field, "expected an integer");
  return static_cast<int>(d);
}

std::vector<double> numbers(const YAML::Node& n, size_t count, const std::string& path,
                            const std::string& field) {
  if (!n.IsSequence())
    throw FormatError(path, field, "expected a list of " + std::to_string(count) + " numbers");
  if (n.size() != count)
    throw FormatError(path, field,
                      "expected " + std::to_string(count) + " numbers, got " + std::to_string(n.size()));
  std::vector<double> out(count);
  for (size_t i = 0; i < count; ++i) out[i] = number(n[i], path, field + "/" + std::to_string(i));
  return out;
}

int keyId(const YAML::Node& key, const std::string& path) {
  int id = 0;
  const std::string text = key.IsScalar() ? key.Scalar() : std::string("?");
  if (!detail::parseInt(text, id) || id < 0)
    throw FormatError(path, text, "key is not a non-negative integer");
  return id;
}

/// Frame numbers of a train.txt/test.txt list, one per line.
std::vector<int> readFrameList(const std::string& path) {
  std::istringstream in(readFile(path));
  std::vector<int> frames;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    const std::string text = line.substr(first, line.find_last_not_of(" \t\r") - first + 1);
    int frame = 0;
    if (!detail::parseInt(text, frame) || frame < 0)
      throw FormatError(path, "line " + std::to_string(line_no), "'" + text + "' is not a frame number");
    frames.push_back(frame);
  }
  return frames;
}

struct ModelInfo {
  double diameter_m = 0.0;
  Eigen::AlignedBox3f bbox;
};

std::map<int, ModelInfo> parseModelsInfo(const std::string& path) {
  std::map<int, ModelInfo> out;
  if (!fs::exists(path)) return out;
  const YAML::Node root = loadYaml(path);
  requireMap(root, path, "");
  for (const auto& kv : root) {
    const int id = keyId(kv.first, path);
    const std::string f = std::to_string(id);
    ModelInfo info;
    info.diameter_m = number(member(kv.second, "diameter", path, f), path, f + "/diameter") / 1000.0;
    Eigen::Vector3f lo, size;
    const char* axes[] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      const std::string mn = std::string("min_") + axes[k], sz = std::string("size_") + axes[k];
      lo[k] = static_cast<float>(number(member(kv.second, mn, path, f), path, f + "/" + mn) / 1000.0);
      size[k] = static_cast<float>(number(member(kv.second, sz, path, f), path, f + "/" + sz) / 1000.0);
    }
    info.bbox = Eigen::AlignedBox3f(lo, lo + size);
    out[id] = info;
  }
  return out;
}

/// LineMOD's name for ids 1..15, "obj_NN" for any other folder.
std::string objectName(int obj_id) {
  return obj_id >= 1 && obj_id <= 15 ? kNames[obj_id - 1] : "obj_" + padded(obj_id, 2);
}

}  // namespace

std::string linemodObjectName(int obj_id) {
  if (obj_id < 1 || obj_id > 15)
    throw InvalidInput("LineMOD has objects 1..15, not " + std::to_string(obj_id));
  return kNames[obj_id - 1];
}

bool linemodIsSymmetric(int obj_id) { return obj_id == 10 || obj_id == 11; }

struct LinemodPreprocessedDataset::Impl {
  struct Frame {
    GtInstance gt;
    CameraIntrinsics camera;
  };
  struct Object {
    fs::path dir;
    std::map<int, Frame> frames;  ///< the split's frames
  };
  fs::path root;
  std::map<int, Object> objects;
  std::map<int, ModelInfo> models_info;

  const Frame& at(const ImageKey& key) const {
    const auto o = objects.find(key.scene_id);
    if (o != objects.end()) {
      const auto f = o->second.frames.find(key.im_id);
      if (f != o->second.frames.end()) return f->second;
    }
    throw InvalidInput((root / "data").string() + ": no frame " + std::to_string(key.im_id) + " of object " +
                       std::to_string(key.scene_id) + " in this split");
  }
  std::string file(const ImageKey& key, const char* folder) const {
    return (objects.at(key.scene_id).dir / folder / (padded(key.im_id, 4) + ".png")).string();
  }
};

LinemodPreprocessedDataset::LinemodPreprocessedDataset(const std::string& root, const std::string& split) {
  auto impl = std::make_shared<Impl>();
  impl->root = root;
  const fs::path data = impl->root / "data";
  if (!fs::is_directory(data)) throw IoError(data.string(), "Linemod_preprocessed data/ folder not found");
  impl->models_info = parseModelsInfo((impl->root / "models" / "models_info.yml").string());

  for (const auto& entry : fs::directory_iterator(data)) {
    int obj_id = 0;
    if (!entry.is_directory() || !detail::parseInt(entry.path().filename().string(), obj_id) || obj_id < 0)
      continue;
    Impl::Object object;
    object.dir = entry.path();
    const std::string gt_path = (object.dir / "gt.yml").string();
    const YAML::Node gt = loadYaml(gt_path);
    requireMap(gt, gt_path, "");
    const std::string info_path = (object.dir / "info.yml").string();
    YAML::Node info_root;
    if (fs::exists(info_path)) {
      info_root = loadYaml(info_path);
      requireMap(info_root, info_path, "");
    }
    const YAML::Node& info = info_root;

    // Every frame of gt.yml, with the entry of this folder's object.
    std::map<int, Impl::Frame> all;
    for (const auto& kv : gt) {
      const int frame_id = keyId(kv.first, gt_path);
      const std::string ff = kv.first.Scalar();
      if (!kv.second.IsSequence())
        throw FormatError(gt_path, ff, "expected a list of {cam_R_m2c, cam_t_m2c, obj_bb, obj_id}");
      bool found = false;
      Impl::Frame frame;
      for (size_t g = 0; g < kv.second.size() && !found; ++g) {
        const YAML::Node e = kv.second[g];
        const std::string field = ff + "/" + std::to_string(g);
        // data/02/gt.yml lists every object visible in the frame; only obj_id == NN has a mask.
        if (integer(member(e, "obj_id", gt_path, field), gt_path, field + "/obj_id") != obj_id) continue;
        const std::vector<double> r =
            numbers(member(e, "cam_R_m2c", gt_path, field), 9, gt_path, field + "/cam_R_m2c");
        const std::vector<double> t =
            numbers(member(e, "cam_t_m2c", gt_path, field), 3, gt_path, field + "/cam_t_m2c");
        for (int i = 0; i < 9; ++i) frame.gt.object_to_camera.R(i / 3, i % 3) = r[i];
        frame.gt.object_to_camera.t = Eigen::Vector3d(t[0], t[1], t[2]) / 1000.0;
        if (!detail::isRotation(frame.gt.object_to_camera.R))
          throw FormatError(gt_path, field + "/cam_R_m2c", "not a rotation matrix (row-major, 9 numbers)");
        frame.gt.obj_id = obj_id;
        frame.gt.gt_index = 0;
        found = true;
      }
      if (!found) throw FormatError(gt_path, ff, "no entry with obj_id " + std::to_string(obj_id));
      frame.camera = CameraIntrinsics::linemod();
      const YAML::Node fi = info ? info[ff] : YAML::Node();
      if (fi) {
        const YAML::Node k = fi.IsMap() ? fi["cam_K"] : YAML::Node();
        if (k) {
          const std::vector<double> kv9 = numbers(k, 9, info_path, ff + "/cam_K");
          for (int i = 0; i < 9; ++i) frame.camera.K(i / 3, i % 3) = kv9[i];
          if (!(frame.camera.fx() > 0.0 && frame.camera.fy() > 0.0))
            throw FormatError(info_path, ff + "/cam_K", "focal lengths must be positive");
        }
        const YAML::Node s = fi.IsMap() ? fi["depth_scale"] : YAML::Node();
        if (s) {
          frame.camera.depth_scale = number(s, info_path, ff + "/depth_scale");
          if (!(frame.camera.depth_scale > 0.0))
            throw FormatError(info_path, ff + "/depth_scale", "depth_scale must be positive");
        }
      }
      all[frame_id] = frame;
    }

    if (split == "all") {
      object.frames = std::move(all);
    } else {
      const std::string list_path = (object.dir / (split + ".txt")).string();
      const std::vector<int> frames = readFrameList(list_path);
      for (size_t i = 0; i < frames.size(); ++i) {
        const auto f = all.find(frames[i]);
        if (f == all.end())
          throw FormatError(list_path, "line " + std::to_string(i + 1),
                            "frame " + std::to_string(frames[i]) + " is not in gt.yml");
        object.frames[frames[i]] = f->second;
      }
    }
    impl->objects[obj_id] = std::move(object);
  }
  impl_ = std::move(impl);
}

std::vector<int> LinemodPreprocessedDataset::objectIds() const {
  std::vector<int> ids;
  for (const auto& [id, object] : impl_->objects) ids.push_back(id);
  return ids;
}

ObjectModel LinemodPreprocessedDataset::loadModel(int obj_id) const {
  ObjectModel model;
  model.id = obj_id;
  model.name = objectName(obj_id);
  model.category = model.name;
  model.symmetric = linemodIsSymmetric(obj_id);
  const std::string ply = (impl_->root / "models" / ("obj_" + padded(obj_id, 2) + ".ply")).string();
  model.mesh = readPly(ply);
  model.mesh.scale(0.001f);
  if (model.mesh.faces.empty()) throw FormatError(ply, "face", "the model has no faces");
  const auto info = impl_->models_info.find(obj_id);
  if (info != impl_->models_info.end()) {
    model.diameter = info->second.diameter_m;
    model.bbox = info->second.bbox;
  } else {
    model.diameter = model.mesh.diameter();
    model.bbox = model.mesh.boundingBox();
  }
  model.keypoints = computeKeypoints(model.mesh, 0);
  if (model.symmetric) {
    // The protocol names eggbox and glue symmetric; their transforms come from the scanned
    // mesh, with the looser tolerances a scan needs. Should the scan show none, the object
    // stays symmetric by the protocol, without transforms.
    SymmetryDetectionConfig scanned;
    scanned.tolerance = 0.02;
    scanned.percentile_tolerance = 0.06;
    model.symmetry = detectSymmetries(model.mesh, model.diameter, scanned);
  }
  return model;
}

std::vector<ImageKey> LinemodPreprocessedDataset::images() const {
  std::vector<ImageKey> keys;
  for (const auto& [id, object] : impl_->objects)
    for (const auto& [frame, data] : object.frames) keys.push_back({id, frame});
  return keys;
}

std::vector<GtInstance> LinemodPreprocessedDataset::groundTruth(const ImageKey& key) const {
  return {impl_->at(key).gt};
}

RgbdFrame LinemodPreprocessedDataset::loadFrame(const ImageKey& key) const {
  const Impl::Frame& f = impl_->at(key);
  RgbdFrame frame;
  frame.camera = f.camera;
  const std::string rgb_path = impl_->file(key, "rgb"), depth_path = impl_->file(key, "depth");
  frame.rgb = readColor(rgb_path);
  detail::checkImageSize(frame.rgb, frame.camera, rgb_path);
  frame.depth = readDepth(depth_path, frame.camera.depth_scale);
  detail::checkImageSize(frame.depth, frame.camera, depth_path);
  frame.source = depth_path;
  frame.validate();
  return frame;
}

cv::Mat LinemodPreprocessedDataset::loadVisibleMask(const ImageKey& key, int gt_index) const {
  const Impl::Frame& f = impl_->at(key);
  if (gt_index != 0)
    throw InvalidInput("Linemod_preprocessed: object " + std::to_string(key.scene_id) + " frame " +
                       std::to_string(key.im_id) + " has one instance, not gt_index " +
                       std::to_string(gt_index));
  const std::string path = impl_->file(key, "mask");
  cv::Mat mask = readMask(path);
  detail::checkImageSize(mask, f.camera, path);
  return mask;
}

std::map<int, std::string> LinemodPreprocessedDataset::categories() const {
  std::map<int, std::string> out;
  for (const auto& [id, object] : impl_->objects) out[id] = objectName(id);
  return out;
}

}  // namespace pcl_gaml::io
