#pragma once
/// \file frame_zoom.h
/// A frame seen through a virtual camera that looks at a square window of it at another
/// scale. The virtual camera has the same centre and axes as the real one (only its focal
/// lengths and principal point differ), so every 3D point, pose and depth is the same in
/// both: a pose estimated in the zoomed frame is the pose in the original frame. This is
/// how the pipeline shows the network an object at the scale it was trained on, whatever
/// the camera and the object's distance (a 60-pixel object in a 640x480 frame, or a close-up).
#include <opencv2/core.hpp>

#include "pcl_gaml/annotated_view.h"
#include "pcl_gaml/rgbd_frame.h"

namespace pcl_gaml {

/// A zoomed frame and its map back to the source pixels.
struct ZoomedFrame {
  RgbdFrame frame;  ///< size x size pixels, camera = the virtual camera
  double scale = 1.0;  ///< virtual pixels per source pixel
  /// Source pixel coordinates of virtual pixel (0, 0): source (u, v) = origin + virtual / scale.
  double origin_u = 0.0, origin_v = 0.0;
  int source_width = 0, source_height = 0;

  /// The source pixel nearest to a virtual pixel, as an index v * width + u into the
  /// source frame (or its organized cloud); -1 when it falls outside the source frame.
  int toSource(int virtual_index) const;
  /// The window in source pixels (may extend beyond the frame).
  cv::Rect2d window() const;
};

/// Zooms `frame` to a `size` x `size` virtual camera looking at the square window of side
/// `window` source pixels centred on (`centre_u`, `centre_v`). Colour is bilinear; depth is
/// bilinear only where the four source pixels around a sample agree (within 1 cm or 1%),
/// else the nearest source pixel's, so no point is invented across a depth edge. Pixels
/// beyond the source frame are black with no depth. Throws InvalidInput (naming the frame's
/// source) on a non-positive window or size, or an invalid frame.
///
///   ZoomedFrame z = zoomFrame(vga_frame, 320.0, 240.0, 150.0, 240);   // 1.6x
///   estimator.setInputFrame(z.frame);            // the same poses as in vga_frame
ZoomedFrame zoomFrame(const RgbdFrame& frame, double centre_u, double centre_v, double window, int size);

/// A CV_8UC1 mask of the source frame's size, sampled (nearest) into `zoom`'s pixels.
cv::Mat zoomMask(const cv::Mat& mask, const ZoomedFrame& zoom);

/// An annotated view zoomed the same way (frame and visible mask; pose unchanged).
AnnotatedView zoomView(const AnnotatedView& view, double centre_u, double centre_v, double window, int size);

}  // namespace pcl_gaml
