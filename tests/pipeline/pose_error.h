#pragma once
// ADD between two poses of a model, in diameters: the pipeline tests' yardstick.
#include "pcl_gaml/object_model.h"
#include "pcl_gaml/pose.h"

namespace pcl_gaml::test {
inline double addInDiameters(const ObjectModel& m, const Pose& a, const Pose& b) {
  double sum = 0;
  for (const auto& v : m.mesh.vertices) sum += (a * v.cast<double>() - b * v.cast<double>()).norm();
  return sum / m.mesh.vertices.size() / m.diameter;
}
}  // namespace pcl_gaml::test
