#include "scene_parts.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "generators.h"
#include "pcl_gaml/synth/primitives.h"

namespace pcl_gaml::synth::detail {

cv::Mat makeBackground(Rng& rng, int width, int height) {
  cv::Mat img(height, width, CV_8UC3);
  const Eigen::Vector3f a = randomColor(rng) * 255.f, b = randomColor(rng) * 255.f;
  Material tex = randomMaterial(rng);
  tex.pattern = Pattern::Noise;
  tex.frequency = rng.uniformf(0.02f, 0.15f);
  const float angle = rng.uniformf(0.f, 6.2832f), ca = std::cos(angle), sa = std::sin(angle);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const float t = 0.5f + 0.5f * ((u - 0.5f * width) * ca + (v - 0.5f * height) * sa) / (0.7f * width);
      const Eigen::Vector3f n = albedo(tex, Eigen::Vector3f(u, v, 0.f), Eigen::Vector3f::Zero()) * 255.f;
      const Eigen::Vector3f c = 0.5f * (a + (b - a) * t) + 0.5f * n;
      img.at<cv::Vec3b>(v, u) = cv::Vec3b(cv::saturate_cast<uchar>(c.z()), cv::saturate_cast<uchar>(c.y()),
                                          cv::saturate_cast<uchar>(c.x()));
    }
  const int shapes = rng.integer(3, 12);
  for (int i = 0; i < shapes; ++i) {
    const Eigen::Vector3f c = randomColor(rng) * 255.f;
    const cv::Scalar color(c.z(), c.y(), c.x());
    const cv::Point p(rng.integer(0, width - 1), rng.integer(0, height - 1));
    const int size = rng.integer(5, width / 3);
    switch (rng.integer(0, 2)) {
      case 0: cv::circle(img, p, size, color, rng.chance(0.5) ? cv::FILLED : 2, cv::LINE_AA); break;
      case 1: cv::rectangle(img, cv::Rect(p.x, p.y, size, rng.integer(5, height / 3)), color, cv::FILLED); break;
      default: cv::line(img, p, cv::Point(rng.integer(0, width - 1), rng.integer(0, height - 1)), color, rng.integer(1, 4), cv::LINE_AA);
    }
  }
  cv::GaussianBlur(img, img, cv::Size(3, 3), 0.8);
  return img;
}

Material randomSurface(Rng& rng) {
  Material m = randomMaterial(rng);
  const int kind = rng.integer(0, 4);
  m.pattern = kind == 0 ? Pattern::Checker : kind == 1 ? Pattern::Stripes : kind == 2 ? Pattern::Noise
            : kind == 3 ? Pattern::Gradient : Pattern::Solid;
  m.frequency = kind == 3 ? rng.uniformf(0.2f, 0.5f) : rng.uniformf(2.f, 12.f);
  m.axis = Eigen::Vector3f(rng.uniformf(-1.f, 1.f), rng.uniformf(-1.f, 1.f), rng.uniformf(-1.f, 1.f)).normalized();
  m.specular = rng.uniformf(0.f, 0.3f);
  return m;
}

TexturedMesh::ConstPtr makeSlab(const Eigen::Vector3f& size, const Material& material) {
  auto mesh = std::make_shared<TexturedMesh>();
  mesh->materials.push_back(material);
  mesh->addPart(makeBox(), 0, Eigen::Affine3f(Eigen::Scaling(size)));
  return mesh;
}

Eigen::Matrix3d randomRotation(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  q.normalize();
  return q.toRotationMatrix();
}

Light randomLight(Rng& rng, const Eigen::Matrix3d& R_cam_world) {
  const double el = rng.uniform(0.5, 1.4), az = rng.uniform(0.0, 6.2832);
  const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  Light light;
  light.direction = (R_cam_world * dir).cast<float>();
  light.ambient = rng.uniformf(0.2f, 0.45f);
  light.diffuse = rng.uniformf(0.5f, 0.9f);
  light.specular = rng.uniformf(0.2f, 0.8f);
  light.color = Eigen::Vector3f(rng.uniformf(0.85f, 1.f), rng.uniformf(0.85f, 1.f), rng.uniformf(0.85f, 1.f));
  return light;
}

}  // namespace pcl_gaml::synth::detail
