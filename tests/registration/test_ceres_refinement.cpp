#include <gtest/gtest.h>

#include <random>

#include <pcl/features/normal_3d.h>

#include "pcl_gaml/error.h"
#include "pcl_gaml/registration/ceres_pose_refinement.h"
#include "pcl_gaml/registration/weighted_rigid_fit.h"
#include "synthetic_votes.h"

using namespace pcl_gaml;
using namespace pcl_gaml::registration;

namespace {

// Dense scene: every model point seen under `truth`, plus Gaussian noise `sigma`.
CeresPoseRefinement::Cloud::Ptr noisyScene(const std::vector<Eigen::Vector3f>& pts,
                                          const Pose& truth, double sigma, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, sigma);
  CeresPoseRefinement::Cloud::Ptr cloud(new CeresPoseRefinement::Cloud);
  for (const auto& p : pts) {
    const Eigen::Vector3d x = truth * p.cast<double>() + Eigen::Vector3d(g(rng), g(rng), g(rng));
    cloud->push_back(pcl::PointXYZ(x.x(), x.y(), x.z()));
  }
  return cloud;
}

std::vector<Eigen::Vector3d> asDouble(const Keypoints& k) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : k) out.push_back(p.cast<double>());
  return out;
}

}  // namespace

TEST(CeresPoseRefinement, DenseStageStrictlyReducesAddFromPerturbedStart) {
  std::mt19937 rng(13);
  for (DenseResidual type : {DenseResidual::PointToPoint, DenseResidual::PointToPlane}) {
    for (int trial = 0; trial < 5; ++trial) {
      const auto obj = test::makeObject(rng, 3000);
      const Pose truth = test::randomPose(rng);
      const auto scene = noisyScene(obj.points, truth, 0.002, rng);
      pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
      pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
      ne.setInputCloud(scene);
      ne.setKSearch(20);
      ne.compute(*normals);
      const std::vector<Eigen::Vector3f> model(obj.points.begin(), obj.points.begin() + 500);

      const Pose start = test::perturb(truth, 5.0 * M_PI / 180.0, 0.01, rng);
      CeresPoseRefinement refine;
      PoseRefinementConfig cfg;
      cfg.dense_residual = type;
      cfg.dense_outer_iterations = 30;
      cfg.relative_max_correspondence_distance = 0.3;  // the 1 cm + 5 deg start is far
      refine.setConfig(cfg);
      refine.setDiameter(obj.diameter);
      refine.setModelPoints(model);
      refine.setScene(scene, normals);
      const RefinementResult r = refine.refine(start);
      const double before = test::add(obj.points, start, truth);
      const double after = test::add(obj.points, r.pose, truth);
      EXPECT_LT(after, before);
      EXPECT_LT(after, 0.35 * before) << "type " << static_cast<int>(type);
      EXPECT_LT(after, 0.003);
      EXPECT_TRUE(r.dense.ran);
      EXPECT_FALSE(r.keypoints.ran);  // no keypoints given
      EXPECT_LE(r.dense.final_cost, r.dense.initial_cost);
      EXPECT_GT(r.dense.iterations, 0);
      EXPECT_GT(r.dense_inlier_ratio, 0.9);
      EXPECT_GE(r.dense.time_ms, 0.0);
    }
  }
}

TEST(CeresPoseRefinement, RobustKeypointStageBeatsSvdWithOneWrongKeypoint) {
  std::mt19937 rng(14);
  for (int trial = 0; trial < 10; ++trial) {
    const auto obj = test::makeObject(rng);
    const Pose truth = test::randomPose(rng);
    const auto canonical = asDouble(obj.keypoints);
    std::vector<Eigen::Vector3d> voted;
    for (const auto& k : canonical) voted.push_back(truth * k);
    voted[2] += Eigen::Vector3d(0.3, 0.0, 0.0) * obj.diameter;  // a wrong mode
    const std::vector<double> w(kNumKeypoints, 1.0);
    const RigidFit svd = fitWeightedRigid(canonical, voted, w);
    CeresPoseRefinement refine;
    refine.setDiameter(obj.diameter);
    refine.setKeypoints(canonical, voted, w);
    const RefinementResult r = refine.refine(svd.pose);
    EXPECT_TRUE(r.keypoints.ran);
    EXPECT_LT(r.keypoints.final_cost, r.keypoints.initial_cost);
    EXPECT_LT(test::add(obj.points, r.pose, truth), 0.5 * test::add(obj.points, svd.pose, truth));
    EXPECT_DOUBLE_EQ(r.dense_inlier_ratio, 1.0);
  }
}

TEST(CeresPoseRefinement, RejectsBadInput) {
  CeresPoseRefinement refine;
  EXPECT_THROW(refine.refine(Pose()), InvalidInput);  // no diameter
  EXPECT_THROW(refine.setKeypoints({Eigen::Vector3d::Zero()}, {}, {}), InvalidInput);
  EXPECT_THROW(refine.setScene(CeresPoseRefinement::Cloud::Ptr(new CeresPoseRefinement::Cloud)),
               InvalidInput);
  refine.setDiameter(0.1);
  CeresPoseRefinement::Cloud::Ptr scene(new CeresPoseRefinement::Cloud);
  scene->push_back(pcl::PointXYZ(0, 0, 0.5));
  refine.setScene(scene);
  refine.setModelPoints({Eigen::Vector3f::Zero()});
  PoseRefinementConfig cfg;
  cfg.dense_residual = DenseResidual::PointToPlane;
  refine.setConfig(cfg);
  try {
    refine.refine(Pose());
    ADD_FAILURE() << "PointToPlane without normals must throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("field 'normals'"), std::string::npos);
  }
}
