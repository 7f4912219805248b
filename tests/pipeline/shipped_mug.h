#pragma once
// The tests with the shipped model share one object: a procedural mug registered from 8 views
// of its mesh, rendered alone (or in copies) in frames of any camera.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "pcl_gaml/learn/runtime.h"
#include "pcl_gaml/pipeline/gaml_pose_estimation.h"
#include "pcl_gaml/synth/categories.h"
#include "pcl_gaml/synth/mesh_views.h"
#include "pcl_gaml/synth/renderer.h"

namespace pcl_gaml::test {

class ShippedMug : public ::testing::Test {
 protected:
  void SetUp() override {
    learn::configureRuntime(1);
    model = std::make_shared<learn::GamlModel>(learn::GamlModel::load(GAML_SHIPPED_MODEL));
    views.seed = 1;
  }
  /// The mug at each of `poses`, rendered in one frame of `cam`.
  RgbdFrame frameOf(const CameraIntrinsics& cam, const std::vector<Pose>& poses, const std::string& source) const {
    std::vector<synth::RenderItem> scene;
    for (const Pose& p : poses) scene.push_back({mug.render_mesh, p});
    const synth::RenderOutput out = synth::Renderer(cam).render(scene);
    RgbdFrame frame;
    frame.rgb = out.rgb;
    frame.depth = out.depth;
    frame.camera = cam;
    frame.source = source;
    return frame;
  }
  /// 8 views of the mug rendered from its mesh, to register it from.
  std::vector<AnnotatedView> meshViews() const { return synth::renderMeshViews(mug.model, views); }

  std::shared_ptr<learn::GamlModel> model;
  const synth::SynthObject mug = synth::generateObject("mug", 21, 1);
  /// A turn that shows the mug from above and its handle aside.
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(2.0, Eigen::Vector3d(0.3, 1.0, 0.2).normalized()).toRotationMatrix();
  synth::MeshViewsConfig views;
};

}  // namespace pcl_gaml::test
