#include "pcl_gaml/pipeline/frame_zoom.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "pcl_gaml/error.h"

namespace pcl_gaml {

int ZoomedFrame::toSource(int virtual_index) const {
  const int size = frame.rgb.cols;
  if (size <= 0 || virtual_index < 0 || virtual_index >= size * frame.rgb.rows) return -1;
  const int u = static_cast<int>(std::lround(origin_u + (virtual_index % size) / scale));
  const int v = static_cast<int>(std::lround(origin_v + (virtual_index / size) / scale));
  if (u < 0 || v < 0 || u >= source_width || v >= source_height) return -1;
  return v * source_width + u;
}

cv::Rect2d ZoomedFrame::window() const {
  const double side = frame.rgb.cols / scale;
  return {origin_u - 0.5 / scale, origin_v - 0.5 / scale, side, side};
}

ZoomedFrame zoomFrame(const RgbdFrame& frame, double centre_u, double centre_v, double window, int size) {
  frame.validate();
  if (!(window > 0) || !std::isfinite(window) || size < 8 || !std::isfinite(centre_u) || !std::isfinite(centre_v))
    throw InvalidInput("zoomFrame: " + frame.source + ": the window must be positive and finite and the size >= 8");
  ZoomedFrame z;
  z.scale = size / window;
  // Virtual pixel (size - 1) / 2 (the image centre) looks at the window's centre.
  z.origin_u = centre_u - 0.5 * (size - 1) / z.scale;
  z.origin_v = centre_v - 0.5 * (size - 1) / z.scale;
  z.source_width = frame.rgb.cols;
  z.source_height = frame.rgb.rows;
  const CameraIntrinsics& c = frame.camera;
  z.frame.camera = CameraIntrinsics::fromFocal(c.fx() * z.scale, c.fy() * z.scale, (c.cx() - z.origin_u) * z.scale,
                                               (c.cy() - z.origin_v) * z.scale, size, size, c.depth_scale);
  z.frame.source = frame.source + " (zoomed x" + std::to_string(z.scale) + ")";

  cv::Mat map_u(size, size, CV_32FC1), map_v(size, size, CV_32FC1);
  for (int v = 0; v < size; ++v)
    for (int u = 0; u < size; ++u) {
      map_u.at<float>(v, u) = static_cast<float>(z.origin_u + u / z.scale);
      map_v.at<float>(v, u) = static_cast<float>(z.origin_v + v / z.scale);
    }
  cv::remap(frame.rgb, z.frame.rgb, map_u, map_v, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));

  z.frame.depth = cv::Mat(size, size, CV_32FC1, cv::Scalar(0.f));
  const cv::Mat& d = frame.depth;
  auto at = [&](int u, int v) { return (u < 0 || v < 0 || u >= d.cols || v >= d.rows) ? 0.f : d.at<float>(v, u); };
  for (int v = 0; v < size; ++v)
    for (int u = 0; u < size; ++u) {
      const double su = map_u.at<float>(v, u), sv = map_v.at<float>(v, u);
      const int u0 = static_cast<int>(std::floor(su)), v0 = static_cast<int>(std::floor(sv));
      const double a = su - u0, b = sv - v0;
      const float q[4] = {at(u0, v0), at(u0 + 1, v0), at(u0, v0 + 1), at(u0 + 1, v0 + 1)};
      const float lo = std::min({q[0], q[1], q[2], q[3]}), hi = std::max({q[0], q[1], q[2], q[3]});
      float out;
      if (lo > 0.f && hi - lo <= std::max(0.01f, 0.01f * lo)) {
        out = static_cast<float>((1 - a) * (1 - b) * q[0] + a * (1 - b) * q[1] + (1 - a) * b * q[2] + a * b * q[3]);
      } else {
        out = at(static_cast<int>(std::lround(su)), static_cast<int>(std::lround(sv)));
      }
      z.frame.depth.at<float>(v, u) = out;
    }
  return z;
}

cv::Mat zoomMask(const cv::Mat& mask, const ZoomedFrame& zoom) {
  if (mask.type() != CV_8UC1 || mask.cols != zoom.source_width || mask.rows != zoom.source_height)
    throw InvalidInput("zoomMask: the mask must be CV_8UC1 of the source frame's size (" +
                       std::to_string(zoom.source_width) + "x" + std::to_string(zoom.source_height) + ")");
  const int size = zoom.frame.rgb.cols;
  cv::Mat out(size, size, CV_8UC1, cv::Scalar(0));
  for (int i = 0; i < size * size; ++i) {
    const int s = zoom.toSource(i);
    if (s >= 0) out.at<uchar>(i / size, i % size) = mask.at<uchar>(s / mask.cols, s % mask.cols);
  }
  return out;
}

AnnotatedView zoomView(const AnnotatedView& view, double centre_u, double centre_v, double window, int size) {
  const ZoomedFrame z = zoomFrame(view.frame, centre_u, centre_v, window, size);
  AnnotatedView out = view;
  out.frame = z.frame;
  out.visible_mask = zoomMask(view.visible_mask, z);
  return out;
}

}  // namespace pcl_gaml
