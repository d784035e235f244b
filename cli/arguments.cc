#include "poincare/cli/arguments.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>

#include <CLI/CLI.hpp>

namespace poincare::cli {

const char* const kCommandList = "list, simulate, limit-cycle, sweep, graph, gait-check, help";

bool IsCommand(const std::string& name) {
  static const std::vector<std::string> kCommands = {"list",  "simulate",   "limit-cycle", "sweep",
                                                     "graph", "gait-check", "help"};
  return std::find(kCommands.begin(), kCommands.end(), name) != kCommands.end();
}

double ParseNumber(const std::string& text, const std::string& what) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (text.empty()) throw UsageError{what + ": the value is empty"};
  if (ec == std::errc::result_out_of_range && ptr == end)
    throw UsageError{what + ": '" + text + "' is out of the range of a double (nonzero magnitudes from about "
                     "4.9e-324 to 1.8e308)"};
  if (ec != std::errc() || ptr != end || std::isnan(value))
    throw UsageError{what + ": '" + text + "' is not a number"};
  if (!std::isfinite(value)) throw UsageError{what + ": '" + text + "' is not finite"};
  return value;
}

namespace {

// The options, what each takes, and which commands take them.
struct OptionSpec {
  const char* name;
  bool takes_value;
  bool repeatable;  // --set and --param; the others may be given once
  std::vector<std::string> commands;
};
const std::vector<OptionSpec>& Options() {
  static const std::vector<OptionSpec> kOptions = {
      {"--set", true, true, {"simulate", "limit-cycle", "sweep", "graph"}},
      {"--params", true, false, {"simulate", "limit-cycle", "sweep", "graph"}},
      {"--param", true, true, {"sweep"}},
      {"--csv", true, false, {"simulate", "sweep"}},
      {"--plot", true, false, {"simulate", "sweep"}},
      {"--jacobian", true, false, {"limit-cycle", "sweep"}},
      {"--threads", true, false, {"limit-cycle", "sweep"}},
      {"--verbose", false, false, {"limit-cycle"}},
      {"--json", false, false, {"list", "simulate", "limit-cycle", "sweep", "gait-check"}},
  };
  return kOptions;
}

const OptionSpec* FindOption(const std::string& name) {
  for (const OptionSpec& o : Options())
    if (name == o.name) return &o;
  return nullptr;
}

// CLI11 reports a value missing at the end of the line as "NAME: 1 required TYPE missing";
// the option's name is what comes before the colon.
std::string OptionOfMissingValue(const std::string& what) {
  const size_t colon = what.find(':');
  return colon == std::string::npos ? std::string() : what.substr(0, colon);
}

}  // namespace

ParsedArgs Parse(const std::vector<std::string>& args) {
  ParsedArgs p;
  if (args.empty()) {
    p.help = true;
    return p;
  }
  if (args[0] == "--help" || args[0] == "-h") {
    p.help = true;
    if (args.size() > 1)
      throw UsageError{"unexpected argument '" + args[1] + "' after " + args[0]};
    return p;
  }
  p.command = args[0];
  if (!IsCommand(p.command))
    throw UsageError{"unknown command '" + p.command + "'; the commands are " + kCommandList};

  // One CLI11 app per command: its options, the help flag and one positional name; anything
  // else is left over (allow_extras) and reported below with what it is.
  CLI::App app("poincare " + p.command, "poincare");
  app.set_help_flag();  // the tool's own --help text (cli.cc)
  app.allow_extras();
  std::map<std::string, CLI::Option*> options;
  for (const OptionSpec& o : Options()) {
    if (std::find(o.commands.begin(), o.commands.end(), p.command) == o.commands.end()) continue;
    CLI::Option* option = o.takes_value ? app.add_option(o.name) : app.add_flag(o.name);
    if (o.takes_value) option->expected(1);
    option->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    options[o.name] = option;
  }
  CLI::Option* help = app.add_flag("-h,--help");
  CLI::Option* name = app.add_option("name")->expected(1);
  std::vector<std::string> reversed(args.rbegin(), args.rend() - 1);  // CLI11's order
  try {
    app.parse(reversed);
  } catch (const CLI::ArgumentMismatch& e) {
    const std::string option = OptionOfMissingValue(e.what());
    throw UsageError{option.empty() ? std::string(e.what()) : "option " + option + " needs a value"};
  } catch (const CLI::ParseError& e) {
    throw UsageError{p.command + ": " + e.what()};
  }
  p.help = help->count() > 0;
  if (name->count() > 0) {
    p.name = name->results().front();
    if (p.name.empty()) throw UsageError{"an empty argument where a name was expected"};
  }
  for (const std::string& extra : app.remaining()) {
    if (extra.size() < 2 || extra[0] != '-') {
      throw UsageError{"unexpected argument '" + extra + "' (the " +
                       (p.command == "help" ? "command" : "diagram") + " is '" + p.name + "')"};
    }
    const std::string option = extra.substr(0, extra.find('='));
    throw UsageError{FindOption(option) != nullptr
                         ? "option " + option + " is not used by '" + p.command + "'"
                         : "unknown option '" + option + "'; see 'poincare " + p.command +
                               " --help'"};
  }
  for (const auto& [option_name, option] : options) {
    const OptionSpec& spec = *FindOption(option_name);
    const std::vector<std::string>& values = option->results();
    if (values.empty()) continue;
    if (!spec.repeatable && values.size() > 1)
      throw UsageError{"option " + option_name + " is given twice"};
    for (const std::string& value : values) {
      if (!spec.takes_value && value != "true")
        throw UsageError{"option " + option_name + " takes no value"};
      if (spec.takes_value && value.empty())
        throw UsageError{"option " + option_name + " needs a value; it is empty"};
    }
  }
  auto value_of = [&](const char* option_name) {
    const auto it = options.find(option_name);
    return it == options.end() || it->second->results().empty() ? std::string()
                                                                : it->second->results().front();
  };
  auto values_of = [&](const char* option_name) {
    const auto it = options.find(option_name);
    return it == options.end() ? std::vector<std::string>() : it->second->results();
  };
  p.sets = values_of("--set");
  p.params = values_of("--param");
  p.params_file = value_of("--params");
  p.csv = value_of("--csv");
  p.plot = value_of("--plot");
  p.jacobian = value_of("--jacobian");
  p.json = !value_of("--json").empty();
  p.verbose = !value_of("--verbose").empty();
  const std::string threads = value_of("--threads");
  if (!threads.empty()) {
    const double n = ParseNumber(threads, "--threads");
    if (n != std::floor(n) || n < 1 || n > 1024)
      throw UsageError{"--threads " + threads + ": must be an integer from 1 to 1024"};
    p.threads = static_cast<int>(n);
  }
  if (p.command == "help" && !p.name.empty() && !IsCommand(p.name))
    throw UsageError{"help: unknown command '" + p.name + "'; the commands are " + kCommandList};
  return p;
}

}  // namespace poincare::cli
