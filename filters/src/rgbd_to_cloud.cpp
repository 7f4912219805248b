#include "pcl_gaml/filters/rgbd_to_cloud.h"

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include <pcl/features/integral_image_normal.h>

#include "gradient_normals.h"
#include "pcl_gaml/error.h"

namespace pcl_gaml::filters {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

using NormalEstimator = pcl::IntegralImageNormalEstimation<SeedPoint, pcl::Normal>;

NormalEstimator::NormalEstimationMethod toPcl(RgbdToCloud::NormalMethod m) {
  switch (m) {
    case RgbdToCloud::NormalMethod::kCovarianceMatrix:
      return NormalEstimator::COVARIANCE_MATRIX;
    case RgbdToCloud::NormalMethod::kAverageDepthChange:
      return NormalEstimator::AVERAGE_DEPTH_CHANGE;
    case RgbdToCloud::NormalMethod::kAverage3DGradient:
      break;
  }
  return NormalEstimator::AVERAGE_3D_GRADIENT;
}

void setInvalid(SeedPoint& p) {
  p.x = p.y = p.z = kNaN;
  p.normal_x = p.normal_y = p.normal_z = kNaN;
  p.curvature = kNaN;
}

}  // namespace

struct RgbdToCloud::NormalCache {
  NormalEstimator estimator;       // whole clouds
  NormalEstimator part_estimator;  // given points (its indices stay set)
  pcl::PointCloud<pcl::Normal> normals;
  detail::GradientNormalsAt local;  // normalsAt with local_normals_at_points
};

namespace {
void configure(NormalEstimator& ne, const RgbdToCloud::Config& config, const SeedCloud& cloud) {
  ne.setNormalEstimationMethod(toPcl(config.normal_method));
  ne.setNormalSmoothingSize(config.normal_smoothing_size);
  ne.setMaxDepthChangeFactor(config.max_depth_change_factor);
  ne.setDepthDependentSmoothing(config.depth_dependent_smoothing);
  ne.setBorderPolicy(NormalEstimator::BORDER_POLICY_MIRROR);
  ne.setViewPoint(0.f, 0.f, 0.f);
  // Non-owning pointer: the estimator only reads the cloud during compute(), so a copy
  // of a 640x480 cloud per frame would be wasted.
  ne.setInputCloud(SeedCloud::ConstPtr(&cloud, [](const SeedCloud*) {}));
}

/// The normal valid point `pos` carries, from PCL's `estimate` (null or NaN: none): facing
/// the camera; where PCL gave none, the viewing direction when `fill_missing`, else NaN.
void carriedNormal(const Eigen::Vector3f& pos, const pcl::Normal* estimate, bool fill_missing, pcl::Normal& out) {
  Eigen::Vector3f n = Eigen::Vector3f::Constant(kNaN);
  out.curvature = kNaN;
  if (estimate != nullptr && std::isfinite(estimate->normal_x)) {
    n = estimate->getNormalVector3fMap();
    out.curvature = estimate->curvature;
  }
  if (!n.allFinite() || n.squaredNorm() < 1e-12f) {
    out.curvature = kNaN;
    if (!fill_missing) {
      out.normal_x = out.normal_y = out.normal_z = kNaN;
      return;
    }
    n = -pos;  // viewing direction; the point is valid so z > 0
  }
  n.normalize();
  if (n.dot(pos) > 0.f) n = -n;  // face the camera at the origin
  out.getNormalVector3fMap() = n;
}
}  // namespace

int countFinitePoints(const SeedCloud& cloud) {
  int n = 0;
  for (const auto& p : cloud.points) n += pcl::isFinite(p);
  return n;
}

void RgbdToCloud::compute(SeedCloud& out) {
  if (frame_ == nullptr) throw InvalidInput("RgbdToCloud: setInputFrame() was not called");
  frame_->validate();
  const std::string where = frame_->source.empty() ? std::string("frame") : frame_->source;
  if (!mask_.empty()) {
    if (mask_.type() != CV_8UC1)
      throw InvalidInput(where + ": field 'mask': must be CV_8UC1");
    if (mask_.cols != frame_->depth.cols || mask_.rows != frame_->depth.rows)
      throw InvalidInput(where + ": field 'mask': is " + std::to_string(mask_.cols) + "x" +
                         std::to_string(mask_.rows) + ", frame is " +
                         std::to_string(frame_->depth.cols) + "x" +
                         std::to_string(frame_->depth.rows));
  }
  if (!(config_.min_depth < config_.max_depth))
    throw InvalidInput(where + ": field 'depth range': min_depth must be < max_depth");
  backProject(out);
  if (config_.estimate_normals) estimateNormals(out);
}

void RgbdToCloud::backProject(SeedCloud& out) const {
  const cv::Mat& depth = frame_->depth;
  const cv::Mat& rgb = frame_->rgb;
  const CameraIntrinsics& cam = frame_->camera;
  const float fx_inv = static_cast<float>(1.0 / cam.fx());
  const float fy_inv = static_cast<float>(1.0 / cam.fy());
  const float cx = static_cast<float>(cam.cx());
  const float cy = static_cast<float>(cam.cy());

  out.resize(static_cast<std::size_t>(depth.cols) * depth.rows);
  out.width = static_cast<std::uint32_t>(depth.cols);
  out.height = static_cast<std::uint32_t>(depth.rows);
  out.is_dense = false;
  out.sensor_origin_.setZero();
  out.sensor_orientation_.setIdentity();

  for (int v = 0; v < depth.rows; ++v) {
    const float* d_row = depth.ptr<float>(v);
    const cv::Vec3b* c_row = rgb.ptr<cv::Vec3b>(v);
    const std::uint8_t* m_row = mask_.empty() ? nullptr : mask_.ptr<std::uint8_t>(v);
    for (int u = 0; u < depth.cols; ++u) {
      SeedPoint& p = out[pixelToIndex(u, v, depth.cols)];
      // rgb is BGR in OpenCV order; PCL's b/g/r fields take it as is.
      p.b = c_row[u][0];
      p.g = c_row[u][1];
      p.r = c_row[u][2];
      p.a = 255;
      const float z = d_row[u];
      const bool keep = z > 0.f && z >= config_.min_depth && z <= config_.max_depth &&
                        (m_row == nullptr || m_row[u] != 0);
      if (!keep) {
        setInvalid(p);
        continue;
      }
      p.x = (static_cast<float>(u) - cx) * z * fx_inv;
      p.y = (static_cast<float>(v) - cy) * z * fy_inv;
      p.z = z;
      p.normal_x = p.normal_y = p.normal_z = p.curvature = kNaN;  // until estimateNormals
    }
  }
}

void RgbdToCloud::estimateNormals(SeedCloud& cloud) {
  if (!cache_) cache_ = std::make_shared<NormalCache>();
  pcl::PointCloud<pcl::Normal>& normals = cache_->normals;
  normals.clear();
  if (cloud.width >= 2 && cloud.height >= 2) {
    configure(cache_->estimator, config_, cloud);
    cache_->estimator.compute(normals);
  }
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    SeedPoint& p = cloud[i];
    if (!pcl::isFinite(p)) continue;
    pcl::Normal n;
    carriedNormal(p.getVector3fMap(), i < normals.size() ? &normals[i] : nullptr, config_.fill_missing_normals, n);
    p.getNormalVector3fMap() = n.getNormalVector3fMap();
    p.curvature = n.curvature;
  }
}

pcl::PointCloud<pcl::Normal> RgbdToCloud::normalsAt(const SeedCloud& cloud, const pcl::Indices& indices) {
  if (!cloud.isOrganized()) throw InvalidInput("RgbdToCloud::normalsAt: the cloud must be organized");
  for (const auto i : indices)
    if (i < 0 || static_cast<std::size_t>(i) >= cloud.size())
      throw InvalidInput("RgbdToCloud::normalsAt: index " + std::to_string(i) + " is outside the cloud of " +
                         std::to_string(cloud.size()) + " points");
  pcl::PointCloud<pcl::Normal> out;
  out.resize(indices.size());
  for (auto& n : out) n.normal_x = n.normal_y = n.normal_z = n.curvature = kNaN;
  if (indices.empty()) return out;
  if (!cache_) cache_ = std::make_shared<NormalCache>();
  pcl::PointCloud<pcl::Normal> estimated;
  if (config_.local_normals_at_points && detail::GradientNormalsAt::handles(config_, cloud)) {
    cache_->local.compute(cloud, indices, config_, estimated);
  } else if (cloud.width >= 2 && cloud.height >= 2) {
    NormalEstimator& ne = cache_->part_estimator;
    configure(ne, config_, cloud);
    // PCL treats as many indices as points as the whole cloud (in pixel order): a whole
    // pass then, read at the indices.
    if (indices.size() < cloud.size()) {
      ne.setIndices(std::make_shared<pcl::Indices>(indices));
      ne.compute(estimated);
    } else {
      configure(cache_->estimator, config_, cloud);
      cache_->estimator.compute(cache_->normals);
      for (std::size_t k = 0; k < indices.size(); ++k) estimated.push_back(cache_->normals[indices[k]]);
    }
  }
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const SeedPoint& p = cloud[indices[k]];
    if (pcl::isFinite(p))
      carriedNormal(p.getVector3fMap(), k < estimated.size() ? &estimated[k] : nullptr, config_.fill_missing_normals,
                    out[k]);
  }
  return out;
}

}  // namespace pcl_gaml::filters
