#pragma once
/// \file material.h
/// Procedural materials: a colour pattern evaluated at the object-space point, plus the
/// specular terms of the Blinn-Phong shading. Inline because the renderer calls them per pixel.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>

namespace pcl_gaml::synth {

enum class Pattern : std::uint8_t {
  Solid,     ///< color_a everywhere
  Stripes,   ///< bands of color_a / color_b across `axis`
  Checker,   ///< 3-D checkerboard of cells 1/frequency wide
  Noise,     ///< value noise blending color_a and color_b
  Gradient,  ///< linear blend along `axis` over 1/frequency metres
  Vertex     ///< interpolated per-vertex colour of the mesh (user meshes)
};

struct Material {
  Eigen::Vector3f color_a{0.7f, 0.7f, 0.7f};  ///< RGB in [0, 1]
  Eigen::Vector3f color_b{0.3f, 0.3f, 0.3f};
  Pattern pattern = Pattern::Solid;
  float frequency = 20.f;  ///< pattern cycles per metre
  Eigen::Vector3f axis{0.f, 0.f, 1.f};
  float specular = 0.2f;    ///< specular weight in [0, 1]
  float shininess = 16.f;   ///< Blinn-Phong exponent
};

namespace detail {
inline float hash3(int x, int y, int z) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 73856093u ^ static_cast<std::uint32_t>(y) * 19349663u ^
                    static_cast<std::uint32_t>(z) * 83492791u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return static_cast<float>(h & 0xFFFFFFu) * (1.f / 16777215.f);
}
/// Trilinear value noise in [0, 1].
inline float valueNoise(const Eigen::Vector3f& p) {
  const float fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const int x = static_cast<int>(fx), y = static_cast<int>(fy), z = static_cast<int>(fz);
  const float tx = p.x() - fx, ty = p.y() - fy, tz = p.z() - fz;
  auto lerp = [](float a, float b, float t) { return a + (b - a) * t; };
  const float c00 = lerp(hash3(x, y, z), hash3(x + 1, y, z), tx);
  const float c10 = lerp(hash3(x, y + 1, z), hash3(x + 1, y + 1, z), tx);
  const float c01 = lerp(hash3(x, y, z + 1), hash3(x + 1, y, z + 1), tx);
  const float c11 = lerp(hash3(x, y + 1, z + 1), hash3(x + 1, y + 1, z + 1), tx);
  return lerp(lerp(c00, c10, ty), lerp(c01, c11, ty), tz);
}
}  // namespace detail

/// Albedo of `m` at object-space point `p` (metres); `vertex_color` is used by Pattern::Vertex.
inline Eigen::Vector3f albedo(const Material& m, const Eigen::Vector3f& p,
                              const Eigen::Vector3f& vertex_color) {
  switch (m.pattern) {
    case Pattern::Solid:
      return m.color_a;
    case Pattern::Stripes: {
      const float s = p.dot(m.axis) * m.frequency;
      return (s - std::floor(s)) < 0.5f ? m.color_a : m.color_b;
    }
    case Pattern::Checker: {
      const Eigen::Vector3f q = p * m.frequency;
      const int parity = static_cast<int>(std::floor(q.x()) + std::floor(q.y()) + std::floor(q.z()));
      return (parity & 1) ? m.color_b : m.color_a;
    }
    case Pattern::Noise: {
      const float n = 0.65f * detail::valueNoise(p * m.frequency) +
                      0.35f * detail::valueNoise(p * (m.frequency * 3.1f));
      return m.color_a + (m.color_b - m.color_a) * n;
    }
    case Pattern::Gradient: {
      float t = p.dot(m.axis) * m.frequency + 0.5f;
      t = t < 0.f ? 0.f : (t > 1.f ? 1.f : t);
      return m.color_a + (m.color_b - m.color_a) * t;
    }
    case Pattern::Vertex:
      return vertex_color;
  }
  return m.color_a;
}

}  // namespace pcl_gaml::synth
