#include "cli.h"
#include "commands.h"

namespace gaml_cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"keypoints", "compute the 9 canonical keypoints of meshes (BOP models folder or PLY files)", runKeypoints},
      {"synth", "generate an MCMS-style synthetic BOP dataset (toy, pbr, occlusion) on the CPU", runSynth, true},
#ifdef GAML_WITH_LEARN
      {"demo", "the main job: few-shot pose of never-seen objects with the shipped model", runDemo},
      {"register", "context views of an object -> an object embedding file", runRegister},
      {"estimate", "poses of a registered object in a frame or a dataset split -> BOP CSV", runEstimate, true},
      {"track", "follow a registered object through a sequence of frames (a BOP scene in image order)", runTrack},
      {"eval", "few-shot evaluation on a split: ADD/ADD-S tables, CSV, bar chart, overlays", runEval, true},
      {"bench", "speed of the pipeline by stage, against a baseline measured in the same run", runBench},
      {"crops", "training-scale crops cut from camera frames, as the pipeline zooms a found region", runCrops},
      {"train", "meta-train a GAML (gnn) or Vanilla-ML (mlp) model on a BOP dataset", runTrain, true},
#endif
      {"version", "print the version and the libraries it was built with", runVersion},
  };
  return table;
}

}  // namespace gaml_cli
