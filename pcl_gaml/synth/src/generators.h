#pragma once
// Internal: the part builder and the per-category generators (one function per category).
#include <vector>

#include "pcl_gaml/synth/primitives.h"
#include "pcl_gaml/synth/rng.h"
#include "pcl_gaml/synth/textured_mesh.h"

namespace pcl_gaml::synth::detail {

using V3 = Eigen::Vector3f;
using V2 = Eigen::Vector2f;

/// Random appearance helpers: a saturated colour, a random pattern, metals and darks.
V3 randomColor(Rng& rng, float sat_lo = 0.25f, float sat_hi = 0.9f, float val_lo = 0.3f, float val_hi = 0.95f);
Material randomMaterial(Rng& rng);
Material solid(const V3& color, float specular = 0.2f, float shininess = 16.f);
Material metal(Rng& rng);
Material dark(Rng& rng);

/// Places primitives in object coordinates (metres, z up, x forward) with a material each.
struct Builder {
  TexturedMesh out;
  int material(const Material& m);
  void box(int mat, const V3& center, const V3& size, float yaw = 0.f);
  /// Box rotated by `pitch` about the y axis (roof panels, screens).
  void tiltedBox(int mat, const V3& center, const V3& size, float pitch);
  void cylinder(int mat, const V3& a, const V3& b, float radius, int segments = 20);
  void frustum(int mat, const V3& a, const V3& b, float radius_a, float radius_b, int segments = 20);
  void ellipsoid(int mat, const V3& center, const V3& radii);
  /// Torus arc; `R` rotates its local xy plane into place.
  void torus(int mat, const V3& center, const Eigen::Matrix3f& R, float major, float minor, float arc);
  void lathe(int mat, const V3& base, const std::vector<V2>& profile, bool smooth);
  /// Polygon in the xy plane extruded over z in [z0, z1].
  void extrudeZ(int mat, const std::vector<V2>& polygon, float z0, float z1);
  /// Side profile in the xz plane (given as (x, z)) extruded over y in [y0, y1].
  void extrudeY(int mat, const std::vector<V2>& profile, float y0, float y1);
  void sweep(int mat, const std::vector<V3>& path, float radius);
};

// furniture.cpp
TexturedMesh makeChair(Rng& rng);
TexturedMesh makeTable(Rng& rng);
TexturedMesh makeBed(Rng& rng);
TexturedMesh makeBench(Rng& rng);
TexturedMesh makeBookshelf(Rng& rng);
TexturedMesh makeCabinet(Rng& rng);
TexturedMesh makeSofa(Rng& rng);
TexturedMesh makePiano(Rng& rng);
// vehicles.cpp
TexturedMesh makeAirplane(Rng& rng);
TexturedMesh makeCar(Rng& rng);
TexturedMesh makeMotorcycle(Rng& rng);
TexturedMesh makeTrain(Rng& rng);
TexturedMesh makeVessel(Rng& rng);
TexturedMesh makeBus(Rng& rng);
// containers.cpp
TexturedMesh makeBag(Rng& rng);
TexturedMesh makeBasket(Rng& rng);
TexturedMesh makeBathtub(Rng& rng);
TexturedMesh makeBirdhouse(Rng& rng);
TexturedMesh makeMug(Rng& rng);
TexturedMesh makePillow(Rng& rng);
TexturedMesh makeHelmet(Rng& rng);
TexturedMesh makeCap(Rng& rng);
// electronics.cpp
TexturedMesh makeCamera(Rng& rng);
TexturedMesh makeWasher(Rng& rng);
TexturedMesh makeLaptop(Rng& rng);
TexturedMesh makeRemote(Rng& rng);
TexturedMesh makeEarphone(Rng& rng);
TexturedMesh makePrinter(Rng& rng);

}  // namespace pcl_gaml::synth::detail
