// Furniture categories: chair, table, bed, bench, bookshelf, cabinet, sofa, piano.
#include <cmath>

#include "generators.h"

namespace pcl_gaml::synth::detail {
namespace {
/// Four legs under a w x d footprint, either round or square.
void legs(Builder& b, Rng& rng, int mat, float w, float d, float h, float inset) {
  const bool round = rng.chance(0.5);
  const float t = rng.uniformf(0.02f, 0.05f);
  for (int i = 0; i < 4; ++i) {
    const float x = (i & 1 ? 1 : -1) * (0.5f * w - inset), y = (i & 2 ? 1 : -1) * (0.5f * d - inset);
    if (round) b.frustum(mat, V3(x, y, 0), V3(x, y, h), t * rng.uniformf(0.5f, 1.f), t);
    else b.box(mat, V3(x, y, 0.5f * h), V3(t, t, h));
  }
}
}  // namespace

TexturedMesh makeChair(Rng& rng) {
  Builder b;
  const int wood = b.material(randomMaterial(rng)), seat = b.material(randomMaterial(rng));
  const float w = rng.uniformf(0.38f, 0.6f), d = rng.uniformf(0.38f, 0.6f), h = rng.uniformf(0.35f, 0.5f);
  const float st = rng.uniformf(0.03f, 0.09f), back = rng.uniformf(0.3f, 0.6f);
  legs(b, rng, wood, w, d, h, 0.03f);
  b.box(seat, V3(0, 0, h + 0.5f * st), V3(w, d, st));
  const int slats = rng.integer(0, 4);
  if (slats == 0) b.box(seat, V3(-0.5f * d + 0.02f, 0, h + st + 0.5f * back), V3(0.04f, w, back));
  for (int i = 0; i < slats; ++i) {
    const float y = -0.5f * w + 0.03f + (w - 0.06f) * (slats == 1 ? 0.5f : float(i) / float(slats - 1));
    b.box(wood, V3(-0.5f * d + 0.02f, y, h + st + 0.5f * back), V3(0.03f, 0.04f, back));
  }
  if (slats > 0) b.box(wood, V3(-0.5f * d + 0.02f, 0, h + st + back), V3(0.04f, w, 0.06f));
  if (rng.chance(0.35))
    for (int s = -1; s <= 1; s += 2) b.box(wood, V3(0, s * 0.5f * w, h + st + 0.2f), V3(d, 0.04f, 0.04f));
  return b.out;
}

TexturedMesh makeTable(Rng& rng) {
  Builder b;
  const int top = b.material(randomMaterial(rng)), leg = b.material(randomMaterial(rng));
  const float w = rng.uniformf(0.6f, 1.6f), d = rng.uniformf(0.5f, 1.0f), h = rng.uniformf(0.4f, 0.8f);
  const float t = rng.uniformf(0.02f, 0.07f);
  if (rng.chance(0.3)) {  // round pedestal table
    b.cylinder(top, V3(0, 0, h - t), V3(0, 0, h), 0.5f * d, 32);
    b.cylinder(leg, V3(0, 0, 0), V3(0, 0, h - t), rng.uniformf(0.03f, 0.08f));
    b.frustum(leg, V3(0, 0, 0), V3(0, 0, 0.05f), rng.uniformf(0.15f, 0.3f) * d, 0.05f);
    return b.out;
  }
  b.box(top, V3(0, 0, h - 0.5f * t), V3(w, d, t));
  legs(b, rng, leg, w, d, h - t, rng.uniformf(0.02f, 0.1f));
  if (rng.chance(0.4)) b.box(top, V3(0, 0, 0.25f * h), V3(0.85f * w, 0.85f * d, 0.5f * t));
  return b.out;
}

TexturedMesh makeBed(Rng& rng) {
  Builder b;
  const int frame = b.material(randomMaterial(rng)), sheet = b.material(randomMaterial(rng));
  const int pillow = b.material(solid(randomColor(rng, 0.f, 0.3f, 0.7f, 1.f)));
  const float l = rng.uniformf(1.8f, 2.2f), w = rng.uniformf(0.9f, 1.9f), fh = rng.uniformf(0.15f, 0.4f);
  const float mh = rng.uniformf(0.15f, 0.3f), head = rng.uniformf(0.4f, 1.0f);
  b.box(frame, V3(0, 0, 0.5f * fh), V3(l, w, fh));
  b.box(sheet, V3(0.02f, 0, fh + 0.5f * mh), V3(l - 0.08f, w - 0.06f, mh));
  b.box(frame, V3(-0.5f * l, 0, 0.5f * (fh + head)), V3(0.06f, w, fh + head));
  if (rng.chance(0.5)) b.box(frame, V3(0.5f * l, 0, 0.5f * (fh + 0.3f * head)), V3(0.06f, w, fh + 0.3f * head));
  const int pillows = w > 1.3f ? 2 : 1;
  for (int i = 0; i < pillows; ++i)
    b.ellipsoid(pillow, V3(-0.5f * l + 0.3f, pillows == 1 ? 0.f : (i ? 0.25f : -0.25f) * w, fh + mh + 0.05f),
                V3(0.15f, std::min(0.3f, 0.4f * w / pillows), 0.07f));
  return b.out;
}

TexturedMesh makeBench(Rng& rng) {
  Builder b;
  const int seat = b.material(randomMaterial(rng)), frame = b.material(rng.chance(0.5) ? metal(rng) : randomMaterial(rng));
  const float l = rng.uniformf(1.0f, 2.0f), d = rng.uniformf(0.3f, 0.55f), h = rng.uniformf(0.35f, 0.5f);
  const int slats = rng.integer(1, 5);
  for (int i = 0; i < slats; ++i)
    b.box(seat, V3(0, -0.5f * d + (i + 0.5f) * d / slats, h), V3(l, 0.9f * d / slats, 0.04f));
  if (rng.chance(0.5)) {
    for (int s = -1; s <= 1; s += 2) b.box(frame, V3(s * 0.42f * l, 0, 0.5f * h), V3(0.05f, d, h));
  } else {
    legs(b, rng, frame, l, d, h - 0.02f, 0.05f);
  }
  if (rng.chance(0.5)) b.box(seat, V3(0, -0.5f * d, h + 0.25f), V3(l, 0.04f, rng.uniformf(0.15f, 0.4f)));
  return b.out;
}

TexturedMesh makeBookshelf(Rng& rng) {
  Builder b;
  const int wood = b.material(randomMaterial(rng));
  int books[3];
  for (int& m : books) m = b.material(solid(randomColor(rng)));
  const float w = rng.uniformf(0.5f, 1.4f), d = rng.uniformf(0.2f, 0.4f), h = rng.uniformf(0.8f, 2.0f);
  const int shelves = rng.integer(2, 6);
  for (int s = -1; s <= 1; s += 2) b.box(wood, V3(0, s * 0.5f * w, 0.5f * h), V3(d, 0.03f, h));
  if (rng.chance(0.7)) b.box(wood, V3(-0.5f * d, 0, 0.5f * h), V3(0.01f, w, h));
  const float gap = h / shelves;
  for (int i = 0; i <= shelves; ++i) b.box(wood, V3(0, 0, std::min(h - 0.015f, i * gap + 0.015f)), V3(d, w, 0.03f));
  for (int i = 0; i < shelves; ++i) {
    float y = -0.5f * w + 0.03f;
    const float end = y + rng.uniformf(0.2f, 1.f) * (w - 0.06f);
    while (y < end) {
      const float bw = rng.uniformf(0.02f, 0.06f), bh = rng.uniformf(0.5f, 0.85f) * gap;
      b.box(books[rng.integer(0, 2)], V3(0.05f, y + 0.5f * bw, i * gap + 0.03f + 0.5f * bh), V3(0.8f * d, bw, bh));
      y += bw + 0.003f;
    }
  }
  return b.out;
}

TexturedMesh makeCabinet(Rng& rng) {
  Builder b;
  const int body = b.material(randomMaterial(rng)), front = b.material(randomMaterial(rng)), knob = b.material(metal(rng));
  const float w = rng.uniformf(0.4f, 1.2f), d = rng.uniformf(0.35f, 0.6f), h = rng.uniformf(0.5f, 1.6f);
  const float foot = rng.chance(0.5) ? rng.uniformf(0.05f, 0.15f) : 0.f;
  if (foot > 0.f) legs(b, rng, body, w, d, foot, 0.04f);
  b.box(body, V3(0, 0, foot + 0.5f * h), V3(d, w, h));
  const bool drawers = rng.chance(0.5);
  const int rows = drawers ? rng.integer(2, 5) : 1, cols = drawers ? 1 : rng.integer(1, 2);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const float cw = w / cols, ch = h / rows;
      const V3 center(0.5f * d + 0.01f, -0.5f * w + (c + 0.5f) * cw, foot + (r + 0.5f) * ch);
      b.box(front, center, V3(0.02f, cw - 0.02f, ch - 0.02f));
      const V3 k = center + V3(0.01f, drawers ? 0.f : (c ? -0.4f : 0.4f) * cw, 0.f);
      b.cylinder(knob, k, k + V3(0.03f, 0, 0), 0.012f, 10);
    }
  return b.out;
}

TexturedMesh makeSofa(Rng& rng) {
  Builder b;
  const int fabric = b.material(randomMaterial(rng)), cushion = b.material(randomMaterial(rng));
  const float l = rng.uniformf(1.2f, 2.4f), d = rng.uniformf(0.7f, 1.0f), sh = rng.uniformf(0.3f, 0.45f);
  const float arm = rng.uniformf(0.1f, 0.25f), bh = rng.uniformf(0.3f, 0.6f);
  b.box(fabric, V3(0, 0, 0.5f * sh), V3(d, l, sh));
  b.box(fabric, V3(-0.5f * d + 0.1f, 0, sh + 0.5f * bh), V3(0.2f, l, bh));
  for (int s = -1; s <= 1; s += 2)
    b.box(fabric, V3(0, s * (0.5f * l - 0.5f * arm), sh + 0.12f), V3(d, arm, 0.24f));
  const int n = rng.integer(1, 3);
  const float cl = (l - 2 * arm) / n;
  for (int i = 0; i < n; ++i)
    b.box(cushion, V3(0.08f, -0.5f * l + arm + (i + 0.5f) * cl, sh + 0.06f), V3(d - 0.25f, cl - 0.02f, 0.12f));
  return b.out;
}

TexturedMesh makePiano(Rng& rng) {
  Builder b;
  const int body = b.material(rng.chance(0.6) ? dark(rng) : randomMaterial(rng));
  Material keys = solid(V3(0.95f, 0.95f, 0.92f));
  keys.pattern = Pattern::Stripes;
  keys.color_b = V3(0.05f, 0.05f, 0.05f);
  keys.axis = V3::UnitY();
  keys.frequency = 45.f;
  const int key = b.material(keys);
  const float w = rng.uniformf(1.2f, 1.6f), kh = rng.uniformf(0.65f, 0.75f);
  if (rng.chance(0.5)) {  // upright
    const float h = rng.uniformf(1.0f, 1.4f), d = rng.uniformf(0.35f, 0.6f);
    b.box(body, V3(-0.15f, 0, 0.5f * h), V3(d, w, h));
    b.box(key, V3(0.5f * d - 0.05f, 0, kh), V3(0.25f, 0.95f * w, 0.05f));
    for (int s = -1; s <= 1; s += 2) b.box(body, V3(0.5f * d - 0.05f, s * 0.47f * w, 0.5f * kh), V3(0.25f, 0.05f, kh));
    return b.out;
  }
  const float len = rng.uniformf(1.4f, 2.4f);  // grand: curved case on three legs
  std::vector<V2> plan = {{0.f, -0.5f * w}, {0.f, 0.5f * w}, {-0.6f * len, 0.5f * w}};
  for (int i = 0; i <= 8; ++i) {
    const float a = 3.1416f * i / 8.f;
    plan.emplace_back(-0.6f * len - 0.4f * len * std::sin(a), 0.5f * w * std::cos(a) * 0.9f);
  }
  b.extrudeZ(body, plan, kh - 0.05f, kh + 0.25f);
  b.box(key, V3(0.12f, 0, kh), V3(0.25f, 0.95f * w, 0.05f));
  for (const V2& p : {V2(-0.1f, 0.4f * w), V2(-0.1f, -0.4f * w), V2(-0.85f * len, 0.f)})
    b.cylinder(body, V3(p.x(), p.y(), 0), V3(p.x(), p.y(), kh - 0.05f), 0.04f);
  b.tiltedBox(body, V3(-0.5f * len, 0.f, kh + 0.45f), V3(0.8f * len, 0.85f * w, 0.02f), -0.45f);
  return b.out;
}

}  // namespace pcl_gaml::synth::detail
