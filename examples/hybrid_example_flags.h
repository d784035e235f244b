#pragma once
// Shared by the seed-000 examples (single_hopper, coupled_hoppers, juggler): a small
// command-line parser whose errors are one line, and the gnuplot runner of gnuplot_runner.h.

#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "gnuplot_runner.h"

namespace poincare::examples {

/// Flags of the form --name VALUE or --name (a switch). Unknown flags, missing values and
/// unparsable numbers throw std::invalid_argument with a one-line message.
class Flags {
 public:
  Flags(int argc, char** argv, const std::map<std::string, bool>& known /* name -> takes value */,
        std::string usage)
      : usage_(std::move(usage)) {
    for (int i = 1; i < argc; ++i) {
      std::string arg = argv[i];
      if (arg == "--help" || arg == "-h") {
        help_ = true;
        continue;
      }
      if (arg.rfind("--", 0) != 0) Fail("unexpected argument '" + arg + "'");
      std::string name = arg.substr(2), value;
      const auto eq = name.find('=');
      if (eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      const auto it = known.find(name);
      if (it == known.end()) Fail("unknown flag '--" + name + "'");
      if (it->second && eq == std::string::npos) {
        if (i + 1 >= argc) Fail("flag '--" + name + "' needs a value");
        value = argv[++i];
      } else if (!it->second && eq != std::string::npos) {
        Fail("flag '--" + name + "' takes no value");
      }
      values_[name] = value;
    }
  }
  bool help() const { return help_; }
  const std::string& usage() const { return usage_; }
  bool Has(const std::string& name) const { return values_.count(name) > 0; }
  std::string GetString(const std::string& name, const std::string& fallback = "") const {
    const auto it = values_.find(name);
    return it == values_.end() ? fallback : it->second;
  }
  double GetDouble(const std::string& name, double fallback) const {
    const auto it = values_.find(name);
    if (it == values_.end()) return fallback;
    try {
      std::size_t used = 0;
      const double v = std::stod(it->second, &used);
      if (used != it->second.size()) throw std::invalid_argument("");
      return v;
    } catch (const std::exception&) {
      Fail("flag '--" + name + "' needs a number, got '" + it->second + "'");
    }
  }
  int GetInt(const std::string& name, int fallback) const {
    const auto it = values_.find(name);
    if (it == values_.end()) return fallback;
    try {
      std::size_t used = 0;
      const int v = std::stoi(it->second, &used);
      if (used != it->second.size()) throw std::invalid_argument("");
      return v;
    } catch (const std::exception&) {
      Fail("flag '--" + name + "' needs an integer, got '" + it->second + "'");
    }
  }
  [[noreturn]] void Fail(const std::string& what) const {
    throw std::invalid_argument(what + " (see --help)");
  }

 private:
  std::string usage_;
  bool help_ = false;
  std::map<std::string, std::string> values_;
};

/// Draws `commands` (a gnuplot script without `set terminal` and `set output`; every file
/// name in it quoted with GnuplotQuote()) into `output`, whose extension chooses the format
/// (gnuplot_runner.h). Returns false, saying why on stderr, if it could not.
inline bool RunGnuplot(const std::string& output, const std::string& commands, int width,
                       int height) {
  const std::string why = PlotWithGnuplot(output, commands, width, height);
  if (!why.empty()) std::fprintf(stderr, "--plot %s: %s; no plot written.\n", output.c_str(), why.c_str());
  return why.empty();
}

/// `status`, or 1 if the standard output failed (a full disk, a closed pipe), which it says
/// on stderr as "program: ...". Flushes std::cout first; for the end of main().
inline int CheckStandardOutput(const char* program, int status) {
  std::cout.flush();
  if (std::cout) return status;
  std::fprintf(stderr, "%s: writing the standard output failed; the report is incomplete.\n",
               program);
  return status == 0 ? 1 : status;
}

}  // namespace poincare::examples
