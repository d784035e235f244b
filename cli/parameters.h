#pragma once
/// @file
/// A diagram's parameter values from the command line: the defaults of its ParameterSpecs,
/// then a JSON parameter file (--params FILE.json: an object of parameter name -> value, a
/// number, or a choice's name as a string), then --set NAME=VALUE. Each value is checked
/// against its spec; a parameter may be given once (in the file or with --set). Errors are
/// UsageError (arguments.h) naming the option, the file, the parameter and what was
/// expected.

#include <map>
#include <string>
#include <vector>

#include "poincare/cli/registry.h"

namespace poincare::cli {

/// The values and, per parameter given on the command line, where ("--set kb=-1",
/// "--params p.json").
struct GivenValues {
  ParameterValues values;
  std::map<std::string, std::string> origin;
};

/// The values of every parameter of `entry` (see the file comment). `params_file` empty:
/// no file. @throws UsageError.
GivenValues ParseParameterValues(const DiagramEntry& entry, const std::vector<std::string>& sets,
                                 const std::string& params_file);

/// The spec named `name` in `entry`, or null.
const ParameterSpec* FindSpec(const DiagramEntry& entry, const std::string& name);
/// The parameters' names, comma-separated, for messages.
std::string ParameterNames(const DiagramEntry& entry);
/// "NAME=..." -> NAME. @throws UsageError naming `option` and the `form` expected.
std::string OptionName(const std::string& option, const std::string& text, const char* form);

}  // namespace poincare::cli
