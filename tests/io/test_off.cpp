// io::readOff: geometry against known shapes, the header variants real files have, colours,
// and every kind of corrupt file refused with a FormatError naming the file and the field.
#include <gtest/gtest.h>

#include <cmath>

#include "io_test_util.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/off.h"

using namespace pcl_gaml;
using namespace gaml_test;

namespace {

// A unit cube as six quads (outward, counter-clockwise), corners at 0 and 1.
const char* const kCubeBody =
    "8 6 12\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
    "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n";

TriangleMesh readText(const TempDir& dir, const std::string& name, const std::string& text) {
  writeBytes(dir(name), text);
  return io::readOff(dir(name));
}

std::optional<FormatError> refused(const TempDir& dir, const std::string& name, const std::string& text) {
  writeBytes(dir(name), text);
  return formatErrorOf([&] { io::readOff(dir(name)); });
}

}  // namespace

TEST(Off, CubeQuadsAreTriangulatedWithTheirOrientation) {
  TempDir dir;
  const TriangleMesh m = readText(dir, "cube.off", std::string("OFF\n") + kCubeBody);
  ASSERT_EQ(m.vertices.size(), 8u);
  ASSERT_EQ(m.faces.size(), 12u);
  EXPECT_TRUE(m.colors.empty());
  EXPECT_NEAR(m.surfaceArea(), 6.0, 1e-6);
  EXPECT_NEAR(m.diameter(), std::sqrt(3.0), 1e-6);
  // Every triangle's normal points away from the centre (the quads' winding kept by the fan).
  const Eigen::Vector3f centre(0.5f, 0.5f, 0.5f);
  for (const auto& f : m.faces) {
    const Eigen::Vector3f a = m.vertices[f[0]], b = m.vertices[f[1]], c = m.vertices[f[2]];
    EXPECT_GT((b - a).cross(c - a).dot((a + b + c) / 3.f - centre), 0.f);
  }
}

TEST(Off, HeaderVariantsAndCommentsReadTheSame) {
  TempDir dir;
  const std::string body = kCubeBody;
  const std::string counts = body.substr(0, body.find('\n'));
  const std::string rest = body.substr(body.find('\n') + 1);
  for (const std::string& text : {
           std::string("OFF\n") + body,
           std::string("OFF ") + counts + "\n" + rest,          // counts on the keyword's line
           std::string("OFF") + counts + "\n" + rest,           // glued, as some ModelNet files
           body,                                                  // no keyword at all
           std::string("# made by hand\n\nOFF # keyword\r\n") + counts + " # counts\r\n" + rest,
       }) {
    const TriangleMesh m = readText(dir, "v.off", text);
    EXPECT_EQ(m.vertices.size(), 8u) << text.substr(0, 30);
    EXPECT_EQ(m.faces.size(), 12u) << text.substr(0, 30);
    EXPECT_NEAR(m.surfaceArea(), 6.0, 1e-6) << text.substr(0, 30);
  }
}

TEST(Off, NormalsAndVertexColoursInBothRanges) {
  TempDir dir;
  // NCOFF is not a keyword: the order is C then N (CNOFF), as Geomview defines it.
  const std::string tri255 = "CNOFF\n3 1 0\n0 0 0 0 0 1 255 0 0 255\n1 0 0 0 0 1 0 255 0 255\n0 1 0 0 0 1 0 0 255 255\n3 0 1 2\n";
  const TriangleMesh a = readText(dir, "a.off", tri255);
  ASSERT_EQ(a.colors.size(), 3u);
  EXPECT_TRUE(a.colors[0].isApprox(Eigen::Vector3f(1, 0, 0)));
  EXPECT_TRUE(a.colors[2].isApprox(Eigen::Vector3f(0, 0, 1)));
  EXPECT_TRUE(a.vertices[1].isApprox(Eigen::Vector3f(1, 0, 0)));  // the normal is not read as a position
  const TriangleMesh b = readText(dir, "b.off", "COFF\n3 1 0\n0 0 0 0.5 0.5 0.5\n1 0 0 0.5 0.5 0.5\n0 1 0 0.5 0.5 0.5\n3 0 1 2\n");
  ASSERT_EQ(b.colors.size(), 3u);
  EXPECT_TRUE(b.colors[1].isApprox(Eigen::Vector3f(0.5f, 0.5f, 0.5f)));
}

TEST(Off, FaceColoursSplitTheVerticesOfEachFace) {
  TempDir dir;
  // Two triangles sharing an edge, one red and one blue (0..255, with alpha).
  const TriangleMesh m =
      readText(dir, "f.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2 255 0 0 255\n3 0 2 3 0 0 255 255\n");
  ASSERT_EQ(m.faces.size(), 2u);
  ASSERT_EQ(m.vertices.size(), 6u);
  ASSERT_EQ(m.colors.size(), 6u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(m.colors[m.faces[0][k]].isApprox(Eigen::Vector3f(1, 0, 0)));
    EXPECT_TRUE(m.colors[m.faces[1][k]].isApprox(Eigen::Vector3f(0, 0, 1)));
  }
  EXPECT_NEAR(m.surfaceArea(), 1.0, 1e-6);
}

TEST(Off, PointsAndEdgesAmongTheFacesAreSkipped) {
  TempDir dir;
  const TriangleMesh m = readText(dir, "p.off", "OFF\n3 3 0\n0 0 0\n1 0 0\n0 1 0\n1 0\n2 0 1\n3 0 1 2\n");
  EXPECT_EQ(m.faces.size(), 1u);
}

TEST(Off, CorruptFilesAreRefusedNamingTheField) {
  TempDir dir;
  struct Case {
    const char* name;
    std::string text;
    const char* field;   // the field's start ("faces (line 7)" starts with "faces")
    const char* phrase;  // in the message
  };
  const std::vector<Case> cases = {
      {"empty", "", "header", "empty"},
      {"comment_only", "# nothing\n", "header", "empty"},
      {"binary", "OFF BINARY\n", "header", "binary OFF"},
      {"four_d", "4OFF\n1 0 0\n0 0 0 1\n", "header", "4-D"},
      {"bad_keyword", "PLY\n3 1 0\n", "header", "not an OFF keyword"},
      {"no_counts", "OFF\n", "counts", "ends after the header"},
      {"text_counts", "OFF\nthree 1 0\n", "counts", "integers"},
      {"negative", "OFF\n-3 1 0\n", "counts", "negative"},
      {"huge", "OFF\n1000000000 1 0\n0 0 0\n", "counts", "cannot fit"},
      {"short_vertices", "OFF\n3 1 0\n0 0 0\n1 0 0\n", "vertices", "ends before vertex 2 of 3"},
      {"two_coordinates", "OFF\n3 1 0\n0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "vertices", "has 2 values"},
      {"nan", "OFF\n3 1 0\n0 0 nan\n1 0 0\n0 1 0\n3 0 1 2\n", "vertices", "not a finite number"},
      {"overflow", "OFF\n3 1 0\n0 0 1e300\n1 0 0\n0 1 0\n3 0 1 2\n", "vertices", "beyond float range"},
      {"word", "OFF\n3 1 0\n0 0 x\n1 0 0\n0 1 0\n3 0 1 2\n", "vertices", "not a finite number"},
      {"missing_color", "COFF\n3 1 0\n0 0 0\n1 0 0 1 1 1\n0 1 0 1 1 1\n3 0 1 2\n", "vertices", "expected 6"},
      {"bright_color", "COFF\n3 1 0\n0 0 0 300 0 0\n1 0 0 1 1 1\n0 1 0 1 1 1\n3 0 1 2\n", "vertices", "0..255"},
      {"short_faces", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "faces", "ends before face 1 of 2"},
      {"index_range", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "faces", "below 3"},
      {"index_negative", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "faces", "below 3"},
      {"index_word", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1t 2\n", "faces", "not a vertex index"},
      {"too_few_indices", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n", "faces", "claims 4 vertices and gives 3"},
      {"bad_face_color", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 1 x 0\n", "faces", "colour"},
  };
  for (const Case& c : cases) {
    const auto e = refused(dir, std::string(c.name) + ".off", c.text);
    ASSERT_TRUE(e) << c.name;
    EXPECT_EQ(e->path(), dir(std::string(c.name) + ".off")) << c.name;
    EXPECT_EQ(e->field().rfind(c.field, 0), 0u) << c.name << ": " << e->what();
    EXPECT_PRED2(contains, std::string(e->what()), c.phrase) << c.name;
  }
}

TEST(Off, MissingFileIsAnIoError) {
  TempDir dir;
  EXPECT_THROW(io::readOff(dir("none.off")), IoError);
}
