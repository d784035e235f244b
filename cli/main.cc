// poincare: simulate the built-in diagrams, find and check their limit cycles, sweep their
// parameters, draw their block diagrams. `poincare --help` lists the commands.
#include <csignal>
#include <iostream>
#include <string>
#include <vector>

#include "poincare/cli/cli.h"

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) then makes a write fail with EFBIG, which the output files
  // report (the file left as it was, no temporary file), instead of killing the process.
  std::signal(SIGXFSZ, SIG_IGN);
  const std::vector<std::string> args(argv + 1, argv + argc);
  return poincare::cli::RunCli(args, std::cout, std::cerr);
}
