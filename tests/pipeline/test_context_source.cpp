// Where an object's context views came from (learn::ContextSource) is recorded at
// registration, travels in its embedding file, and picks the dense search's switch margin:
// GamlPoseEstimationConfig::mesh_switch_margin for an object registered from its mesh alone.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "shipped_mug.h"

using namespace pcl_gaml;

namespace {

class ContextSourceOf : public pcl_gaml::test::ShippedMug {
 protected:
  double switchMarginAfter(const GamlPoseEstimationConfig& c, const std::vector<AnnotatedView>& views,
                           learn::ContextSource* source) const {
    GamlPoseEstimation est(model, c);
    est.setContext(views, mug.model);
    *source = est.objectEmbedding().context_source;
    return est.objectSearch(c.pose.search).config().switch_margin;
  }
};

}  // namespace

TEST_F(ContextSourceOf, AnObjectFromItsMeshAloneIsSearchedWithTheMeshSwitchMargin) {
  GamlPoseEstimationConfig c;
  c.mesh_switch_margin = 0.0;
  c.pose.search.switch_margin = 0.03;
  const std::vector<AnnotatedView> rendered = meshViews();
  for (const AnnotatedView& v : rendered) ASSERT_TRUE(v.rendered_from_mesh);
  learn::ContextSource source{};
  EXPECT_EQ(switchMarginAfter(c, rendered, &source), 0.0);
  EXPECT_EQ(source, learn::ContextSource::kMesh);

  // One captured view among them: mesh and views, the margin of annotated objects.
  std::vector<AnnotatedView> mixed = rendered;
  mixed[0].rendered_from_mesh = false;
  EXPECT_EQ(switchMarginAfter(c, mixed, &source), 0.03);
  EXPECT_EQ(source, learn::ContextSource::kMeshAndViews);

  std::vector<AnnotatedView> captured = rendered;
  for (AnnotatedView& v : captured) v.rendered_from_mesh = false;
  EXPECT_EQ(switchMarginAfter(c, captured, &source), 0.03);
  EXPECT_EQ(source, learn::ContextSource::kViews);

  // Negative: one margin for every object.
  GamlPoseEstimationConfig same = c;
  same.mesh_switch_margin = -1.0;
  EXPECT_EQ(switchMarginAfter(same, rendered, &source), 0.03);
  EXPECT_EQ(source, learn::ContextSource::kMesh);
}

TEST_F(ContextSourceOf, ASavedEmbeddingKeepsItsSource) {
  GamlPoseEstimationConfig c;
  GamlPoseEstimation est(model, c);
  est.setContext(meshViews(), mug.model);
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("gaml_context_source_" + std::to_string(::getpid()) + ".emb");
  est.objectEmbedding().save(path.string());
  GamlPoseEstimation loaded(model, c);
  loaded.setObjectEmbedding(path.string());
  std::filesystem::remove(path);
  EXPECT_EQ(loaded.objectEmbedding().context_source, learn::ContextSource::kMesh);
  EXPECT_EQ(loaded.objectSearch(c.pose.search).config().switch_margin, c.mesh_switch_margin);
  EXPECT_NE(c.mesh_switch_margin, c.pose.search.switch_margin);  // the defaults differ
}
