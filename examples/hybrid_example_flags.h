#pragma once
// Shared by the examples: their command-line flags (on CLI11) whose errors are one line,
// their main() with the tool's exit statuses (cli/exit_status.h), and the gnuplot runner of
// the command-line tool (cli/gnuplot_runner.h).

#include <cstdio>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "poincare/cli/exit_status.h"
#include "poincare/cli/gnuplot_runner.h"
#include "poincare/framework/output_file.h"
#include "poincare/framework/simulation_log.h"

namespace poincare::examples {

using cli::GnuplotQuote;
using cli::PlotWithGnuplot;
using cli::TemporaryFile;
using cli::TemporaryFolder;

/// Flags of the form --name VALUE, --name=VALUE or --name (a switch), parsed with CLI11.
/// Unknown flags, missing values and unparsable numbers throw cli::UsageError (exit status 2
/// in RunExampleMain()) with a one-line message. A flag given twice keeps its last value.
class Flags {
 public:
  Flags(int argc, char** argv, const std::map<std::string, bool>& known /* name -> takes value */,
        std::string usage)
      : usage_(std::move(usage)) {
    CLI::App app;
    app.set_help_flag();  // the example's own usage line
    app.allow_extras();   // reported below, with what they are
    std::map<std::string, CLI::Option*> options;
    for (const auto& [name, takes_value] : known) {
      CLI::Option* option = takes_value ? app.add_option("--" + name)->expected(1)
                                        : app.add_flag("--" + name);
      options[name] = option->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    }
    CLI::Option* help = app.add_flag("-h,--help");
    try {
      app.parse(argc, argv);
    } catch (const CLI::ArgumentMismatch& e) {
      // A value missing at the end: CLI11 says "--NAME: 1 required TEXT missing".
      const std::string what = e.what();
      Fail("flag '" + what.substr(0, what.find(':')) + "' needs a value");
    } catch (const CLI::ParseError& e) {
      Fail(e.what());
    }
    help_ = help->count() > 0;
    for (const std::string& extra : app.remaining()) {
      if (extra.rfind("--", 0) != 0) Fail("unexpected argument '" + extra + "'");
      Fail("unknown flag '" + extra.substr(0, extra.find('=')) + "'");
    }
    for (const auto& [name, option] : options) {
      if (option->count() == 0) continue;
      const std::string value = option->results().back();
      if (!known.at(name) && value != "true") Fail("flag '--" + name + "' takes no value");
      values_[name] = known.at(name) ? value : std::string();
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
    cli::ThrowUsageError(what, " (see --help)");
  }

 private:
  std::string usage_;
  bool help_ = false;
  std::map<std::string, std::string> values_;
};

/// True once a requested plot could not be made. The example still prints its report
/// (nothing computed is lost) and CheckStandardOutput() then makes the exit status 1.
inline bool& PlotFailed() {
  static bool failed = false;
  return failed;
}

/// Says on stderr why the plot `output` was not written, and records it in PlotFailed().
inline void ReportPlotFailure(const std::string& output, std::string why) {
  if (!why.empty() && why.back() == '.') why.pop_back();
  std::fprintf(stderr, "--plot %s: %s; no plot written.\n", output.c_str(), why.c_str());
  PlotFailed() = true;
}

/// Writes a data file of the plot `output` at `path` (through an OutputFile, so a failed
/// write is seen) with `write`. Returns false, after ReportPlotFailure(), if it failed.
inline bool WritePlotData(const std::string& output, const std::string& path,
                          const std::function<void(std::ostream&)>& write) {
  try {
    OutputFile file(path, "the plot's data");
    write(file.stream());
    file.Commit();
    return true;
  } catch (const std::exception& e) {
    ReportPlotFailure(output, e.what());
    return false;
  }
}

/// Draws `commands` (a gnuplot script without `set terminal` and `set output`; every file
/// name in it quoted with GnuplotQuote()) into `output`, whose extension chooses the format
/// (gnuplot_runner.h). Returns false, after ReportPlotFailure(), if it could not.
inline bool RunGnuplot(const std::string& output, const std::string& commands, int width,
                       int height) {
  const std::string why = PlotWithGnuplot(output, commands, width, height);
  if (!why.empty()) ReportPlotFailure(output, why);
  return why.empty();
}

/// Writes, per sample of `log`, its time and the elements `columns` of the sample, one line
/// each: a plot's data.
inline void WriteLogColumns(std::ostream& out, const SignalLog& log, std::initializer_list<int> columns) {
  for (int i = 0; i < log.num_samples(); ++i) {
    out << log.times()[i];
    for (int c : columns) out << ' ' << log.sample(i)[c];
    out << '\n';
  }
}

/// `status`, or 1 if the standard output failed (a full disk, a closed pipe), which it says
/// on stderr as "program: ...", or if a requested plot could not be made (PlotFailed()).
/// Flushes std::cout first; for the end of main().
inline int CheckStandardOutput(const char* program, int status) {
  std::cout.flush();
  if (std::cout) return status == 0 && PlotFailed() ? 1 : status;
  std::fprintf(stderr, "%s: writing the standard output failed; the report is incomplete.\n",
               program);
  return status == 0 ? 1 : status;
}

/// The whole of an example's main(): `do_main`, then CheckStandardOutput(). A usage error
/// (cli::UsageError, from Flags::Fail()) exits with status 2 and any other exception with 1,
/// each said on stderr as "program: ..." (cli/exit_status.h, as the command-line tool does).
inline int RunExampleMain(const char* program, int (*do_main)(int, char**), int argc,
                          char** argv) {
  try {
    return CheckStandardOutput(program, do_main(argc, argv));
  } catch (const std::exception&) {
    return cli::ReportCurrentException(program, std::cerr);
  }
}

}  // namespace poincare::examples
