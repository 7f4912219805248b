// Container and soft-goods categories: bag, basket, bathtub, birdhouse, mug, pillow, helmet, cap.
#include <cmath>

#include "generators.h"

namespace pcl_gaml::synth::detail {
namespace {
/// Lathe profile of an open vessel: outer wall up, rim, inner wall down, inner floor.
std::vector<V2> openVessel(float r_bottom, float r_top, float h, float wall) {
  return {{0.f, 0.f}, {r_bottom, 0.f}, {r_top, h}, {r_top - wall, h}, {r_bottom - wall, wall}, {0.f, wall}};
}
Eigen::Matrix3f uprightArc(float yaw) {
  return (Eigen::AngleAxisf(yaw, V3::UnitZ()) * Eigen::AngleAxisf(1.5708f, V3::UnitX())).toRotationMatrix();
}
}  // namespace

TexturedMesh makeBag(Rng& rng) {
  Builder b;
  const int body = b.material(randomMaterial(rng)), strap = b.material(randomMaterial(rng));
  const float w = rng.uniformf(0.3f, 0.5f), d = rng.uniformf(0.1f, 0.25f), h = rng.uniformf(0.25f, 0.45f);
  const float taper = rng.uniformf(0.6f, 1.f);
  b.extrudeY(body, {{-0.5f * w, 0.f}, {0.5f * w, 0.f}, {0.5f * w * taper, h}, {-0.5f * w * taper, h}}, -0.5f * d, 0.5f * d);
  const int handles = rng.integer(1, 2);
  const float hr = rng.uniformf(0.08f, 0.2f) * (rng.chance(0.3) ? 2.5f : 1.f);
  for (int i = 0; i < handles; ++i) {
    const float y = handles == 1 ? 0.f : (i ? 0.3f : -0.3f) * d;
    b.torus(strap, V3(0, y, h), uprightArc(0.f), std::min(hr, 0.45f * w * taper), 0.012f, 3.1416f);
  }
  if (rng.chance(0.6)) b.box(strap, V3(0, 0.5f * d + 0.01f, 0.4f * h), V3(0.6f * w, 0.03f, 0.4f * h));
  return b.out;
}

TexturedMesh makeBasket(Rng& rng) {
  Builder b;
  Material weave = randomMaterial(rng);
  weave.pattern = rng.chance(0.5) ? Pattern::Checker : Pattern::Stripes;
  weave.frequency = rng.uniformf(30.f, 80.f);
  const int wm = b.material(weave), rim = b.material(randomMaterial(rng));
  const float r = rng.uniformf(0.12f, 0.25f), h = rng.uniformf(0.08f, 0.3f), flare = rng.uniformf(1.f, 1.5f);
  b.lathe(wm, V3::Zero(), openVessel(r, r * flare, h, 0.01f), false);
  b.torus(rim, V3(0, 0, h), Eigen::Matrix3f::Identity(), r * flare - 0.005f, 0.01f, 6.2832f);
  if (rng.chance(0.6)) b.torus(rim, V3(0, 0, h), uprightArc(rng.uniformf(0.f, 3.f)), r * flare - 0.01f, 0.008f, 3.1416f);
  return b.out;
}

TexturedMesh makeBathtub(Rng& rng) {
  Builder b;
  const int shell = b.material(solid(randomColor(rng, 0.f, 0.2f, 0.75f, 1.f), 0.6f, 40.f)), fittings = b.material(metal(rng));
  const float l = rng.uniformf(1.4f, 1.9f), w = rng.uniformf(0.65f, 0.9f), h = rng.uniformf(0.45f, 0.65f), t = 0.06f;
  b.box(shell, V3(0, 0, 0.5f * t), V3(l, w, t));
  for (int s = -1; s <= 1; s += 2) {
    b.box(shell, V3(s * 0.5f * (l - t), 0, 0.5f * h), V3(t, w, h));
    b.box(shell, V3(0, s * 0.5f * (w - t), 0.5f * h), V3(l, t, h));
  }
  if (rng.chance(0.5))
    for (int i = 0; i < 4; ++i) b.ellipsoid(fittings, V3((i & 1 ? 0.4f : -0.4f) * l, (i & 2 ? 0.4f : -0.4f) * w, 0.f), V3(0.05f, 0.05f, 0.05f));
  b.sweep(fittings, {{0.5f * l - 0.03f, 0, h}, {0.5f * l - 0.03f, 0, h + 0.15f}, {0.5f * l - 0.15f, 0, h + 0.18f}, {0.5f * l - 0.2f, 0, h + 0.1f}}, 0.015f);
  return b.out;
}

TexturedMesh makeBirdhouse(Rng& rng) {
  Builder b;
  const int wood = b.material(randomMaterial(rng)), roofm = b.material(randomMaterial(rng)), hole = b.material(dark(rng));
  const float w = rng.uniformf(0.12f, 0.25f), h = rng.uniformf(0.15f, 0.35f), pitch = rng.uniformf(0.4f, 0.9f);
  const float base = rng.chance(0.5) ? rng.uniformf(0.2f, 0.6f) : 0.f;
  if (base > 0.f) b.cylinder(wood, V3(0, 0, 0), V3(0, 0, base), 0.02f, 10);
  b.box(wood, V3(0, 0, base + 0.5f * h), V3(w, w, h));
  const float half = 0.5f * w / std::cos(pitch) + 0.02f;
  for (int s = -1; s <= 1; s += 2)
    b.tiltedBox(roofm, V3(s * 0.25f * w, 0, base + h + 0.25f * w * std::tan(pitch)), V3(half + 0.02f, w + 0.06f, 0.015f), s * pitch);
  b.extrudeY(wood, {{-0.5f * w, base + h}, {0.5f * w, base + h}, {0.f, base + h + 0.5f * w * std::tan(pitch)}}, -0.5f * w, 0.5f * w);
  const float hz = base + rng.uniformf(0.5f, 0.75f) * h;
  b.cylinder(hole, V3(0, 0.5f * w - 0.004f, hz), V3(0, 0.5f * w + 0.004f, hz), rng.uniformf(0.15f, 0.3f) * w, 16);
  if (rng.chance(0.7)) b.cylinder(wood, V3(0, 0.5f * w, hz - 0.3f * w), V3(0, 0.5f * w + 0.06f, hz - 0.3f * w), 0.006f, 8);
  return b.out;
}

TexturedMesh makeMug(Rng& rng) {
  Builder b;
  const int body = b.material(randomMaterial(rng)), handle = b.material(rng.chance(0.5) ? randomMaterial(rng) : b.out.materials[0]);
  const float r = rng.uniformf(0.035f, 0.06f), h = rng.uniformf(0.07f, 0.14f), top = rng.uniformf(0.9f, 1.25f);
  b.lathe(body, V3::Zero(), openVessel(r, r * top, h, 0.005f), false);
  const float hr = rng.uniformf(0.25f, 0.4f) * h;
  Eigen::Matrix3f c_shape;  // local arc x -> up, local y -> outwards: a C opening towards the body
  c_shape << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  b.torus(handle, V3(r * (1.f + 0.5f * (top - 1.f)) - 0.003f, 0, 0.5f * h), c_shape, hr, rng.uniformf(0.005f, 0.01f), 3.1416f);
  return b.out;
}

TexturedMesh makePillow(Rng& rng) {
  Builder b;
  const int fabric = b.material(randomMaterial(rng));
  const float w = rng.uniformf(0.35f, 0.6f), d = rng.uniformf(0.3f, 0.5f), h = rng.uniformf(0.08f, 0.18f);
  b.ellipsoid(fabric, V3(0, 0, 0.5f * h), V3(0.5f * w, 0.5f * d, 0.5f * h));
  if (rng.chance(0.5)) b.box(fabric, V3(0, 0, 0.5f * h), V3(0.9f * w, 0.85f * d, 0.4f * h));
  if (rng.chance(0.3)) b.torus(b.material(randomMaterial(rng)), V3(0, 0, 0.5f * h), Eigen::Matrix3f::Identity(), 0.1f * w, 0.02f, 6.2832f);
  return b.out;
}

TexturedMesh makeHelmet(Rng& rng) {
  Builder b;
  const int shell = b.material(randomMaterial(rng)), visor = b.material(solid(V3(0.05f, 0.05f, 0.08f), 0.9f, 80.f));
  const float r = rng.uniformf(0.12f, 0.16f), elong = rng.uniformf(1.f, 1.3f), depth = rng.uniformf(0.5f, 0.9f);
  std::vector<V2> dome;
  for (int i = 0; i <= 10; ++i) {
    const float a = -depth + (1.5708f + depth) * i / 10.f;
    dome.emplace_back(i == 10 ? 0.f : r * std::cos(a), r * std::sin(a));
  }
  dome.insert(dome.begin(), V2(0.f, -r * std::sin(depth)));
  b.out.addPart(makeLathe(dome, true), shell, Eigen::Affine3f(Eigen::Scaling(elong, 1.f, 1.f)));
  if (rng.chance(0.6)) b.box(visor, V3(r * elong * 0.9f, 0, -0.1f * r), V3(0.03f, 1.4f * r, 0.5f * r));
  if (rng.chance(0.4)) b.torus(shell, V3(0, 0, -0.5f * r), Eigen::AngleAxisf(1.5708f, V3::UnitX()).toRotationMatrix(), 0.9f * r, 0.03f, 3.1416f);
  if (rng.chance(0.4)) b.box(b.material(randomMaterial(rng)), V3(0, 0, r - 0.01f), V3(1.2f * r, 0.04f, 0.04f));
  return b.out;
}

TexturedMesh makeCap(Rng& rng) {
  Builder b;
  const int crown = b.material(randomMaterial(rng)), brim = b.material(rng.chance(0.5) ? randomMaterial(rng) : b.out.materials[0]);
  const float r = rng.uniformf(0.09f, 0.11f), h = rng.uniformf(0.06f, 0.11f), bl = rng.uniformf(0.05f, 0.09f);
  std::vector<V2> dome;
  for (int i = 0; i <= 8; ++i) {
    const float a = 1.5708f * i / 8.f;
    dome.emplace_back(i == 8 ? 0.f : r * std::cos(a), h * std::sin(a));
  }
  dome.insert(dome.begin(), V2(0.f, 0.f));
  b.lathe(crown, V3::Zero(), dome, true);
  std::vector<V2> visor;
  for (int i = 0; i <= 10; ++i) {
    const float a = -1.3f + 2.6f * i / 10.f;
    visor.emplace_back((r + bl) * std::cos(a), (r + 0.3f * bl) * std::sin(a));
  }
  visor.emplace_back(0.5f * r, 0.f);
  b.extrudeZ(brim, visor, 0.f, 0.006f);
  b.ellipsoid(crown, V3(0, 0, h), V3(0.008f, 0.008f, 0.006f));
  return b.out;
}

}  // namespace pcl_gaml::synth::detail
