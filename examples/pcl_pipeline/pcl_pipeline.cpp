// pcl_pipeline: GAML as one stage of an ordinary PCL pipeline.
//
// usage: pcl_pipeline --data BOP_ROOT --object N --image IM [--scene S] [--split test]
//                     (--embedding OBJ.emb | --views 8 [--context-split SPLIT]) [--gt-seg] [--model M]
//
// RGB-D frame -> pcl_gaml::filters::RgbdToCloud (organized cloud) -> GamlPoseEstimation (pose)
// -> the object's scene points -> pcl::VoxelGrid -> pcl::StatisticalOutlierRemoval
// -> pcl::IterativeClosestPoint against the mesh posed by GAML -> refined pose.
// Both poses are printed, with their errors when the image has ground truth.
#include <filesystem>
#include <iostream>
#include <optional>
#include <set>


#include "example_common.h"
#include "icp_refinement.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/eval/metrics.h"
#include "pcl_gaml/filters/rgbd_to_cloud.h"

namespace {
using namespace gaml_examples;
constexpr double kDegrees = 180.0 / 3.14159265358979323846;

void printPose(const std::string& label, const pcl_gaml::Pose& pose, const pcl_gaml::ObjectModel& model,
               const pcl_gaml::Pose* gt) {
  const Eigen::AngleAxisd aa(pose.R);
  std::cout << label << ": t (mm) = " << (1000.0 * pose.t).transpose() << ", rotation " << aa.angle() * kDegrees
            << " deg about " << aa.axis().transpose() << "\n";
  if (!gt) return;
  const auto pts = pcl_gaml::evaluationPoints(model.mesh);
  std::cout << "  vs ground truth: " << pcl_gaml::Pose::rotationError(pose, *gt) * kDegrees << " deg, "
            << 1000 * pcl_gaml::Pose::translationError(pose, *gt) << " mm, "
            << (model.symmetric ? "ADD-S " : "ADD ")
            << 1000 * (model.symmetric ? pcl_gaml::eval::adds(pts, pose, *gt) : pcl_gaml::eval::add(pts, pose, *gt))
            << " mm (diameter " << 1000 * model.diameter << " mm)\n";
}

int run(int argc, char** argv) {
  Flags flags("pcl_pipeline",
              "usage: pcl_pipeline --data BOP_ROOT --object N --image IM (--embedding E | --views N) [options]\n"
              "GAML pose, then VoxelGrid + StatisticalOutlierRemoval + ICP refinement, on one image.");
  flags.option("data", "", "BOP (or Linemod_preprocessed) root (required)")
      .option("split", "test", "split of the image")
      .option("object", "", "object id (required)")
      .option("image", "", "im_id (required)")
      .option("scene", "-1", "scene_id (-1 = the first showing the object with that im_id)")
      .option("embedding", "", "object embedding file (from `gaml register`)")
      .option("views", "8", "without --embedding: context views of the object")
      .option("context-split", "", "split of the context views (default: --split, target excluded)")
      .flag("gt-seg", "segment with the ground-truth mask")
      .option("model", "", "model file (default: share/models/gaml_pbr_gnn.model)");
  if (!flags.parse(argc, argv)) return kExitOk;
  for (const char* required : {"data", "object", "image"})
    if (flags.str(required).empty()) throw UsageError(std::string("--") + required + " is required (see --help)");
  if (!std::filesystem::is_directory(flags.str("data")))
    throw pcl_gaml::IoError(flags.str("data"), "no such dataset folder");
  const int obj = flags.integer("object"), im = flags.integer("image"), scene = flags.integer("scene");

  const auto dataset = pcl_gaml::io::openDataset(flags.str("data"), flags.str("split"));
  requireObject(*dataset, obj, flags.str("data"));
  const pcl_gaml::ObjectModel model = dataset->loadModel(obj);
  // Without --scene, prefer a scene where the object is annotated (BOP lm: scene = object).
  pcl_gaml::io::ImageKey key{-1, -1};
  for (const auto& keys : {dataset->imagesOf(obj), dataset->images()})
    for (const auto& k : keys)
      if (key.scene_id < 0 && k.im_id == im && (scene < 0 || k.scene_id == scene)) key = k;
  if (key.scene_id < 0)
    throw pcl_gaml::InvalidInput(flags.str("data") + " split '" + flags.str("split") + "': no image " +
                                 std::to_string(im) + (scene >= 0 ? " in scene " + std::to_string(scene) : ""));
  std::optional<pcl_gaml::io::GtInstance> gt;
  for (const auto& g : dataset->groundTruth(key))
    if (g.obj_id == obj) gt = g;

  auto estimator = makeEstimator(flags.str("model"));
  if (!flags.str("embedding").empty()) {
    estimator->setObjectEmbedding(flags.str("embedding"), &model);
  } else {
    const std::string ctx_split = flags.str("context-split").empty() ? flags.str("split") : flags.str("context-split");
    const auto ctx = ctx_split == flags.str("split") ? dataset : pcl_gaml::io::openDataset(flags.str("data"), ctx_split);
    std::set<pcl_gaml::io::ImageKey> exclude;
    if (ctx == dataset) exclude.insert(key);
    estimator->setContext(contextViews(*ctx, obj, flags.integer("views"), exclude), model);
  }

  // 1. RGB-D -> organized cloud with normals (one point per pixel).
  const pcl_gaml::RgbdFrame frame = dataset->loadFrame(key);
  pcl_gaml::filters::SeedCloud::Ptr cloud(new pcl_gaml::filters::SeedCloud);
  pcl_gaml::filters::RgbdToCloud to_cloud;
  to_cloud.setInputFrame(frame);
  to_cloud.compute(*cloud);
  std::cout << "organized cloud " << cloud->width << " x " << cloud->height << ", "
            << pcl_gaml::filters::countFinitePoints(*cloud) << " finite points\n";

  // 2. GAML: segmentation, keypoint votes, pose.
  estimator->setInputCloud(cloud);
  if (flags.on("gt-seg")) {
    if (!gt) throw pcl_gaml::InvalidInput("--gt-seg: image " + std::to_string(im) + " has no ground truth of object " +
                                          std::to_string(obj));
    estimator->setSegmentationMask(dataset->loadVisibleMask(key, gt->gt_index));
  }
  const pcl_gaml::GamlPoseResult r = estimator->estimate();
  if (!r.found) throw pcl_gaml::NotFound("object " + std::to_string(obj) + " in image " + std::to_string(im) + ": " + r.reason);
  const pcl_gaml::Pose* gt_pose = gt ? &gt->object_to_camera : nullptr;
  std::cout << "GAML: " << r.object_indices.size() << " object seeds, confidence " << r.confidence << "\n";
  printPose("GAML pose", r.pose, model, gt_pose);

  // 3. Stock PCL on the object's scene points: VoxelGrid, StatisticalOutlierRemoval, ICP.
  const IcpRefinementResult icp = refineWithIcp(*cloud, r.object_indices, model, r.pose);
  std::cout << "scene points: " << icp.region_points << " in the object region, " << icp.voxel_points
            << " after VoxelGrid, " << icp.scene_points << " after StatisticalOutlierRemoval\n"
            << "ICP: " << (icp.converged ? "converged" : "did not converge") << ", fitness " << icp.fitness << " m^2\n";
  printPose("GAML + ICP pose", icp.pose, model, gt_pose);
  return kExitOk;
}
}  // namespace

int main(int argc, char** argv) {
  return runMain("pcl_pipeline", [&] { return run(argc, argv); });
}
