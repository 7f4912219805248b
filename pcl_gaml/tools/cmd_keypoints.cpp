#include "cli.h"
#include "commands.h"

namespace gaml_cli {
int runKeypoints(const std::vector<std::string>& argv) {
  Args args("keypoints", "Not yet available.");
  if (!args.parse(argv)) return kExitOk;
  return kExitError;
}
}  // namespace gaml_cli
