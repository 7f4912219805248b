#include "pcl_gaml/object_model.h"

#include "pcl_gaml/keypoints.h"

namespace pcl_gaml {

void ObjectModel::updateFromMesh(bool compute_keypoints, unsigned seed) {
  mesh.validate(name.empty() ? "object " + std::to_string(id) : name);
  bbox = mesh.boundingBox();
  diameter = mesh.diameter();
  if (compute_keypoints) keypoints = computeKeypoints(mesh, seed);
}

void ObjectModel::detectSymmetry(const SymmetryDetectionConfig& config) {
  setSymmetry(detectSymmetries(mesh, diameter, config));
}

}  // namespace pcl_gaml
