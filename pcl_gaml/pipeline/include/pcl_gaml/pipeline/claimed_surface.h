#pragma once
/// \file claimed_surface.h
/// Where the frame shows a posed object, and another object's answer of the same frame as
/// an estimator sees it (shared_surface.h has what is done with them).
#include <vector>

namespace pcl_gaml {

/// Where the frame shows a posed object: the pixels that confirm it (DensePoseSearch::
/// confirmedPixels), counted in square cells of about 0.05 of the object's diameter.
struct ClaimedSurface {
  int width = 0;            ///< the frame's width: a pixel is v x width + u
  double cell = 1.0;        ///< the cells' side, pixels (at least 1)
  std::vector<int> pixels;  ///< sorted, each once
};

/// An earlier answer of another object in the same frame (GamlPoseEstimation::
/// setTakenSurfaces): the surface it claims, whose it is, and how sure it is.
struct TakenSurface {
  ClaimedSurface surface;
  int object_id = -1;
  double confidence = 0.0;
};

}  // namespace pcl_gaml
