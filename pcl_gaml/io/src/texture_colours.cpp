#include "pcl_gaml/io/texture_colours.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "pcl_gaml/error.h"

namespace pcl_gaml::io {

std::string fileBesideMesh(const std::string& mesh_path, const std::string& name) {
  namespace fs = std::filesystem;
  std::string rel = name;
  std::replace(rel.begin(), rel.end(), '\\', '/');
  std::error_code ec;
  std::vector<fs::path> candidates;
  if (fs::path(rel).is_absolute()) {
    candidates.push_back(rel);
  } else {
    candidates.push_back(fs::path(mesh_path).parent_path() / rel);
    if (fs::is_symlink(mesh_path, ec)) candidates.push_back(fs::canonical(mesh_path, ec).parent_path() / rel);
  }
  for (const fs::path& file : candidates)
    if (fs::is_regular_file(file, ec)) return file.string();
  return "";
}

Eigen::Vector3f sampleTexture(const cv::Mat& bgr, float u, float v) {
  if (!std::isfinite(u) || !std::isfinite(v)) return Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  const float x = (u - std::floor(u)) * bgr.cols - 0.5f, y = (1.f - (v - std::floor(v))) * bgr.rows - 0.5f;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
  auto at = [&](int xi, int yi) -> Eigen::Vector3f {  // a value, not an expression of a temporary
    xi = ((xi % bgr.cols) + bgr.cols) % bgr.cols;
    yi = ((yi % bgr.rows) + bgr.rows) % bgr.rows;
    const cv::Vec3b& b = bgr.at<cv::Vec3b>(yi, xi);
    return Eigen::Vector3f(b[2], b[1], b[0]) / 255.f;
  };
  return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
         fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
}

std::vector<Eigen::Vector3f> textureVertexColours(const std::vector<Eigen::Vector3f>& vertices,
                                                  const std::vector<Eigen::Vector3i>& faces,
                                                  const std::vector<Eigen::Vector2f>& uvs, const cv::Mat& bgr,
                                                  const Eigen::Vector3f& fallback) {
  if (uvs.size() != vertices.size())
    throw InvalidInput("textureVertexColours: " + std::to_string(uvs.size()) + " texture coordinates for " +
                       std::to_string(vertices.size()) + " vertices");
  if (bgr.empty() || bgr.type() != CV_8UC3) throw InvalidInput("textureVertexColours: the texture must be 8-bit BGR");
  const int n = static_cast<int>(vertices.size());
  std::vector<Eigen::Vector3d> sum(vertices.size(), Eigen::Vector3d::Zero());
  std::vector<double> weight(vertices.size(), 0.0);
  for (const Eigen::Vector3i& f : faces) {
    if ((f.array() < 0).any() || (f.array() >= n).any())
      throw InvalidInput("textureVertexColours: a face indexes outside the " + std::to_string(n) + " vertices");
    const Eigen::Vector3f& p0 = vertices[f[0]];
    const double area = 0.5 * (vertices[f[1]] - p0).cross(vertices[f[2]] - p0).cast<double>().norm();
    if (!(area > 0)) continue;
    const Eigen::Vector2f t0 = uvs[f[0]], t1 = uvs[f[1]], t2 = uvs[f[2]];
    const Eigen::Vector2f a = t1 - t0, b = t2 - t0;
    const double texels = 0.5 * std::abs(static_cast<double>(a.x()) * b.y() - static_cast<double>(a.y()) * b.x()) *
                          bgr.cols * bgr.rows;
    // (A non-finite footprint, from non-finite coordinates, samples at the least density.)
    const int k = std::isfinite(texels) ? std::clamp(static_cast<int>(std::ceil(std::sqrt(std::min(texels, 1e6) / 4.0))), 2, 16) : 2;
    const double w = area / (k * k);
    auto add = [&](double s, double t) {
      const double l[3] = {1.0 - s - t, s, t};
      const Eigen::Vector2f at =
          static_cast<float>(l[0]) * t0 + static_cast<float>(l[1]) * t1 + static_cast<float>(l[2]) * t2;
      const Eigen::Vector3f c = sampleTexture(bgr, at.x(), at.y());
      if (!c.allFinite()) return;
      const int corner = f[static_cast<int>(std::max_element(l, l + 3) - l)];
      sum[corner] += w * c.cast<double>();
      weight[corner] += w;
    };
    // The centroids of the k * k sub-triangles: k(k+1)/2 upright, k(k-1)/2 upside down.
    for (int i = 0; i < k; ++i)
      for (int j = 0; i + j < k; ++j) {
        add((i + 1.0 / 3) / k, (j + 1.0 / 3) / k);
        if (i + j + 1 < k) add((i + 2.0 / 3) / k, (j + 2.0 / 3) / k);
      }
  }
  std::vector<Eigen::Vector3f> out(vertices.size(), fallback);
  for (size_t v = 0; v < vertices.size(); ++v)
    if (weight[v] > 0) out[v] = (sum[v] / weight[v]).cast<float>().cwiseMax(0.f).cwiseMin(1.f);
  return out;
}

}  // namespace pcl_gaml::io
