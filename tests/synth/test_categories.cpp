// Procedural categories: valid meshes, diameters in range, instances and categories differ.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "pcl_gaml/error.h"
#include "pcl_gaml/symmetry.h"
#include "pcl_gaml/synth/categories.h"

namespace pcl_gaml::synth {
namespace {

// Shape descriptor: sorted box extents over the diameter, and area over diameter^2.
Eigen::Vector4d descriptor(const ObjectModel& m) {
  Eigen::Vector3f e = m.bbox.sizes();
  std::sort(e.data(), e.data() + 3);
  return {e[0] / m.diameter, e[1] / m.diameter, e[2] / m.diameter, m.mesh.surfaceArea() / (m.diameter * m.diameter)};
}

TEST(Categories, AllRequiredCategoriesExist) {
  const std::vector<std::string> required = {"airplane", "bag", "basket", "bathtub", "bed", "bench", "birdhouse",
                                             "bookshelf", "cabinet", "car", "camera", "chair", "helmet",
                                             "motorcycle", "mug", "pillow", "table", "train", "vessel", "washer",
                                             "bus", "cap", "laptop", "piano", "remote", "earphone", "printer", "sofa"};
  for (const auto& name : required) EXPECT_TRUE(isProceduralCategory(name)) << name;
  for (const auto& preset : {"toy", "pbr", "occlusion"})
    for (bool novel : {false, true})
      for (const auto& name : categorySplit(preset, novel)) EXPECT_TRUE(isProceduralCategory(name)) << name;
  EXPECT_EQ(categorySplit("toy", false).size(), 20u);
  EXPECT_EQ(categorySplit("pbr", false).size(), 19u);
  EXPECT_THROW(categorySplit("blender", false), InvalidInput);
  EXPECT_THROW(generateMesh("teapot", 1), InvalidInput);
}

TEST(Categories, EveryCategoryGivesValidDistinctInstances) {
  std::vector<Eigen::Vector4d> mean_descriptors;
  for (const auto& info : proceduralCategories()) {
    std::vector<Eigen::Vector4d> ds;
    for (int k = 0; k < 4; ++k) {
      const SynthObject obj = generateObject(info.name, 1000 + k, k + 1, /*keypoints=*/false);
      ASSERT_NO_THROW(obj.model.mesh.validate(info.name));
      ASSERT_NO_THROW(obj.render_mesh->validate(info.name));
      EXPECT_GE(obj.model.diameter, 0.1 - 1e-6) << info.name;
      EXPECT_LE(obj.model.diameter, 0.5 + 1e-6) << info.name;
      EXPECT_NEAR(obj.model.bbox.center().norm(), 0.0, 1e-4) << info.name;
      ds.push_back(descriptor(obj.model));
    }
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) EXPECT_GT((ds[a] - ds[b]).norm(), 1e-3) << info.name << " " << a << "/" << b;
    Eigen::Vector4d mean = Eigen::Vector4d::Zero();
    for (const auto& d : ds) mean += d / 4.0;
    mean_descriptors.push_back(mean);
  }
  const auto& infos = proceduralCategories();
  for (size_t a = 0; a < infos.size(); ++a)
    for (size_t b = a + 1; b < infos.size(); ++b)
      EXPECT_GT((mean_descriptors[a] - mean_descriptors[b]).norm(), 1e-3) << infos[a].name << " vs " << infos[b].name;
}

TEST(Categories, SameSeedSameMeshOtherSeedOtherMesh) {
  const TexturedMesh a = generateMesh("chair", 7), b = generateMesh("chair", 7), c = generateMesh("chair", 8);
  ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
  for (size_t i = 0; i < a.mesh.vertices.size(); ++i) ASSERT_EQ(a.mesh.vertices[i], b.mesh.vertices[i]);
  EXPECT_TRUE(a.mesh.vertices.size() != c.mesh.vertices.size() ||
              (a.mesh.vertices[0] - c.mesh.vertices[0]).norm() > 1e-6);
}

TEST(Categories, ObjectsCarryTheirDetectedSymmetry) {
  // A round table: turns about its vertical axis; a mug: its handle breaks every symmetry.
  const SynthObject table = generateObject("table", 2, 1, false);
  EXPECT_TRUE(table.model.symmetric);
  ASSERT_EQ(table.model.symmetry.continuous.size(), 1u) << table.model.symmetry.describe();
  EXPECT_GT(std::abs(table.model.symmetry.continuous[0].axis.z()), 0.999);
  const SynthObject mug = generateObject("mug", 1, 1, false);
  EXPECT_FALSE(mug.model.symmetric);
  EXPECT_TRUE(mug.model.symmetry.empty()) << mug.model.symmetry.describe();
}

TEST(Categories, SymmetryDetectionAgreesWithTheGeneratedModels) {
  // detectSymmetries on each category's mesh (3 instances of each) finds what generateObject
  // recorded, and some categories are symmetric. Its cost is bench_synth's
  // BM_DetectSymmetriesProcedural.
  int n = 0, symmetric = 0;
  for (const CategoryInfo& c : proceduralCategories())
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const SynthObject obj = generateObject(c.name, seed, 1, false);
      const ObjectSymmetry s = detectSymmetries(obj.model.mesh, obj.model.diameter);
      ++n, symmetric += !s.empty();
      EXPECT_EQ(s.empty(), obj.model.symmetry.empty()) << c.name;
      EXPECT_EQ(s.discrete.size(), obj.model.symmetry.discrete.size()) << c.name;
      EXPECT_EQ(s.continuous.size(), obj.model.symmetry.continuous.size()) << c.name;
    }
  EXPECT_GT(symmetric, 0);
  EXPECT_LT(symmetric, n);
}

}  // namespace
}  // namespace pcl_gaml::synth
