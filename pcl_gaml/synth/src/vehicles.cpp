// Vehicle categories: airplane, car, motorcycle, train, vessel, bus.
#include <cmath>

#include "generators.h"

namespace pcl_gaml::synth::detail {
namespace {
const Eigen::Matrix3f kWheelPlane = Eigen::AngleAxisf(1.5708f, V3::UnitX()).toRotationMatrix();

void wheel(Builder& b, int tyre, int hub, const V3& center, float radius, float width) {
  b.cylinder(tyre, center - V3(0, 0.5f * width, 0), center + V3(0, 0.5f * width, 0), radius);
  b.cylinder(hub, center - V3(0, 0.55f * width, 0), center + V3(0, 0.55f * width, 0), 0.55f * radius, 12);
}
}  // namespace

TexturedMesh makeAirplane(Rng& rng) {
  Builder b;
  const int skin = b.material(randomMaterial(rng)), wingm = b.material(rng.chance(0.5) ? metal(rng) : randomMaterial(rng));
  const float len = rng.uniformf(1.f, 1.6f), rad = rng.uniformf(0.05f, 0.1f) * len;
  b.ellipsoid(skin, V3(0, 0, 0), V3(0.5f * len, rad, rad));
  const float span = rng.uniformf(0.7f, 1.3f) * len, chord = rng.uniformf(0.12f, 0.3f) * len, sweep = rng.uniformf(0.f, 0.3f) * len;
  const float wx = rng.uniformf(-0.1f, 0.1f) * len, wz = rng.uniformf(-0.6f, 0.3f) * rad;
  for (int s = -1; s <= 1; s += 2) {
    std::vector<V2> wing = {{wx + 0.5f * chord, 0.f}, {wx - 0.5f * chord, 0.f},
                            {wx - sweep - 0.2f * chord, s * 0.5f * span}, {wx - sweep + 0.15f * chord, s * 0.5f * span}};
    b.extrudeZ(wingm, wing, wz - 0.01f * len, wz + 0.01f * len);
    const int engines = rng.integer(0, 2);
    for (int e = 1; e <= engines; ++e) {
      const float y = s * 0.5f * span * e / (engines + 1.f), x = wx - sweep * e / (engines + 1.f);
      b.cylinder(wingm, V3(x - 0.1f * len, y, wz - 0.5f * rad), V3(x + 0.1f * len, y, wz - 0.5f * rad), 0.4f * rad, 14);
    }
  }
  const float tail = rng.uniformf(0.12f, 0.25f) * len;
  b.extrudeY(skin, {{-0.5f * len, 0.f}, {-0.32f * len, 0.f}, {-0.45f * len, tail + rad}, {-0.52f * len, tail + rad}}, -0.01f * len, 0.01f * len);
  for (int s = -1; s <= 1; s += 2)
    b.extrudeZ(wingm, {{-0.35f * len, 0.f}, {-0.48f * len, 0.f}, {-0.5f * len, s * 0.4f * tail}, {-0.44f * len, s * 0.4f * tail}}, -0.01f * len, 0.01f * len);
  return b.out;
}

TexturedMesh makeCar(Rng& rng) {
  Builder b;
  const int paint = b.material(randomMaterial(rng)), glass = b.material(solid(V3(0.1f, 0.15f, 0.2f), 0.9f, 64.f));
  const int tyre = b.material(dark(rng)), hub = b.material(metal(rng));
  const float l = rng.uniformf(3.5f, 5.f), w = rng.uniformf(1.6f, 2.f), h = rng.uniformf(0.6f, 1.0f), wr = rng.uniformf(0.3f, 0.4f);
  const float cab = rng.uniformf(0.35f, 0.7f) * h, hood = rng.uniformf(0.15f, 0.35f) * l, trunk = rng.uniformf(0.05f, 0.3f) * l;
  b.extrudeY(paint, {{-0.5f * l, 0.3f * wr}, {0.5f * l, 0.3f * wr}, {0.5f * l, 0.8f * h}, {0.45f * l, h}, {-0.48f * l, h}, {-0.5f * l, 0.85f * h}}, -0.5f * w, 0.5f * w);
  b.extrudeY(glass, {{0.5f * l - hood, h}, {-0.5f * l + trunk, h}, {-0.5f * l + trunk + 0.15f * l, h + cab}, {0.5f * l - hood - 0.2f * l, h + cab}}, -0.45f * w, 0.45f * w);
  for (int i = 0; i < 4; ++i)
    wheel(b, tyre, hub, V3((i & 1 ? 0.33f : -0.33f) * l, (i & 2 ? 0.47f : -0.47f) * w, wr), wr, 0.22f);
  return b.out;
}

TexturedMesh makeMotorcycle(Rng& rng) {
  Builder b;
  const int frame = b.material(randomMaterial(rng)), tyre = b.material(dark(rng)), chrome = b.material(metal(rng));
  const float wb = rng.uniformf(1.2f, 1.6f), wr = rng.uniformf(0.28f, 0.36f), tw = rng.uniformf(0.05f, 0.1f);
  for (int s = -1; s <= 1; s += 2) {
    b.torus(tyre, V3(s * 0.5f * wb, 0, wr), kWheelPlane, wr - tw, tw, 6.2832f);
    b.cylinder(chrome, V3(s * 0.5f * wb, -0.04f, wr), V3(s * 0.5f * wb, 0.04f, wr), 0.08f, 12);
  }
  const float seat = wr + rng.uniformf(0.4f, 0.6f);
  b.sweep(chrome, {{0.5f * wb, 0, wr}, {0.38f * wb, 0, seat + 0.15f}, {0.3f * wb, 0, seat + 0.25f}}, 0.025f);
  b.sweep(frame, {{-0.5f * wb, 0, wr}, {-0.1f * wb, 0, 0.6f * seat}, {0.3f * wb, 0, seat}}, 0.035f);
  b.ellipsoid(frame, V3(0.12f * wb, 0, seat + 0.05f), V3(rng.uniformf(0.15f, 0.25f), 0.13f, 0.1f));
  b.box(tyre, V3(-0.15f * wb, 0, seat + 0.02f), V3(rng.uniformf(0.3f, 0.5f), 0.22f, 0.06f));
  b.box(chrome, V3(0.02f * wb, 0, 0.75f * wr + 0.1f), V3(rng.uniformf(0.25f, 0.4f), 0.25f, rng.uniformf(0.2f, 0.3f)));
  b.sweep(chrome, {{0.28f * wb, -0.35f, seat + 0.35f}, {0.3f * wb, 0, seat + 0.28f}, {0.28f * wb, 0.35f, seat + 0.35f}}, 0.018f);
  if (rng.chance(0.5)) b.cylinder(chrome, V3(-0.1f * wb, 0.15f, 0.5f * wr), V3(-0.55f * wb, 0.15f, 0.6f * wr), 0.04f, 12);
  return b.out;
}

TexturedMesh makeTrain(Rng& rng) {
  Builder b;
  const int paint = b.material(randomMaterial(rng)), roof = b.material(randomMaterial(rng)), wheelm = b.material(dark(rng));
  Material windows = solid(V3(0.1f, 0.12f, 0.18f), 0.8f, 64.f);
  windows.pattern = Pattern::Stripes;
  windows.color_b = b.out.materials[paint].color_a;
  windows.axis = V3::UnitX();
  windows.frequency = rng.uniformf(1.5f, 4.f);
  const int win = b.material(windows);
  const int cars = rng.integer(1, 3);
  const float cl = rng.uniformf(2.5f, 4.f), w = rng.uniformf(0.8f, 1.1f), h = rng.uniformf(1.0f, 1.5f), gap = 0.15f;
  const float total = cars * cl + (cars - 1) * gap;
  for (int c = 0; c < cars; ++c) {
    const float x0 = -0.5f * total + c * (cl + gap), x1 = x0 + cl;
    const bool front = c == cars - 1;
    const float nose = front ? rng.uniformf(0.2f, 0.8f) : 0.f;
    b.extrudeY(paint, {{x0, 0.25f}, {x1, 0.25f}, {x1, 0.25f + 0.4f * h}, {x1 - nose, 0.25f + h}, {x0, 0.25f + h}}, -0.5f * w, 0.5f * w);
    b.box(win, V3(0.5f * (x0 + x1 - nose), 0, 0.25f + 0.7f * h), V3(cl - nose - 0.2f, w + 0.02f, 0.25f * h));
    b.box(roof, V3(0.5f * (x0 + x1 - nose), 0, 0.27f + h), V3(cl - nose, 0.8f * w, 0.05f));
    for (int a = 0; a < 4; ++a)
      b.cylinder(wheelm, V3(x0 + (a < 2 ? 0.15f : 0.75f) * cl + (a & 1) * 0.1f * cl, -0.45f * w, 0.15f),
                 V3(x0 + (a < 2 ? 0.15f : 0.75f) * cl + (a & 1) * 0.1f * cl, 0.45f * w, 0.15f), 0.15f, 14);
  }
  return b.out;
}

TexturedMesh makeVessel(Rng& rng) {
  Builder b;
  const int hull = b.material(randomMaterial(rng)), deck = b.material(randomMaterial(rng)), cabin = b.material(randomMaterial(rng));
  const float l = rng.uniformf(3.f, 6.f), w = rng.uniformf(0.2f, 0.4f) * l, h = rng.uniformf(0.08f, 0.18f) * l;
  const float bow = rng.uniformf(0.15f, 0.35f) * l;
  std::vector<V2> plan = {{-0.5f * l, -0.4f * w}, {0.5f * l - bow, -0.5f * w}, {0.5f * l, 0.f}, {0.5f * l - bow, 0.5f * w}, {-0.5f * l, 0.4f * w}};
  b.extrudeZ(hull, plan, 0.f, h);
  b.extrudeZ(deck, {{-0.48f * l, -0.38f * w}, {0.48f * l - bow, -0.48f * w}, {0.47f * l, 0.f}, {0.48f * l - bow, 0.48f * w}, {-0.48f * l, 0.38f * w}}, h, h + 0.02f * l);
  const int decks = rng.integer(0, 3);
  float z = h + 0.02f * l, dl = rng.uniformf(0.2f, 0.45f) * l, x = rng.uniformf(-0.3f, 0.05f) * l;
  for (int i = 0; i < decks; ++i, dl *= 0.7f) {
    const float dh = rng.uniformf(0.05f, 0.1f) * l;
    b.box(cabin, V3(x, 0, z + 0.5f * dh), V3(dl, 0.7f * w, dh));
    z += dh;
  }
  if (decks == 0 || rng.chance(0.4)) b.cylinder(deck, V3(0.1f * l, 0, h), V3(0.1f * l, 0, h + rng.uniformf(0.4f, 0.9f) * l), 0.015f * l, 10);
  if (decks > 0 && rng.chance(0.6)) b.frustum(hull, V3(x - 0.2f * dl, 0, z), V3(x - 0.2f * dl, 0, z + 0.12f * l), 0.05f * l, 0.04f * l);
  return b.out;
}

TexturedMesh makeBus(Rng& rng) {
  Builder b;
  const int paint = b.material(randomMaterial(rng)), tyre = b.material(dark(rng)), hub = b.material(metal(rng));
  const int glass = b.material(solid(V3(0.08f, 0.1f, 0.15f), 0.9f, 64.f));
  const float l = rng.uniformf(8.f, 13.f), w = rng.uniformf(2.3f, 2.6f), h = rng.uniformf(2.6f, 4.2f), wr = 0.5f;
  const float round = rng.uniformf(0.05f, 0.3f);
  b.extrudeY(paint, {{-0.5f * l, 0.35f}, {0.5f * l, 0.35f}, {0.5f * l, h - round}, {0.5f * l - round, h}, {-0.5f * l + round, h}, {-0.5f * l, h - round}}, -0.5f * w, 0.5f * w);
  const int bands = h > 3.6f ? 2 : 1;
  for (int k = 0; k < bands; ++k)
    b.box(glass, V3(0.02f * l, 0, 0.35f + (k + 0.6f) * (h - 0.35f) / (bands + 0.3f)), V3(0.9f * l, w + 0.02f, 0.3f * (h - 0.35f) / bands));
  b.box(glass, V3(0.5f * l, 0, 0.6f * h), V3(0.04f, 0.9f * w, 0.35f * h));
  const int axles = l > 11.f ? 3 : 2;
  for (int a = 0; a < axles; ++a)
    for (int s = -1; s <= 1; s += 2)
      wheel(b, tyre, hub, V3(a == 0 ? 0.33f * l : -0.3f * l + (a - 1) * 0.13f * l, s * 0.47f * w, wr), wr, 0.3f);
  return b.out;
}

}  // namespace pcl_gaml::synth::detail
