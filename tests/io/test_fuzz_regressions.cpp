// Inputs the fuzz harnesses (tests/fuzz, scripts/fuzz) found bugs with, kept as they were found
// under tests/data/fuzz_regressions/ or shortened inline: each must now be refused with a
// FormatError naming the file and the field (or read), never crash under ASan / UBSan.
#include <gtest/gtest.h>

#include "io_test_util.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/ply.h"

using namespace pcl_gaml;
using namespace gaml_test;

namespace {

std::string regressionFile(const std::string& name) {
  return std::string(GAML_TEST_DATA_DIR) + "/fuzz_regressions/" + name;
}

}  // namespace

// fuzz_ply: 'end_header' as the last line, without '\n', put the body one byte past the end
// of the file, and the binary reader then read beyond the buffer (ASan heap-buffer-overflow).
TEST(FuzzRegression, PlyEndHeaderWithoutNewline) {
  const std::string path = regressionFile("ply_end_header_without_newline.ply");
  const auto e = formatErrorOf([&] { io::readPly(path); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->path(), path);
  EXPECT_EQ(e->field(), "face.vertex_indices");

  TempDir dir;
  const std::string minimal = dir("minimal.ply");
  writeBytes(minimal,
             "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty uchar x\nproperty uchar y\n"
             "property uchar z\nend_header");
  const auto m = formatErrorOf([&] { io::readPly(minimal); });
  ASSERT_TRUE(m);
  EXPECT_EQ(m->field(), "vertex.x");
  EXPECT_NE(std::string(m->what()).find("file ends inside vertex 0 of 1"), std::string::npos) << m->what();
}

// fuzz_ply: an element count with a NUL byte in it ("element vertex \0\0junk") was read as 0.
TEST(FuzzRegression, PlyElementCountWithNulByte) {
  TempDir dir;
  const std::string path = dir("nul.ply");
  const char text[] = "ply\nformat ascii 1.0\nelement vertex \0\0junk\nproperty float x\nend_header\n";
  writeBytes(path, std::string(text, sizeof(text) - 1));
  const auto e = formatErrorOf([&] { io::readPly(path); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field(), "header");
}
