#pragma once
/// \file scene.h
/// MCMS-style scene presets:
///  - toy: one object, random orientation, on a procedural background image;
///  - pbr: the object resting on the floor of a textured room with four distractors, random
///    lighting, camera orbiting over a range of distances and elevations; the object is
///    neither occluded nor truncated (checked on the rendered masks, else resampled);
///  - occlusion: as pbr, plus one floating occluder between camera and object, placed by
///    bisection so that visib_fract lies in [0.80, 0.95] (checked on the final masks).
#include <cstdint>
#include <string>
#include <vector>

#include "pcl_gaml/pose.h"
#include "pcl_gaml/rgbd_frame.h"
#include "pcl_gaml/synth/categories.h"
#include "pcl_gaml/synth/depth_noise.h"

namespace pcl_gaml::synth {

enum class Preset { Toy, Pbr, Occlusion };
/// "toy" / "pbr" / "occlusion"; throws InvalidInput otherwise.
Preset parsePreset(const std::string& name);
std::string presetName(Preset preset);

struct SceneConfig {
  Preset preset = Preset::Pbr;
  CameraIntrinsics camera = CameraIntrinsics::mcmsDefault();
  DepthNoiseConfig noise;
  int distractors = 4;          ///< pbr/occlusion: objects besides the queried one
  /// pbr/occlusion: how many of the distractors stand right beside the queried object (a gap
  /// of 1-40% of its diameter), rescaled to 0.5-1.0 x its size, so that they share the image
  /// with it (the others stand 0.55-1.6 x (diameter + 0.3 m) away, mostly out of view). The
  /// query stays unoccluded in pbr. Training data with them teaches the segmentation to tell
  /// the object from a look-alike neighbour by the context, not by being in the middle.
  int near_distractors = 0;
  /// pbr/occlusion: copies of the queried object per image, drawn in [min_copies, max_copies]
  /// (instance data: `gaml synth --copies 2,3`). The first is the query, under the preset's
  /// rules; each other stands beside one already placed (a gap of 1-40% of its diameter, its
  /// own yaw), is in view without touching the border and at least half visible, and has its
  /// own ground truth (SynthView::more_copies).
  int min_copies = 1;
  int max_copies = 1;
  float min_distance = 1.5f;    ///< camera distance range, in object diameters
  float max_distance = 2.8f;
  /// pbr/occlusion: the object's size in the image instead of its distance. When
  /// max_object_pixels > 0 the camera distance is drawn so that the object's diameter
  /// projects to [min_object_pixels, max_object_pixels] pixels (f * diameter / z, f the mean
  /// focal length), and the camera is turned so that the object's centre lands on a random
  /// pixel at least half its projection from every border: a real camera that is not aimed
  /// at the object (LineMOD: 640x480, objects of 60-200 px among clutter). The room grows
  /// with the distance. 0: the distance range above and the object near the image centre.
  float min_object_pixels = 0.f;
  float max_object_pixels = 0.f;
  float min_elevation_deg = 15.f;
  float max_elevation_deg = 70.f;
  float min_visib = 0.80f;      ///< occlusion preset's visib_fract range
  float max_visib = 0.95f;
  int max_attempts = 60;        ///< resampling budget before the scene is simplified
};

/// Another copy of the queried object in a view.
struct CopyView {
  Pose object_to_camera;
  cv::Mat visible_mask, full_mask;  ///< as SynthView's
  double visib_fract = 0.0;
};

/// One rendered image of the queried object.
struct SynthView {
  RgbdFrame frame;
  Pose object_to_camera;
  cv::Mat visible_mask;  ///< CV_8UC1 255 where the object is visible
  cv::Mat full_mask;     ///< CV_8UC1 255 where it projects when rendered alone
  int visible_pixels = 0;
  int full_pixels = 0;
  double visib_fract = 0.0;
  std::vector<CopyView> more_copies;  ///< with SceneConfig::max_copies > 1
  /// Layouts drawn until this view passed the preset's checks (1: the seed's first).
  int attempts = 0;
};

/// A requested viewing direction, in the object's frame as it rests on the floor (its mesh's
/// z axis up): the camera looks at the object from `elevation_deg` above its base plane and
/// from `azimuth_deg` about its z axis, counted from its +x axis. Camera distance, aim,
/// lighting and distractors are still drawn from the scene's seed.
struct ViewDirection {
  double elevation_deg = 30.0;
  double azimuth_deg = 0.0;
};

class SceneGenerator {
 public:
  explicit SceneGenerator(SceneConfig config = {}) : config_(std::move(config)) {}
  const SceneConfig& config() const { return config_; }

  /// Renders one view of `query`; distractors (pbr, occlusion) are drawn from
  /// `distractors` at their own size and get no ground truth. Deterministic in `seed`. Throws NotFound when no valid view
  /// was found within the attempt budget (e.g. a camera too small for the object).
  ///   SynthView view = SceneGenerator({Preset::Toy}).render(mug, {}, 17);
  /// With `direction` (optional) the camera looks from there instead of a random elevation
  /// and azimuth (toy: the object keeps its mesh's orientation, seen from that direction).
  SynthView render(const SynthObject& query, const std::vector<TexturedMesh::ConstPtr>& distractors,
                   std::uint64_t seed, const ViewDirection* direction = nullptr) const;

 private:
  SceneConfig config_;
};

}  // namespace pcl_gaml::synth
