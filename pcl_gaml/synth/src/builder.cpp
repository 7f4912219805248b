#include <cmath>

#include "generators.h"

namespace pcl_gaml::synth::detail {

V3 randomColor(Rng& rng, float sat_lo, float sat_hi, float val_lo, float val_hi) {
  const float h = rng.uniformf(0.f, 6.f), s = rng.uniformf(sat_lo, sat_hi), v = rng.uniformf(val_lo, val_hi);
  const float c = v * s, x = c * (1.f - std::abs(std::fmod(h, 2.f) - 1.f)), m = v - c;
  const int sector = static_cast<int>(h) % 6;
  const V3 table[6] = {{c, x, 0}, {x, c, 0}, {0, c, x}, {0, x, c}, {x, 0, c}, {c, 0, x}};
  return table[sector] + V3::Constant(m);
}

Material solid(const V3& color, float specular, float shininess) {
  Material m;
  m.color_a = color;
  m.color_b = color;
  m.specular = specular;
  m.shininess = shininess;
  return m;
}

Material randomMaterial(Rng& rng) {
  Material m = solid(randomColor(rng), rng.uniformf(0.f, 0.6f), rng.uniformf(4.f, 64.f));
  m.color_b = rng.chance(0.5) ? randomColor(rng) : m.color_a * rng.uniformf(0.3f, 0.7f);
  const int kind = rng.integer(0, 9);
  m.pattern = kind < 4 ? Pattern::Solid : kind < 6 ? Pattern::Stripes : kind < 7 ? Pattern::Checker
            : kind < 9 ? Pattern::Noise : Pattern::Gradient;
  m.frequency = rng.uniformf(4.f, 30.f);
  const int axis = rng.integer(0, 2);
  m.axis = V3::Unit(axis);
  return m;
}

Material metal(Rng& rng) {
  const float g = rng.uniformf(0.45f, 0.85f);
  return solid(V3(g, g, g * rng.uniformf(0.95f, 1.05f)), 0.9f, 48.f);
}

Material dark(Rng& rng) {
  const float g = rng.uniformf(0.04f, 0.15f);
  return solid(V3(g, g, g), 0.3f, 24.f);
}

int Builder::material(const Material& m) {
  out.materials.push_back(m);
  return static_cast<int>(out.materials.size()) - 1;
}

void Builder::box(int mat, const V3& center, const V3& size, float yaw) {
  out.addPart(makeBox(), mat,
              Eigen::Translation3f(center) * Eigen::AngleAxisf(yaw, V3::UnitZ()) * Eigen::Scaling(size));
}

void Builder::tiltedBox(int mat, const V3& center, const V3& size, float pitch) {
  out.addPart(makeBox(), mat,
              Eigen::Translation3f(center) * Eigen::AngleAxisf(pitch, V3::UnitY()) * Eigen::Scaling(size));
}

void Builder::frustum(int mat, const V3& a, const V3& b, float radius_a, float radius_b, int segments) {
  const V3 d = b - a;
  const float ratio = radius_a > 0.f ? radius_b / radius_a : 1.f;
  const Eigen::Quaternionf q = Eigen::Quaternionf::FromTwoVectors(V3::UnitZ(), d.normalized());
  out.addPart(makeFrustum(ratio, segments), mat,
              Eigen::Translation3f(0.5f * (a + b)) * q * Eigen::Scaling(2.f * radius_a, 2.f * radius_a, d.norm()));
}

void Builder::cylinder(int mat, const V3& a, const V3& b, float radius, int segments) {
  frustum(mat, a, b, radius, radius, segments);
}

void Builder::ellipsoid(int mat, const V3& center, const V3& radii) {
  out.addPart(makeSphere(20, 10), mat, Eigen::Translation3f(center) * Eigen::Scaling(V3(2.f * radii)));
}

void Builder::torus(int mat, const V3& center, const Eigen::Matrix3f& R, float major, float minor, float arc) {
  Eigen::Affine3f T = Eigen::Affine3f::Identity();
  T.linear() = R;
  T.translation() = center;
  out.addPart(makeTorus(major, minor, arc, 20, 8), mat, T);
}

void Builder::lathe(int mat, const V3& base, const std::vector<V2>& profile, bool smooth) {
  out.addPart(makeLathe(profile, smooth, 24), mat, Eigen::Affine3f(Eigen::Translation3f(base)));
}

void Builder::extrudeZ(int mat, const std::vector<V2>& polygon, float z0, float z1) {
  out.addPart(makeExtrusion(polygon), mat,
              Eigen::Translation3f(0.f, 0.f, 0.5f * (z0 + z1)) * Eigen::Scaling(1.f, 1.f, z1 - z0));
}

void Builder::extrudeY(int mat, const std::vector<V2>& profile, float y0, float y1) {
  // Map extrusion (x, y, z) -> (x, z, y): the polygon's second coordinate becomes height.
  Eigen::Matrix3f swap;
  swap << 1, 0, 0, 0, 0, 1, 0, 1, 0;
  Eigen::Affine3f T = Eigen::Affine3f::Identity();
  T.linear() = swap * Eigen::Scaling(1.f, 1.f, y1 - y0);
  T.translation() = V3(0.f, 0.5f * (y0 + y1), 0.f);
  out.addPart(makeExtrusion(profile), mat, T);
}

void Builder::sweep(int mat, const std::vector<V3>& path, float radius) {
  out.addPart(makeSweep(path, radius, 8), mat, Eigen::Affine3f::Identity());
}

}  // namespace pcl_gaml::synth::detail
