#pragma once
/// @file
/// The command-line tool's registry: the parameters a diagram takes (ParameterSpec), the
/// built model the commands run (CliModel), a diagram's entry (DiagramEntry), a gait's entry
/// (GaitEntry), and the registry that holds them (DiagramRegistry). The commands (cli.h)
/// read only these; every model's own entry is in cli/entries/.
///
/// Units: SI, as each parameter's description says.

#include <functional>
#include <iosfwd>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/framework/context.h"
#include "poincare/framework/simulation_log.h"
#include "poincare/framework/system.h"

namespace poincare::cli {

/// The tool's JSON reports (nlohmann-json; keys keep their insertion order). They are
/// written with DumpJson() (analysis/json.h).
using Json = nlohmann::ordered_json;

/// One parameter a diagram accepts in --set and --param: a number, or one of a list of
/// names (`choices`).
struct ParameterSpec {
  std::string name;            ///< "omega".
  /// A number; for a choice, the index of the default name in `choices`.
  double default_value = 0.0;
  std::string description;     ///< "compression spring frequency [rad/s]".
  /// Valid range [min, max] (or open where `*_open`); infinite: no bound on that side (a
  /// value must be finite all the same).
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
  /// False for a parameter that only takes effect when the diagram is built (an initial
  /// state, the simulation length); --param refuses it.
  bool sweepable = true;
  /// True for a whole number (a count, a 0/1 switch): 0.5 is refused.
  bool integer = false;
  /// Non-empty for a choice: --set NAME=CHOICE takes one of these names, and the value the
  /// model receives is its index (ParameterValues holds numbers). Choices are not sweepable.
  std::vector<std::string> choices{};

  /// Empty if `value` is valid, else why not ("must be < 0", "must be a whole number").
  std::string Check(double value) const;
  /// The range as `list` shows it ("(0, 1000]", "< 0", "[1, 1000], whole"); empty for a
  /// choice or an unbounded number.
  std::string FormatRange() const;
  /// The index of `text` in `choices`, or -1.
  int FindChoice(const std::string& text) const;
  /// The choices, comma-separated ("pid, computed-torque").
  std::string ListChoices() const;
  /// `value` as the user writes it: the choice's name, or the number.
  std::string FormatValue(double value) const;
};

/// The simulate command's memory budget for its log [bytes] (cli.h says how it is used).
inline constexpr double kMaxLogBytes = 1024.0 * 1024.0 * 1024.0;
/// The largest sweep grid, in points.
inline constexpr long long kMaxSweepPoints = 100000;
/// The log's memory per sample of `num_values` values [bytes]: the time (8), the vector
/// (16, plus its heap block of 8 per value and about 16 of allocator overhead).
inline double LogBytesPerSample(int num_values) { return 8.0 + 16.0 + 16.0 + 8.0 * num_values; }
/// The largest duration [s] a run of `num_values` logged values at `samples_per_second` (a
/// measured rate; one per iteration for a map) can have within kMaxLogBytes, with a margin
/// of 4 for runs that step faster than the measured one.
inline double MaxLoggedDuration(int num_values, double samples_per_second) {
  return kMaxLogBytes / (4.0 * LogBytesPerSample(num_values) * samples_per_second);
}

/// Parameter values by name.
using ParameterValues = std::map<std::string, double>;

/// What a model's own simulate report (CliModel::Simulate()) gives the simulate command.
struct CliSimulateReport {
  /// False when the run failed (a fall, a simulator failure): exit status 1 with `message`.
  bool succeeded = false;
  /// One line: the outcome.
  std::string message;
  /// --json: the report as an object (the command adds "command", "diagram", "parameters"
  /// and "succeeded").
  Json json = Json::object();
  /// The text report (several lines).
  std::string text;
  /// gnuplot commands that draw the figures from the CSV file Simulate() wrote (after
  /// `set terminal` and `set output`); empty if the model has no plot.
  std::string plot_commands;
  /// The size of the plot [pixels].
  int plot_width = 900;
  int plot_height = 600;
};

/// A built diagram, ready for the commands.
class CliModel {
 public:
  virtual ~CliModel() = default;
  virtual const System& get_system() const = 0;
  /// A context with the initial state (for simulate) that is also the finder's template.
  virtual std::unique_ptr<Context> MakeContext() const = 0;
  /// The finder's options: the section and its coordinates, warm-up, start.
  virtual LimitCycleFinderOptions MakeFinderOptions() const = 0;
  /// Writes a sweepable parameter into `context` (a context of get_system()).
  virtual void SetParameter(const std::string& name, double value, Context* context) const = 0;
  /// The simulate command's default duration [s].
  virtual double default_duration_sec() const = 0;
  /// Model-specific lines after the limit-cycle report (a phase difference, the closed
  /// forms to compare with), and the same as JSON members of `json`.
  virtual void AddCycleReport(const LimitCycleSummary& summary, std::ostream* out,
                              Json* json) const {
    (void)summary;
    (void)out;
    (void)json;
  }
  /// A model-specific simulate (a run whose report is not a plain state trajectory, such as
  /// a walk with its steps): runs the model as its parameters say, writes its CSV to
  /// `csv_path` unless that is empty, and reports. std::nullopt (the default, which runs
  /// nothing): the generic simulate (the state trajectory for the `duration` parameter).
  virtual std::optional<CliSimulateReport> Simulate(const std::string& csv_path) const {
    (void)csv_path;
    return std::nullopt;
  }
  /// The generic simulate's physical check of a run that the simulator completed: empty if
  /// the run is plausible, else why not, in one line (a ball below the paddle it should
  /// bounce on: a missed impact). `state_log` holds the continuous state at every step,
  /// `final_context` the state at the end. The default accepts every run.
  virtual std::string CheckRun(const SignalLog& state_log, const Context& final_context) const {
    (void)state_log;
    (void)final_context;
    return "";
  }
};

/// A diagram the tool knows by name.
struct DiagramEntry {
  std::string name;         ///< "coupled-hoppers".
  std::string description;  ///< One line.
  std::vector<ParameterSpec> parameters;
  /// Builds the model from values for every parameter (defaults filled in, ranges checked).
  /// May throw std::exception with a message for values the model refuses.
  std::function<std::unique_ptr<CliModel>(const ParameterValues&)> make;
  /// Optional: a check of a combination of values that each parameter's own range cannot
  /// express (2 pi |kappa2| < kappa1); empty if valid, else why not. The tool runs it before
  /// `make` and at every point of a sweep's grid.
  std::function<std::string(const ParameterValues&)> check{};
};

/// What a gait check (GaitEntry::run) gives the gait-check command.
struct CliGaitReport {
  /// False when the gait fails its check: exit status 1 with `message`.
  bool ok = false;
  /// One line: the outcome.
  std::string message;
  /// --json: the report as an object (the command adds "command" and "gait").
  Json json = Json::object();
  /// The text report (a table).
  std::string text;
};

/// A gait the gait-check command knows by name: a nominal gait whose reduced dynamics are
/// checked phase by phase (no parameters).
struct GaitEntry {
  std::string name;         ///< "semiquad".
  std::string description;  ///< One line.
  /// Runs the check. May throw std::exception with a message.
  std::function<CliGaitReport()> run;
};

/// The diagrams and gaits the tool knows. Each model or study registers its own entries
/// (cli/entries/), and RegisterBuiltinEntries() (entries/builtin.h) calls those
/// registrations from one list; the commands know no model by name.
class DiagramRegistry {
 public:
  /// Adds a diagram. @throws std::exception if the name is taken or empty, or `make` is empty.
  void Register(DiagramEntry entry);
  /// Adds a gait. @throws std::exception if the name is taken or empty, or `run` is empty.
  void RegisterGait(GaitEntry entry);
  /// The entry named `name`, or null.
  const DiagramEntry* Find(std::string_view name) const;
  /// The gait named `name`, or null.
  const GaitEntry* FindGait(std::string_view name) const;
  const std::vector<DiagramEntry>& entries() const { return entries_; }
  const std::vector<GaitEntry>& gaits() const { return gaits_; }
  /// The names, comma-separated, for messages.
  std::string ListNames() const;
  /// The gaits' names, comma-separated, for messages ("none" if there is none).
  std::string ListGaitNames() const;

 private:
  std::vector<DiagramEntry> entries_;
  std::vector<GaitEntry> gaits_;
};

}  // namespace poincare::cli
