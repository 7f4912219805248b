#include <nlohmann/json.hpp>

#include <cstdint>
#include <type_traits>

#include "pcl_gaml/error.h"
#include "pcl_gaml/learn/config.h"

namespace pcl_gaml::learn {

using nlohmann::json;

namespace {
const char* name(KeypointDecoderType t) { return t == KeypointDecoderType::kMlp ? "mlp" : "gnn"; }
const char* name(BackboneType t) { return t == BackboneType::kLearned ? "learned" : "precomputed"; }

// Every integer of the config is a size (widths, neighbours, point counts); a larger one is
// refused before a network is built with it.
constexpr int64_t kMaxSize = 65536;

// nlohmann converts a float or an out-of-range integer to int with a bare cast (undefined past
// INT_MAX), so integers are checked before get<int>.
void checkSize(const json& v, const std::string& field, const std::string& source) {
  const bool ok = v.is_number_integer() && (v.is_number_unsigned() ? v.get<uint64_t>() <= kMaxSize
                                                                   : v.get<int64_t>() >= 0 && v.get<int64_t>() <= kMaxSize);
  if (!ok) throw FormatError(source, field, "expected an integer in [0, " + std::to_string(kMaxSize) + "], got " + v.dump());
}

// Reads j[key] into out when present; a wrong type names the field.
template <typename T>
void read(const json& j, const std::string& section, const std::string& key, T& out, const std::string& source) {
  if (!j.contains(key)) return;
  const std::string field = section.empty() ? key : section + "." + key;
  if constexpr (std::is_same_v<T, int>) checkSize(j.at(key), field, source);
  if constexpr (std::is_same_v<T, std::vector<int>>)
    if (j.at(key).is_array())
      for (const json& v : j.at(key)) checkSize(v, field, source);
  try {
    out = j.at(key).get<T>();
  } catch (const json::exception& e) {
    throw FormatError(source, field, e.what());
  }
}

// A section of the config ("backbone", "meta", "loss"): a JSON object, {} when absent.
json sectionOf(const json& j, const char* name, const std::string& source) {
  const auto it = j.find(name);
  if (it == j.end()) return json::object();
  if (!it->is_object()) throw FormatError(source, name, std::string("expected a JSON object, got ") + it->type_name());
  return *it;
}
}  // namespace

std::string toJson(const ModelConfig& c) {
  json j;
  j["name"] = c.name;
  j["backbone"] = {{"type", name(c.backbone.type)},
                   {"feature_dim", c.backbone.feature_dim},
                   {"image_channels", c.backbone.image_channels},
                   {"image_context_channels", c.backbone.image_context_channels},
                   {"point_channels", c.backbone.point_channels},
                   {"point_neighbours", c.backbone.point_neighbours},
                   {"precomputed_dim", c.backbone.precomputed_dim}};
  j["meta"] = {{"latent_dim", c.meta.latent_dim},
               {"encoder_layers", c.meta.encoder_layers},
               {"segmentation_layers", c.meta.segmentation_layers},
               {"local_layers", c.meta.local_layers},
               {"global_layers", c.meta.global_layers},
               {"decoder", name(c.meta.decoder)},
               {"graph_neighbours", c.meta.graph_neighbours},
               {"geometry_scale", c.meta.geometry_scale},
               {"object_context", c.meta.object_context},
               {"global_context", c.meta.global_context},
               {"context_free", c.meta.context_free}};
  j["loss"] = {{"segmentation_weight", c.loss.segmentation_weight},
               {"offset_weight", c.loss.offset_weight},
               {"focal_gamma", c.loss.focal_gamma},
               {"keypoint_weights", c.loss.keypoint_weights},
               {"max_object_points", c.loss.max_object_points}};
  return j.dump(2);
}

ModelConfig modelConfigFromJson(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw FormatError(source, "config", std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_object()) throw FormatError(source, "config", std::string("expected a JSON object, got ") + j.type_name());
  ModelConfig c;
  read(j, "", "name", c.name, source);
  const json b = sectionOf(j, "backbone", source);
  std::string type = name(c.backbone.type);
  read(b, "backbone", "type", type, source);
  if (type == "learned") c.backbone.type = BackboneType::kLearned;
  else if (type == "precomputed") c.backbone.type = BackboneType::kPrecomputed;
  else throw FormatError(source, "backbone.type", "expected learned or precomputed, got '" + type + "'");
  read(b, "backbone", "feature_dim", c.backbone.feature_dim, source);
  read(b, "backbone", "image_channels", c.backbone.image_channels, source);
  read(b, "backbone", "image_context_channels", c.backbone.image_context_channels, source);
  read(b, "backbone", "point_channels", c.backbone.point_channels, source);
  read(b, "backbone", "point_neighbours", c.backbone.point_neighbours, source);
  read(b, "backbone", "precomputed_dim", c.backbone.precomputed_dim, source);

  const json m = sectionOf(j, "meta", source);
  read(m, "meta", "latent_dim", c.meta.latent_dim, source);
  read(m, "meta", "encoder_layers", c.meta.encoder_layers, source);
  read(m, "meta", "segmentation_layers", c.meta.segmentation_layers, source);
  read(m, "meta", "local_layers", c.meta.local_layers, source);
  read(m, "meta", "global_layers", c.meta.global_layers, source);
  std::string decoder = name(c.meta.decoder);
  read(m, "meta", "decoder", decoder, source);
  if (decoder == "mlp") c.meta.decoder = KeypointDecoderType::kMlp;
  else if (decoder == "gnn") c.meta.decoder = KeypointDecoderType::kGnn;
  else throw FormatError(source, "meta.decoder", "expected mlp or gnn, got '" + decoder + "'");
  read(m, "meta", "graph_neighbours", c.meta.graph_neighbours, source);
  read(m, "meta", "geometry_scale", c.meta.geometry_scale, source);
  read(m, "meta", "object_context", c.meta.object_context, source);
  read(m, "meta", "global_context", c.meta.global_context, source);
  read(m, "meta", "context_free", c.meta.context_free, source);

  const json l = sectionOf(j, "loss", source);
  read(l, "loss", "segmentation_weight", c.loss.segmentation_weight, source);
  read(l, "loss", "offset_weight", c.loss.offset_weight, source);
  read(l, "loss", "focal_gamma", c.loss.focal_gamma, source);
  read(l, "loss", "keypoint_weights", c.loss.keypoint_weights, source);
  read(l, "loss", "max_object_points", c.loss.max_object_points, source);
  return c;
}

}  // namespace pcl_gaml::learn
