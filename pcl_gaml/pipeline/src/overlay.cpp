#include "pcl_gaml/pipeline/overlay.h"

#include <opencv2/imgproc.hpp>

namespace pcl_gaml {

namespace {
cv::Point pixel(const CameraIntrinsics& cam, const Eigen::Vector3f& p) {
  const Eigen::Vector2d uv = cam.project(p.cast<double>());
  return {static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y()))};
}

// Silhouette of the posed mesh (triangles filled in a mask), then its contour.
void drawOutline(cv::Mat& img, const CameraIntrinsics& cam, const TriangleMesh& mesh, const Pose& pose,
                 const cv::Scalar& colour) {
  cv::Mat mask = cv::Mat::zeros(img.size(), CV_8UC1);
  std::vector<cv::Point> tri(3);
  for (const auto& f : mesh.faces) {
    bool in_front = true;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f p = (pose * mesh.vertices[f[k]].cast<double>()).cast<float>();
      in_front = in_front && p.z() > 1e-3f;
      tri[k] = pixel(cam, p);
    }
    if (in_front) cv::fillConvexPoly(mask, tri, 255);
  }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(img, contours, -1, colour, 1, cv::LINE_AA);
}
}  // namespace

cv::Mat drawPoseOverlay(const cv::Mat& bgr, const CameraIntrinsics& cam, const ObjectModel& object, const Pose* estimate,
                        const std::array<Eigen::Vector3f, kNumKeypoints>* predicted, const Pose* gt) {
  cv::Mat img = bgr.clone();
  const cv::Scalar green(60, 220, 60), red(60, 60, 230), yellow(0, 230, 255);
  if (gt) drawOutline(img, cam, object.mesh, *gt, red);
  if (estimate) drawOutline(img, cam, object.mesh, *estimate, green);
  for (int k = 0; k < kNumKeypoints; ++k) {
    if (gt) {
      const cv::Point c = pixel(cam, (*gt * object.keypoints[k].cast<double>()).cast<float>());
      const std::vector<cv::Point> t = {c + cv::Point(0, -4), c + cv::Point(-4, 3), c + cv::Point(4, 3)};
      cv::polylines(img, t, true, red, 1, cv::LINE_AA);
    }
    if (predicted) cv::circle(img, pixel(cam, (*predicted)[k]), 3, yellow, 1, cv::LINE_AA);
  }
  return img;
}

}  // namespace pcl_gaml
