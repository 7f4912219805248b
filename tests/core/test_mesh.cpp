#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pcl_gaml/error.h"
#include "pcl_gaml/mesh.h"
#include "test_meshes.h"

using namespace pcl_gaml;
using gaml_test::makeBox;

namespace {

/// Runs `f`, expects InvalidInput, returns its message.
template <typename F>
std::string invalidInputMessage(F&& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected InvalidInput";
  return "";
}

}  // namespace

TEST(Mesh, AreaDiameterAndBoxOfABox) {
  const TriangleMesh box = makeBox({0, 0, 0}, {0.2f, 0.1f, 0.05f});
  EXPECT_NEAR(box.surfaceArea(), 2 * (0.2 * 0.1 + 0.2 * 0.05 + 0.1 * 0.05), 1e-7);
  EXPECT_NEAR(box.diameter(), std::sqrt(0.2 * 0.2 + 0.1 * 0.1 + 0.05 * 0.05), 1e-7);
  const Eigen::AlignedBox3f bb = box.boundingBox();
  EXPECT_TRUE(bb.min().isApprox(Eigen::Vector3f(0, 0, 0)));
  EXPECT_TRUE(bb.max().isApprox(Eigen::Vector3f(0.2f, 0.1f, 0.05f)));
  EXPECT_NO_THROW(box.validate("box"));
}

TEST(Mesh, ScaleAppendAndNormals) {
  TriangleMesh box = makeBox({-1, -1, -1}, {1, 1, 1});
  box.scale(0.5f);
  EXPECT_NEAR(box.diameter(), std::sqrt(3.0), 1e-6);
  EXPECT_NEAR(box.surfaceArea(), 6.0, 1e-6);

  TriangleMesh two = box;
  two.append(makeBox({2, 2, 2}, {3, 3, 3}));
  ASSERT_EQ(two.vertices.size(), 16u);
  ASSERT_EQ(two.faces.size(), 24u);
  EXPECT_EQ(two.faces[12], Eigen::Vector3i(8, 10, 11));  // indices offset by 8
  EXPECT_NEAR(two.surfaceArea(), 12.0, 1e-5);
  EXPECT_NO_THROW(two.validate("two boxes"));

  box.computeVertexNormals();
  ASSERT_EQ(box.normals.size(), 8u);
  for (size_t i = 0; i < 8; ++i) {
    EXPECT_NEAR(box.normals[i].norm(), 1.f, 1e-6f);
    // Outward at every corner: along the corner's direction from the centre.
    EXPECT_GT(box.normals[i].dot(box.vertices[i].normalized()), 0.5f) << "vertex " << i;
  }
}

TEST(Mesh, AppendDropsAttributesOnlyOneSideHas) {
  TriangleMesh a = makeBox({0, 0, 0}, {1, 1, 1});
  a.computeVertexNormals();
  a.append(makeBox({2, 2, 2}, {3, 3, 3}));  // no normals
  EXPECT_TRUE(a.normals.empty());
  EXPECT_NO_THROW(a.validate("a"));
}

TEST(Mesh, ValidateNamesTheMeshAndTheProblem) {
  EXPECT_NE(invalidInputMessage([] { TriangleMesh().validate("empty_model"); }).find("empty_model"),
            std::string::npos);

  TriangleMesh bad_index = makeBox({0, 0, 0}, {1, 1, 1});
  bad_index.faces.emplace_back(0, 1, 8);
  const std::string m1 = invalidInputMessage([&] { bad_index.validate("mug_07"); });
  EXPECT_NE(m1.find("mug_07"), std::string::npos) << m1;
  EXPECT_NE(m1.find("face 12"), std::string::npos) << m1;

  TriangleMesh negative = makeBox({0, 0, 0}, {1, 1, 1});
  negative.faces[0][1] = -1;
  EXPECT_NE(invalidInputMessage([&] { negative.validate("neg"); }).find("face 0"), std::string::npos);

  TriangleMesh nan = makeBox({0, 0, 0}, {1, 1, 1});
  nan.vertices[5].y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(invalidInputMessage([&] { nan.validate("nan"); }).find("vertex 5"), std::string::npos);

  TriangleMesh normals = makeBox({0, 0, 0}, {1, 1, 1});
  normals.normals.resize(3);
  EXPECT_NE(invalidInputMessage([&] { normals.validate("n"); }).find("normals"), std::string::npos);

  TriangleMesh colors = makeBox({0, 0, 0}, {1, 1, 1});
  colors.colors.resize(9);
  EXPECT_NE(invalidInputMessage([&] { colors.validate("c"); }).find("colours"), std::string::npos);
}
