// gaml: the pcl_gaml command-line tool. `gaml --help` lists the subcommands.
#include <iostream>
#include <memory>

#include "cli.h"
#include "pcl_gaml/parallel/communicator.h"

namespace {
void printUsage() {
  std::cout << "usage: gaml <command> [options]\n\ncommands:\n";
  for (const auto& c : gaml_cli::commands())
    std::cout << "  " << c.name << std::string(c.name.size() < 12 ? 12 - c.name.size() : 1, ' ')
              << c.summary << "\n";
  std::cout << "\n`gaml <command> --help` describes a command's options.\n"
               "exit codes: 0 ok, 1 bad input or failure, 2 usage error, 3 object not found\n";
}
}  // namespace

int main(int argc, char** argv) {
  // Under mpirun -np N: one of N processes (MPI_Init); started alone: nothing changes.
  std::unique_ptr<pcl_gaml::parallel::Session> session;
  try {
    session = std::make_unique<pcl_gaml::parallel::Session>(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "gaml: " << e.what() << "\n";
    return gaml_cli::kExitError;
  }
  if (argc < 2) {
    printUsage();
    return gaml_cli::kExitUsage;
  }
  const std::string name = argv[1];
  if (name == "-h" || name == "--help" || name == "help") {
    printUsage();
    return gaml_cli::kExitOk;
  }
  const std::vector<std::string> args(argv + 2, argv + argc);
  const auto& world = pcl_gaml::parallel::Communicator::world();
  for (const auto& c : gaml_cli::commands()) {
    if (c.name != name) continue;
    if (world.distributed() && !c.splits_over_ranks && !world.root()) return gaml_cli::kExitOk;  // rank 0 does it
    return gaml_cli::runGuarded("gaml " + name, [&] { return c.run(args); });
  }
  std::cerr << "gaml: unknown command '" << name << "' (see gaml --help)\n";
  return gaml_cli::kExitUsage;
}
