// Downstream use of an installed pcl_gaml: the 9 keypoints of a box (core) moved by a known
// pose, then the pose recovered from them by the weighted rigid fit (registration).
#include <iostream>

#include <pcl_gaml/keypoints.h>
#include <pcl_gaml/registration/weighted_rigid_fit.h>

int main() {
  pcl_gaml::TriangleMesh box;
  for (int i = 0; i < 8; ++i)
    box.vertices.emplace_back(i & 1 ? 0.05f : -0.05f, i & 2 ? 0.03f : -0.03f, i & 4 ? 0.02f : -0.02f);
  // Two triangles per face of the box, counter-clockwise from outside.
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) box.faces.emplace_back(f[0], f[1], f[2]);
  const pcl_gaml::Keypoints keypoints = pcl_gaml::computeKeypoints(box, 0, 2000);

  const pcl_gaml::Pose truth(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
                             Eigen::Vector3d(0.1, -0.05, 0.8));
  std::vector<Eigen::Vector3d> canonical, observed;
  for (const auto& k : keypoints) {
    canonical.push_back(k.cast<double>());
    observed.push_back(truth * k.cast<double>());
  }
  const pcl_gaml::registration::RigidFit fit =
      pcl_gaml::registration::fitWeightedRigid(canonical, observed, std::vector<double>(canonical.size(), 1.0));
  const double rot = pcl_gaml::Pose::rotationError(fit.pose, truth);
  const double trans = pcl_gaml::Pose::translationError(fit.pose, truth);
  std::cout << "recovered pose from " << keypoints.size() << " keypoints: rotation error " << rot
            << " rad, translation error " << trans << " m\n";
  if (rot > 1e-6 || trans > 1e-6) {
    std::cerr << "downstream: pose not recovered\n";
    return 1;
  }
  return 0;
}
