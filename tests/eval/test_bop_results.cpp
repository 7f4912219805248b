#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>
#include <random>

#include "pcl_gaml/error.h"
#include "pcl_gaml/eval/bop_results.h"
#include "pcl_gaml/io/atomic_file.h"

using namespace pcl_gaml;
using namespace pcl_gaml::eval;

namespace {

std::string expectFormatError(const std::string& text, const std::string& field_part) {
  try {
    parseBopResults(text, "results.csv");
  } catch (const FormatError& e) {
    EXPECT_EQ(e.path(), "results.csv");
    EXPECT_NE(e.field().find(field_part), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no FormatError for:\n" << text;
  return {};
}

const std::string kHeader = "scene_id,im_id,obj_id,score,R,t,time\n";
const std::string kGoodRow = "1,2,3,0.5,1 0 0 0 1 0 0 0 1,10 20 30,0.25\n";

}  // namespace

TEST(BopResults, WritesTranslationInMillimetres) {
  BopResult r;
  r.scene_id = 48;
  r.im_id = 7;
  r.obj_id = 5;
  r.score = 0.75;
  r.object_to_camera.t = Eigen::Vector3d(0.1, -0.2, 0.3);
  const std::string text = formatBopResults({r});
  EXPECT_EQ(text, kHeader + "48,7,5,0.75,1 0 0 0 1 0 0 0 1,100 -200 300,-1\n");
}

TEST(BopResults, FileRoundTrip) {
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<BopResult> results;
  for (int i = 0; i < 20; ++i) {
    BopResult r;
    r.scene_id = i / 5;
    r.im_id = i;
    r.obj_id = 1 + i % 3;
    r.score = 0.05 * i;
    r.object_to_camera.R =
        Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
    r.object_to_camera.t = Eigen::Vector3d(0.1 * n(rng), 0.1 * n(rng), 0.5 + 0.1 * n(rng));
    r.time = i % 2 ? -1.0 : 0.0123 * i;
    results.push_back(r);
  }
  const auto path = (std::filesystem::temp_directory_path() /
                     ("gaml_test_bop_" + std::to_string(::getpid())) / "res.csv")
                        .string();
  writeBopResults(path, results);
  const auto back = readBopResults(path);
  ASSERT_EQ(back.size(), results.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    EXPECT_EQ(back[i].scene_id, results[i].scene_id);
    EXPECT_EQ(back[i].im_id, results[i].im_id);
    EXPECT_EQ(back[i].obj_id, results[i].obj_id);
    EXPECT_NEAR(back[i].score, results[i].score, 1e-12);
    EXPECT_NEAR(back[i].time, results[i].time, 1e-12);
    EXPECT_LT((back[i].object_to_camera.R - results[i].object_to_camera.R).norm(), 1e-9);
    EXPECT_LT((back[i].object_to_camera.t - results[i].object_to_camera.t).norm(), 1e-9);
  }
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
  EXPECT_THROW(readBopResults(path), IoError);
}

TEST(BopResults, ParsesCrLfAndBlankLines) {
  const auto rows = parseBopResults("scene_id,im_id,obj_id,score,R,t,time\r\n\r\n" + kGoodRow,
                                    "results.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].obj_id, 3);
  EXPECT_NEAR(rows[0].object_to_camera.t.z(), 0.03, 1e-12);
  EXPECT_TRUE(parseBopResults(kHeader, "results.csv").empty());
}

TEST(BopResults, ParseErrorsNameFileLineAndColumn) {
  expectFormatError("", "line 1 (header)");
  expectFormatError("scene,im,obj\n" + kGoodRow, "line 1 (header)");
  const std::string msg =
      expectFormatError(kHeader + kGoodRow + "1,2,3,0.5,1 0 0 0 x 0 0 0 1,10 20 30,0.25\n",
                        "line 3, column 5 (R)");
  EXPECT_NE(msg.find("results.csv"), std::string::npos);
  EXPECT_NE(msg.find("'x'"), std::string::npos) << msg;
  expectFormatError(kHeader + "1,2,3,0.5,1 0 0 0 1 0 0 0,10 20 30,0.25\n",
                    "line 2, column 5 (R)");
  expectFormatError(kHeader + "1,2,3,0.5,1 0 0 0 1 0 0 0 1,10 20,0.25\n",
                    "line 2, column 6 (t)");
  expectFormatError(kHeader + "1,2.5,3,0.5,1 0 0 0 1 0 0 0 1,10 20 30,0.25\n",
                    "line 2, column 2 (im_id)");
  expectFormatError(kHeader + "1,2,3,0.5,1 0 0 0 1 0 0 0 1,10 20 30\n", "line 2");
  expectFormatError(kHeader + "1,2,3,high,1 0 0 0 1 0 0 0 1,10 20 30,0.25\n",
                    "line 2, column 4 (score)");
  expectFormatError(kHeader + "1,2,3,0.5,1 0 0 0 1 0 0 0 1,10 20 30,\n",
                    "line 2, column 7 (time)");
}
