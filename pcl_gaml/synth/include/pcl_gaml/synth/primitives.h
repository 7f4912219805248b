#pragma once
/// \file primitives.h
/// Closed triangle-mesh primitives the procedural categories are built from. Unit shapes
/// fill the cube [-0.5, 0.5]^3 so that a scaling gives their size directly; all faces are
/// counter-clockwise seen from outside; creases have split vertices (flat shading there).
#include <Eigen/Core>
#include <vector>

#include "pcl_gaml/mesh.h"

namespace pcl_gaml::synth {

/// Unit cube, 24 vertices (flat faces).
TriangleMesh makeBox();
/// Unit cylinder along z (radius 0.5, height 1) with flat caps.
TriangleMesh makeCylinder(int segments = 24);
/// Frustum along z: bottom radius 0.5, top radius 0.5 * top_ratio (0 gives a cone).
TriangleMesh makeFrustum(float top_ratio, int segments = 24);
/// Unit sphere (radius 0.5), smooth.
TriangleMesh makeSphere(int segments = 24, int rings = 12);
/// Torus in the xy plane: ring radius `major`, tube radius `minor`, over `arc` radians
/// starting at +x (2*pi closes it). Real units, not unit-sized.
TriangleMesh makeTorus(float major, float minor, float arc = 6.2831853f, int segments = 24,
                       int sides = 10);
/// Surface of revolution about z of the profile (r, z) points, bottom to top. Profile points
/// with r = 0 close the shape on the axis. `smooth` shares vertices between profile segments.
///   TriangleMesh cup = makeLathe({{0, 0}, {0.04f, 0}, {0.045f, 0.1f}, {0.04f, 0.1f}, ...}, false);
TriangleMesh makeLathe(const std::vector<Eigen::Vector2f>& profile, bool smooth, int segments = 24);
/// Prism: a polygon in the xy plane (star-shaped about its centroid) extruded over
/// z in [-0.5, 0.5]. Real units in xy.
TriangleMesh makeExtrusion(const std::vector<Eigen::Vector2f>& polygon);
/// Tube of `radius` along the polyline `path` (parallel-transported frame), capped.
TriangleMesh makeSweep(const std::vector<Eigen::Vector3f>& path, float radius, int sides = 10);
/// Flips all faces when the (closed) mesh has a negative signed volume.
void orientOutward(TriangleMesh& mesh);

}  // namespace pcl_gaml::synth
