#pragma once
/// \file point_types.h
/// The descriptor point type of the learned and FPFH backbones, registered with PCL so that
/// pcl::PointCloud<GamlSignature128> works with PCL's I/O, search and correspondence code.
#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>

namespace pcl_gaml {

/// One 128-d per-point feature (the paper's FFB6D feature size).
struct GamlSignature128 {
  float descriptor[128];
  static constexpr int descriptorSize() { return 128; }
};

}  // namespace pcl_gaml

POINT_CLOUD_REGISTER_POINT_STRUCT(pcl_gaml::GamlSignature128, (float[128], descriptor, descriptor))
