// pcl_pipeline's stock-PCL stage: VoxelGrid + StatisticalOutlierRemoval + ICP pull a perturbed
// pose back towards the ground truth on a rendered frame.
#include <gtest/gtest.h>

#include "example_common.h"
#include "examples_fixture.h"
#include "icp_refinement.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/eval/metrics.h"
#include "pcl_gaml/io/bop.h"

namespace gaml_examples {
namespace {

struct Scene {
  pcl_gaml::filters::SeedCloud cloud;
  pcl::Indices object_seeds;  ///< every 7th finite pixel of the visible mask, as sparse as GAML's seeds
  pcl_gaml::ObjectModel model;
  pcl_gaml::Pose truth;
};

Scene renderedScene(int obj_id) {
  const pcl_gaml::io::BopDataset dataset(testing::exampleData().root, "test");
  const auto key = dataset.imagesOf(obj_id).front();
  const pcl_gaml::AnnotatedView view = dataset.loadView(key, obj_id);
  Scene s;
  pcl_gaml::filters::RgbdToCloud to_cloud;
  to_cloud.setInputFrame(view.frame);
  to_cloud.compute(s.cloud);
  for (int v = 0, n = 0; v < view.visible_mask.rows; ++v)
    for (int u = 0; u < view.visible_mask.cols; ++u) {
      const int i = pcl_gaml::filters::pixelToIndex(u, v, view.visible_mask.cols);
      if (view.visible_mask.at<uchar>(v, u) && pcl::isFinite(s.cloud[i]) && n++ % 7 == 0) s.object_seeds.push_back(i);
    }
  s.model = dataset.loadModel(obj_id);
  s.truth = view.object_to_camera;
  return s;
}

TEST(IcpRefinement, PullsAPerturbedPoseTowardsTheTruth) {
  for (int obj : {1, 2}) {
    const Scene s = renderedScene(obj);
    ASSERT_GT(s.object_seeds.size(), 50u);
    // 4 degrees about the object's origin and 6% of the diameter off: a good GAML estimate.
    const pcl_gaml::Pose offset(Eigen::AngleAxisd(4.0 * 3.14159265 / 180, Eigen::Vector3d(1, 1, 0).normalized())
                                    .toRotationMatrix(),
                                Eigen::Vector3d(0.06 * s.model.diameter, 0, 0.02 * s.model.diameter));
    const pcl_gaml::Pose initial = s.truth * offset;
    const IcpRefinementResult r = refineWithIcp(s.cloud, s.object_seeds, s.model, initial);
    EXPECT_TRUE(r.converged);
    EXPECT_GT(r.region_points, r.voxel_points);
    EXPECT_GE(r.voxel_points, r.scene_points);
    const auto pts = pcl_gaml::evaluationPoints(s.model.mesh);
    const double before = pcl_gaml::eval::adds(pts, initial, s.truth);
    const double after = pcl_gaml::eval::adds(pts, r.pose, s.truth);
    EXPECT_LT(after, 0.5 * before) << "object " << obj << ": ADD-S " << before << " -> " << after << " m";
    EXPECT_LT(after, 0.02 * s.model.diameter) << "object " << obj;
  }
}

TEST(IcpRefinement, RegionKeepsThePixelsInsideTheSeedsHull) {
  const Scene s = renderedScene(1);
  const auto region = objectRegion(s.cloud, s.object_seeds, s.model.diameter);
  // The hull of every 7th mask pixel covers most of the mask (convex objects: more).
  EXPECT_GT(region->size(), 5 * s.object_seeds.size());
  for (const auto& p : *region) {
    const Eigen::Vector3d in_object = s.truth.inverse() * p.getVector3fMap().cast<double>();
    EXPECT_LT(in_object.norm(), 1.5 * s.model.diameter);
  }
}

TEST(IcpRefinement, BadInputIsRefused) {
  const Scene s = renderedScene(1);
  EXPECT_THROW(refineWithIcp(s.cloud, {}, s.model, s.truth), pcl_gaml::InvalidInput);
  pcl_gaml::filters::SeedCloud flat = s.cloud;
  flat.width = static_cast<uint32_t>(flat.size());
  flat.height = 1;
  EXPECT_THROW(objectRegion(flat, s.object_seeds, s.model.diameter), pcl_gaml::InvalidInput);
  // A handful of seeds leaves too few points after the filters: an answer, not a crash.
  EXPECT_THROW(refineWithIcp(s.cloud, {s.object_seeds[0], s.object_seeds[1]}, s.model, s.truth), pcl_gaml::NotFound);
}

}  // namespace
}  // namespace gaml_examples
