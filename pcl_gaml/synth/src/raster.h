#pragma once
// Internal: the rasteriser's per-pixel buffers, shared by rasterisation and shading.
#include <cstdint>
#include <vector>

#include "pcl_gaml/synth/renderer.h"

namespace pcl_gaml::synth::detail {

struct FragmentBuffer {
  int width = 0, height = 0;
  std::vector<float> inv_z;          ///< 1/z of the nearest surface, 0 = empty
  std::vector<std::int32_t> face;    ///< face index within its item
  std::vector<std::int16_t> item;    ///< item index, -1 = empty
  std::vector<float> b1, b2;         ///< perspective-correct barycentrics of the face

  void reset(int w, int h) {
    width = w;
    height = h;
    const size_t n = static_cast<size_t>(w) * h;
    inv_z.assign(n, 0.f);
    face.assign(n, -1);
    item.assign(n, -1);
    b1.assign(n, 0.f);
    b2.assign(n, 0.f);
  }
};

/// Deferred shading of every covered pixel into `rgb` (CV_8UC3, pre-filled with background).
void shadeFragments(const FragmentBuffer& buf, const std::vector<RenderItem>& items,
                    const CameraIntrinsics& camera, const Light& light, cv::Mat& rgb);

}  // namespace pcl_gaml::synth::detail
