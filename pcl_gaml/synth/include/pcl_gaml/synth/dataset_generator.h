#pragma once
/// \file dataset_generator.h
/// Writes an MCMS-style BOP dataset: one scene per object (scene_id = obj_id), the object
/// being that scene's only ground-truth entry. Distractors and occluders are anonymous
/// procedural meshes with no model and no scene_gt entry (so imagesOf(obj) only returns the
/// object's own, controlled views, and segmentation treats distractors as background).
/// Every scene is deterministic in (seed, scene_id): results do not depend on the thread
/// count, and a re-run skips scenes that are already complete (resumable).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pcl_gaml/synth/scene.h"
#include "pcl_gaml/synth/user_meshes.h"

namespace pcl_gaml::synth {

struct DatasetConfig {
  std::string out;                      ///< dataset root
  SceneConfig scene;                    ///< preset, camera, depth noise
  std::vector<std::string> categories;  ///< procedural category names
  std::string mesh_dir;                 ///< optional folder of user meshes: one more category, or one per sub-folder
  float mesh_scale = 1.f;               ///< user mesh unit to metres (0.001 for mm)
  UserMeshOptions mesh_options;         ///< how their textures colour them, and their models
  int objects_per_category = 30;
  int images_per_object = 50;
  /// Tracking data: this many more images per scene after the images_per_object random ones
  /// (im_id images_per_object, ...): one room, layout and light (one scene seed), seen by a
  /// camera moving smoothly around the object: its azimuth sweeps `sequence_degrees` over the
  /// sequence and its elevation swings 8 degrees about a drawn one, at a fixed distance.
  /// Up to 6 rooms and paths are drawn until every frame passes the preset's checks (the
  /// object neither occluded nor cut); failing that, the last path's failed frames are
  /// redrawn in another layout, and the sequence jumps there, as a tracker's input can. 0: none.
  int sequence_frames = 0;
  double sequence_degrees = 90.0;
  std::string split = "train";          ///< BOP split folder; also part of the object seeds
  std::uint64_t seed = 0;
  int threads = 0;                      ///< 0 = all cores
  /// Unit of the 16-bit depth PNGs, mm (0.1: up to 6.55 m; 1: up to 65 m, as LineMOD's).
  double depth_scale_mm = 0.1;
  /// Several processes make one dataset (gaml synth under mpirun): this one writes the scenes
  /// of part `part` of `parts` (split by their rendering cost, the same split in every
  /// process); part 0 also writes the models, models_info.json and categories.json. Each scene is a
  /// function of (seed, scene_id), so the files are those one process writes.
  int part = 0;
  int parts = 1;
};

struct DatasetReport {
  int objects = 0;
  int scenes_written = 0;
  int scenes_skipped = 0;  ///< already complete from an earlier run
  int images = 0;          ///< images written by this run
  int scenes = 0;          ///< scenes of this part (all of them with one part)
  /// Objects left out because no valid view of them could be rendered (SceneGenerator's
  /// NotFound: e.g. a flat two-triangle mesh), as "name (id N): reason". Their models are in
  /// models/, but they have no scene; the other objects are as they would be without them.
  std::vector<std::string> unrenderable;
};

class DatasetGenerator {
 public:
  /// Called after every finished scene with (done, total) of this part; may be called from any
  /// worker.
  using Progress = std::function<void(int done, int total)>;

  explicit DatasetGenerator(DatasetConfig config) : config_(std::move(config)) {}
  void setProgressCallback(Progress progress) { progress_ = std::move(progress); }

  /// The dataset's objects (ids 1..N, categories in the configured order, then user meshes).
  /// The split takes part in the seeds, so train and test objects differ.
  std::vector<SynthObject> buildObjects() const;
  /// Writes models, models_info.json, categories.json and every missing scene.
  /// Throws InvalidInput on a bad configuration, IoError when writing fails.
  DatasetReport run();
  /// The same with the objects buildObjects() gave (built once when the caller needs them too).
  DatasetReport run(const std::vector<SynthObject>& objects);

 private:
  /// The sequence_frames views of `obj` (empty without a sequence); throws NotFound.
  std::vector<SynthView> renderSequence(const SceneGenerator& generator, const SynthObject& obj,
                                        const std::vector<TexturedMesh::ConstPtr>& distractors, std::uint64_t seed) const;
  DatasetConfig config_;
  Progress progress_;
};

}  // namespace pcl_gaml::synth
