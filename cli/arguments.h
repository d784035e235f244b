#pragma once
/// @file
/// The command line of the `poincare` tool, parsed with CLI11: which command, which name,
/// and the options, each checked for its form (a value where one is needed, an option the
/// command takes, at most once unless repeatable). What the values mean (a parameter's
/// range, a file that can be written) the commands check (cli.cc, parameters.h).
///
/// Errors are UsageError (exit status 2, found before anything runs; exit_status.h).

#include <string>
#include <vector>

#include "poincare/cli/exit_status.h"

namespace poincare::cli {

/// The commands, for messages ("list, simulate, ...").
extern const char* const kCommandList;
/// True if `name` is one of kCommandList.
bool IsCommand(const std::string& name);

/// A parsed command line.
struct ParsedArgs {
  std::string command;  ///< Empty for `poincare` and `poincare --help`.
  std::string name;     ///< The diagram, the gait, or (help) the command; empty if none.
  std::vector<std::string> sets;    ///< --set P=V, in order.
  std::vector<std::string> params;  ///< --param P=A:B:N, in order.
  std::string params_file;          ///< --params FILE.json.
  bool json = false;
  bool help = false;
  bool verbose = false;
  std::string csv, plot, jacobian;
  int threads = -1;  ///< --threads N; -1 if not given.
};

/// Parses `args` (without the program name). @throws UsageError.
ParsedArgs Parse(const std::vector<std::string>& args);

/// `text` as a finite double; `what` names it in the message ("--set mu=x: 'x' is not a
/// number"). @throws UsageError.
double ParseNumber(const std::string& text, const std::string& what);

}  // namespace poincare::cli
