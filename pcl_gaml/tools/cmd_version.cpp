#include <iostream>

#include "cli.h"
#include "commands.h"

namespace gaml_cli {

int runVersion(const std::vector<std::string>& argv) {
  Args args("version", "Prints the pcl_gaml version.");
  if (!args.parse(argv)) return kExitOk;
  std::cout << "pcl_gaml " << GAML_VERSION << "\n";
  return kExitOk;
}

}  // namespace gaml_cli
