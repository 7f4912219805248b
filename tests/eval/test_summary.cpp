#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <unistd.h>

#include "pcl_gaml/error.h"
#include "pcl_gaml/eval/summary.h"
#include "pcl_gaml/io/atomic_file.h"

using namespace pcl_gaml;
using namespace pcl_gaml::eval;

namespace {

// obj 1 (mug, intra, not symmetric, d = 0.1 -> limit 1 cm): pass/pass, fail/pass, not found.
// obj 2 (cap, cross, symmetric, d = 0.2 -> limit 2 cm): fail/pass, pass/pass.
// MSSD: obj 1 pass / fail, obj 2 (its symmetric turn: ADD fails, MSSD passes) pass / pass.
ResultSummary handMade() {
  ResultSummary s;
  s.add({1, "mug", false, 0.005, 0.004, 0.1, false, true, 0.009});
  s.add({1, "mug", false, 0.020, 0.008, 0.1, false, true, 0.030});
  s.add({1, "mug", false, 0.0, 0.0, 0.1, false, false});
  s.add({2, "cap", true, 0.050, 0.010, 0.2, true, true, 0.012});
  s.add({2, "cap", true, 0.010, 0.005, 0.2, true, true, 0.019});
  return s;
}

void expectStats(const GroupStats& g, const std::string& name, int images, int found,
                 double add, double adds, double add_s, double auc_add, double auc_adds) {
  EXPECT_EQ(g.name, name);
  EXPECT_EQ(g.images, images) << name;
  EXPECT_EQ(g.found, found) << name;
  EXPECT_NEAR(g.add_01d, add, 1e-9) << name;
  EXPECT_NEAR(g.adds_01d, adds, 1e-9) << name;
  EXPECT_NEAR(g.add_s_01d, add_s, 1e-9) << name;
  EXPECT_NEAR(g.auc_add, auc_add, 1e-9) << name;
  EXPECT_NEAR(g.auc_adds, auc_adds, 1e-9) << name;
}

}  // namespace

TEST(ResultSummary, GroupsOnAHandMadeSet) {
  const ResultSummary s = handMade();
  // AUC of ADD for obj 1: (1 - 0.05) + (1 - 0.2) + 0 (not found) over 3 images.
  const double obj1_auc_add = 100.0 * (0.95 + 0.8) / 3, obj1_auc_adds = 100.0 * (0.96 + 0.92) / 3;
  const auto objects = s.perObject();
  ASSERT_EQ(objects.size(), 2u);
  expectStats(objects[0], "obj_1", 3, 2, 100.0 / 3, 200.0 / 3, 100.0 / 3, obj1_auc_add,
              obj1_auc_adds);
  expectStats(objects[1], "obj_2", 2, 2, 50.0, 100.0, 100.0, 70.0, 92.5);

  const auto categories = s.perCategory();
  ASSERT_EQ(categories.size(), 2u);
  EXPECT_EQ(categories[0].name, "cap");
  EXPECT_EQ(categories[1].name, "mug");
  EXPECT_NEAR(categories[1].add_01d, objects[0].add_01d, 1e-12);

  const auto splits = s.perSplit();
  ASSERT_EQ(splits.size(), 2u);
  expectStats(splits[0], "intra", 3, 2, 100.0 / 3, 200.0 / 3, 100.0 / 3, obj1_auc_add,
              obj1_auc_adds);
  expectStats(splits[1], "cross", 2, 2, 50.0, 100.0, 100.0, 70.0, 92.5);

  const double all_auc_add = 100.0 * (0.95 + 0.8 + 0.5 + 0.9) / 5;
  const double all_auc_adds = 100.0 * (0.96 + 0.92 + 0.9 + 0.95) / 5;
  expectStats(s.overall(), "all", 5, 4, 40.0, 80.0, 60.0, all_auc_add, all_auc_adds);
}

TEST(ResultSummary, MarkdownAndCsvCarryTheNumbers) {
  const ResultSummary s = handMade();
  const std::string md = s.markdown();
  EXPECT_NE(md.find("## Intra vs cross"), std::string::npos);
  EXPECT_NE(md.find("| group | images | found | ADD-0.1d % | ADD-S-0.1d % | ADD(-S)-0.1d % | AUC ADD % | "
                    "AUC ADD-S % | MSSD-0.1d % |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| all | 5 | 4 | 40.00 | 80.00 | 60.00 | 63.00 | 74.60 | 60.00 |"), std::string::npos)
      << md;
  const std::string csv = s.csv();
  EXPECT_EQ(csv.rfind("group_kind,name,images,found,add_01d,adds_01d,add_s_01d,auc_add,auc_adds,mssd_01d\n",
                      0),
            0u);
  EXPECT_NE(csv.find("split,cross,2,2,50.00,100.00,100.00,70.00,92.50,100.00\n"), std::string::npos)
      << csv;
  EXPECT_NE(csv.find("object,obj_1,3,2,33.33,66.67,33.33,58.33,62.67,33.33\n"), std::string::npos)
      << csv;

  const auto dir = std::filesystem::temp_directory_path() /
                   ("gaml_test_summary_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  s.writeCsv((dir / "summary.csv").string());
  s.writeMarkdown((dir / "summary.md").string());
  EXPECT_EQ(io::readFile((dir / "summary.csv").string()), csv);
  EXPECT_EQ(io::readFile((dir / "summary.md").string()), md);
  std::filesystem::remove_all(dir);
}

TEST(ResultSummary, MssdPerGroupAndNotMeasured) {
  const ResultSummary s = handMade();
  EXPECT_NEAR(s.perObject()[0].mssd_01d, 100.0 / 3, 1e-9);  // 1 of 3 (one not found)
  EXPECT_NEAR(s.perObject()[1].mssd_01d, 100.0, 1e-9);       // ADD passes only one of these
  EXPECT_NEAR(s.perObject()[1].add_01d, 50.0, 1e-9);
  EXPECT_NEAR(s.overall().mssd_01d, 60.0, 1e-9);
  // A found result without MSSD (older callers) makes its groups "n/a", not a failure.
  ResultSummary partial = handMade();
  partial.add({3, "bowl", false, 0.001, 0.001, 0.1, false, true});
  EXPECT_TRUE(std::isnan(partial.overall().mssd_01d));
  EXPECT_TRUE(std::isnan(partial.perObject()[2].mssd_01d));
  EXPECT_NEAR(partial.perObject()[0].mssd_01d, 100.0 / 3, 1e-9);
  EXPECT_NE(partial.markdown().find("| obj_3 | 1 | 1 | 100.00 | 100.00 | 100.00 | 99.00 | 99.00 | n/a |"),
            std::string::npos)
      << partial.markdown();
  EXPECT_NE(partial.csv().find("object,obj_3,1,1,100.00,100.00,100.00,99.00,99.00,nan\n"), std::string::npos);
  ResultSummary bad;
  EXPECT_THROW(bad.add({1, "mug", false, 0.01, 0.01, 0.1, false, true, -0.1}), InvalidInput);
}

TEST(ResultSummary, RejectsBadResults) {
  ResultSummary s;
  EXPECT_THROW(s.add({1, "mug", false, 0.01, 0.01, 0.0, false, true}), InvalidInput);
  EXPECT_THROW(s.add({1, "mug", false, -1.0, 0.01, 0.1, false, true}), InvalidInput);
  EXPECT_THROW(s.add({1, "mug", false, 0.01, NAN, 0.1, false, true}), InvalidInput);
  // A not-found result may carry any error value.
  EXPECT_NO_THROW(s.add({1, "mug", false, -1.0, NAN, 0.1, false, false}));
  EXPECT_EQ(s.overall().add_01d, 0.0);
}
