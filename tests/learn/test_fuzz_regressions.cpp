// Inputs the fuzz harnesses (tests/fuzz, scripts/fuzz) found bugs with: each must now be
// refused with a FormatError naming the file and the field, never crash or escape as another
// exception type.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "../../learn/src/container.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/learn/config.h"
#include "pcl_gaml/learn/model.h"
#include "pcl_gaml/learn/types.h"

using namespace pcl_gaml;
using namespace pcl_gaml::learn;

namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("pcl_gaml_fuzzreg_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

/// The FormatError of f, or a test failure.
template <typename F>
FormatError formatErrorOf(F&& f) {
  try {
    f();
  } catch (const FormatError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
  ADD_FAILURE() << "no FormatError";
  return FormatError("", "", "");
}

}  // namespace

// fuzz_container: a model file whose config JSON is not an object made nlohmann's value()
// throw json::type_error out of GamlModel::load.
TEST(FuzzRegression, ModelConfigThatIsNotAnObject) {
  const std::string path = tempPath("array.model");
  detail::writeContainer(path, detail::FileKind::kModel, {"[]", ""});
  const FormatError e = formatErrorOf([&] { GamlModel::load(path); });
  EXPECT_EQ(e.path(), path);
  EXPECT_EQ(e.field(), "config");
  EXPECT_EQ(formatErrorOf([&] { modelConfigFromJson("{\"meta\": [1]}", "x.model"); }).field(), "meta");
  std::filesystem::remove(path);
}

// fuzz_container: an integer field holding 1e30 (or 2^40) was cast to int unchecked (UBSan:
// "outside the range of representable values of type 'int'").
TEST(FuzzRegression, ModelConfigIntegerOutOfRange) {
  EXPECT_EQ(formatErrorOf([] { modelConfigFromJson("{\"meta\": {\"latent_dim\": 1e30}}", "x.model"); }).field(),
            "meta.latent_dim");
  EXPECT_EQ(formatErrorOf([] { modelConfigFromJson("{\"backbone\": {\"feature_dim\": 1099511627776}}", "x.model"); })
                .field(),
            "backbone.feature_dim");
  EXPECT_EQ(
      formatErrorOf([] { modelConfigFromJson("{\"backbone\": {\"image_channels\": [16, 1e300]}}", "x.model"); })
          .field(),
      "backbone.image_channels");
  EXPECT_EQ(formatErrorOf([] { modelConfigFromJson("{\"loss\": {\"max_object_points\": -5}}", "x.model"); }).field(),
            "loss.max_object_points");
  // In range: read as before.
  EXPECT_EQ(modelConfigFromJson("{\"meta\": {\"latent_dim\": 64}}", "x.model").meta.latent_dim, 64);
}

// fuzz_container: an embedding whose object_id / latent_dim is 1e300 or 2^31 - 1 (9 * L overflowed).
TEST(FuzzRegression, EmbeddingIntegersOutOfRange) {
  const std::string path = tempPath("huge.emb");
  const std::string rest = ", \"diameter\": 1, \"model_id\": \"x\", \"z_kp\": [], \"z_seg\": [], \"keypoints_m\": []}";
  detail::writeContainer(path, detail::FileKind::kEmbedding, {"{\"object_id\": 1e300, \"latent_dim\": 1" + rest, ""});
  EXPECT_EQ(formatErrorOf([&] { ObjectEmbedding::load(path); }).field(), "object_id");
  detail::writeContainer(path, detail::FileKind::kEmbedding, {"{\"object_id\": 1, \"latent_dim\": 2147483647" + rest, ""});
  EXPECT_EQ(formatErrorOf([&] { ObjectEmbedding::load(path); }).field(), "z_kp");
  detail::writeContainer(path, detail::FileKind::kEmbedding, {"{\"object_id\": 1, \"latent_dim\": 4294967296" + rest, ""});
  EXPECT_EQ(formatErrorOf([&] { ObjectEmbedding::load(path); }).field(), "latent_dim");
  std::filesystem::remove(path);
}
