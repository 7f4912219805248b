// Inputs the fuzz harnesses (tests/fuzz, scripts/fuzz) found bugs with, kept as they were found
// under tests/data/fuzz_regressions/ or shortened inline: each must now be refused with a
// FormatError naming the file and the field (or read), never crash under ASan / UBSan.
#include <gtest/gtest.h>

#include "io_test_util.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/image.h"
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
  EXPECT_EQ(e->field(), "header");  // its "element v\t\0\0..." line is refused first now (below)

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

// fuzz_image: a 57-byte PNG whose header claims 30000 x 30000 RGB made OpenCV allocate 2.7 GB
// (its own limit is 2^30 pixels); PNG and JPEG headers are now checked before decoding.
TEST(FuzzRegression, ImageHeaderClaimingHugeSize) {
  TempDir dir;
  const std::string png = dir("huge.png");
  // Signature, IHDR (30000 x 30000, 8-bit RGB; CRC not checked: refused before decoding), IEND.
  const unsigned char png_bytes[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R',
                                     0, 0, 0x75, 0x30, 0, 0, 0x75, 0x30, 8, 2, 0, 0, 0, 0, 0, 0, 0,
                                     0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
  writeBytes(png, std::string(reinterpret_cast<const char*>(png_bytes), sizeof(png_bytes)));
  // JPEG: SOI, SOF0 (8-bit, 30000 x 30000, 3 components), EOI.
  const std::string jpg = dir("huge.jpg");
  const unsigned char jpg_bytes[] = {0xff, 0xd8, 0xff, 0xc0, 0, 17, 8, 0x75, 0x30, 0x75, 0x30, 3,
                                     1, 0x11, 0, 2, 0x11, 0, 3, 0x11, 0, 0xff, 0xd9};
  writeBytes(jpg, std::string(reinterpret_cast<const char*>(jpg_bytes), sizeof(jpg_bytes)));
  for (const std::string& path : {png, jpg}) {
    for (int reader = 0; reader < 3; ++reader) {
      const auto e = formatErrorOf([&] {
        if (reader == 0) io::readColor(path);
        if (reader == 1) io::readDepth(path, 1.0);
        if (reader == 2) io::readMask(path);
      });
      ASSERT_TRUE(e) << path;
      EXPECT_EQ(e->path(), path);
      EXPECT_EQ(e->field(), "image");
      EXPECT_PRED2(contains, std::string(e->what()), "30000x30000");
    }
  }
}

// fuzz_image: a file with "DICM" at byte 128 went to OpenCV's DICOM decoder, where Debian's
// GDCM asserts (abort). Only PNG, JPEG, BMP, PNM and TIFF reach a decoder now.
TEST(FuzzRegression, ImageOfAnotherFormatIsRefusedBeforeDecoding) {
  const std::string path = regressionFile("image_dicom_signature.png");
  for (int reader = 0; reader < 3; ++reader) {
    const auto e = formatErrorOf([&] {
      if (reader == 0) io::readColor(path);
      if (reader == 1) io::readDepth(path, 1.0);
      if (reader == 2) io::readMask(path);
    });
    ASSERT_TRUE(e);
    EXPECT_EQ(e->path(), path);
    EXPECT_EQ(e->field(), "image");
  }
}

// fuzz_ply: an ASCII face index of 3.3e116 was cast to long long for the error message (UBSan:
// outside the range of representable values).
TEST(FuzzRegression, PlyHugeFaceIndexInTheMessage) {
  TempDir dir;
  const std::string path = dir("huge_index.ply");
  writeBytes(path,
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
             "3 0 1 3.33333e116\n");
  const auto e = formatErrorOf([&] { io::readPly(path); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field(), "face.vertex_indices");
  EXPECT_PRED2(contains, std::string(e->what()), "index 3.33333e+116 in face 0 is out of range");
}
