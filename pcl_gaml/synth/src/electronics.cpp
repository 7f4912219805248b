// Electronics and appliances: camera, washer, laptop, remote, earphone, printer.
#include <cmath>

#include "generators.h"

namespace pcl_gaml::synth::detail {

TexturedMesh makeCamera(Rng& rng) {
  Builder b;
  const int body = b.material(rng.chance(0.6) ? dark(rng) : randomMaterial(rng)), trim = b.material(randomMaterial(rng));
  const int lensm = b.material(dark(rng)), glass = b.material(solid(V3(0.1f, 0.1f, 0.2f), 1.f, 96.f));
  const float w = rng.uniformf(0.1f, 0.16f), h = rng.uniformf(0.06f, 0.11f), d = rng.uniformf(0.03f, 0.08f);
  b.box(body, V3(0, 0, 0.5f * h), V3(d, w, h));
  float x = 0.5f * d, lr = rng.uniformf(0.25f, 0.4f) * h;
  const int rings = rng.integer(1, 3);
  for (int i = 0; i < rings; ++i) {
    const float len = rng.uniformf(0.01f, 0.04f);
    b.frustum(i % 2 ? trim : lensm, V3(x, 0, 0.45f * h), V3(x + len, 0, 0.45f * h), lr, lr * rng.uniformf(0.85f, 1.05f));
    x += len;
    lr *= 0.9f;
  }
  b.cylinder(glass, V3(x, 0, 0.45f * h), V3(x + 0.002f, 0, 0.45f * h), 0.8f * lr);
  if (rng.chance(0.6)) b.box(body, V3(0, 0, h + 0.012f), V3(0.7f * d, 0.3f * w, 0.025f));
  b.cylinder(trim, V3(0, 0.35f * w, h), V3(0, 0.35f * w, h + 0.008f), 0.006f, 10);
  if (rng.chance(0.5)) b.box(trim, V3(0.5f * d, -0.4f * w, 0.45f * h), V3(0.02f, 0.15f * w, 0.8f * h));
  return b.out;
}

TexturedMesh makeWasher(Rng& rng) {
  Builder b;
  const int body = b.material(solid(randomColor(rng, 0.f, 0.15f, 0.7f, 0.98f), 0.4f, 30.f));
  const int trim = b.material(metal(rng)), glass = b.material(solid(V3(0.15f, 0.2f, 0.3f), 0.9f, 80.f));
  const int panel = b.material(randomMaterial(rng));
  const float w = rng.uniformf(0.55f, 0.65f), d = rng.uniformf(0.5f, 0.65f), h = rng.uniformf(0.8f, 0.95f);
  b.box(body, V3(0, 0, 0.5f * h), V3(d, w, h));
  const bool top_loader = rng.chance(0.3);
  if (top_loader) {
    b.cylinder(glass, V3(0.05f, 0, h), V3(0.05f, 0, h + 0.01f), 0.35f * w);
    b.box(panel, V3(-0.45f * d, 0, h + 0.08f), V3(0.08f, w, 0.16f));
  } else {
    const float r = rng.uniformf(0.3f, 0.38f) * w, zc = 0.45f * h;
    const Eigen::Matrix3f facing = Eigen::AngleAxisf(1.5708f, V3::UnitY()).toRotationMatrix();
    b.torus(trim, V3(0.5f * d + 0.01f, 0, zc), facing, r, 0.025f, 6.2832f);
    b.cylinder(glass, V3(0.5f * d - 0.01f, 0, zc), V3(0.5f * d + 0.015f, 0, zc), r);
    b.box(panel, V3(0.5f * d + 0.005f, 0, h - 0.07f), V3(0.01f, w - 0.02f, 0.12f));
  }
  const int knobs = rng.integer(1, 3);
  for (int k = 0; k < knobs; ++k) {
    const float y = -0.35f * w + 0.3f * w * k;
    const V3 p = top_loader ? V3(-0.41f * d, y, h + 0.1f) : V3(0.5f * d + 0.01f, y, h - 0.07f);
    b.cylinder(trim, p, p + V3(0.03f, 0, 0), 0.025f, 14);
  }
  return b.out;
}

TexturedMesh makeLaptop(Rng& rng) {
  Builder b;
  const int shell = b.material(rng.chance(0.5) ? metal(rng) : randomMaterial(rng));
  Material keys = solid(V3(0.1f, 0.1f, 0.1f));
  keys.pattern = Pattern::Checker;
  keys.color_b = V3(0.3f, 0.3f, 0.3f);
  keys.frequency = rng.uniformf(50.f, 70.f);
  const int kb = b.material(keys), screen = b.material(solid(randomColor(rng, 0.2f, 0.6f, 0.1f, 0.4f), 0.9f, 80.f));
  const float w = rng.uniformf(0.28f, 0.4f), d = rng.uniformf(0.2f, 0.28f), t = rng.uniformf(0.012f, 0.025f);
  const float open = rng.uniformf(1.6f, 2.3f);  // angle between base and lid
  b.box(shell, V3(0, 0, 0.5f * t), V3(d, w, t));
  b.box(kb, V3(-0.1f * d, 0, t + 0.001f), V3(0.45f * d, 0.85f * w, 0.002f));
  const float lt = 0.7f * t, lid = rng.uniformf(0.9f, 1.f) * d;
  // The lid turns about the hinge line at the back edge; `open` is measured from the base's +x.
  const V3 hinge(-0.5f * d, 0, t), dir(std::cos(open), 0, std::sin(open)), inward(std::sin(open), 0, -std::cos(open));
  const V3 centre = hinge + 0.5f * lid * dir;
  b.tiltedBox(shell, centre, V3(lid, w, lt), -open);
  b.tiltedBox(screen, centre + (0.5f * lt + 0.001f) * inward, V3(0.9f * lid, 0.92f * w, 0.002f), -open);
  b.box(shell, V3(0.3f * d, 0, t + 0.001f), V3(0.2f * d, 0.3f * w, 0.002f));
  return b.out;
}

TexturedMesh makeRemote(Rng& rng) {
  Builder b;
  const int body = b.material(rng.chance(0.6) ? dark(rng) : randomMaterial(rng)), btn = b.material(randomMaterial(rng));
  const int red = b.material(solid(V3(0.8f, 0.1f, 0.1f), 0.5f, 30.f));
  const float l = rng.uniformf(0.14f, 0.24f), w = rng.uniformf(0.035f, 0.06f), t = rng.uniformf(0.015f, 0.03f);
  if (rng.chance(0.5)) b.box(body, V3(0, 0, 0.5f * t), V3(l, w, t));
  else b.ellipsoid(body, V3(0, 0, 0.5f * t), V3(0.5f * l, 0.5f * w, 0.5f * t));
  const int rows = rng.integer(3, 7), cols = rng.integer(2, 3);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const V3 p(-0.3f * l + 0.55f * l * r / rows, (c - 0.5f * (cols - 1)) * 0.8f * w / cols, t);
      b.cylinder(btn, p - V3(0, 0, 0.002f), p + V3(0, 0, 0.003f), 0.25f * w / cols, 8);
    }
  b.cylinder(red, V3(0.38f * l, 0, t - 0.002f), V3(0.38f * l, 0, t + 0.004f), 0.12f * w, 10);
  return b.out;
}

TexturedMesh makeEarphone(Rng& rng) {
  Builder b;
  const int band = b.material(randomMaterial(rng)), cup = b.material(randomMaterial(rng)), pad = b.material(dark(rng));
  const float span = rng.uniformf(0.14f, 0.2f), height = rng.uniformf(0.15f, 0.22f), cr = rng.uniformf(0.035f, 0.055f);
  std::vector<V3> arc;
  for (int i = 0; i <= 16; ++i) {
    const float a = 3.1416f * i / 16.f;
    arc.emplace_back(0.f, -0.5f * span * std::cos(a), height * std::sin(a));
  }
  b.sweep(band, arc, rng.uniformf(0.006f, 0.012f));
  const float cup_d = rng.uniformf(0.02f, 0.04f);
  for (int s = -1; s <= 1; s += 2) {
    const V3 c(0.f, s * 0.5f * span, -0.2f * cr);
    b.cylinder(cup, c, c + V3(0, s * cup_d, 0), cr, 20);
    b.torus(pad, c - V3(0, s * 0.005f, 0), Eigen::AngleAxisf(1.5708f, V3::UnitX()).toRotationMatrix(), 0.8f * cr, 0.012f, 6.2832f);
  }
  return b.out;
}

TexturedMesh makePrinter(Rng& rng) {
  Builder b;
  const int body = b.material(solid(randomColor(rng, 0.f, 0.2f, 0.15f, 0.9f), 0.3f, 20.f)), trim = b.material(randomMaterial(rng));
  const int paper = b.material(solid(V3(0.97f, 0.97f, 0.95f), 0.05f, 4.f));
  const float w = rng.uniformf(0.35f, 0.5f), d = rng.uniformf(0.3f, 0.45f), h = rng.uniformf(0.12f, 0.3f);
  b.box(body, V3(0, 0, 0.5f * h), V3(d, w, h));
  b.box(trim, V3(0.5f * d + 0.04f, 0, 0.3f * h), V3(0.08f, 0.7f * w, 0.01f));
  b.box(paper, V3(0.5f * d + 0.03f, 0, 0.3f * h + 0.006f), V3(0.06f, 0.55f * w, 0.002f));
  if (rng.chance(0.7)) {
    b.tiltedBox(trim, V3(-0.5f * d - 0.02f, 0, h + 0.06f), V3(0.01f, 0.7f * w, 0.16f), -0.4f);
    b.tiltedBox(paper, V3(-0.5f * d - 0.01f, 0, h + 0.07f), V3(0.002f, 0.55f * w, 0.14f), -0.4f);
  }
  b.box(trim, V3(0.4f * d, 0.35f * w, h + 0.005f), V3(0.08f, 0.15f * w, 0.01f));
  if (rng.chance(0.5)) b.box(body, V3(0, 0, h + 0.02f), V3(0.8f * d, w, 0.04f));
  return b.out;
}

}  // namespace pcl_gaml::synth::detail
