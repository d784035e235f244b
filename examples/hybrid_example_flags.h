#pragma once
// Shared by the seed-000 examples (single_hopper, coupled_hoppers, juggler): a small
// command-line parser whose errors are one line, and the gnuplot runner of the command-line
// tool (cli/gnuplot_runner.h).

#include <cstdio>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "poincare/cli/gnuplot_runner.h"
#include "poincare/framework/output_file.h"
#include "poincare/framework/simulation_log.h"

namespace poincare::examples {

using cli::GnuplotQuote;
using cli::PlotWithGnuplot;
using cli::TemporaryFile;
using cli::TemporaryFolder;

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
/// (std::invalid_argument) exits with status 2 and any other exception with 1, each said
/// on stderr as "program: ...".
inline int RunExampleMain(const char* program, int (*do_main)(int, char**), int argc,
                          char** argv) {
  try {
    return CheckStandardOutput(program, do_main(argc, argv));
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 1;
  }
}

}  // namespace poincare::examples
