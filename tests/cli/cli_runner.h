#pragma once
// Runs the command-line tool (cli/) in the test's process, for the CLI suites.
#include <sstream>
#include <string>
#include <vector>

#include "poincare/cli/cli.h"

namespace poincare::testing_cli {

/// What one run of the tool gave: its exit status and both streams.
struct CliRun {
  int status;
  std::string out;
  std::string err;
};

/// RunCli() on the built-in diagrams with `args`.
inline CliRun Cli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int status = cli::RunCli(args, out, err);
  return {status, out.str(), err.str()};
}

}  // namespace poincare::testing_cli
