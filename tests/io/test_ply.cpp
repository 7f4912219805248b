#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <sstream>

#include <opencv2/core.hpp>

#include "../core/test_meshes.h"
#include "io_test_util.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/image.h"
#include "pcl_gaml/io/texture_colours.h"
#include "pcl_gaml/io/ply.h"

using namespace pcl_gaml;
using namespace gaml_test;

namespace {

/// Appends `value` to `out` in little- or big-endian byte order.
template <typename T>
void put(std::string& out, T value, bool big_endian) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  const uint16_t one = 1;
  const bool host_little = *reinterpret_cast<const unsigned char*>(&one) == 1;
  if (big_endian == host_little) std::reverse(b, b + sizeof(T));
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

// A unit cube: 8 corners, 6 quads (each triangulated as a fan: (a,b,c), (a,c,d)).
const float kCorners[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                              {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
const int kQuads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 4, 7, 3}, {1, 2, 6, 5}};

void expectCubeFaces(const TriangleMesh& m) {
  ASSERT_EQ(m.faces.size(), 12u);
  for (int q = 0; q < 6; ++q) {
    EXPECT_EQ(m.faces[2 * q], Eigen::Vector3i(kQuads[q][0], kQuads[q][1], kQuads[q][2])) << "quad " << q;
    EXPECT_EQ(m.faces[2 * q + 1], Eigen::Vector3i(kQuads[q][0], kQuads[q][2], kQuads[q][3])) << "quad " << q;
  }
  EXPECT_NEAR(m.surfaceArea(), 6.0, 1e-6);
}

std::string asciiCube() {
  std::string s =
      "ply\r\n"
      "format ascii 1.0\r\n"
      "comment made by hand\r\n"
      "obj_info a cube\r\n"
      "element vertex 8\r\n"
      "property float x\r\nproperty float y\r\nproperty float z\r\n"
      "property float confidence\r\n"
      "property float nx\r\nproperty float ny\r\nproperty float nz\r\n"
      "property uchar red\r\nproperty uchar green\r\nproperty uchar blue\r\nproperty uchar alpha\r\n"
      "element material 2\r\n"
      "property list uchar float params\r\n"
      "property int material_id\r\n"
      "element face 6\r\n"
      "property list uchar float texcoord\r\n"
      "property list uchar int vertex_indices\r\n"
      "property uchar flags\r\n"
      "element edge 1\r\n"
      "property int vertex1\r\nproperty int vertex2\r\n"
      "end_header\r\n";
  for (int i = 0; i < 8; ++i)
    s += std::to_string(kCorners[i][0]) + " " + std::to_string(kCorners[i][1]) + " " +
         std::to_string(kCorners[i][2]) + " 0.5  0 0 1  " + std::to_string(i * 30) + " 255 0 128\n";
  s += "3 0.1 0.2 0.3 7\n0 8\n";
  for (int q = 0; q < 6; ++q)
    s += "8 0 0 1 0 1 1 0 1 4 " + std::to_string(kQuads[q][0]) + " " + std::to_string(kQuads[q][1]) + " " +
         std::to_string(kQuads[q][2]) + " " + std::to_string(kQuads[q][3]) + " 3\n";
  s += "0 1\n";
  return s;
}

}  // namespace

TEST(Ply, ReadsAsciiWithNormalsColoursQuadsAndUnknownProperties) {
  TempDir dir;
  writeBytes(dir("cube.ply"), asciiCube());
  const TriangleMesh m = io::readPly(dir("cube.ply"));
  ASSERT_EQ(m.vertices.size(), 8u);
  for (int i = 0; i < 8; ++i)
    EXPECT_EQ(m.vertices[i], Eigen::Vector3f(kCorners[i][0], kCorners[i][1], kCorners[i][2]));
  ASSERT_EQ(m.normals.size(), 8u);
  EXPECT_EQ(m.normals[3], Eigen::Vector3f(0, 0, 1));
  ASSERT_EQ(m.colors.size(), 8u);
  EXPECT_NEAR(m.colors[5].x(), 150.f / 255.f, 1e-6f);
  EXPECT_NEAR(m.colors[5].y(), 1.f, 1e-6f);
  EXPECT_NEAR(m.colors[5].z(), 0.f, 1e-6f);
  expectCubeFaces(m);
}

TEST(Ply, ReadsBinaryLittleEndianWithDoublesFloatColoursAndVertexIndex) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\n"
      "element vertex 8\n"
      "property double x\nproperty double y\nproperty double z\n"
      "property float red\nproperty float green\nproperty float blue\n"
      "property list uchar float uv\n"
      "element face 6\n"
      "property list int uint vertex_index\n"
      "element extra 2\nproperty short a\n"
      "end_header\n";
  for (int i = 0; i < 8; ++i) {
    for (int k = 0; k < 3; ++k) put<double>(s, kCorners[i][k], false);
    put<float>(s, 0.25f, false), put<float>(s, 0.5f, false), put<float>(s, 1.0f, false);
    put<uint8_t>(s, 2, false), put<float>(s, 0.f, false), put<float>(s, 1.f, false);
  }
  for (const auto& q : kQuads) {
    put<int32_t>(s, 4, false);
    for (int k = 0; k < 4; ++k) put<uint32_t>(s, q[k], false);
  }
  put<int16_t>(s, -3, false), put<int16_t>(s, 9, false);
  TempDir dir;
  writeBytes(dir("cube_le.ply"), s);
  const TriangleMesh m = io::readPly(dir("cube_le.ply"));
  ASSERT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.vertices[6], Eigen::Vector3f(1, 1, 1));
  EXPECT_TRUE(m.normals.empty());
  ASSERT_EQ(m.colors.size(), 8u);
  EXPECT_EQ(m.colors[2], Eigen::Vector3f(0.25f, 0.5f, 1.0f));
  expectCubeFaces(m);
}

TEST(Ply, ReadsBinaryBigEndian) {
  std::string s =
      "ply\nformat binary_big_endian 1.0\n"
      "element vertex 8\n"
      "property float x\nproperty float y\nproperty float z\nproperty ushort quality\n"
      "element face 6\n"
      "property list ushort short vertex_indices\n"
      "end_header\n";
  for (int i = 0; i < 8; ++i) {
    for (int k = 0; k < 3; ++k) put<float>(s, kCorners[i][k] * 2.5f - 1.f, true);
    put<uint16_t>(s, 1000, true);
  }
  for (const auto& q : kQuads) {
    put<uint16_t>(s, 4, true);
    for (int k = 0; k < 4; ++k) put<int16_t>(s, static_cast<int16_t>(q[k]), true);
  }
  TempDir dir;
  writeBytes(dir("cube_be.ply"), s);
  const TriangleMesh m = io::readPly(dir("cube_be.ply"));
  ASSERT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.vertices[0], Eigen::Vector3f(-1, -1, -1));
  EXPECT_EQ(m.vertices[6], Eigen::Vector3f(1.5f, 1.5f, 1.5f));
  ASSERT_EQ(m.faces.size(), 12u);
  EXPECT_NEAR(m.surfaceArea(), 6.0 * 2.5 * 2.5, 1e-5);
}

TEST(Ply, WriterRoundTripsVerticesNormalsColoursAndFaces) {
  TriangleMesh box = makeBox({-0.05f, -0.02f, 0.f}, {0.05f, 0.02f, 0.1f});
  box.computeVertexNormals();
  for (size_t i = 0; i < box.vertices.size(); ++i) box.colors.emplace_back(i / 7.f, 1.f - i / 7.f, 0.5f);
  TempDir dir;
  const std::string path = dir("sub/box.ply");  // the folder is created
  io::writePly(path, box);
  const TriangleMesh m = io::readPly(path);
  ASSERT_EQ(m.vertices.size(), box.vertices.size());
  ASSERT_EQ(m.normals.size(), box.normals.size());
  ASSERT_EQ(m.colors.size(), box.colors.size());
  for (size_t i = 0; i < m.vertices.size(); ++i) {
    EXPECT_EQ(m.vertices[i], box.vertices[i]);  // float32 both ways: exact
    EXPECT_EQ(m.normals[i], box.normals[i]);
    EXPECT_LE((m.colors[i] - box.colors[i]).cwiseAbs().maxCoeff(), 0.5f / 255.f + 1e-6f);
  }
  EXPECT_EQ(m.faces, box.faces);
  EXPECT_EQ(readBytes(path).substr(0, 36), "ply\nformat binary_little_endian 1.0\n");
  // Atomic: nothing but the target is left in the folder.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir("sub"))) {
    ++files;
    EXPECT_EQ(e.path().filename(), "box.ply");
  }
  EXPECT_EQ(files, 1);

  // Without attributes the writer writes none.
  const TriangleMesh plain = makeBox({0, 0, 0}, {1, 1, 1});
  io::writePly(dir("plain.ply"), plain);
  const TriangleMesh p = io::readPly(dir("plain.ply"));
  EXPECT_TRUE(p.normals.empty());
  EXPECT_TRUE(p.colors.empty());
  EXPECT_EQ(p.faces, plain.faces);
  // The writer refuses a broken mesh.
  TriangleMesh broken = plain;
  broken.faces.emplace_back(0, 1, 42);
  EXPECT_THROW(io::writePly(dir("broken.ply"), broken), InvalidInput);
  EXPECT_FALSE(fs::exists(dir("broken.ply")));
}

TEST(Ply, MissingFileIsAnIoError) {
  TempDir dir;
  const std::string msg = messageOf<IoError>([&] { io::readPly(dir("nope.ply")); });
  EXPECT_PRED2(contains, msg, "nope.ply");
}

TEST(Ply, TruncatedBinaryNamesTheElementAndProperty) {
  TempDir dir;
  const TriangleMesh box = makeBox({0, 0, 0}, {1, 1, 1});
  io::writePly(dir("box.ply"), box);
  const std::string full = readBytes(dir("box.ply"));

  writeBytes(dir("cut_faces.ply"), full.substr(0, full.size() - 5));
  auto e = formatErrorOf([&] { io::readPly(dir("cut_faces.ply")); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field(), "face.vertex_indices");
  EXPECT_EQ(e->path(), dir("cut_faces.ply"));
  EXPECT_PRED2(contains, e->what(), "face 11 of 12");

  // Cut inside the 4th vertex (12 bytes each), at its y coordinate.
  const size_t body = full.find("end_header\n") + 11;
  writeBytes(dir("cut_vertices.ply"), full.substr(0, body + 3 * 12 + 6));
  e = formatErrorOf([&] { io::readPly(dir("cut_vertices.ply")); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field(), "vertex.y");
  EXPECT_PRED2(contains, e->what(), "vertex 3 of 8");
}

TEST(Ply, CorruptAsciiNamesTheProperty) {
  TempDir dir;
  std::string text = asciiCube();
  // Second vertex: "1.000000 0.000000 0.000000 ..." -> make its y a word.
  const size_t second = text.find("\n1.000000 ") + 1;
  text.replace(text.find(' ', second) + 1, 8, "oops_not");
  writeBytes(dir("bad_value.ply"), text);
  auto e = formatErrorOf([&] { io::readPly(dir("bad_value.ply")); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field(), "vertex.y");
  EXPECT_PRED2(contains, e->what(), "oops_not");

  // A list property of an unknown element is still parsed, and its errors named.
  text = asciiCube();
  text.replace(text.find("3 0.1 0.2 0.3 7"), 15, "3 0.1 x 0.3 7");
  writeBytes(dir("bad_list.ply"), text);
  e = formatErrorOf([&] { io::readPly(dir("bad_list.ply")); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field(), "material.params");

  // Missing last lines: truncated inside the faces.
  text = asciiCube();
  text = text.substr(0, text.rfind("8 0 0 1"));
  writeBytes(dir("short.ply"), text);
  e = formatErrorOf([&] { io::readPly(dir("short.ply")); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field(), "face.texcoord");
  EXPECT_PRED2(contains, e->what(), "face 5 of 6");
}

TEST(Ply, HeaderAndIndexErrors) {
  TempDir dir;
  auto fieldOf = [&](const std::string& name, const std::string& content) {
    writeBytes(dir(name), content);
    auto e = formatErrorOf([&] { io::readPly(dir(name)); });
    return e ? e->field() : std::string("(none)");
  };
  EXPECT_EQ(fieldOf("not_ply.ply", "hello\nworld\n"), "header");
  EXPECT_EQ(fieldOf("no_end.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"), "header");
  EXPECT_EQ(fieldOf("bad_format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n"), "header");
  EXPECT_EQ(fieldOf("bad_type.ply",
                    "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n0\n"),
            "vertex.x");
  EXPECT_EQ(fieldOf("no_z.ply",
                    "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                    "end_header\n0 0\n"),
            "vertex.z");
  EXPECT_EQ(fieldOf("bad_index.ply",
                    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                    "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
            "face.vertex_indices");
  EXPECT_EQ(fieldOf("neg_index.ply",
                    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                    "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"),
            "face.vertex_indices");
  EXPECT_EQ(fieldOf("nan.ply",
                    "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                    "property float z\nend_header\n0 nan 0\n"),
            "vertex.x");
}

namespace {
/// An ASCII PLY of a flat n x n grid of quads over [0, 1]^2 (z = 0) whose vertices carry
/// texture coordinates u = x, v = y, naming `texture` in its header (none: no comment).
std::string texturedGridPly(int n, const std::string& texture, bool with_colours = false) {
  std::ostringstream o;
  o << "ply\nformat ascii 1.0\n";
  if (!texture.empty()) o << "comment TextureFile " << texture << "\n";
  o << "element vertex " << (n + 1) * (n + 1)
    << "\nproperty float x\nproperty float y\nproperty float z\nproperty float texture_u\nproperty float texture_v\n";
  if (with_colours) o << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  o << "element face " << n * n << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      o << double(i) / n << " " << double(j) / n << " 0 " << double(i) / n << " " << double(j) / n;
      o << (with_colours ? " 10 20 30\n" : "\n");
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      o << "4 " << j * (n + 1) + i << " " << j * (n + 1) + i + 1 << " " << (j + 1) * (n + 1) + i + 1 << " "
        << (j + 1) * (n + 1) + i << "\n";
  return o.str();
}
}  // namespace

TEST(Ply, TextureNamedInTheHeaderColoursTheVertices) {
  TempDir dir;
  fs::create_directories(dir("sub"));
  // As an image (row 0 at the top): red above, blue below. texture_v = 1 is the top row.
  cv::Mat tex(32, 32, CV_8UC3, cv::Scalar(255, 0, 0));
  tex(cv::Rect(0, 0, 32, 16)).setTo(cv::Scalar(0, 0, 255));
  io::writeImage(dir("sub/obj_000001.png"), tex);
  writeBytes(dir("sub/obj.ply"), texturedGridPly(8, "obj_000001.png"));
  const TriangleMesh m = io::readPly(dir("sub/obj.ply"));
  ASSERT_EQ(m.colors.size(), m.vertices.size());
  int checked = 0;
  for (size_t k = 0; k < m.vertices.size(); ++k) {
    const float y = m.vertices[k].y();
    if (std::abs(y - 0.5f) < 0.2f) continue;
    const Eigen::Vector3f want = y > 0.5f ? Eigen::Vector3f(1, 0, 0) : Eigen::Vector3f(0, 0, 1);
    EXPECT_LT((m.colors[k] - want).cwiseAbs().maxCoeff(), 0.1f) << "vertex " << m.vertices[k].transpose();
    ++checked;
  }
  EXPECT_EQ(checked, 54);  // 6 rows of 9 vertices
  // Not asked for, a missing texture, or vertex colours of the file's own: no texture colours.
  EXPECT_TRUE(io::readPly(dir("sub/obj.ply"), false).colors.empty());
  writeBytes(dir("sub/missing.ply"), texturedGridPly(2, "nothere.png"));
  EXPECT_TRUE(io::readPly(dir("sub/missing.ply")).colors.empty());
  writeBytes(dir("sub/coloured.ply"), texturedGridPly(2, "obj_000001.png", true));
  const TriangleMesh coloured = io::readPly(dir("sub/coloured.ply"));
  ASSERT_EQ(coloured.colors.size(), 9u);
  EXPECT_NEAR(coloured.colors[0].y(), 20.f / 255.f, 1e-6f);
  // Texture coordinates without a texture named: no colours.
  writeBytes(dir("sub/plain.ply"), texturedGridPly(2, ""));
  EXPECT_TRUE(io::readPly(dir("sub/plain.ply")).colors.empty());
}

TEST(Ply, TextureVertexColoursChecksItsInputsAndKeepsTheFallback) {
  const std::vector<Eigen::Vector3f> vertices{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}};
  const std::vector<Eigen::Vector3i> faces{{0, 1, 2}};
  const cv::Mat green(4, 4, CV_8UC3, cv::Scalar(0, 255, 0));
  const Eigen::Vector3f grey(0.6f, 0.6f, 0.6f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Vertex 3 is in no triangle; a triangle whose coordinates are all NaN gives no samples.
  std::vector<Eigen::Vector2f> uvs{{0.1f, 0.1f}, {0.9f, 0.1f}, {0.1f, 0.9f}, {0.5f, 0.5f}};
  std::vector<Eigen::Vector3f> c = io::textureVertexColours(vertices, faces, uvs, green, grey);
  ASSERT_EQ(c.size(), 4u);
  for (int k = 0; k < 3; ++k) EXPECT_LT((c[k] - Eigen::Vector3f(0, 1, 0)).norm(), 1e-6f) << k;
  EXPECT_EQ(c[3], grey);
  uvs.assign(4, Eigen::Vector2f(nan, nan));
  c = io::textureVertexColours(vertices, faces, uvs, green, grey);
  for (const Eigen::Vector3f& x : c) EXPECT_EQ(x, grey);
  EXPECT_THROW(io::textureVertexColours(vertices, faces, {{0, 0}}, green, grey), InvalidInput);
  EXPECT_THROW(io::textureVertexColours(vertices, faces, uvs, cv::Mat(4, 4, CV_8UC1), grey), InvalidInput);
  EXPECT_THROW(io::textureVertexColours(vertices, {{0, 1, 4}}, uvs, green, grey), InvalidInput);
}
