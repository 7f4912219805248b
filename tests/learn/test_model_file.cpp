// Model and embedding files: round trips, and corrupt or mismatched files refused.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../../learn/src/container.h"  // test-only: to forge a file with a mismatched config
#include "synthetic_frames.h"

using namespace gaml_test;
namespace fs = std::filesystem;

namespace {
std::string tempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("gaml_modelfile_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}
std::string readBytes(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
void writeBytes(const std::string& p, const std::string& b) { std::ofstream(p, std::ios::binary) << b; }

template <typename F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const pcl_gaml::FormatError& e) {
    return e.what();
  }
  return "no FormatError";
}
}  // namespace

TEST(ModelFile, SaveLoadGivesIdenticalOutputs) {
  GamlModel model(smallConfig(), 31);
  const ObjectTask task = makeTask(1, 31, 2, 1);
  const std::string path = tempPath("m.model");
  model.save(path);
  GamlModel loaded = GamlModel::load(path);
  EXPECT_EQ(loaded.modelId(), model.modelId());
  EXPECT_EQ(pcl_gaml::learn::toJson(loaded.config()), pcl_gaml::learn::toJson(model.config()));
  const ObjectEmbedding a = model.encode(task.context, task.keypoints);
  const ObjectEmbedding b = loaded.encode(task.context, task.keypoints);
  EXPECT_EQ(a.z_kp, b.z_kp);
  PredictOptions opt;
  opt.object_threshold = 0.f;
  const Prediction pa = model.predict(task.targets[0].input, a, opt);
  const Prediction pb = loaded.predict(task.targets[0].input, b, opt);
  EXPECT_EQ(pa.object_probability, pb.object_probability);
  EXPECT_EQ(pa.offsets, pb.offsets);
}

TEST(ModelFile, EmbeddingRoundTrips) {
  GamlModel model(smallConfig(), 32);
  const ObjectTask task = makeTask(2, 32, 2, 0);
  ObjectEmbedding e = model.encode(task.context, task.keypoints);
  e.object_id = 7;
  e.diameter = 0.123;
  const std::string path = tempPath("obj.emb");
  e.save(path);
  const ObjectEmbedding r = ObjectEmbedding::load(path);
  EXPECT_EQ(r.z_kp, e.z_kp);
  EXPECT_EQ(r.z_seg, e.z_seg);
  EXPECT_EQ(r.object_id, 7);
  EXPECT_DOUBLE_EQ(r.diameter, 0.123);
  EXPECT_EQ(r.model_id, model.modelId());
  for (int u = 0; u < 9; ++u) EXPECT_EQ(r.keypoints[u], e.keypoints[u]);
  EXPECT_TRUE(r.appearance_points.empty());  // none given, none read
  EXPECT_EQ(r.context_source, ContextSource::kViews);

  e.appearance_points = {{0.01f, -0.02f, 0.03f}, {0.f, 0.05f, -0.01f}};
  e.appearance_chroma = {{0.5f, 0.3f, 0.2f}, {0.1f, 0.1f, 0.8f}};
  e.save(path);
  const ObjectEmbedding coloured = ObjectEmbedding::load(path);
  EXPECT_EQ(coloured.appearance_points, e.appearance_points);
  EXPECT_EQ(coloured.appearance_chroma, e.appearance_chroma);
  EXPECT_TRUE(coloured.model_points.empty());  // none given, none read
  // The dense stage's model points travel with the embedding, bit for bit.
  for (int i = 0; i < 50; ++i) e.model_points.emplace_back(0.001f * i, -0.0137f * i, 0.25f - 0.003f * i);
  e.save(path);
  EXPECT_EQ(ObjectEmbedding::load(path).model_points, e.model_points);
  // So does where the context views came from. A file written before session 30 has no such
  // field: annotated views. An unknown source is refused with the field named.
  for (ContextSource s : {ContextSource::kMesh, ContextSource::kMeshAndViews, ContextSource::kViews}) {
    e.context_source = s;
    e.save(path);
    EXPECT_EQ(ObjectEmbedding::load(path).context_source, s) << contextSourceName(s);
  }
  e.context_source = ContextSource::kMesh;
  e.save(path);
  nlohmann::json j = nlohmann::json::parse(detail::readContainer(path, detail::FileKind::kEmbedding).json);
  EXPECT_EQ(j.at("context_source"), "mesh");
  j.erase("context_source");
  detail::writeContainer(path, detail::FileKind::kEmbedding, {j.dump(), ""});
  EXPECT_EQ(ObjectEmbedding::load(path).context_source, ContextSource::kViews);
  j["context_source"] = "cad";
  detail::writeContainer(path, detail::FileKind::kEmbedding, {j.dump(), ""});
  const std::string bad = messageOf([&] { ObjectEmbedding::load(path); });
  EXPECT_NE(bad.find("context_source"), std::string::npos) << bad;
  EXPECT_NE(bad.find("'cad'"), std::string::npos) << bad;
  e.appearance_chroma.pop_back();
  EXPECT_THROW(e.save(path), InvalidInput);
  // An embedding is not a model, and vice versa.
  EXPECT_NE(messageOf([&] { GamlModel::load(path); }).find("kind"), std::string::npos);
}

TEST(ModelFile, CorruptFilesAreRejectedWithTheFieldNamed) {
  GamlModel model(smallConfig(), 33);
  const std::string path = tempPath("c.model");
  model.save(path);
  const std::string good = readBytes(path);

  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x40;
  writeBytes(path, flipped);
  EXPECT_NE(messageOf([&] { GamlModel::load(path); }).find("crc32"), std::string::npos);

  writeBytes(path, good.substr(0, good.size() - 100));
  EXPECT_NE(messageOf([&] { GamlModel::load(path); }).find("truncated"), std::string::npos);

  std::string version = good;
  version[8] = 9;
  writeBytes(path, version);
  EXPECT_NE(messageOf([&] { GamlModel::load(path); }).find("version"), std::string::npos);

  writeBytes(path, "not a model at all");
  EXPECT_NE(messageOf([&] { GamlModel::load(path); }).find("magic"), std::string::npos);

  EXPECT_THROW(GamlModel::load(tempPath("missing.model")), pcl_gaml::IoError);
}

TEST(ModelFile, WeightsThatDoNotMatchTheConfigAreRejected) {
  GamlModel model(smallConfig(), 34);
  const std::string path = tempPath("shape.model");
  model.save(path);
  auto c = pcl_gaml::learn::detail::readContainer(path, pcl_gaml::learn::detail::FileKind::kModel);
  ModelConfig wider = smallConfig();
  wider.backbone.feature_dim = 48;  // every layer after the backbone changes shape
  c.json = pcl_gaml::learn::toJson(wider);
  pcl_gaml::learn::detail::writeContainer(path, pcl_gaml::learn::detail::FileKind::kModel, c);
  const std::string msg = messageOf([&] { GamlModel::load(path); });
  EXPECT_NE(msg.find("weights"), std::string::npos) << msg;
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
}

TEST(ModelFile, CameraFrameLatentsRoundTripAndAreChecked) {
  GamlModel model(smallConfig(), 35), frames(smallConfig(), 36);
  const ObjectTask task = makeTask(3, 35, 2, 1);
  ObjectEmbedding e = model.encode(task.context, task.keypoints);
  EXPECT_THROW(e.forCameraFrames(), InvalidInput);  // registered without a camera-frame model
  const ObjectEmbedding f = frames.encode(task.context, task.keypoints);
  ASSERT_NE(f.model_id, e.model_id);
  e.object_id = 4;
  e.diameter = 0.2;
  e.camera_frames = {f.z_kp, f.z_seg, f.model_id};
  const std::string path = tempPath("frames.emb");
  e.save(path);
  const ObjectEmbedding r = ObjectEmbedding::load(path);
  EXPECT_EQ(r.z_kp, e.z_kp);
  EXPECT_EQ(r.model_id, model.modelId());
  EXPECT_EQ(r.camera_frames.z_kp, f.z_kp);
  EXPECT_EQ(r.camera_frames.z_seg, f.z_seg);
  EXPECT_EQ(r.camera_frames.model_id, frames.modelId());
  // What the camera-frame model decodes with: its own latents, the object's keypoints and size.
  const ObjectEmbedding c = r.forCameraFrames();
  EXPECT_EQ(c.model_id, frames.modelId());
  EXPECT_TRUE(c.camera_frames.model_id.empty());
  EXPECT_EQ(c.object_id, 4);
  EXPECT_DOUBLE_EQ(c.diameter, 0.2);
  PredictOptions opt;
  opt.object_threshold = 0.f;
  EXPECT_EQ(frames.predict(task.targets[0].input, c, opt).offsets, frames.predict(task.targets[0].input, f, opt).offsets);
  EXPECT_THROW(model.predict(task.targets[0].input, c, opt), InvalidInput);  // the other model's latents

  // A file whose camera-frame latents do not fit is refused with the field named.
  auto container = pcl_gaml::learn::detail::readContainer(path, pcl_gaml::learn::detail::FileKind::kEmbedding);
  nlohmann::json j = nlohmann::json::parse(container.json);
  ASSERT_TRUE(j.contains("camera_frames"));
  j["camera_frames"]["z_kp"] = std::vector<float>{1.f, 2.f};
  container.json = j.dump();
  pcl_gaml::learn::detail::writeContainer(path, pcl_gaml::learn::detail::FileKind::kEmbedding, container);
  const std::string msg = messageOf([&] { ObjectEmbedding::load(path); });
  EXPECT_NE(msg.find("camera_frames.z_kp"), std::string::npos) << msg;
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
}
