#include "pcl_gaml/pipeline/model_colours.h"

#include <flann/flann.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "nearest_point.h"
#include "points_within.h"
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
    std::vector<Eigen::Vector3f> points;  // the view's masked pixels in object coordinates
    std::vector<cv::Point> pixels;
    for (int v = 0; v < f.depth.rows; v += stride)
      for (int u = 0; u < f.depth.cols; u += stride) {
        const float z = f.depth.at<float>(v, u);
        if (!(z > 0.f) || view.visible_mask.at<uchar>(v, u) == 0) continue;
        const Eigen::Vector3d camera_point((u - cam.cx()) * z / cam.fx(), (v - cam.cy()) * z / cam.fy(), z);
        points.push_back((to_object * camera_point).cast<float>());
        pixels.emplace_back(u, v);
      }
    const std::vector<int> nearest = model.within(points, max_distance);
    for (size_t k = 0; k < pixels.size(); ++k) {
      if (nearest[k] < 0) continue;
      const cv::Vec3b bgr = f.rgb.at<cv::Vec3b>(pixels[k]);
      const Eigen::Vector3f c = registration::DensePoseSearch::chromaticity(bgr[2] / 255.f, bgr[1] / 255.f, bgr[0] / 255.f);
      if (!c.allFinite()) continue;
      sum[nearest[k]] += c;
      ++count[nearest[k]];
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
  const std::vector<int> nearest = detail::NearestPoint(from_points).within(to_points, max_distance);
  for (size_t i = 0; i < to_points.size(); ++i)
    if (nearest[i] >= 0) out[i] = from_chroma[nearest[i]];
  return out;
}

struct ColourPalette::Index {
  std::vector<float> data;  ///< n x 3, row-major: the seen colours
  std::unique_ptr<flann::Index<flann::L2_Simple<float>>> tree;
};

ColourPalette::ColourPalette(const std::vector<Eigen::Vector3f>& palette) {
  auto index = std::make_unique<Index>();
  for (const Eigen::Vector3f& c : palette)
    if (c.allFinite()) index->data.insert(index->data.end(), c.data(), c.data() + 3);
  if (index->data.empty()) return;
  index->tree = std::make_unique<flann::Index<flann::L2_Simple<float>>>(
      flann::Matrix<float>(index->data.data(), index->data.size() / 3, 3), flann::KDTreeSingleIndexParams(15));
  index->tree->buildIndex();
  index_ = std::move(index);
}

ColourPalette::~ColourPalette() = default;

std::vector<bool> ColourPalette::matches(const std::vector<Eigen::Vector3f>& colours, double tolerance) const {
  std::vector<bool> out(colours.size(), true);
  if (!index_) return out;
  std::vector<float> queries;
  std::vector<size_t> at;
  for (size_t i = 0; i < colours.size(); ++i)
    if (colours[i].allFinite()) {
      queries.insert(queries.end(), colours[i].data(), colours[i].data() + 3);
      at.push_back(i);
    }
  if (at.empty()) return out;
  std::vector<int> nn(at.size());
  std::vector<float> d2(at.size());
  flann::Matrix<int> i(nn.data(), at.size(), 1);
  flann::Matrix<float> d(d2.data(), at.size(), 1);
  flann::SearchParams params(-1, 0.f, false);
  params.cores = 1;
  index_->tree->knnSearch(flann::Matrix<float>(queries.data(), at.size(), 3), i, d, 1, params);
  for (size_t j = 0; j < at.size(); ++j) out[at[j]] = d2[j] <= tolerance * tolerance;
  return out;
}

PaletteTable::PaletteTable(const ColourPalette& palette, double tolerance, int bins) : bins_(bins) {
  if (bins < 1) throw InvalidInput("PaletteTable: bins must be >= 1, got " + std::to_string(bins));
  std::vector<Eigen::Vector3f> centres;
  centres.reserve(static_cast<size_t>(bins) * bins);
  for (int i = 0; i < bins; ++i)
    for (int j = 0; j < bins; ++j) {
      const float r = (i + 0.5f) / bins, g = (j + 0.5f) / bins;
      centres.emplace_back(r, g, 1.f - r - g);
    }
  // Half a cell's diagonal in (r, g) is at most that in (r, g, b): b moves by dr + dg.
  const double half_diagonal = std::sqrt(6.0) / 2.0 / bins;
  const std::vector<bool> keep = palette.matches(centres, tolerance + half_diagonal);
  all_ = std::all_of(keep.begin(), keep.end(), [](bool k) { return k; });
  cells_.assign(keep.begin(), keep.end());
}

double PaletteTable::fraction() const {
  if (all_) return 1.0;
  int in = 0, on = 0;
  for (int i = 0; i < bins_; ++i)
    for (int j = 0; i + j < bins_; ++j) {
      ++in;
      on += cells_[static_cast<size_t>(i) * bins_ + j];
    }
  return in == 0 ? 0.0 : static_cast<double>(on) / in;
}

std::vector<bool> matchesPalette(const std::vector<Eigen::Vector3f>& palette, const std::vector<Eigen::Vector3f>& colours,
                                 double tolerance) {
  return ColourPalette(palette).matches(colours, tolerance);
}

double keepPaletteColours(const ColourPalette& palette, const std::vector<Eigen::Vector3f>& colours, double tolerance,
                          int min_kept, double min_fraction, std::vector<int>& indices) {
  if (colours.size() != indices.size())
    throw InvalidInput("keepPaletteColours: " + std::to_string(colours.size()) + " colours for " +
                       std::to_string(indices.size()) + " points");
  const std::vector<bool> keep = palette.matches(colours, tolerance);
  const auto kept = std::count(keep.begin(), keep.end(), true);
  const double share = keep.empty() ? 0.0 : static_cast<double>(kept) / static_cast<double>(keep.size());
  if (kept < min_kept || kept < min_fraction * static_cast<double>(keep.size())) return share;
  std::vector<int> gated;
  for (size_t j = 0; j < keep.size(); ++j)
    if (keep[j]) gated.push_back(indices[j]);
  indices = std::move(gated);
  return share;
}

std::vector<int> pointsNearPosedModel(const std::vector<Eigen::Vector3f>& points,
                                      const std::vector<Eigen::Vector3f>& model_points, const Pose& object_to_camera,
                                      double max_distance) {
  std::vector<Eigen::Vector3f> posed;
  for (const Eigen::Vector3f& m : model_points) posed.push_back((object_to_camera * m.cast<double>()).cast<float>());
  const std::vector<char> near = detail::pointsWithin(posed, points, max_distance);
  std::vector<int> out;
  for (size_t i = 0; i < points.size(); ++i)
    if (near[i]) out.push_back(static_cast<int>(i));
  return out;
}

}  // namespace pcl_gaml
