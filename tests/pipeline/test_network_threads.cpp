// The network's thread count (GamlPoseEstimationConfig::network_threads) changes float
// rounding only: with the shipped model, the embedding and the estimates of a crop and of a
// LineMOD-sized frame on 1 and 2 threads agree to rounding (OpenBLAS sums in another order
// on 2 threads, so they are not bit for bit the same). The default follows the machine's load.
#include <gtest/gtest.h>

#include "pose_error.h"
#include "shipped_mug.h"

using namespace pcl_gaml;
using pcl_gaml::test::addInDiameters;

namespace {

class NetworkThreads : public pcl_gaml::test::ShippedMug {
 protected:
  GamlPoseEstimation registered(int threads) const {
    GamlPoseEstimationConfig c;
    c.network_threads = threads;
    c.search_threads = 1;  // the search's own count is tested elsewhere
    GamlPoseEstimation est(model, c);
    est.setContext(meshViews(), mug.model);
    return est;
  }
  void expectSameAnswer(const GamlPoseResult& a, const GamlPoseResult& b) const {
    ASSERT_EQ(a.found, b.found) << a.reason << " / " << b.reason;
    EXPECT_LT(addInDiameters(mug.model, a.pose, b.pose), 1e-3);
    EXPECT_NEAR(a.confidence, b.confidence, 1e-3);
    EXPECT_NEAR(a.mean_object_probability, b.mean_object_probability, 1e-4);
    EXPECT_EQ(a.regions_tried, b.regions_tried);
    EXPECT_EQ(a.refocused, b.refocused);
  }
};

}  // namespace

TEST(IntraOpThreadsScope, SetsTheCountForItsLifeAndRestoresIt) {
  learn::configureRuntime(1);
  EXPECT_EQ(learn::intraOpThreads(), 1);
  {
    const learn::IntraOpThreads two(2);
    EXPECT_EQ(learn::intraOpThreads(), 2);
    {
      const learn::IntraOpThreads same(2), ignored(0);
      EXPECT_EQ(learn::intraOpThreads(), 2);
    }
    EXPECT_EQ(learn::intraOpThreads(), 2);
  }
  EXPECT_EQ(learn::intraOpThreads(), 1);
}

TEST_F(NetworkThreads, OneAndTwoThreadsAgreeToRounding) {
  const GamlPoseEstimation one = registered(1), two = registered(2);
  const learn::ObjectEmbedding &e1 = one.objectEmbedding(), &e2 = two.objectEmbedding();
  ASSERT_EQ(e1.z_kp.rows(), e2.z_kp.rows());
  EXPECT_TRUE(e1.z_kp.isApprox(e2.z_kp, 1e-4f));
  EXPECT_TRUE(e1.z_seg.isApprox(e2.z_seg, 1e-4f));
  EXPECT_EQ(learn::intraOpThreads(), 1) << "setContext gives LibTorch's threads back";

  // A crop at the training scale (backbone, segmentation, decoder once) and a mug of about
  // 100 px in a LineMOD frame (the coarse pass, the regions' passes, the second window).
  const CameraIntrinsics crop = CameraIntrinsics::mcmsDefault(), vga = CameraIntrinsics::linemod();
  const double d = mug.model.diameter;
  const Pose at_crop(turn, Eigen::Vector3d(0.02, -0.01, 2.2 * d));
  const double z = 0.5 * (vga.fx() + vga.fy()) * d / 100.0;
  const Pose at_vga(turn, Eigen::Vector3d(0.25 * z, -0.1 * z, z));
  for (const auto& [cam, truth, name] : {std::make_tuple(crop, at_crop, "a crop"), std::make_tuple(vga, at_vga, "a VGA frame")}) {
    SCOPED_TRACE(name);
    const RgbdFrame frame = frameOf(cam, {truth}, name);
    GamlPoseEstimation a = one, b = two;
    a.setInputFrame(frame);
    b.setInputFrame(frame);
    const GamlPoseResult ra = a.estimate(), rb = b.estimate();
    ASSERT_TRUE(ra.found) << ra.reason;
    EXPECT_LT(addInDiameters(mug.model, ra.pose, truth), 0.1);  // a real answer, not two equal failures
    expectSameAnswer(ra, rb);
    EXPECT_EQ(learn::intraOpThreads(), 1) << "estimate gives LibTorch's threads back";
  }
}
