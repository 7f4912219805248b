// User meshes through Assimp: OBJ + MTL (materials, texture), PLY with vertex colours, binary
// STL, OFF, COLLADA with node transforms; bad files; the unit sanity check; folder trees.
#include <gtest/gtest.h>
#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pcl_gaml/error.h"
#include "pcl_gaml/synth/dataset_generator.h"
#include "pcl_gaml/synth/user_meshes.h"

namespace fs = std::filesystem;

namespace pcl_gaml::synth {
namespace {

class UserMeshTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gaml_user_mesh_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = (dir_ / name).string();
    fs::create_directories(fs::path(p).parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  fs::path dir_;
};

/// An axis-aligned cube of side `s` as 8 vertices and 6 quads (outward winding); the top
/// face (z = s) uses material `top`, the others `side`.
std::string cubeObj(double s, const std::string& mtllib = "", const std::string& side = "", const std::string& top = "") {
  std::ostringstream o;
  if (!mtllib.empty()) o << "mtllib " << mtllib << "\n";
  o << "v 0 0 0\nv " << s << " 0 0\nv " << s << " " << s << " 0\nv 0 " << s << " 0\n";
  o << "v 0 0 " << s << "\nv " << s << " 0 " << s << "\nv " << s << " " << s << " " << s << "\nv 0 " << s << " " << s << "\n";
  if (!side.empty()) o << "usemtl " << side << "\n";
  o << "f 1 4 3 2\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  if (!top.empty()) o << "usemtl " << top << "\n";
  o << "f 5 6 7 8\n";
  return o.str();
}

int countColor(const TriangleMesh& m, const Eigen::Vector3f& c) {
  return static_cast<int>(std::count_if(m.colors.begin(), m.colors.end(),
                                        [&](const Eigen::Vector3f& x) { return (x - c).norm() < 1e-6f; }));
}

/// The sorted extents of the bounding box.
std::vector<double> extents(const TriangleMesh& m) {
  const Eigen::Vector3f e = m.boundingBox().sizes();
  std::vector<double> v{e.x(), e.y(), e.z()};
  std::sort(v.begin(), v.end());
  return v;
}

TEST_F(UserMeshTest, ObjWithMtlGivesPerMaterialColours) {
  write("cube.mtl", "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n");
  const std::string obj = write("cube.obj", cubeObj(0.1, "cube.mtl", "red", "blue"));
  const TriangleMesh m = loadUserMesh(obj);
  // Two meshes after splitting by material: the 5 red faces use all 8 corners, the blue top 4.
  EXPECT_EQ(m.vertices.size(), 12u);
  EXPECT_EQ(m.faces.size(), 12u);
  ASSERT_EQ(m.colors.size(), 12u);
  EXPECT_EQ(countColor(m, {1.f, 0.f, 0.f}), 8);
  EXPECT_EQ(countColor(m, {0.f, 0.f, 1.f}), 4);
  EXPECT_NEAR(m.surfaceArea(), 0.06, 1e-7);
  EXPECT_NEAR(m.diameter(), 0.1 * std::sqrt(3.0), 1e-6);
  EXPECT_EQ(m.normals.size(), m.vertices.size());
}

TEST_F(UserMeshTest, ObjTextureGivesItsMeanColour) {
  // 2x2 texture: red, red, green, blue -> mean RGB (0.5, 0.25, 0.25).
  cv::Mat tex(2, 2, CV_8UC3);
  tex.at<cv::Vec3b>(0, 0) = {0, 0, 255};
  tex.at<cv::Vec3b>(0, 1) = {0, 0, 255};
  tex.at<cv::Vec3b>(1, 0) = {0, 255, 0};
  tex.at<cv::Vec3b>(1, 1) = {255, 0, 0};
  ASSERT_TRUE(cv::imwrite((dir_ / "wood.png").string(), tex));
  write("t.mtl", "newmtl wood\nKd 0 0 0\nmap_Kd wood.png\nnewmtl plain\nKd 0 1 0\nnewmtl missing\nKd 1 1 0\nmap_Kd nothere.png\n");
  const std::string obj = write("t.obj", cubeObj(0.1, "t.mtl", "wood", "missing"));
  const TriangleMesh m = loadUserMesh(obj);
  ASSERT_EQ(m.colors.size(), 12u);
  EXPECT_EQ(countColor(m, {0.5f, 0.25f, 0.25f}), 8);
  // An unreadable texture falls back to the material's diffuse colour.
  EXPECT_EQ(countColor(m, {1.f, 1.f, 0.f}), 4);
}

/// A flat n x n grid of quads over [0, s]^2 (z = 0) with texture coordinates u = x / s, v = y / s.
std::string texturedGridObj(int n, double s, const std::string& mtllib, const std::string& material) {
  std::ostringstream o;
  o << "mtllib " << mtllib << "\nusemtl " << material << "\n";
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) o << "v " << s * i / n << " " << s * j / n << " 0\nvt " << double(i) / n << " " << double(j) / n << "\n";
  auto at = [&](int i, int j) { return std::to_string(j * (n + 1) + i + 1); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::string a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      o << "f " << a << "/" << a << " " << b << "/" << b << " " << c << "/" << c << " " << d << "/" << d << "\n";
    }
  return o.str();
}

TEST_F(UserMeshTest, ObjTextureIsMappedByItsCoordinates) {
  // 64 x 64 texture in quadrants, as an image (row 0 at the top): red top left, green top
  // right, blue bottom left, yellow bottom right. Texture coordinates put v = 1 at the top.
  cv::Mat tex(64, 64, CV_8UC3);
  tex(cv::Rect(0, 0, 32, 32)).setTo(cv::Scalar(0, 0, 255));
  tex(cv::Rect(32, 0, 32, 32)).setTo(cv::Scalar(0, 255, 0));
  tex(cv::Rect(0, 32, 32, 32)).setTo(cv::Scalar(255, 0, 0));
  tex(cv::Rect(32, 32, 32, 32)).setTo(cv::Scalar(0, 255, 255));
  ASSERT_TRUE(cv::imwrite((dir_ / "quad.png").string(), tex));
  write("g.mtl", "newmtl quad\nKd 0.5 0.5 0.5\nmap_Kd quad.png\n");
  const std::string obj = write("g.obj", texturedGridObj(8, 0.1, "g.mtl", "quad"));
  const TriangleMesh mapped = loadUserMesh(obj);
  ASSERT_EQ(mapped.colors.size(), mapped.vertices.size());
  // Each vertex away from the quadrants' borders has its quadrant's colour; the mean of the
  // texture (0.5, 0.5, 0.25) is nowhere.
  int checked = 0;
  for (size_t k = 0; k < mapped.vertices.size(); ++k) {
    const Eigen::Vector3f& p = mapped.vertices[k];
    const float x = p.x() / 0.1f, y = p.y() / 0.1f;
    if (std::abs(x - 0.5f) < 0.2f || std::abs(y - 0.5f) < 0.2f) continue;
    const Eigen::Vector3f want = y > 0.5f ? (x < 0.5f ? Eigen::Vector3f(1, 0, 0) : Eigen::Vector3f(0, 1, 0))
                                          : (x < 0.5f ? Eigen::Vector3f(0, 0, 1) : Eigen::Vector3f(1, 1, 0));
    EXPECT_LT((mapped.colors[k] - want).cwiseAbs().maxCoeff(), 0.1f) << "vertex at " << x << ", " << y << ": " << mapped.colors[k].transpose();
    ++checked;
  }
  EXPECT_EQ(checked, 36);  // 3 x 3 vertices in each quadrant
  // MeshTextures::kMean: the texture's mean colour on every vertex, as before.
  const TriangleMesh mean = loadUserMesh(obj, 1.f, MeshTextures::kMean);
  ASSERT_EQ(mean.colors.size(), mean.vertices.size());
  EXPECT_EQ(countColor(mean, {0.5f, 0.5f, 0.25f}), static_cast<int>(mean.vertices.size()));
  EXPECT_EQ(meshTexturesFromName("mean"), MeshTextures::kMean);
  EXPECT_THROW(meshTexturesFromName("uv"), InvalidInput);
}

TEST_F(UserMeshTest, PlyVertexColours) {
  const std::string ply = write("tet.ply",
                                "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                                "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
                                "0 0 0 255 0 0\n0.2 0 0 0 255 0\n0 0.2 0 0 0 255\n0 0 0.2 255 255 255\n"
                                "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  const TriangleMesh m = loadUserMesh(ply);
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.faces.size(), 4u);
  ASSERT_EQ(m.colors.size(), 4u);
  for (const Eigen::Vector3f& c : {Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 1, 0), Eigen::Vector3f(0, 0, 1),
                                  Eigen::Vector3f(1, 1, 1)})
    EXPECT_EQ(countColor(m, c), 1);
  // Three right triangles of legs 0.2 and an equilateral one of side 0.2 * sqrt(2).
  EXPECT_NEAR(m.surfaceArea(), 3 * 0.02 + std::sqrt(3.0) / 4 * 0.08, 1e-7);
  EXPECT_NEAR(m.diameter(), 0.2 * std::sqrt(2.0), 1e-6);
}

TEST_F(UserMeshTest, BinaryStlInMillimetresHasNoColours) {
  // A 200 x 100 mm rectangle as two triangles.
  const float tris[2][9] = {{0, 0, 0, 200, 0, 0, 200, 100, 0}, {0, 0, 0, 200, 100, 0, 0, 100, 0}};
  std::string bytes(80, '\0');
  const std::uint32_t n = 2;
  bytes.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : tris) {
    const float normal[3] = {0, 0, 1};
    bytes.append(reinterpret_cast<const char*>(normal), 12);
    bytes.append(reinterpret_cast<const char*>(t), 36);
    bytes.append(2, '\0');
  }
  const std::string stl = write("plate.stl", bytes);
  const TriangleMesh m = loadUserMesh(stl, 0.001f);
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.faces.size(), 2u);
  EXPECT_TRUE(m.colors.empty());  // Assimp's default material is not a colour
  EXPECT_NEAR(m.surfaceArea(), 0.02, 1e-7);
  EXPECT_NEAR(m.diameter(), std::sqrt(0.05), 1e-6);
}

TEST_F(UserMeshTest, OffPolygonsAreTriangulated) {
  // A square pyramid: base 0.1 x 0.1 (one quad), apex 0.1 above the base centre.
  const std::string off = write("pyr.off",
                                "OFF\n5 5 0\n0 0 0\n0.1 0 0\n0.1 0.1 0\n0 0.1 0\n0.05 0.05 0.1\n"
                                "4 0 3 2 1\n3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n");
  const TriangleMesh m = loadUserMesh(off);
  EXPECT_EQ(m.vertices.size(), 5u);
  EXPECT_EQ(m.faces.size(), 6u);
  EXPECT_TRUE(m.colors.empty());
  // Each side: base 0.1, slant height sqrt(0.05^2 + 0.1^2).
  EXPECT_NEAR(m.surfaceArea(), 0.01 + 4 * 0.5 * 0.1 * std::sqrt(0.0125), 1e-7);
}

TEST_F(UserMeshTest, ColladaNodeTransformsAreApplied) {
  // One triangle instanced twice: as it is, and scaled by 2 and lifted by 1 m.
  const std::string dae = write("two.dae", R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit meter="1" name="meter"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tri" name="tri"><mesh>
      <source id="tri-pos"><float_array id="tri-pos-array" count="9">0 0 0 0.1 0 0 0 0.1 0</float_array>
        <technique_common><accessor source="#tri-pos-array" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="tri-vtx"><input semantic="POSITION" source="#tri-pos"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="Scene" name="Scene">
    <node id="a" name="a"><matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</matrix><instance_geometry url="#tri"/></node>
    <node id="b" name="b"><matrix>2 0 0 0 0 2 0 0 0 0 2 1 0 0 0 1</matrix><instance_geometry url="#tri"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#Scene"/></scene>
</COLLADA>
)");
  const TriangleMesh m = loadUserMesh(dae);
  EXPECT_EQ(m.vertices.size(), 6u);
  EXPECT_EQ(m.faces.size(), 2u);
  EXPECT_NEAR(m.surfaceArea(), 0.005 + 0.02, 1e-7);
  const auto e = extents(m);  // the up axis may be rotated; the extents are not
  EXPECT_NEAR(e[0], 0.2, 1e-6);
  EXPECT_NEAR(e[1], 0.2, 1e-6);
  EXPECT_NEAR(e[2], 1.0, 1e-6);
  EXPECT_NEAR(m.diameter(), std::sqrt(1.05), 1e-6);
}

TEST_F(UserMeshTest, LinesAmongFacesAreDropped) {
  // A cube with a line to a far vertex in the same group: the line and its vertex go.
  const std::string obj = write("wire.obj", cubeObj(0.1) + "v 3 3 3\nl 1 9\nl 2 7\n");
  const TriangleMesh m = loadUserMesh(obj);
  EXPECT_EQ(m.faces.size(), 12u);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_NEAR(m.diameter(), 0.1 * std::sqrt(3.0), 1e-6);
}

std::string base64(const std::string& bytes) {
  static const char* const kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
    for (int k = 0; k < 4; ++k)
      out.push_back(i + k - 1 < bytes.size() || k < 2 ? kAlphabet[(v >> (18 - 6 * k)) & 63] : '=');
  }
  return out;
}

TEST_F(UserMeshTest, GltfBaseColourAndNodeScale) {
  // One triangle (legs 0.1 m), an unnamed material of base colour (0.2, 0.4, 0.8), the node
  // scaled by 3.
  std::string buf;
  const float pos[9] = {0, 0, 0, 0.1f, 0, 0, 0, 0.1f, 0};
  const std::uint16_t idx[4] = {0, 1, 2, 0};  // 3 indices + padding
  buf.append(reinterpret_cast<const char*>(pos), sizeof pos);
  buf.append(reinterpret_cast<const char*>(idx), sizeof idx);
  const std::string gltf = write("tri.gltf", R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
 "nodes": [{"mesh": 0, "scale": [3, 3, 3]}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
 "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.4, 0.8, 1.0]}}],
 "buffers": [{"byteLength": 44, "uri": "data:application/octet-stream;base64,)" + base64(buf) + R"("}],
 "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [0.1, 0.1, 0]},
               {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]})");
  const TriangleMesh m = loadUserMesh(gltf);
  EXPECT_EQ(m.vertices.size(), 3u);
  EXPECT_EQ(m.faces.size(), 1u);
  EXPECT_NEAR(m.surfaceArea(), 0.5 * 0.3 * 0.3, 1e-7);
  ASSERT_EQ(m.colors.size(), 3u);
  EXPECT_EQ(countColor(m, {0.2f, 0.4f, 0.8f}), 3);
}

TEST_F(UserMeshTest, BadFilesGiveIoErrorNamingTheFile) {
  std::string junk;
  for (int i = 0; i < 4096; ++i) junk.push_back(static_cast<char>((i * 2654435761u) >> 13));
  for (const char* name : {"junk.stl", "junk.dae"}) {
    const std::string p = write(name, junk);
    try {
      loadUserMesh(p);
      ADD_FAILURE() << name << " loaded";
    } catch (const IoError& e) {
      EXPECT_EQ(e.path(), p);
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos);
    }
  }
  // PLY goes through io::readPly (Assimp's PLY loader crashed on fuzzed files): its errors
  // name the file and the field.
  const std::string junk_ply = write("junk.ply", junk);
  try {
    loadUserMesh(junk_ply);
    ADD_FAILURE() << "junk.ply loaded";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.path(), junk_ply);
    EXPECT_EQ(e.field(), "header");
  }
  const std::string empty = write("empty.obj", "");
  try {
    loadUserMesh(empty);
    ADD_FAILURE() << "empty file loaded";
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), empty);
  }
  // Only points and lines: no triangles.
  const std::string lines = write("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\np 1\n");
  try {
    loadUserMesh(lines);
    ADD_FAILURE() << "lines loaded";
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), lines);
    EXPECT_NE(std::string(e.what()).find("no triangles"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadUserMesh((dir_ / "missing.obj").string()), IoError);
}

TEST_F(UserMeshTest, NonFiniteVerticesAreRefused) {
  const std::string ply = write("nan.ply",
                                "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                "0 0 0\n0.1 0 0\nnan 0.1 0\n3 0 1 2\n");
  EXPECT_THROW(loadUserMesh(ply), Error);
  // The same in binary, where a NaN is unambiguous.
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float v[9] = {0, 0, 0, 0.1f, 0, 0, std::nanf(""), 0.1f, 0};
  bytes.append(reinterpret_cast<const char*>(v), sizeof v);
  const unsigned char count = 3;
  const int idx[3] = {0, 1, 2};
  bytes.append(reinterpret_cast<const char*>(&count), 1);
  bytes.append(reinterpret_cast<const char*>(idx), sizeof idx);
  const std::string bin = write("nan_bin.ply", bytes);
  try {
    loadUserMesh(bin);
    ADD_FAILURE() << "NaN vertex loaded";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.path(), bin);
    EXPECT_EQ(e.field(), "vertex.x");
  }
}

TEST_F(UserMeshTest, UnitSanityCheck) {
  // A 30 m "mug" (really 30 mm, given in metres) is refused with a hint at --mesh-unit mm.
  const std::string mug = write("mug.obj", cubeObj(30.0));
  try {
    loadUserMesh(mug, 1.f);
    ADD_FAILURE() << "30 m mug loaded";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(mug), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("--mesh-unit mm"), std::string::npos) << e.what();
  }
  EXPECT_NEAR(loadUserMesh(mug, 0.001f).diameter(), 0.03 * std::sqrt(3.0), 1e-6);
  // A 2 mm part read as millimetres of a metre file: hint at --mesh-unit m.
  const std::string tiny = write("tiny.obj", cubeObj(2.0));
  try {
    loadUserMesh(tiny, 0.001f);
    ADD_FAILURE() << "2 mm cube loaded";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("--mesh-unit m"), std::string::npos) << e.what();
  }
}

TEST_F(UserMeshTest, FolderKeepsEveryAssimpFormatAndSkipsOthers) {
  write("parts/a.obj", cubeObj(0.1));
  write("parts/b.off", "OFF\n3 1 0\n0 0 0\n0.1 0 0\n0 0.1 0\n3 0 1 2\n");
  write("parts/notes.txt", "not a mesh");
  write("parts/a.mtl", "newmtl x\nKd 1 0 0\n");
  const auto objs = loadUserCategory((dir_ / "parts").string(), 1.f, 5, 3);
  ASSERT_EQ(objs.size(), 2u);
  EXPECT_EQ(objs[0].model.name, "a");
  EXPECT_EQ(objs[1].model.name, "b");
  EXPECT_EQ(objs[1].model.id, 6);
  EXPECT_EQ(objs[1].model.category, "parts");
  EXPECT_TRUE(isMeshFile("X.GLB"));
  EXPECT_FALSE(isMeshFile("a.mtl"));
  EXPECT_FALSE(isMeshFile("model.xml"));
}

TEST_F(UserMeshTest, SubFoldersAreCategories) {
  // tree/chair/{b.obj, nested/a.off}, tree/lamp/z.ply, tree/empty/, tree/stray.obj (ignored).
  const std::string tri = "OFF\n3 1 0\n0 0 0\n0.1 0 0\n0 0.1 0\n3 0 1 2\n";
  write("tree/chair/b.obj", cubeObj(0.1));
  write("tree/chair/nested/a.off", tri);
  write("tree/lamp/z.off", tri);
  write("tree/stray.obj", cubeObj(0.2));
  fs::create_directories(dir_ / "tree/empty");
  const std::string tree = (dir_ / "tree").string();
  const auto cats = listUserMeshes(tree);
  ASSERT_EQ(cats.size(), 2u);
  EXPECT_EQ(cats[0].category, "chair");
  ASSERT_EQ(cats[0].files.size(), 2u);
  EXPECT_EQ(cats[0].files[0], (dir_ / "tree/chair/b.obj").string());  // sorted by path
  EXPECT_EQ(cats[0].files[1], (dir_ / "tree/chair/nested/a.off").string());
  EXPECT_EQ(cats[1].category, "lamp");
  const auto objs = loadUserCategories(tree, 1.f, 10, 4);
  ASSERT_EQ(objs.size(), 3u);
  EXPECT_EQ(objs[0].model.id, 10);
  EXPECT_EQ(objs[0].model.category, "chair");
  EXPECT_EQ(objs[0].model.name, "b");
  EXPECT_EQ(objs[1].model.name, "a");
  EXPECT_EQ(objs[2].model.id, 12);
  EXPECT_EQ(objs[2].model.category, "lamp");
  EXPECT_NEAR(objs[0].model.diameter, 0.1 * std::sqrt(3.0), 1e-6);
  // Deterministic: the same objects and materials again.
  const auto again = loadUserCategories(tree, 1.f, 10, 4);
  for (size_t i = 0; i < objs.size(); ++i) {
    EXPECT_EQ(again[i].model.name, objs[i].model.name);
    EXPECT_EQ(again[i].render_mesh->materials[0].color_a, objs[i].render_mesh->materials[0].color_a);
  }
  // A symbolic link to a folder is followed.
  fs::create_directories(dir_ / "linked");
  fs::create_directory_symlink(dir_ / "tree/lamp", dir_ / "linked/lamps");
  const auto linked = listUserMeshes((dir_ / "linked").string());
  ASSERT_EQ(linked.size(), 1u);
  EXPECT_EQ(linked[0].category, "lamps");
  EXPECT_EQ(linked[0].files.size(), 1u);
  // Sub-folders without meshes: an error naming the folder.
  fs::create_directories(dir_ / "hollow/a/b");
  try {
    listUserMeshes((dir_ / "hollow").string());
    ADD_FAILURE() << "empty tree listed";
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), (dir_ / "hollow").string());
  }
}

TEST_F(UserMeshTest, FlatFolderIsOneCategoryAsBefore) {
  write("flat/b.off", "OFF\n3 1 0\n0 0 0\n0.1 0 0\n0 0.1 0\n3 0 1 2\n");
  write("flat/a.obj", cubeObj(0.1));
  const std::string flat = (dir_ / "flat").string();
  const auto cats = listUserMeshes(flat);
  ASSERT_EQ(cats.size(), 1u);
  EXPECT_EQ(cats[0].category, "flat");
  const auto a = loadUserCategories(flat, 1.f, 1, 9);
  const auto b = loadUserCategory(flat, 1.f, 1, 9);
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].model.name, b[i].model.name);
    EXPECT_EQ(a[i].model.category, "flat");
    EXPECT_EQ(a[i].render_mesh->materials[0].color_a, b[i].render_mesh->materials[0].color_a);
  }
}

TEST_F(UserMeshTest, DatasetFromAMeshTreeOnly) {
  write("tree/box/a.obj", cubeObj(0.1));
  write("tree/plate/p.off", "OFF\n4 1 0\n0 0 0\n0.2 0 0\n0.2 0.1 0\n0 0.1 0\n4 0 1 2 3\n");
  DatasetConfig c;
  c.out = (dir_ / "out").string();
  c.mesh_dir = (dir_ / "tree").string();  // no procedural categories: meshes only
  c.images_per_object = 1;
  c.threads = 1;
  const auto objs = DatasetGenerator(c).buildObjects();
  ASSERT_EQ(objs.size(), 2u);
  EXPECT_EQ(objs[0].model.id, 1);
  EXPECT_EQ(objs[0].model.category, "box");
  EXPECT_EQ(objs[1].model.id, 2);
  EXPECT_EQ(objs[1].model.category, "plate");
  const DatasetReport r = DatasetGenerator(c).run();
  EXPECT_EQ(r.objects, 2);
  EXPECT_EQ(r.images, 2);
  std::ifstream cats(dir_ / "out/categories.json");
  std::stringstream ss;
  ss << cats.rdbuf();
  EXPECT_NE(ss.str().find("plate"), std::string::npos) << ss.str();
}

// The models a dataset writes carry the meshes' own colours (before session 28 a coloured user
// mesh's model was written plain grey, and --context-from-mesh rendered it so);
// UserMeshOptions::grey_models keeps the old datasets reproducible.
TEST_F(UserMeshTest, DatasetModelsKeepTheMeshColours) {
  write("tree/box/cube.mtl", "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n");
  write("tree/box/cube.obj", cubeObj(0.1, "cube.mtl", "red", "blue"));
  DatasetConfig c;
  c.out = (dir_ / "out").string();
  c.mesh_dir = (dir_ / "tree").string();
  c.images_per_object = 1;
  c.threads = 1;
  const auto objs = DatasetGenerator(c).buildObjects();
  ASSERT_EQ(objs.size(), 1u);
  const TriangleMesh& model = objs[0].model.mesh;
  ASSERT_EQ(model.colors.size(), model.vertices.size());
  EXPECT_EQ(countColor(model, {1.f, 0.f, 0.f}), 8);
  EXPECT_EQ(countColor(model, {0.f, 0.f, 1.f}), 4);
  // Written and read back: models/obj_000001.ply has them too.
  DatasetGenerator(c).run();
  const TriangleMesh written = loadUserMesh((dir_ / "out/models/obj_000001.ply").string(), 0.001f);
  EXPECT_GT(countColor(written, {1.f, 0.f, 0.f}), 0);
  EXPECT_GT(countColor(written, {0.f, 0.f, 1.f}), 0);
  c.mesh_options.grey_models = true;
  const auto grey = DatasetGenerator(c).buildObjects();
  EXPECT_EQ(countColor(grey[0].model.mesh, {0.5f, 0.5f, 0.5f}), 12);
}

// A mesh no valid view can be made of (a 6 mm speck: fewer than 50 pixels from any allowed
// distance) is left out and named; the other objects' scenes are written as usual.
TEST_F(UserMeshTest, AnUnrenderableMeshIsLeftOutAndNamed) {
  write("tree/box/a.obj", cubeObj(0.1));
  write("tree/speck/s.off", "OFF\n3 1 0\n0 0 0\n0.006 0 0\n0 0.0001 0\n3 0 1 2\n");
  DatasetConfig c;
  c.out = (dir_ / "out").string();
  c.mesh_dir = (dir_ / "tree").string();
  c.images_per_object = 2;
  c.threads = 1;
  c.scene.max_attempts = 5;
  const DatasetReport r = DatasetGenerator(c).run();
  EXPECT_EQ(r.objects, 2);
  EXPECT_EQ(r.scenes_written, 1);
  EXPECT_EQ(r.images, 2);
  ASSERT_EQ(r.unrenderable.size(), 1u);
  EXPECT_NE(r.unrenderable[0].find("s (id 2)"), std::string::npos) << r.unrenderable[0];
  EXPECT_TRUE(fs::exists(dir_ / "out/train/000001/scene_gt.json"));
  EXPECT_FALSE(fs::exists(dir_ / "out/train/000002"));
}

}  // namespace
}  // namespace pcl_gaml::synth
