#pragma once
/// \file mesh_views.h
/// Context views of an object rendered from its mesh alone, for registering an object of
/// which a user has a CAD model or a scan but no annotated RGB-D views. The views are made
/// as the training data is (SceneGenerator's pbr room: textured floor and walls, distractors,
/// random lighting, the same depth noise), from directions spread evenly over the part of the
/// view sphere the targets are expected in, so masks, depth and poses are exact.
#include <cstdint>
#include <vector>

#include "pcl_gaml/annotated_view.h"
#include "pcl_gaml/object_model.h"
#include "pcl_gaml/synth/depth_noise.h"
#include "pcl_gaml/synth/scene.h"

namespace pcl_gaml::synth {

struct MeshViewsConfig {
  /// Context views to render (the models were meta-trained on 2-8).
  int views = 8;
  /// The camera of the expected targets. A camera larger than the training scale is fine:
  /// GamlPoseEstimation::setContext zooms each view to it around the object.
  CameraIntrinsics camera = CameraIntrinsics::mcmsDefault();
  /// Viewing directions, spread evenly over this band of elevations above the object's base
  /// plane (the mesh's z axis is up, and it rests on its lowest point, as in the training
  /// data; BOP and LineMOD models are so): a spherical Fibonacci lattice, its turn about z
  /// drawn from `seed`. At most 85 degrees.
  float min_elevation_deg = 15.f;
  float max_elevation_deg = 70.f;
  /// The mesh's up direction, in its own frame: the object rests on the floor with this up.
  /// Its z axis by default (BOP, LineMOD, the training data); glTF and many OBJ files are y-up.
  /// The views' poses stay in the mesh's own frame whatever it is.
  Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  /// Camera distance in object diameters (SceneConfig::min/max_distance), or with
  /// max_object_pixels > 0 the object's size in the image (SceneConfig::min/max_object_pixels).
  float min_distance = 1.5f;
  float max_distance = 2.8f;
  float min_object_pixels = 0.f;
  float max_object_pixels = 0.f;
  /// Procedural distractors in the room (SceneConfig::distractors).
  int distractors = 4;
  /// Depth noise of the views; set it as the expected targets have it.
  DepthNoiseConfig noise;
  std::uint64_t seed = 0;
};

/// Renders `config.views` context views of `object` (its mesh in object coordinates, metres;
/// vertex colours when it has them, else plain grey). Poses, visible masks (the object is
/// never occluded) and depth are exact; views are deterministic in `config.seed`.
/// Throws InvalidInput on an object without triangles or diameter, or a bad config; NotFound
/// when the camera cannot show the object whole (e.g. far too small a camera).
///
///   ObjectModel part = ...;  // loadUserMesh + updateFromMesh(true)
///   std::vector<AnnotatedView> views = renderMeshViews(part);
///   estimator.setContext(views, part);
std::vector<AnnotatedView> renderMeshViews(const ObjectModel& object, const MeshViewsConfig& config = {});

/// The directions renderMeshViews looks from (elevation ascending through the band, azimuths
/// a golden-angle spiral turned by `turn_deg`).
std::vector<ViewDirection> spreadViewDirections(int n, float min_elevation_deg, float max_elevation_deg,
                                                double turn_deg);

}  // namespace pcl_gaml::synth
