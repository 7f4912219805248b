// Several registered objects, one of them in the frame, with the shipped model: the present
// one's right pose is confident, and the others' answers are not (the confidence of
// GamlPoseEstimationConfig: the chance that a pose of its score and visible support is right).
// The bench's set: a mug in the frame, a laptop and a camera registered beside it.
#include <gtest/gtest.h>

#include "pcl_gaml/pipeline/multi_object_estimation.h"
#include "pose_error.h"
#include "shipped_mug.h"

using namespace pcl_gaml;
using pcl_gaml::test::addInDiameters;

namespace {
class AbsentObjects : public pcl_gaml::test::ShippedMug {};
}  // namespace

TEST_F(AbsentObjects, OnlyThePresentObjectsPoseIsConfident) {
  const Pose at_crop(turn, Eigen::Vector3d(0.02, -0.01, 2.2 * mug.model.diameter));
  const RgbdFrame crop = frameOf(CameraIntrinsics::mcmsDefault(), {at_crop}, "a crop of the mug");
  // Their colours differ from the mug's, which alone would turn them away before the search
  // (absent_colour_below); off, as for the bench's olive laptop beside the olive mug, they
  // reach it, and the confidence must tell.
  GamlPoseEstimationConfig c;
  c.absent_colour_below = 0.0;
  MultiObjectPoseEstimation multi(model, c);
  multi.addObject(meshViews(), mug.model);
  std::vector<synth::SynthObject> others;
  int id = 2;
  for (const char* category : {"laptop", "camera"}) {
    others.push_back(synth::generateObject(category, 21, id++));
    multi.addObject(synth::renderMeshViews(others.back().model, views), others.back().model);
  }
  multi.setInputFrame(crop);
  const std::vector<GamlPoseResult> rs = multi.estimate();
  ASSERT_EQ(rs.size(), 3u);
  ASSERT_TRUE(rs[0].found) << rs[0].reason;
  EXPECT_LT(addInDiameters(mug.model, rs[0].pose, at_crop), 0.1);
  EXPECT_GT(rs[0].confidence, 0.5);
  EXPECT_GT(rs[0].visible_support, 0.8);
  for (size_t k = 1; k < rs.size(); ++k) {
    const std::string& what = others[k - 1].model.category;
    EXPECT_GT(rs[k].details.search.starts, 0) << what << ": " << rs[k].reason;  // it reached the search
    if (!rs[k].found) continue;
    EXPECT_LT(rs[k].confidence, 0.5) << what << " is not in the frame";
    EXPECT_LT(rs[k].confidence, rs[0].confidence);
  }
}
