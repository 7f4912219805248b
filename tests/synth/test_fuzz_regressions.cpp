// Inputs the fuzz harness fuzz_user_mesh (tests/fuzz, scripts/fuzz) found bugs with.
#include <gtest/gtest.h>

#include <string>

#include "pcl_gaml/error.h"
#include "pcl_gaml/synth/user_meshes.h"

using namespace pcl_gaml;

// A corrupt binary PLY for which Assimp 5.2's loader marks a mesh of triangles as polygons:
// aiProcess_Triangulate then aborted on an assert. It now loads or is refused, never aborts.
TEST(FuzzRegression, UserMeshWithWrongPrimitiveTypes) {
  const std::string path = std::string(GAML_TEST_DATA_DIR) + "/fuzz_regressions/user_mesh_wrong_primitive_types.ply";
  try {
    synth::loadUserMesh(path, 0.001f);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

// fuzz_user_mesh (session 8): Assimp 5.2's OFF importer SEGVed inside Importer::ReadFile on
// this file (its second face reads "3 0t vertex 4", then PLY header lines and binary bytes).
// .off files are now read by io::readOff, which refuses it naming the face.
TEST(FuzzRegression, UserMeshOffThatCrashedAssimp) {
  const std::string path = std::string(GAML_TEST_DATA_DIR) + "/fuzz_regressions/user_mesh_off_assimp_segv.off";
  try {
    synth::loadUserMesh(path, 0.001f);
    FAIL() << "the corrupt OFF file was accepted";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_EQ(e.field().rfind("faces", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("face 1 of 4"), std::string::npos) << e.what();
  }
}
