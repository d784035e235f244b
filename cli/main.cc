// poincare: simulate the built-in diagrams, find and check their limit cycles, sweep their
// parameters, draw their block diagrams. `poincare --help` lists the commands.
#include <iostream>
#include <string>
#include <vector>

#include "poincare/cli/cli.h"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return poincare::cli::RunCli(args, std::cout, std::cerr);
}
