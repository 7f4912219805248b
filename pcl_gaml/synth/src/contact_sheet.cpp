#include "pcl_gaml/synth/contact_sheet.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "pcl_gaml/error.h"
#include "pcl_gaml/synth/renderer.h"

namespace pcl_gaml::synth {

Pose lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d forward = target - eye;
  const Eigen::Vector3d right = forward.cross(up);
  if (forward.norm() < 1e-12 || right.norm() < 1e-9 * forward.norm())
    throw InvalidInput("lookAt: eye equals target or looks along the up vector");
  Eigen::Matrix3d R;
  R.row(2) = forward.normalized();
  R.row(0) = right.normalized();
  R.row(1) = R.row(2).cross(R.row(0));
  return Pose(R, -R * eye);
}

cv::Mat renderContactSheet(const std::vector<SynthObject>& objects, int cell, int columns) {
  if (objects.empty() || cell < 32 || columns < 1) throw InvalidInput("renderContactSheet: nothing to draw");
  const int rows = (static_cast<int>(objects.size()) + columns - 1) / columns;
  cv::Mat sheet(rows * cell, columns * cell, CV_8UC3, cv::Scalar(255, 255, 255));
  const double f = cell * 375.0 / 240.0;
  Renderer renderer(CameraIntrinsics::fromFocal(f, f, 0.5 * cell, 0.5 * cell, cell, cell));
  renderer.setBackground(cv::Mat(cell, cell, CV_8UC3, cv::Scalar(215, 215, 215)));
  Light light;
  light.direction = Eigen::Vector3f(-0.4f, -0.8f, -0.5f);
  renderer.setLight(light);
  for (size_t i = 0; i < objects.size(); ++i) {
    const ObjectModel& m = objects[i].model;
    const double dist = 2.3 * m.diameter, elev = 35.0 * M_PI / 180.0, azim = 30.0 * M_PI / 180.0;
    const Eigen::Vector3d target = m.bbox.center().cast<double>();
    const Eigen::Vector3d eye = target + dist * Eigen::Vector3d(std::cos(elev) * std::cos(azim),
                                                                std::cos(elev) * std::sin(azim), std::sin(elev));
    const RenderOutput out = renderer.render({{objects[i].render_mesh, lookAt(eye, target)}});
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    cv::Mat tile = sheet(cv::Rect(c * cell, r * cell, cell, cell));
    out.rgb.copyTo(tile);
    cv::rectangle(tile, cv::Rect(0, cell - 18, cell, 18), cv::Scalar(40, 40, 40), cv::FILLED);
    cv::putText(tile, m.category.empty() ? m.name : m.category, cv::Point(4, cell - 5), cv::FONT_HERSHEY_SIMPLEX,
                0.45, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  return sheet;
}

}  // namespace pcl_gaml::synth
