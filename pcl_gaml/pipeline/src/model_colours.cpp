#include "pcl_gaml/pipeline/model_colours.h"

#include <limits>

#include "nearest_point.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/registration/dense_pose_search.h"

namespace pcl_gaml {

namespace {
const Eigen::Vector3f kUnseen = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
}  // namespace

std::vector<Eigen::Vector3f> modelChromaticity(const std::vector<Eigen::Vector3f>& model_points,
                                               const std::vector<AnnotatedView>& views, double max_distance,
                                               int pixel_stride) {
  if (model_points.empty()) throw InvalidInput("modelChromaticity: field 'model points': empty");
  const detail::NearestPoint model(model_points);
  std::vector<Eigen::Vector3f> sum(model_points.size(), Eigen::Vector3f::Zero());
  std::vector<int> count(model_points.size(), 0);
  const int stride = std::max(1, pixel_stride);
  for (const AnnotatedView& view : views) {
    const RgbdFrame& f = view.frame;
    if (view.visible_mask.empty() || f.depth.empty() || f.rgb.empty()) continue;
    const Pose to_object = view.object_to_camera.inverse();
    const CameraIntrinsics& cam = f.camera;
    for (int v = 0; v < f.depth.rows; v += stride)
      for (int u = 0; u < f.depth.cols; u += stride) {
        const float z = f.depth.at<float>(v, u);
        if (!(z > 0.f) || view.visible_mask.at<uchar>(v, u) == 0) continue;
        const Eigen::Vector3d camera_point((u - cam.cx()) * z / cam.fx(), (v - cam.cy()) * z / cam.fy(), z);
        const int nearest = model.within((to_object * camera_point).cast<float>(), max_distance);
        if (nearest < 0) continue;
        const cv::Vec3b bgr = f.rgb.at<cv::Vec3b>(v, u);
        const Eigen::Vector3f c = registration::DensePoseSearch::chromaticity(bgr[2] / 255.f, bgr[1] / 255.f, bgr[0] / 255.f);
        if (!c.allFinite()) continue;
        sum[nearest] += c;
        ++count[nearest];
      }
  }
  std::vector<Eigen::Vector3f> out(model_points.size(), kUnseen);
  for (size_t i = 0; i < out.size(); ++i)
    if (count[i] > 0) out[i] = sum[i] / static_cast<float>(count[i]);
  return out;
}

std::vector<Eigen::Vector3f> transferChromaticity(const std::vector<Eigen::Vector3f>& from_points,
                                                  const std::vector<Eigen::Vector3f>& from_chroma,
                                                  const std::vector<Eigen::Vector3f>& to_points, double max_distance) {
  if (from_points.size() != from_chroma.size())
    throw InvalidInput("transferChromaticity: " + std::to_string(from_points.size()) + " points but " +
                       std::to_string(from_chroma.size()) + " colours");
  std::vector<Eigen::Vector3f> out(to_points.size(), kUnseen);
  const detail::NearestPoint from(from_points);
  for (size_t i = 0; i < to_points.size(); ++i) {
    const int nearest = from.within(to_points[i], max_distance);
    if (nearest >= 0) out[i] = from_chroma[nearest];
  }
  return out;
}

std::vector<bool> matchesPalette(const std::vector<Eigen::Vector3f>& palette, const std::vector<Eigen::Vector3f>& colours,
                                 double tolerance) {
  std::vector<Eigen::Vector3f> seen;
  for (const Eigen::Vector3f& c : palette)
    if (c.allFinite()) seen.push_back(c);
  std::vector<bool> out(colours.size(), true);
  if (seen.empty()) return out;
  const detail::NearestPoint palette_index(seen);
  for (size_t i = 0; i < colours.size(); ++i)
    if (colours[i].allFinite()) out[i] = palette_index.within(colours[i], tolerance) >= 0;
  return out;
}

std::vector<int> pointsNearPosedModel(const std::vector<Eigen::Vector3f>& points,
                                      const std::vector<Eigen::Vector3f>& model_points, const Pose& object_to_camera,
                                      double max_distance) {
  std::vector<Eigen::Vector3f> posed;
  for (const Eigen::Vector3f& m : model_points) posed.push_back((object_to_camera * m.cast<double>()).cast<float>());
  const detail::NearestPoint model(posed);
  std::vector<int> out;
  for (size_t i = 0; i < points.size(); ++i)
    if (model.within(points[i], max_distance) >= 0) out.push_back(static_cast<int>(i));
  return out;
}

}  // namespace pcl_gaml
