#include <nlohmann/json.hpp>

#include <cstdint>

#include "container.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/learn/types.h"

namespace pcl_gaml::learn {

using nlohmann::json;

const char* contextSourceName(ContextSource source) {
  switch (source) {
    case ContextSource::kMesh:
      return "mesh";
    case ContextSource::kMeshAndViews:
      return "mesh+views";
    case ContextSource::kViews:
      break;
  }
  return "views";
}

void ObjectEmbedding::save(const std::string& path) const {
  json j;
  j["object_id"] = object_id;
  j["diameter"] = diameter;
  j["model_id"] = model_id;
  j["context_source"] = contextSourceName(context_source);
  j["latent_dim"] = z_seg.size();
  j["z_kp"] = std::vector<float>(z_kp.data(), z_kp.data() + z_kp.size());
  j["z_seg"] = std::vector<float>(z_seg.data(), z_seg.data() + z_seg.size());
  std::vector<float> kp;
  for (const auto& k : keypoints) kp.insert(kp.end(), {k.x(), k.y(), k.z()});
  j["keypoints_m"] = kp;
  if (!appearance_points.empty()) {
    if (appearance_points.size() != appearance_chroma.size())
      throw InvalidInput("ObjectEmbedding::save: appearance points and colours differ in number");
    std::vector<float> pts, chroma;
    for (size_t i = 0; i < appearance_points.size(); ++i) {
      pts.insert(pts.end(), appearance_points[i].data(), appearance_points[i].data() + 3);
      chroma.insert(chroma.end(), appearance_chroma[i].data(), appearance_chroma[i].data() + 3);
    }
    j["appearance_points_m"] = pts;
    j["appearance_chroma"] = chroma;
  }
  if (!model_points.empty()) {
    std::vector<float> pts;
    pts.reserve(3 * model_points.size());
    for (const auto& p : model_points) pts.insert(pts.end(), p.data(), p.data() + 3);
    j["model_points_m"] = pts;
  }
  if (!camera_frames.model_id.empty()) {
    const Latents& c = camera_frames;
    if (c.z_kp.rows() != 9 || c.z_kp.cols() != c.z_seg.size() || c.z_seg.size() == 0)
      throw InvalidInput("ObjectEmbedding::save: the camera-frame latents are not 9 x latent_dim and latent_dim");
    j["camera_frames"] = {{"model_id", c.model_id},
                          {"z_kp", std::vector<float>(c.z_kp.data(), c.z_kp.data() + c.z_kp.size())},
                          {"z_seg", std::vector<float>(c.z_seg.data(), c.z_seg.data() + c.z_seg.size())}};
  }
  detail::writeContainer(path, detail::FileKind::kEmbedding, {j.dump(), ""});
}

ObjectEmbedding ObjectEmbedding::load(const std::string& path) {
  const detail::Container c = detail::readContainer(path, detail::FileKind::kEmbedding);
  ObjectEmbedding e;
  std::string field = "json";
  try {
    const json j = json::parse(c.json);
    // nlohmann casts a float or an out-of-range integer to int unchecked (undefined behaviour).
    auto integer = [&](const json& v) {
      if (!v.is_number_integer() || (v.is_number_unsigned() ? v.get<uint64_t>() > INT32_MAX
                                                            : v.get<int64_t>() < INT32_MIN || v.get<int64_t>() > INT32_MAX))
        throw FormatError(path, field, "expected an integer, got " + v.dump());
      return v.get<int>();
    };
    field = "object_id";
    e.object_id = integer(j.at(field));
    field = "diameter";
    e.diameter = j.at(field).get<double>();
    field = "model_id";
    e.model_id = j.at(field).get<std::string>();
    // Optional (files written before session 30: annotated views).
    field = "context_source";
    if (j.contains(field)) {
      const std::string source = j.at(field).get<std::string>();
      bool known = false;
      for (ContextSource s : {ContextSource::kViews, ContextSource::kMesh, ContextSource::kMeshAndViews})
        if (source == contextSourceName(s)) e.context_source = s, known = true;
      if (!known) throw FormatError(path, field, "expected views, mesh or mesh+views, got '" + source + "'");
    }
    field = "latent_dim";
    const int L = integer(j.at(field));
    if (L <= 0) throw FormatError(path, field, "latent_dim must be positive");
    field = "z_kp";
    const auto z_kp = j.at(field).get<std::vector<float>>();
    if (z_kp.size() != 9 * static_cast<size_t>(L)) throw FormatError(path, field, "expected 9 x latent_dim numbers");
    e.z_kp = Eigen::Map<const FeatureMatrix>(z_kp.data(), 9, L);
    field = "z_seg";
    const auto z_seg = j.at(field).get<std::vector<float>>();
    if (z_seg.size() != static_cast<size_t>(L)) throw FormatError(path, field, "expected latent_dim numbers");
    e.z_seg = Eigen::Map<const Eigen::VectorXf>(z_seg.data(), L);
    field = "keypoints_m";
    const auto kp = j.at(field).get<std::vector<float>>();
    if (kp.size() != 27) throw FormatError(path, field, "expected 27 numbers");
    for (int u = 0; u < 9; ++u) e.keypoints[u] = {kp[3 * u], kp[3 * u + 1], kp[3 * u + 2]};
    // Optional (files written before it have none): the colour check is then off.
    field = "appearance_points_m";
    if (j.contains(field)) {
      const auto pts = j.at(field).get<std::vector<float>>();
      field = "appearance_chroma";
      const auto chroma = j.at(field).get<std::vector<float>>();
      if (pts.size() % 3 != 0 || chroma.size() != pts.size())
        throw FormatError(path, field, "expected 3 numbers per appearance point");
      for (size_t i = 0; i < pts.size(); i += 3) {
        e.appearance_points.emplace_back(pts[i], pts[i + 1], pts[i + 2]);
        e.appearance_chroma.emplace_back(chroma[i], chroma[i + 1], chroma[i + 2]);
      }
    }
    field = "model_points_m";
    if (j.contains(field)) {
      const auto pts = j.at(field).get<std::vector<float>>();
      if (pts.size() % 3 != 0 || pts.size() < 9) throw FormatError(path, field, "expected 3 numbers per point, at least 3 points");
      for (size_t i = 0; i < pts.size(); i += 3) {
        e.model_points.emplace_back(pts[i], pts[i + 1], pts[i + 2]);
        if (!e.model_points.back().allFinite()) throw FormatError(path, field, "a point is not finite");
      }
    }
    // Optional (files written before session 22, or registered without a camera-frame model).
    field = "camera_frames";
    if (j.contains(field)) {
      const json& c = j.at(field);
      field = "camera_frames.model_id";
      e.camera_frames.model_id = c.at("model_id").get<std::string>();
      if (e.camera_frames.model_id.empty()) throw FormatError(path, field, "empty");
      field = "camera_frames.z_seg";
      const auto cz_seg = c.at("z_seg").get<std::vector<float>>();
      if (cz_seg.empty()) throw FormatError(path, field, "expected latent_dim numbers");
      field = "camera_frames.z_kp";
      const auto cz_kp = c.at("z_kp").get<std::vector<float>>();
      if (cz_kp.size() != 9 * cz_seg.size()) throw FormatError(path, field, "expected 9 x the length of z_seg numbers");
      e.camera_frames.z_seg = Eigen::Map<const Eigen::VectorXf>(cz_seg.data(), static_cast<Eigen::Index>(cz_seg.size()));
      e.camera_frames.z_kp = Eigen::Map<const FeatureMatrix>(cz_kp.data(), 9, static_cast<Eigen::Index>(cz_seg.size()));
    }
  } catch (const json::exception& ex) {
    throw FormatError(path, field, ex.what());
  }
  return e;
}

ObjectEmbedding ObjectEmbedding::forCameraFrames() const {
  if (camera_frames.model_id.empty())
    throw InvalidInput("ObjectEmbedding::forCameraFrames: object " + std::to_string(object_id) +
                       " has no camera-frame latents (registered without a camera-frame model)");
  ObjectEmbedding e = *this;
  e.z_kp = camera_frames.z_kp;
  e.z_seg = camera_frames.z_seg;
  e.model_id = camera_frames.model_id;
  e.camera_frames = Latents();
  return e;
}

}  // namespace pcl_gaml::learn
