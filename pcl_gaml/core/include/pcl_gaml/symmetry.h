#pragma once
/// \file symmetry.h
/// Object symmetries (the rigid transforms of the object frame that leave its surface where
/// it was) and their detection from a mesh. Geometry only: BOP also counts texture (a box
/// printed on one side has no symmetry there), this does not look at colours.
///
/// The representation is BOP's (models_info.json): a list of discrete transforms and a list
/// of continuous ones, each an axis through a point ("offset"). A pose P of a symmetric object
/// is only defined up to them: P and P * S put the same surface in the same place.
///
///   ObjectSymmetry sym = detectSymmetries(model.mesh, model.diameter);
///   for (const Eigen::Isometry3d& s : sym.expand(36)) use(pose.isometry() * s);
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "pcl_gaml/mesh.h"

namespace pcl_gaml {

/// Rotations by any angle about the line through `offset` along `axis` (object coordinates,
/// metres): x -> R(x - offset) + offset. BOP's "symmetries_continuous" entry.
struct ContinuousSymmetry {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit length
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< a point on the axis
  /// The rotation by `angle` (radians) about this axis, as a transform of object coordinates.
  Eigen::Isometry3d transform(double angle) const;
};

/// The symmetries of one object, in object coordinates (metres).
struct ObjectSymmetry {
  /// Discrete symmetries, the identity excluded (BOP's "symmetries_discrete"). With a
  /// continuous symmetry, these are the ones not about its axis (e.g. the flip of a cylinder
  /// capped the same at both ends): every symmetry is a continuous turn times one of these.
  std::vector<Eigen::Isometry3d> discrete;
  std::vector<ContinuousSymmetry> continuous;

  bool empty() const { return discrete.empty() && continuous.empty(); }
  /// A finite set of the symmetries: every continuous one sampled at `continuous_steps`
  /// angles (2 pi k / steps), combined with the discrete ones as BOP's toolkit does
  /// (continuous turn after discrete transform). With two or more continuous axes (a sphere)
  /// only the first two are combined, which already covers every rotation. The identity
  /// comes first when `with_identity`, else it is left out. Throws InvalidInput when
  /// continuous_steps < 1 and there is a continuous symmetry.
  std::vector<Eigen::Isometry3d> expand(int continuous_steps = 36, bool with_identity = false) const;
  /// Throws InvalidInput (naming `what`) when a transform is not a rigid motion (rotation
  /// matrix with det +1 to 1e-4, finite), or an axis is not of unit length (to 1e-4).
  void validate(const std::string& what) const;
  /// One line: "none", or e.g. "continuous about (0, 0, 1) + 1 discrete".
  std::string describe() const;
};

/// Symmetry detection settings. Distances are fractions of the diameter passed to
/// detectSymmetries(). The defaults find exact symmetries of CAD-like meshes (procedural
/// objects, the unit tests' shapes) and the near-symmetries of machined parts; scanned meshes
/// (LineMOD) need tolerance about 0.02 and percentile_tolerance about 0.06.
struct SymmetryDetectionConfig {
  /// Area-weighted surface samples mapped by every candidate transform.
  int samples = 1500;
  unsigned seed = 0;
  /// A candidate is a symmetry when the mapped samples' distances to the surface have a
  /// mean of at most `tolerance` and their `percentile` quantile at most
  /// `percentile_tolerance` (the quantile keeps a small feature, a handle or a notch, from
  /// being averaged away; the mean keeps a uniform small misfit from passing the quantile).
  /// Distances are capped at 2 x percentile_tolerance before the mean is taken.
  double tolerance = 0.01;
  double percentile = 0.95;
  double percentile_tolerance = 0.03;
  /// Discrete orders tried about each candidate axis: 2 .. max_order.
  int max_order = 8;
  /// A continuous symmetry about an axis must pass at these many turns (angles chosen to be
  /// no multiple of 2 pi / n for n <= max_order, so an n-fold shape does not pass).
  int continuous_angles = 4;
  /// Two eigenvalues of the surface's covariance closer than this fraction of the largest
  /// are near-degenerate: their eigenvectors are arbitrary, so the bounding-box axes and the
  /// dominant face normals are tried as axes too.
  double degenerate_eigenvalues = 0.05;
  /// Products of the symmetries found are added (each checked like a candidate) until the
  /// set is closed or holds max_group_size elements (60 is the icosahedron's).
  bool close_group = true;
  int max_group_size = 60;
  /// Two transforms whose rotations differ by less than this (degrees) are the same
  /// symmetry (all found ones fix the centroid). Two half turns about axes a apart differ by
  /// 2a: it must exceed twice the axis error the tolerances let through (a few degrees on a
  /// near-symmetric part) and stay under the 22.5 degrees between the half turns tried about
  /// an 8-fold axis. Turns smaller than 0.75 x 360 / max_order are never taken as discrete
  /// symmetries (such a turn passing is the tolerances' slack).
  double duplicate_angle_deg = 10.0;
};

/// Finds the symmetries of a closed or open triangle mesh (metres) whose largest extent is
/// `diameter`. Candidate axes pass through the area-weighted centroid: the principal axes of
/// the surface (and, for near-degenerate eigenvalues, the bounding-box axes and dominant face
/// normals). About each it tests a continuous symmetry, else the highest order n <= max_order
/// all of whose turns pass, then half turns about axes perpendicular to it (2 n directions
/// per in-plane reference: other candidate axes, the farthest vertex). With close_group,
/// products of what was found are checked and added. Deterministic for a config. Throws
/// InvalidInput on a mesh without faces or area, a non-positive diameter or a bad config.
///
///   SymmetryDetectionConfig cfg;            // defaults: 1% mean, 3% at the 95th percentile
///   ObjectSymmetry s = detectSymmetries(mesh, mesh.diameter(), cfg);
///   bool cylinder = !s.continuous.empty();
ObjectSymmetry detectSymmetries(const TriangleMesh& mesh, double diameter,
                                const SymmetryDetectionConfig& config = {});

/// The distances test of detectSymmetries for one transform: mean and `percentile` quantile
/// of the distances from `transform` applied to area-weighted samples of `mesh` to the mesh
/// surface, in metres (capped at 2 x percentile_tolerance x diameter). For tests and tuning.
struct SymmetryFit {
  double mean = 0.0;
  double quantile = 0.0;
};
SymmetryFit symmetryFit(const TriangleMesh& mesh, double diameter, const Eigen::Isometry3d& transform,
                        const SymmetryDetectionConfig& config = {});

}  // namespace pcl_gaml
