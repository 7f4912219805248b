// scoreEstimate and frames.csv: the symmetry-aware columns.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <unistd.h>

#include "../core/test_meshes.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/atomic_file.h"
#include "pcl_gaml/pipeline/dataset_evaluation.h"
#include "pcl_gaml/pipeline/model_colours.h"

namespace pcl_gaml {
namespace {

ObjectModel symmetricBox() {
  ObjectModel m;
  m.id = 4;
  m.mesh = gaml_test::makeBox({-0.1f, -0.05f, -0.03f}, {0.1f, 0.05f, 0.03f});
  m.updateFromMesh(false);
  m.detectSymmetry();  // the three half turns
  return m;
}

TEST(ScoreEstimate, SymmetricTurnPassesMssdAndFailsAdd) {
  const ObjectModel box = symmetricBox();
  ASSERT_EQ(box.symmetry.discrete.size(), 3u);
  const eval::AddsEvaluator metric(evaluationPoints(box.mesh));
  const Pose gt(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
                Eigen::Vector3d(0.02, -0.01, 0.7));
  GamlPoseResult r;
  r.found = true;
  r.pose = gt * Pose(box.symmetry.discrete[0]);
  const eval::ImageResult ir = scoreEstimate(box, metric, r, gt, "box", false);
  EXPECT_TRUE(ir.symmetric);
  EXPECT_LT(ir.mssd, 1e-6);
  EXPECT_GT(ir.add, 0.05);
  EXPECT_LT(ir.adds, 1e-6);
  // Without the symmetry, MSSD is the largest corner error: the whole box is turned.
  ObjectModel plain = box;
  plain.setSymmetry({});
  EXPECT_GT(scoreEstimate(plain, metric, r, gt, "box", false).mssd, 0.1);
  r.found = false;
  EXPECT_TRUE(std::isnan(scoreEstimate(box, metric, r, gt, "box", false).mssd));
}

TEST(FrameRecords, MssdTheInstanceCountsThenTheReasonAreTheLastColumns) {
  FrameRecord a, b;
  a.found = true;
  a.add = 0.5;
  a.mssd = 0.0123;
  a.gt_instances = 3;
  a.found_instances = 2;
  a.correct_instances = 1;
  a.located_instances = 2;
  b.found = true;
  b.has_ground_truth_score = true;
  b.mssd = 0.25;
  b.refocused = true;
  b.first_model_fallback = true;
  b.zoomed = true;
  b.region_tried = true;
  b.region_on_object = true;
  b.found = false;
  b.confidence = 0.625;
  b.object_seeds = 17;
  b.object_probability = 0.5;
  b.colour_match = 0.25;
  b.visible_support = 0.75;
  b.surface_share = 0.875;
  b.surface_taken = true;
  b.seeds_share = 0.375;
  b.segmented_seeds = 21;
  b.presence = 12.5;
  b.deferred = true;
  b.reason = "segmentation found 3 object seeds (need 20, \"min\")";  // a comma and quotes: one cell
  const auto path = std::filesystem::temp_directory_path() / ("gaml_frames_" + std::to_string(::getpid()) + ".csv");
  writeFrameRecords(path.string(), {a, b});
  const std::string text = io::readFile(path.string());
  std::filesystem::remove(path);
  const std::string header = text.substr(0, text.find('\n'));
  const std::string tail =
      ",gt_icp_add_d,zoomed,zoom,regions_found,regions_tried,region_on_object,chosen_region_on_object,mssd_d,"
      "gt_instances,found_instances,correct_instances,located_instances,refocused,first_model_fallback,confidence,"
      "object_seeds,object_probability,colour_match,visible_support,surface_share,surface_taken,seeds_share,segmented_seeds,presence,deferred,"
      "reason";
  EXPECT_EQ(header.rfind(tail), header.size() - tail.size()) << header;
  const size_t second = text.find('\n') + 1, third = text.find('\n', second) + 1;
  const std::string row_a = text.substr(second, third - second - 1), row_b = text.substr(third);
  auto ends = [](const std::string& s, const std::string& end) {
    return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
  };
  // No ground-truth score, not zoomed (zoom 1, no regions: the region cells empty), MSSD, the
  // instance counts, whether the answer came from its own window and from the first model's
  // search, the confidence, the segmentation's seeds, probability and colour share (-1: not
  // gated), the visible support (-1: not measured), the share of its surface on another
  // object's answer in a joint estimate and whether that took it, the share of its seeds on the
  // other's answer (-1: not measured), the seeds its segmentation found before any second
  // pass, its presence (-1: not measured) and whether its second pass waited for another
  // object's, then the reason: none when
  // found, and a plain cell (commas as semicolons, no quotes) when not. b tried a region on the
  // object and chose another.
  EXPECT_TRUE(ends(row_a, ",,,,,,,,0,1.000,0,0,,,0.0123,3,2,1,2,0,0,0.0000,0,0.0000,-1.0000,-1.0000,-1.0000,0,-1.0000,0,-1.0000,0,")) << row_a;
  EXPECT_TRUE(ends(row_b, ",1,1.000,0,0,1,0,0.2500,1,0,0,0,1,1,0.6250,17,0.5000,0.2500,0.7500,0.8750,1,0.3750,21,12.5000,1,segmentation found 3 object seeds (need 20;  min )\n")) << row_b;
  auto commas = [](const std::string& s) { return std::count(s.begin(), s.end(), ','); };
  EXPECT_EQ(commas(row_a), commas(header));
  EXPECT_EQ(commas(row_b), commas(header));
}

// The report's "Not found" line: causes without their numbers, most frequent first.
TEST(FrameRecords, NotFoundCausesDropTheNumbersAndCountEachCause) {
  std::vector<FrameRecord> frames(6);
  frames[0].reason = "segmentation found 3 object seeds (need 20)";
  frames[1].reason = "segmentation found 11 object seeds (need 20)";
  frames[2].reason = "not here: 4% of the segmented seeds have the object's colours";
  frames[3].reason = "the coarse pass over the whole frame found no region of the object";
  frames[4].found = true;  // found: not counted, whatever its reason says
  frames[4].reason = "not here: 90%";
  frames[5].reason = "";
  const auto causes = notFoundCauses(frames);
  ASSERT_EQ(causes.size(), 4u);
  EXPECT_EQ(causes[0], std::make_pair(std::string("segmentation found"), 2));
  EXPECT_EQ(causes[1].second, 1);  // ties in alphabetical order
  EXPECT_EQ(causes[1].first, "no reason given");
  EXPECT_EQ(causes[2].first, "not here");
  EXPECT_EQ(causes[3].first, "the coarse pass over the whole frame found no region of the object");
  EXPECT_TRUE(notFoundCauses({frames[4]}).empty());
}

}  // namespace
}  // namespace pcl_gaml

// ColourPalette (one index, batch queries) answers as a brute-force search does; NaN colours
// match, NaN palette entries are ignored, an all-NaN palette matches everything.
TEST(ColourPalette, MatchesWhatABruteForceSearchFinds) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  auto chroma = [&] {
    Eigen::Vector3f c(u(rng), u(rng), u(rng));
    return Eigen::Vector3f(c / c.sum());
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Eigen::Vector3f> palette, colours;
  for (int k = 0; k < 300; ++k) palette.push_back(chroma());
  palette.push_back(Eigen::Vector3f::Constant(nan));
  for (int k = 0; k < 2000; ++k) colours.push_back(chroma());
  colours.push_back(Eigen::Vector3f::Constant(nan));
  const double tolerance = 0.03;
  const std::vector<bool> got = pcl_gaml::ColourPalette(palette).matches(colours, tolerance);
  ASSERT_EQ(got.size(), colours.size());
  int matched = 0;
  for (size_t i = 0; i + 1 < colours.size(); ++i) {
    bool near = false;
    for (size_t j = 0; j + 1 < palette.size(); ++j) near = near || (colours[i] - palette[j]).norm() <= tolerance;
    EXPECT_EQ(got[i], near) << i;
    matched += near;
  }
  EXPECT_GT(matched, 100);
  EXPECT_LT(matched, 1900);
  EXPECT_TRUE(got.back()) << "a NaN colour (too dark) matches";
  EXPECT_EQ(pcl_gaml::matchesPalette(palette, colours, tolerance), got);
  const std::vector<bool> open = pcl_gaml::ColourPalette({Eigen::Vector3f::Constant(nan)}).matches(colours, tolerance);
  EXPECT_EQ(std::count(open.begin(), open.end(), true), static_cast<long>(colours.size()));
}

// PaletteTable (a whole frame's pixels at once) accepts every colour the palette matches,
// rejects colours far from every palette colour, lets dark pixels through, and an empty
// palette passes everything.
TEST(ColourPalette, TableAcceptsWhatThePaletteMatchesAndRejectsFarColours) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> byte(0, 255);
  // Two object colours: a red and a blue.
  const std::vector<Eigen::Vector3f> palette{Eigen::Vector3f(0.6f, 0.25f, 0.15f), Eigen::Vector3f(0.2f, 0.3f, 0.5f)};
  const pcl_gaml::ColourPalette index(palette);
  const double tolerance = 0.05;
  const pcl_gaml::PaletteTable table(index, tolerance);
  int matched = 0, far = 0;
  for (int k = 0; k < 20000; ++k) {
    const float r = byte(rng), g = byte(rng), b = byte(rng);
    if (r + g + b < 0.1f * 255.f) continue;
    const Eigen::Vector3f c = Eigen::Vector3f(r, g, b) / (r + g + b);
    const bool exact = index.matches({c}, tolerance)[0];
    if (exact) {
      ++matched;
      EXPECT_TRUE(table.matches(r, g, b)) << r << " " << g << " " << b;
    }
    double nearest = 1e9;
    for (const auto& p : palette) nearest = std::min(nearest, static_cast<double>((c - p).norm()));
    if (nearest > tolerance + 0.02) {
      ++far;
      EXPECT_FALSE(table.matches(r, g, b)) << r << " " << g << " " << b;
    }
  }
  EXPECT_GT(matched, 50);
  EXPECT_GT(far, 10000);
  EXPECT_TRUE(table.matches(5.f, 5.f, 5.f)) << "too dark to tell: matches";
  EXPECT_GT(table.fraction(), 0.0);
  EXPECT_LT(table.fraction(), 0.2);
  const pcl_gaml::PaletteTable open(pcl_gaml::ColourPalette({}), tolerance);
  EXPECT_TRUE(open.matches(255.f, 0.f, 0.f));
  EXPECT_DOUBLE_EQ(open.fraction(), 1.0);
  EXPECT_THROW(pcl_gaml::PaletteTable(index, tolerance, 0), pcl_gaml::InvalidInput);
}
