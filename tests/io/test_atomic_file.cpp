// Atomic writes and what a killed writer leaves: its temporaries are removed by the next run,
// a live writer's are not.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io_test_util.h"
#include "pcl_gaml/io/atomic_file.h"
#include "pcl_gaml/io/bop.h"

using namespace pcl_gaml;
using namespace gaml_test;

namespace {

/// The id of a process that has exited (and been reaped): a writer killed mid-write.
long deadPid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return static_cast<long>(child);
}

std::string temporary(long pid, const std::string& name) { return ".tmp." + std::to_string(pid) + ".3." + name; }

}  // namespace

TEST(AtomicFile, RecognisesItsTemporaries) {
  long pid = 0;
  EXPECT_TRUE(io::isAtomicTemporary(".tmp.123.0.model.gaml", &pid));
  EXPECT_EQ(pid, 123);
  EXPECT_TRUE(io::isAtomicTemporary(".tmp.1.22.x"));
  for (const char* not_one : {"model.gaml", ".tmp.model", ".tmp.12.model", ".tmp..1.x", ".tmp.1.2.", ".tmp.a.1.x", "tmp.1.2.x"})
    EXPECT_FALSE(io::isAtomicTemporary(not_one)) << not_one;
}

TEST(AtomicFile, RemovesTheTemporariesOfAGoneWriterOnly) {
  TempDir dir;
  const long dead = deadPid(), alive = static_cast<long>(::getpid());
  for (const std::string& f : {temporary(dead, "out.model"), temporary(dead, "out.model.ckpt"),
                               temporary(dead, "my.out.model"), temporary(alive, "out.model"), std::string("out.model")})
    writeBytes(dir(f), "x");
  EXPECT_EQ(io::removeStaleTemporaries(dir("out.model")), 1);
  EXPECT_FALSE(fs::exists(dir(temporary(dead, "out.model"))));
  EXPECT_TRUE(fs::exists(dir(temporary(dead, "out.model.ckpt"))));  // another target's
  EXPECT_TRUE(fs::exists(dir(temporary(dead, "my.out.model"))));
  EXPECT_TRUE(fs::exists(dir(temporary(alive, "out.model"))));  // still being written
  EXPECT_TRUE(fs::exists(dir("out.model")));
  EXPECT_EQ(io::removeStaleTemporaries(dir("missing/out.model")), 0);
}

TEST(AtomicFile, RemovesStaleTemporariesInAFolderTree) {
  TempDir dir;
  const long dead = deadPid();
  writeBytes(dir("a/" + temporary(dead, "000001.png")), "x");
  writeBytes(dir("a/b/" + temporary(dead, "000002.png")), "x");
  writeBytes(dir(temporary(dead, "staging") + "/results.md"), "x");  // a staging folder
  writeBytes(dir("a/000001.png"), "x");
  writeBytes(dir("a/" + temporary(::getpid(), "000003.png")), "x");
  EXPECT_EQ(io::removeStaleTemporariesIn(dir(), false), 1);
  EXPECT_FALSE(fs::exists(dir(temporary(dead, "staging"))));
  EXPECT_EQ(io::removeStaleTemporariesIn(dir(), true), 2);
  EXPECT_TRUE(fs::exists(dir("a/000001.png")));
  EXPECT_TRUE(fs::exists(dir("a/" + temporary(::getpid(), "000003.png"))));
  EXPECT_EQ(io::removeStaleTemporariesIn(dir("missing"), true), 0);
}

// A scene a killed synth left half-written is rewritten without the dead writer's temporaries.
TEST(AtomicFile, RewritingASceneRemovesAKilledWritersTemporaries) {
  TempDir dir;
  const std::string stale = dir("test/000001/rgb/" + temporary(deadPid(), "000000.png"));
  writeBytes(stale, "half a png");
  io::BopImageRecord r;
  r.frame.camera = CameraIntrinsics::fromFocal(20, 20, 4, 3, 8, 6);
  r.frame.rgb = cv::Mat(6, 8, CV_8UC3, cv::Scalar(1, 2, 3));
  r.frame.depth = cv::Mat(6, 8, CV_32FC1, cv::Scalar(0.5f));
  io::GtInstance gt;
  gt.obj_id = 1;
  r.gt.push_back(gt);
  r.visible_masks.push_back(cv::Mat(6, 8, CV_8UC1, cv::Scalar(255)));
  io::BopWriter(dir()).writeScene("test", 1, {r});
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(dir("test/000001/rgb/000000.png")));
  EXPECT_TRUE(fs::exists(dir("test/000001/scene_gt.json")));
}
