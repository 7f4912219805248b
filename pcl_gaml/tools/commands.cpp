#include "cli.h"
#include "commands.h"

namespace gaml_cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"keypoints", "compute the 9 canonical keypoints of meshes (BOP models folder or PLY files)", runKeypoints},
      {"synth", "generate an MCMS-style synthetic BOP dataset (toy, pbr, occlusion) on the CPU", runSynth},
#ifdef GAML_WITH_LEARN
      {"train", "meta-train a GAML (gnn) or Vanilla-ML (mlp) model on a BOP dataset", runTrain},
#endif
      {"version", "print the version and the libraries it was built with", runVersion},
  };
  return table;
}

}  // namespace gaml_cli
