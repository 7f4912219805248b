// linemod_fewshot's protocol on a generated dataset in the LineMOD BOP layout.
#include <gtest/gtest.h>

#include "example_common.h"
#include "examples_fixture.h"
#include "linemod_fewshot.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/bop.h"

namespace gaml_examples {
namespace {

LinemodFewshotOptions smallOptions() {
  LinemodFewshotOptions o;
  o.data = testing::exampleData().root;
  o.objects = {1, 2};
  o.views = 2;
  o.max_targets = 2;
  o.gt_segmentation = true;
  return o;
}

TEST(LinemodFewshot, TableHasTheRequestedObjectsWithAnUntrainedModel) {
  const auto& data = testing::exampleData();
  auto estimator = makeEstimator(data.model);
  const LinemodFewshotReport report = runLinemodFewshot(smallOptions(), *estimator);
  const pcl_gaml::io::BopDataset dataset(data.root, "test");
  ASSERT_EQ(report.objects.size(), 2u);
  const std::vector<std::string> names = {"mug", "laptop"};
  for (size_t i = 0; i < 2; ++i) {
    const LinemodObjectScore& s = report.objects[i];
    EXPECT_EQ(s.obj_id, static_cast<int>(i) + 1);
    EXPECT_EQ(s.name, names[i]);
    EXPECT_EQ(s.symmetric, dataset.loadModel(s.obj_id).symmetric);
    EXPECT_EQ(s.targets, 2);
    EXPECT_LE(s.found, s.targets);
    EXPECT_GE(s.accuracy, 0.0);
    EXPECT_LE(s.accuracy, 100.0 * s.found / s.targets);
  }
  EXPECT_EQ(report.summary.results().size(), 4u);
  const std::string table = report.table();
  EXPECT_NE(table.find("| 1 | mug |"), std::string::npos) << table;
  EXPECT_NE(table.find("| 2 | laptop |"), std::string::npos) << table;
  EXPECT_NE(table.find("| mean |"), std::string::npos) << table;
}

TEST(LinemodFewshot, WithinOneSplitTheContextViewsAreNotTargets) {
  const auto& data = testing::exampleData();
  auto estimator = makeEstimator(data.model);
  LinemodFewshotOptions o = smallOptions();
  o.context_split = "test";
  o.max_targets = 0;
  o.objects = {2};
  const LinemodFewshotReport report = runLinemodFewshot(o, *estimator);
  ASSERT_EQ(report.objects.size(), 1u);
  EXPECT_EQ(report.objects[0].targets, data.images_per_object - o.views);
}

TEST(LinemodFewshot, MissingFolderIsAnErrorNamingIt) {
  auto estimator = makeEstimator(testing::exampleData().model);
  LinemodFewshotOptions o = smallOptions();
  o.data = testing::exampleData().tmp + "/no_such_lm";
  try {
    runLinemodFewshot(o, *estimator);
    FAIL() << "expected an error";
  } catch (const pcl_gaml::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_lm"), std::string::npos) << e.what();
  }
}

TEST(LinemodFewshot, ObjectNotInTheDatasetIsInvalidInputListingTheObjects) {
  auto estimator = makeEstimator(testing::exampleData().model);
  LinemodFewshotOptions o = smallOptions();
  o.objects = {1, 13};
  try {
    runLinemodFewshot(o, *estimator);
    FAIL() << "expected InvalidInput";
  } catch (const pcl_gaml::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("no object 13 (objects: 1,2)"), std::string::npos) << e.what();
  }
}

TEST(LinemodFewshot, MoreViewsThanImagesIsInvalidInput) {
  auto estimator = makeEstimator(testing::exampleData().model);
  LinemodFewshotOptions o = smallOptions();
  o.views = 50;
  EXPECT_THROW(runLinemodFewshot(o, *estimator), pcl_gaml::InvalidInput);
}

TEST(ExampleCommon, ContextViewsSpreadOverTheSequenceAndHonourExclusions) {
  const pcl_gaml::io::BopDataset dataset(testing::exampleData().root, "test");
  const auto all = dataset.imagesOf(1);
  std::vector<pcl_gaml::io::ImageKey> keys;
  const auto views = contextViews(dataset, 1, 2, {all[0]}, &keys);
  ASSERT_EQ(views.size(), 2u);
  ASSERT_EQ(keys.size(), 2u);
  // Candidates are all[1..4]: evenly spaced picks are the 1st and the 3rd of them.
  EXPECT_EQ(keys[0], all[1]);
  EXPECT_EQ(keys[1], all[3]);
  EXPECT_EQ(views[0].object_id, 1);
  EXPECT_GT(cv::countNonZero(views[0].visible_mask), 0);
}

TEST(ExampleCommon, MissingModelFileIsAnIoErrorNamingIt) {
  try {
    makeEstimator(testing::exampleData().tmp + "/absent.model");
    FAIL() << "expected IoError";
  } catch (const pcl_gaml::IoError& e) {
    EXPECT_NE(e.path().find("absent.model"), std::string::npos);
  }
}

}  // namespace
}  // namespace gaml_examples
