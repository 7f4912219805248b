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
