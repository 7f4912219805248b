// Deferred shading: ambient + Lambert + Blinn-Phong specular, once per visible pixel.
#include <algorithm>
#include <cmath>

#include "raster.h"

namespace pcl_gaml::synth::detail {

void shadeFragments(const FragmentBuffer& buf, const std::vector<RenderItem>& items,
                    const CameraIntrinsics& camera, const Light& light, cv::Mat& rgb) {
  const Eigen::Vector3f L = light.direction.normalized();
  const float ifx = static_cast<float>(1.0 / camera.fx()), ify = static_cast<float>(1.0 / camera.fy());
  const float cx = static_cast<float>(camera.cx()), cy = static_cast<float>(camera.cy());
  std::vector<Eigen::Matrix3f> rotations;
  for (const auto& item : items) rotations.push_back(item.pose.R.cast<float>());
  for (int v = 0; v < buf.height; ++v) {
    cv::Vec3b* row = rgb.ptr<cv::Vec3b>(v);
    for (int u = 0; u < buf.width; ++u) {
      const size_t idx = static_cast<size_t>(v) * buf.width + u;
      const int it = buf.item[idx];
      if (it < 0) continue;
      const TexturedMesh& tm = *items[it].mesh;
      const Eigen::Vector3i& f = tm.mesh.faces[buf.face[idx]];
      const float b1 = buf.b1[idx], b2 = buf.b2[idx], b0 = 1.f - b1 - b2;
      const Eigen::Vector3f p = b0 * tm.mesh.vertices[f[0]] + b1 * tm.mesh.vertices[f[1]] + b2 * tm.mesh.vertices[f[2]];
      Eigen::Vector3f n = rotations[it] * (b0 * tm.mesh.normals[f[0]] + b1 * tm.mesh.normals[f[1]] + b2 * tm.mesh.normals[f[2]]);
      n.normalize();
      const float z = 1.f / buf.inv_z[idx];
      const Eigen::Vector3f view = -Eigen::Vector3f((u - cx) * z * ifx, (v - cy) * z * ify, z).normalized();
      if (n.dot(view) < 0.f) n = -n;  // two-sided surfaces and interpolated normals at silhouettes
      Eigen::Vector3f vertex_color(0.5f, 0.5f, 0.5f);
      if (!tm.mesh.colors.empty())
        vertex_color = b0 * tm.mesh.colors[f[0]] + b1 * tm.mesh.colors[f[1]] + b2 * tm.mesh.colors[f[2]];
      const Material& m = tm.materials[tm.face_material[buf.face[idx]]];
      const Eigen::Vector3f a = albedo(m, p, vertex_color);
      const float lambert = std::max(0.f, n.dot(L));
      float spec = 0.f;
      if (lambert > 0.f && m.specular > 0.f) {
        const float nh = std::max(0.f, n.dot((L + view).normalized()));
        spec = light.specular * m.specular * std::pow(nh, m.shininess);
      }
      const Eigen::Vector3f c =
          (a * (light.ambient + light.diffuse * lambert) + Eigen::Vector3f::Constant(spec)).cwiseProduct(light.color);
      for (int k = 0; k < 3; ++k) {
        const float value = std::min(255.f, std::max(0.f, c[2 - k] * 255.f + 0.5f));  // RGB -> BGR
        row[u][k] = static_cast<std::uint8_t>(value);
      }
    }
  }
}

}  // namespace pcl_gaml::synth::detail
