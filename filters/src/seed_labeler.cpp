#include "pcl_gaml/filters/seed_labeler.h"

#include <string>

#include "pcl_gaml/error.h"

namespace pcl_gaml::filters {

namespace {
std::string dims(std::size_t w, std::size_t h) {
  return std::to_string(w) + "x" + std::to_string(h);
}
}  // namespace

void SeedLabeler::compute(SeedLabels& labels) const {
  if (!cloud_ || cloud_->empty())
    throw InvalidInput("SeedLabeler: field 'cloud': not set or empty");
  if (!cloud_->isOrganized())
    throw InvalidInput("SeedLabeler: field 'cloud': must be organized (width x height)");
  if (mask_.empty() || mask_.type() != CV_8UC1)
    throw InvalidInput("SeedLabeler: field 'visible_mask': must be a non-empty CV_8UC1 image");
  if (static_cast<std::size_t>(mask_.cols) != cloud_->width ||
      static_cast<std::size_t>(mask_.rows) != cloud_->height)
    throw InvalidInput("SeedLabeler: field 'visible_mask': is " + dims(mask_.cols, mask_.rows) +
                       ", cloud is " + dims(cloud_->width, cloud_->height));
  if (indices_.empty()) throw InvalidInput("SeedLabeler: field 'seed indices': empty");

  // Keypoints go to the camera frame once, in double, then to float like the points.
  std::array<Eigen::Vector3f, kNumKeypoints> kp_cam;
  for (int u = 0; u < kNumKeypoints; ++u)
    kp_cam[u] = (pose_ * keypoints_[u].cast<double>()).cast<float>();

  const std::size_t n = indices_.size();
  labels.is_object.assign(n, 0);
  labels.offsets.setZero(static_cast<Eigen::Index>(n), 3 * kNumKeypoints);
  const int width = static_cast<int>(cloud_->width);
  for (std::size_t i = 0; i < n; ++i) {
    const auto idx = indices_[i];
    if (idx < 0 || static_cast<std::size_t>(idx) >= cloud_->size())
      throw InvalidInput("SeedLabeler: field 'seed indices': index " + std::to_string(idx) +
                         " (seed " + std::to_string(i) + ") is outside the cloud");
    const SeedPoint& p = (*cloud_)[idx];
    if (!pcl::isFinite(p))
      throw InvalidInput("SeedLabeler: field 'seed indices': index " + std::to_string(idx) +
                         " (seed " + std::to_string(i) + ") is a NaN point");
    const cv::Point px = indexToPixel(static_cast<int>(idx), width);
    if (mask_.at<std::uint8_t>(px) == 0) continue;  // background: offsets stay zero
    labels.is_object[i] = 1;
    const Eigen::Vector3f pos = p.getVector3fMap();
    for (int u = 0; u < kNumKeypoints; ++u)
      labels.offsets.block<1, 3>(static_cast<Eigen::Index>(i), 3 * u) =
          (kp_cam[u] - pos).transpose();
  }
}

}  // namespace pcl_gaml::filters
