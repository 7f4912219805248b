// gaml: the pcl_gaml command-line tool. `gaml --help` lists the subcommands.
#include <iostream>

#include "cli.h"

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
  for (const auto& c : gaml_cli::commands())
    if (c.name == name) return gaml_cli::runGuarded("gaml " + name, [&] { return c.run(args); });
  std::cerr << "gaml: unknown command '" << name << "' (see gaml --help)\n";
  return gaml_cli::kExitUsage;
}
