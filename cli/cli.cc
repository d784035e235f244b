#include "poincare/cli/cli.h"

#include <signal.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>
#include <thread>

#include "poincare/analysis/json.h"
#include "poincare/analysis/parameter_sweep.h"
#include "poincare/cli/arguments.h"
#include "poincare/cli/entries/builtin.h"
#include "poincare/cli/gnuplot_runner.h"
#include "poincare/cli/parameters.h"
#include "poincare/framework/error.h"
#include "poincare/framework/graphviz.h"
#include "poincare/framework/output_file.h"
#include "poincare/framework/simulator.h"
#include "poincare/framework/system_names.h"

namespace poincare::cli {

namespace {

constexpr const char* kUsage =
    "usage: poincare COMMAND [NAME] [OPTIONS]\n"
    "\n"
    "Simulate the built-in diagrams, find and check their limit cycles, sweep their\n"
    "parameters, and draw their block diagrams.\n"
    "\n"
    "commands:\n"
    "  list                      the diagrams and their parameters\n"
    "  simulate NAME             run the diagram and report its final state and events\n"
    "  limit-cycle NAME          find its limit cycle: period, fixed point, multipliers\n"
    "  sweep NAME --param P=A:B:N   the limit cycle over a grid of parameter values\n"
    "  graph NAME                the block diagram as Graphviz DOT\n"
    "  gait-check GAIT           a gait's reduced dynamics, phase by phase\n"
    "  help [COMMAND]            this text, or a command's\n"
    "\n"
    "Run 'poincare COMMAND --help' for a command's options. Exit status: 0 on success, 1 if\n"
    "the command ran and failed (no cycle found, a run stopped early, an output that could\n"
    "not be written), 2 for a usage error (found before anything runs), 130 or 143 for a\n"
    "sweep stopped by SIGINT or SIGTERM (its computed points are written).\n";

std::string CommandUsage(const DiagramRegistry& registry, const std::string& command) {
  const std::string set =
      "  --set P=V        set parameter P (see 'poincare list'); repeatable\n"
      "  --params FILE    parameters from a JSON object of name -> value, such as\n"
      "                   {\"kb\": -1.5, \"controller\": \"pid\"}; with --set, each given once\n";
  if (command == "list")
    return "usage: poincare list [--json]\n\nLists the diagrams, their parameters and defaults.\n";
  if (command == "simulate")
    return "usage: poincare simulate NAME [--set P=V]... [--params FILE] [--csv FILE] [--plot FILE]\n"
           "                         [--json]\n\n"
           "Simulates the diagram for its 'duration' parameter (seconds; for the maps, "
           "iterations)\nand reports the final state and the events.\n\n" + set +
           "  --csv FILE       write the sampled state (or the map's output) as CSV\n"
           "  --plot FILE      plot it with gnuplot (FILE.png, FILE.svg or FILE.pdf)\n"
           "  --json           print one JSON object instead of text\n";
  if (command == "limit-cycle")
    return "usage: poincare limit-cycle NAME [--set P=V]... [--params FILE]\n"
           "                            [--jacobian fd|variational] [--threads N] [--verbose]\n"
           "                            [--json]\n\n"
           "Finds the diagram's limit cycle as a fixed point of its return map and reports "
           "the\nperiod, the fixed point, the multipliers and the stability verdict, next to "
           "the\nclosed forms of the seed where there are any.\n\n" + set +
           "  --jacobian M     central differences (fd, default) or variational equations\n"
           "  --threads N      threads for the central differences' columns (default 1)\n"
           "  --verbose        the full report, with the Jacobian and Ceres' own report\n"
           "  --json           print one JSON object: converged, period, fixed_point,\n"
           "                   multipliers [{re, im}], spectral_radius, stable, iterations,\n"
           "                   simulations, ...\n";
  if (command == "sweep")
    return "usage: poincare sweep NAME --param P=START:STOP:COUNT [--param ...] [--set P=V]...\n"
           "                      [--params FILE] [--threads N] [--jacobian fd|variational] [--csv FILE]\n"
           "                      [--plot FILE] [--json]\n\n"
           "Finds the limit cycle at every point of a grid of parameter values (the product of\n"
           "the --param axes, the last fastest), each point starting from the previous cycle;\n"
           "the diagram is built at the grid's first point.\n\n"
           "  --param P=A:B:N  sweep parameter P over N values from A to B; repeatable\n" + set +
           "  --threads N      parallel threads (default: all cores)\n"
           "  --jacobian M     fd (default) or variational\n"
           "  --csv FILE       write the table as CSV\n"
           "  --plot FILE      plot the spectral radius against the first parameter (gnuplot;\n"
           "                   .png, .svg or .pdf)\n"
           "  --json           print one JSON object\n";
  if (command == "gait-check") {
    std::string text =
        "usage: poincare gait-check GAIT [--json]\n\n"
        "Runs a gait's reduced dynamics phase by phase and prints, per phase, where theta and\n"
        "theta' start and end, the duration, the smallest normal force, the largest friction\n"
        "ratio and |I|.\n\n"
        "  --json           print one JSON object: phases [{phase, theta_start,\n"
        "                   thetadot_start, theta_end, thetadot_end, duration,\n"
        "                   min_normal_force, max_abs_integral, ...}], ok, message\n\n"
        "gaits:\n";
    for (const GaitEntry& g : registry.gaits()) text += "  " + g.name + "\n      " + g.description + "\n";
    return text;
  }
  if (command == "graph")
    return "usage: poincare graph NAME [--set P=V]... [--params FILE]\n\nPrints the block diagram as Graphviz "
           "DOT (render with: dot -Tsvg -o d.svg).\n" + set;
  return kUsage;
}

// Runs the entry's check of a combination of values; `where` says which values.
void CheckCombination(const DiagramEntry& entry, const ParameterValues& values,
                      const std::string& where) {
  if (!entry.check) return;
  const std::string why = entry.check(values);
  if (!why.empty()) throw UsageError{where + ": " + why};
}

std::unique_ptr<CliModel> MakeModel(const DiagramEntry& entry, const ParameterValues& values) {
  CheckCombination(entry, values, "diagram '" + entry.name + "'");
  try {
    return entry.make(values);
  } catch (const std::exception& e) {
    throw UsageError{"diagram '" + entry.name + "' refuses these parameters: " + e.what()};
  }
}

std::string DescribeValues(const DiagramEntry& entry, const ParameterValues& values) {
  std::string out;
  for (const ParameterSpec& s : entry.parameters) {
    if (s.name == "duration") continue;
    out += (out.empty() ? "" : ", ") + s.name + " = " + s.FormatValue(values.at(s.name));
  }
  return out;
}

// A parameter's value as JSON: the choice's name, or the number.
Json ValueToJson(const ParameterSpec& spec, double value) {
  return spec.choices.empty() ? Json(value) : Json(spec.FormatValue(value));
}

Json ValuesToJson(const DiagramEntry& entry, const ParameterValues& values) {
  Json out = Json::object();
  for (const ParameterSpec& s : entry.parameters) out[s.name] = ValueToJson(s, values.at(s.name));
  return out;
}

// The text rows of a diagram's parameters, for list and --help.
std::string FormatParameters(const DiagramEntry& entry) {
  std::ostringstream out;
  for (const ParameterSpec& s : entry.parameters) {
    out << "      " << std::left << std::setw(10) << s.name << std::right << " " << std::setw(8)
        << s.FormatValue(s.default_value) << "  " << s.description;
    if (!s.choices.empty()) out << " (one of: " << s.ListChoices() << ")";
    const std::string range = s.FormatRange();
    if (!range.empty()) out << " {" << range << "}";
    out << (s.sweepable ? "" : " (not sweepable)") << "\n";
  }
  return out.str();
}

// Draws `commands` into `output` with gnuplot (gnuplot_runner.h); throws RunError
// with gnuplot's last message line if it fails.
void Plot(const std::string& output, const std::string& commands, int width = 900,
          int height = 600) {
  const std::string why = PlotWithGnuplot(output, commands, width, height);
  if (!why.empty()) throw RunError{"--plot " + output + ": " + why};
}

// The checks of the output options made before anything is computed: a plot format from
// the extension, gnuplot, files that can be written, --csv and --plot not the same file.
void CheckOutputs(const ParsedArgs& args) {
  for (const auto& [option, path] : {std::pair<std::string, std::string>{"--csv", args.csv},
                                     {"--plot", args.plot}}) {
    if (path.empty()) continue;
    // Refused here, not after the run: a name with a line break cannot go into the plot's
    // gnuplot script, and is no name to give a file.
    for (char c : path)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
        throw UsageError{option + " '" + path.substr(0, 80) + "': the file name contains a "
                         "control character (a line break?); give a name without one"};
    const std::string why = CheckOutputPath(path);
    if (!why.empty()) throw UsageError{option + " " + path + ": " + why};
  }
  if (args.plot.empty()) return;
  if (GnuplotTerminal(args.plot).empty())
    throw UsageError{"--plot " + args.plot + ": the format is chosen from the extension: " +
                     GnuplotFormats()};
  if (!args.csv.empty()) {
    namespace fs = std::filesystem;
    // The same after normalisation (./a.png, a link to it), or the same file (a hard link).
    auto normal = [](const std::string& path) {
      std::error_code ec;
      const fs::path absolute = fs::absolute(path, ec);
      const fs::path canonical = fs::weakly_canonical(absolute, ec);
      return (ec ? absolute : canonical).lexically_normal();
    };
    std::error_code ec;
    const bool same = normal(args.csv) == normal(args.plot) ||
                      (fs::exists(args.csv, ec) && fs::exists(args.plot, ec) &&
                       fs::equivalent(args.csv, args.plot, ec));
    if (same)
      throw UsageError{"--csv " + args.csv + " and --plot " + args.plot +
                       " are the same file; the plot would overwrite the data"};
  }
  if (!HaveGnuplot())
    throw RunError{"--plot " + args.plot +
                   ": gnuplot is not installed (Debian: apt-get install gnuplot-nox)"};
}

// ------------------------------------------------------------------------------------------
int CommandList(const DiagramRegistry& registry, const ParsedArgs& args, std::ostream& out) {
  if (args.json) {
    Json list = Json::array();
    for (const DiagramEntry& e : registry.entries()) {
      Json params = Json::array();
      for (const ParameterSpec& s : e.parameters) {
        Json param = {{"name", s.name},
                      {"default", ValueToJson(s, s.default_value)},
                      {"description", s.description},
                      {"sweepable", s.sweepable}};
        if (!s.choices.empty()) param["choices"] = s.choices;
        params.push_back(std::move(param));
      }
      list.push_back({{"name", e.name}, {"description", e.description}, {"parameters", params}});
    }
    out << DumpJson(Json{{"diagrams", list}}) << "\n";
    return 0;
  }
  for (const DiagramEntry& e : registry.entries())
    out << e.name << "\n    " << e.description << "\n" << FormatParameters(e);
  return 0;
}

// SIGINT and SIGTERM during a sweep or a simulation: the handler records the signal and asks
// the run to stop (ParameterSweepOptions::stop, the simulator's stop predicate); a sweep's
// points in progress finish and the computed ones are written, a simulation writes nothing;
// temporary files are removed, and the tool exits with 128 + the signal. The handler is
// installed with SA_RESETHAND, so a second signal takes its default action (ends the process
// at once).
std::atomic<bool> g_stop_requested{false};
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void OnStopSignal(int signal_number) {
  g_stop_signal = signal_number;
  g_stop_requested.store(true);
}

class StopSignalGuard {
 public:
  StopSignalGuard() {
    g_stop_requested.store(false);
    g_stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = OnStopSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
    // A signal the tool was started ignoring (a background job's SIGINT) stays ignored.
    if (old_int_.sa_handler == SIG_IGN) sigaction(SIGINT, &old_int_, nullptr);
    if (old_term_.sa_handler == SIG_IGN) sigaction(SIGTERM, &old_term_, nullptr);
  }
  ~StopSignalGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignalGuard(const StopSignalGuard&) = delete;
  StopSignalGuard& operator=(const StopSignalGuard&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

// A run stopped by a signal: exit status 128 + the signal.
struct Interrupted {
  int signal_number;
  std::string message;
};

const char* SignalName(int signal_number) { return signal_number == SIGTERM ? "SIGTERM" : "SIGINT"; }

// The simulate command for a model with its own report (CliModel::Simulate()); true if the
// model has one.
bool SimulateWithModelReport(const DiagramEntry& entry, const ParameterValues& values,
                             const CliModel& model, const ParsedArgs& args, std::ostream& out) {
  // A plot without --csv draws from a temporary CSV (removed on every way out).
  std::optional<TemporaryFile> scratch;
  std::string data = args.csv;
  if (data.empty() && !args.plot.empty()) {
    scratch.emplace(TemporaryFolder(), ".csv");
    data = scratch->path();
  }
  std::optional<CliSimulateReport> report;
  {
    // The model's run cannot be stopped part-way: a signal is held until it returns (a second
    // one ends the process), so that the temporary files are removed.
    const StopSignalGuard signals;
    try {
      report = model.Simulate(data);
    } catch (const std::exception& e) {
      throw RunError{"simulate " + entry.name + ": " + e.what()};
    }
    if (g_stop_signal != 0)
      throw Interrupted{g_stop_signal, "simulate " + entry.name + ": stopped by " +
                                           SignalName(g_stop_signal) + " after the run" +
                                           (args.csv.empty() ? "" : "; " + args.csv + " was written")};
  }
  if (!report.has_value()) return false;
  if (!args.plot.empty()) {
    if (report->plot_commands.empty())
      throw RunError{"--plot " + args.plot + ": diagram '" + entry.name + "' has no plot"};
    Plot(args.plot, report->plot_commands, report->plot_width, report->plot_height);
  }
  if (args.json) {
    report->json["command"] = "simulate";
    report->json["diagram"] = entry.name;
    report->json["parameters"] = ValuesToJson(entry, values);
    report->json["succeeded"] = report->succeeded;
    out << DumpJson(report->json) << "\n";
  } else {
    out << "poincare simulate " << entry.name << " (" << DescribeValues(entry, values) << ")\n"
        << report->text;
    if (!args.csv.empty()) out << "  wrote " << args.csv << "\n";
    if (!args.plot.empty()) out << "  plotted " << args.plot << "\n";
  }
  if (!report->succeeded) throw RunError{"simulate " + entry.name + ": " + report->message};
  return true;
}

int CommandSimulate(const DiagramEntry& entry, const ParsedArgs& args, std::ostream& out) {
  const ParameterValues values = ParseParameterValues(entry, args.sets, args.params_file).values;
  CheckOutputs(args);
  const std::unique_ptr<CliModel> model = MakeModel(entry, values);
  if (SimulateWithModelReport(entry, values, *model, args, out)) return 0;
  const System& system = model->get_system();
  const double duration = values.count("duration") ? values.at("duration")
                                                   : model->default_duration_sec();
  // The limit-cycle tools' tolerances, with Dormand-Prince 5(4) rather than their DOP853: the
  // log keeps every step, and DOP853's steps (about 8 times longer at 1e-12) would make a
  // coarse table and plot of the trajectory.
  SimulatorOptions options = MakeLimitCycleSimulatorOptions();
  options.scheme = IntegrationScheme::kDormandPrince;
  options.guard_samples_per_step = SimulatorOptions().guard_samples_per_step;
  Simulator simulator(system, model->MakeContext(), options);
  const bool continuous = system.num_continuous_states() > 0;
  int port_log = -1;
  if (continuous) {
    simulator.EnableStateLogging();
  } else if (system.num_output_ports() > 0) {
    port_log = simulator.AddLoggedPort(system.get_output_port(0));
  }
  auto get_log = [&]() -> const SignalLog& {
    return continuous ? simulator.get_state_log()
                      : (port_log >= 0 ? simulator.get_signal_log(port_log)
                                       : simulator.get_state_log());
  };
  // The log's memory budget (cli.h): a run that outgrows it stops here rather than in
  // std::bad_alloc.
  const int num_logged = static_cast<int>(get_log().column_names().size());
  const long long max_samples =
      static_cast<long long>(kMaxLogBytes / LogBytesPerSample(num_logged));
  bool over_budget = false;
  const StopSignalGuard signals;
  simulator.set_stop_predicate([&](const Context&) {
    over_budget = get_log().num_samples() >= max_samples;
    return over_budget || g_stop_requested.load();
  });
  const double t0 = simulator.get_context().get_time();
  SimulatorStatus status;
  try {
    status = simulator.AdvanceTo(t0 + duration);
  } catch (const std::exception& e) {
    throw RunError{"simulate " + entry.name + ": the run stopped: " + e.what()};
  }
  if (g_stop_signal != 0) {
    std::ostringstream why;
    why << "simulate " << entry.name << ": stopped by " << SignalName(g_stop_signal)
        << " at t = " << simulator.get_context().get_time() << " s; nothing written";
    throw Interrupted{g_stop_signal, why.str()};
  }
  if (over_budget) {
    std::ostringstream why;
    why.precision(6);
    why << "simulate " << entry.name << ": the run's log reached " << max_samples
        << " samples (the limit of " << kMaxLogBytes / (1024.0 * 1024.0 * 1024.0)
        << " GiB) at t = " << simulator.get_context().get_time() << " s of " << t0 + duration
        << " s; shorten duration";
    throw RunError{why.str()};
  }
  const SignalLog& log = get_log();
  std::map<std::string, int> by_guard;
  const std::string root_path = system.GetPathName();
  for (const EventRecord& e : simulator.get_event_log().records())
    ++by_guard[JoinSystemPath(GetRelativeName(e.system_path, root_path), e.guard_name)];
  std::vector<std::string> names = log.column_names();
  Eigen::VectorXd final_values = log.num_samples() > 0 ? log.sample(log.num_samples() - 1)
                                                       : simulator.get_context().CopyContinuousStateVector();
  // A run the simulator completed may still have left the model's physics (a ball through
  // its paddle): the model's own check turns it into a failure.
  std::string message = status.FormatMessage();
  bool ok = status.succeeded();
  if (ok) {
    const std::string why = model->CheckRun(simulator.get_state_log(), simulator.get_context());
    if (!why.empty()) {
      ok = false;
      message = why;
    }
  }
  if (!args.csv.empty()) {
    try {
      log.WriteCsv(args.csv);
    } catch (const std::exception& e) {
      throw RunError{std::string("--csv: ") + e.what()};
    }
  }
  if (!args.plot.empty()) {
    std::optional<TemporaryFile> scratch;
    std::string data = args.csv;
    if (data.empty()) {
      scratch.emplace(TemporaryFolder(), ".csv");
      data = scratch->path();
      log.WriteCsv(data);
    }
    std::ostringstream script;
    script << "set datafile separator ','\nset key outside\nset xlabel 'time [s]'\n"
           << "set title " << GnuplotQuote(entry.name + ": " + DescribeValues(entry, values)) << "\n"
           << "plot ";
    for (size_t c = 0; c < names.size(); ++c)
      script << (c ? ", " : "") << GnuplotQuote(data) << " using 1:" << c + 2 << " with "
             << (continuous ? "lines" : "linespoints") << " title " << GnuplotQuote(names[c]);
    script << "\n";
    Plot(args.plot, script.str());
  }
  if (args.json) {
    Json state = Json::object();
    for (size_t c = 0; c < names.size(); ++c) state[names[c]] = final_values[c];
    Json events = Json::object();
    for (const auto& [name, count] : by_guard) events[name] = count;
    const Json report = {{"command", "simulate"},
                         {"diagram", entry.name},
                         {"parameters", ValuesToJson(entry, values)},
                         {"succeeded", ok},
                         {"status", to_string(status.reason())},
                         {"message", message},
                         {"final_time", simulator.get_context().get_time()},
                         {"final_state", state},
                         {"events", static_cast<int>(simulator.get_event_log().size())},
                         {"events_by_guard", events}};
    out << DumpJson(report) << "\n";
  } else {
    out << "poincare simulate " << entry.name << " (" << DescribeValues(entry, values) << ")\n"
        << "  " << message << "\n"
        << "  events: " << simulator.get_event_log().size() << "\n";
    for (const auto& [name, count] : by_guard) out << "    " << std::setw(6) << count << "  " << name << "\n";
    out << "  final " << (continuous ? "state" : "output") << " at t = "
        << simulator.get_context().get_time() << " s:\n";
    out.precision(12);
    for (size_t c = 0; c < names.size(); ++c)
      out << "    " << std::left << std::setw(28) << names[c] << std::right << " " << final_values[c] << "\n";
    if (!args.csv.empty()) out << "  wrote " << args.csv << "\n";
    if (!args.plot.empty()) out << "  plotted " << args.plot << "\n";
  }
  if (!ok) throw RunError{"simulate " + entry.name + ": " + message};
  return 0;
}

JacobianMethod ParseJacobian(const std::string& text) {
  if (text.empty() /* not given */ || text == "fd" || text == "central-differences") return JacobianMethod::kCentralDifferences;
  if (text == "variational") return JacobianMethod::kVariational;
  throw UsageError{"--jacobian " + text + ": expected fd or variational"};
}

void PrintCycleReport(const DiagramEntry& entry, const ParameterValues& values,
                      const CliModel& model, const LimitCycleSummary& s, std::ostream& out) {
  out << "poincare limit-cycle " << entry.name << " (" << DescribeValues(entry, values) << ")\n";
  out << s.BriefReport() << "\n";
  const bool cycle = s.converged || s.termination_type == LimitCycleTermination::kUnstable;
  if (!cycle) return;
  std::ostringstream o;
  o.precision(12);
  o << "  period            " << s.period_sec << " s\n"
    << "  residual          |P(x) - x| = " << std::setprecision(3) << s.residual_norm << " after "
    << s.num_iterations << " iterations, " << s.num_simulations << " simulations, "
    << s.wall_time_sec << " s\n"
    << std::setprecision(12) << "  fixed point       on the section, node 0\n";
  for (int i = 0; i < s.fixed_point.size(); ++i)
    o << "    " << std::left << std::setw(24) << s.coordinate_names[i] << std::right << " "
      << s.fixed_point[i] << "\n";
  o << "  multipliers       eigenvalues of the return-map Jacobian (" << to_string(s.jacobian_method)
    << ")\n";
  const double floor = 1e-6 * std::max(1.0, s.spectral_radius);
  int num_small = 0;
  for (int i = 0; i < s.multipliers.size(); ++i) {
    const std::complex<double> m = s.multipliers[i];
    if (i > 0 && std::abs(m) < floor) {
      ++num_small;
      continue;
    }
    std::ostringstream value;
    value.precision(10);
    value << m.real();
    if (std::abs(m.imag()) > 1e-13) value << (m.imag() < 0 ? " - " : " + ") << std::abs(m.imag()) << "i";
    o << "    " << std::setw(2) << i + 1 << "  " << std::left << std::setw(34) << value.str()
      << std::right << " |mu| = " << std::setprecision(10) << std::abs(m) << "\n";
  }
  if (num_small > 0)
    o << "    " << (num_small == 1 ? std::to_string(s.multipliers.size())
                           : std::to_string(s.multipliers.size() - num_small + 1) + "-" +
                                 std::to_string(s.multipliers.size()))
      << "  |mu| < " << std::setprecision(3) << floor
      << " (coordinates fixed by the others on the section)\n";
  if (s.monodromy_matrix.size() > 0) {
    o << "  Floquet           trivial multiplier " << std::setprecision(10) << s.trivial_multiplier.real()
      << " (along the flow), nontrivial:";
    for (int i = 0; i < s.floquet_multipliers.size(); ++i) o << " " << s.floquet_multipliers[i].real();
    o << "\n";
  }
  o << "  spectral radius   " << std::setprecision(10) << s.spectral_radius << ": "
    << s.stability_verdict() << "\n";
  out << o.str();
  model.AddCycleReport(s, &out, nullptr);
}

int CommandLimitCycle(const DiagramEntry& entry, const ParsedArgs& args, std::ostream& out) {
  const ParameterValues values = ParseParameterValues(entry, args.sets, args.params_file).values;
  const std::unique_ptr<CliModel> model = MakeModel(entry, values);
  LimitCycleFinderOptions options = model->MakeFinderOptions();
  options.jacobian.method = ParseJacobian(args.jacobian);
  if (args.threads > 0) options.jacobian.num_threads = args.threads;
  const std::unique_ptr<Context> context = model->MakeContext();
  const LimitCycleSummary summary = FindLimitCycle(model->get_system(), *context, options);
  if (args.json) {
    Json json = summary;
    json["command"] = "limit-cycle";
    json["diagram"] = entry.name;
    json["parameters"] = ValuesToJson(entry, values);
    model->AddCycleReport(summary, nullptr, &json);
    out << DumpJson(json) << "\n";
  } else if (args.verbose) {
    out << "poincare limit-cycle " << entry.name << " (" << DescribeValues(entry, values) << ")\n"
        << summary.FullReport();
    model->AddCycleReport(summary, &out, nullptr);
  } else {
    PrintCycleReport(entry, values, *model, summary, out);
  }
  if (!summary.converged) throw RunError{"limit-cycle " + entry.name + ": " + summary.message};
  return 0;
}

int CommandSweep(const DiagramEntry& entry, const ParsedArgs& args, std::ostream& out) {
  if (args.params.empty())
    throw UsageError{"sweep needs at least one --param NAME=START:STOP:COUNT"};
  const GivenValues given = ParseParameterValues(entry, args.sets, args.params_file);
  ParameterValues values = given.values;
  // Parse the axes first: the diagram is built at the sweep's first point, so that its first
  // cycle starts near its own parameters (and the others by continuation).
  struct AxisSpec {
    std::string name;
    std::vector<double> values;
  };
  std::vector<AxisSpec> specs;
  double num_points = 1.0;  // in double: four axes of 1e5 overflow every integer type we have
  for (const std::string& param : args.params) {
    const std::string name = OptionName("--param", param, "NAME=START:STOP:COUNT");
    std::vector<std::string> parts;
    std::stringstream range(param.substr(name.size() + 1));
    for (std::string part; std::getline(range, part, ':');) parts.push_back(part);
    if (parts.size() != 3 || param.back() == ':')
      throw UsageError{"--param " + param + ": expected NAME=START:STOP:COUNT"};
    const ParameterSpec* spec = FindSpec(entry, name);
    if (spec == nullptr)
      throw UsageError{"diagram '" + entry.name + "' has no parameter '" + name +
                       "'; its parameters are " + ParameterNames(entry)};
    for (const AxisSpec& a : specs)
      if (a.name == name)
        throw UsageError{"--param " + name + " is given twice; a parameter is one axis of the "
                         "sweep"};
    if (given.origin.count(name))
      throw UsageError{"--param " + param + ": " + name + " is also given with " +
                       given.origin.at(name) + "; give it once"};
    if (!spec->sweepable || !spec->choices.empty())
      throw UsageError{"--param " + param + ": parameter '" + name +
                       "' cannot be swept (it takes effect when the diagram is built); use --set"};
    const double start = ParseNumber(parts[0], "--param " + param);
    const double stop = ParseNumber(parts[1], "--param " + param);
    const double count = ParseNumber(parts[2], "--param " + param);
    if (count != std::floor(count) || count < 1 || count > static_cast<double>(kMaxSweepPoints))
      throw UsageError{"--param " + param + ": COUNT must be a whole number from 1 to " +
                       std::to_string(kMaxSweepPoints)};
    for (double v : {start, stop}) {
      const std::string why = spec->Check(v);
      if (!why.empty()) throw UsageError{"--param " + param + ": " + name + " " + why};
    }
    if (!std::isfinite(stop - start))
      throw UsageError{"--param " + param + ": the range STOP - START overflows a double; "
                       "give bounds whose difference is below about 1.8e308"};
    num_points *= count;
    if (num_points > static_cast<double>(kMaxSweepPoints)) {
      std::ostringstream why;
      why << "the sweep's grid has " << std::setprecision(6) << num_points << " points or more; "
          << "at most " << kMaxSweepPoints << " (each point is a limit-cycle search and keeps "
          << "its summary and its cycle)";
      throw UsageError{why.str()};
    }
    specs.push_back({name, SweepAxis::Linspace(start, stop, static_cast<int>(count))});
  }
  // A combination of values the model refuses (2 pi |kappa2| < kappa1) anywhere on the grid
  // is refused before anything runs, naming the first such point.
  if (entry.check) {
    std::vector<size_t> index(specs.size(), 0);
    for (long long k = 0; k < static_cast<long long>(num_points); ++k) {
      ParameterValues point = values;
      std::string where = "--param: at";
      for (size_t a = 0; a < specs.size(); ++a) {
        point[specs[a].name] = specs[a].values[index[a]];
        where += " " + specs[a].name + " = " + FindSpec(entry, specs[a].name)->FormatValue(specs[a].values[index[a]]);
      }
      CheckCombination(entry, point, where);
      for (size_t a = specs.size(); a-- > 0;) {
        if (++index[a] < specs[a].values.size()) break;
        index[a] = 0;
      }
    }
  }
  for (const AxisSpec& spec : specs) values[spec.name] = spec.values.front();
  CheckOutputs(args);
  const std::unique_ptr<CliModel> model = MakeModel(entry, values);
  ParameterSweepOptions options;
  for (const AxisSpec& spec : specs) {
    SweepAxis axis;
    axis.name = spec.name;
    axis.values = spec.values;
    const CliModel* m = model.get();
    const std::string name = spec.name;
    axis.apply = [m, name](double value, Context* context) { m->SetParameter(name, value, context); };
    options.axes.push_back(std::move(axis));
  }
  options.finder = model->MakeFinderOptions();
  options.finder.jacobian.method = ParseJacobian(args.jacobian);
  options.num_threads = args.threads > 0 ? args.threads : 0;
  options.stop = &g_stop_requested;
  const std::unique_ptr<Context> context = model->MakeContext();
  // Signals stay caught until the results are written (so that no temporary file is left).
  const StopSignalGuard signals;
  const ParameterSweepResult result = SweepParameters(model->get_system(), *context, options);
  int converged = 0;
  for (const SweepPoint& p : result.points) converged += p.computed && p.summary.converged ? 1 : 0;
  if (!args.csv.empty()) {
    try {
      result.WriteCsv(args.csv);
    } catch (const std::exception& e) {
      throw RunError{std::string("--csv: ") + e.what()};
    }
  }
  if (!args.plot.empty() && !result.stopped) {
    TemporaryFile data(TemporaryFolder(), ".dat");
    {
      std::ofstream file(data.path());
      file.precision(12);
      for (const SweepPoint& p : result.points)
        if (p.summary.converged) file << p.values[0] << " " << p.summary.spectral_radius << "\n";
      file.flush();
      if (!file) throw RunError{"--plot " + args.plot + ": cannot write the plot's data to '" +
                                data.path() + "'"};
    }
    std::ostringstream script;
    script << "set xlabel " << GnuplotQuote(result.axis_names[0]) << "\nset ylabel 'spectral radius'\n"
           << "set title " << GnuplotQuote(entry.name + ": spectral radius of the return map") << "\n"
           << "set grid\nplot " << GnuplotQuote(data.path()) << " using 1:2 with linespoints title "
           << GnuplotQuote(entry.name) << ", 1 with lines dashtype 2 title 'stability limit'\n";
    Plot(args.plot, script.str());
  }
  if (args.json) {
    Json json = result;
    json["command"] = "sweep";
    json["diagram"] = entry.name;
    json["parameters"] = ValuesToJson(entry, values);
    out << DumpJson(json) << "\n";
  } else {
    out << "poincare sweep " << entry.name << " (" << DescribeValues(entry, values) << "): "
        << result.points.size() << (result.points.size() == 1 ? " point on " : " points on ")
        << result.num_threads << (result.num_threads == 1 ? " thread, " : " threads, ")
        << std::setprecision(3) << result.wall_time_sec << " s\n";
    for (const std::string& a : result.axis_names) out << std::setw(12) << a;
    out << std::setw(11) << "converged" << std::setw(18) << "period [s]" << std::setw(18)
        << "spectral radius" << std::setw(10) << "stable" << "\n";
    out << std::setprecision(10);
    for (const SweepPoint& p : result.points) {
      if (!p.computed) continue;
      for (double v : p.values) out << std::setw(12) << v;
      out << std::setw(11) << (p.summary.converged ? "yes" : "no");
      if (p.summary.converged) {
        out << std::setw(18) << p.summary.period_sec << std::setw(18) << p.summary.spectral_radius
            << std::setw(10) << (p.summary.is_stable() ? "yes" : "no");
      } else {
        out << "   " << p.summary.message;
      }
      out << "\n";
    }
    if (!args.csv.empty()) out << "wrote " << args.csv << "\n";
    if (!args.plot.empty() && !result.stopped) out << "plotted " << args.plot << "\n";
  }
  if (result.stopped || g_stop_signal != 0) {
    const int signal_number = g_stop_signal != 0 ? g_stop_signal : SIGINT;
    std::ostringstream why;
    why << "sweep " << entry.name << ": stopped by " << SignalName(signal_number)
        << " after " << result.num_computed() << " of " << result.points.size() << " points"
        << (args.csv.empty() ? "" : "; they are in " + args.csv)
        << (args.plot.empty() ? "" : "; no plot drawn");
    throw Interrupted{signal_number, why.str()};
  }
  if (converged == 0) throw RunError{"sweep " + entry.name + ": no point converged"};
  return 0;
}

int CommandGaitCheck(const DiagramRegistry& registry, const ParsedArgs& args, std::ostream& out) {
  const GaitEntry* gait = registry.FindGait(args.name);
  if (gait == nullptr)
    throw UsageError{"unknown gait '" + args.name + "'; the gaits are " + registry.ListGaitNames()};
  CliGaitReport check = gait->run();
  if (args.json) {
    check.json["command"] = "gait-check";
    check.json["gait"] = gait->name;
    out << DumpJson(check.json) << "\n";
  } else {
    out << check.text;
  }
  if (!check.ok) throw RunError{"gait-check " + gait->name + ": " + check.message};
  return 0;
}

int CommandGraph(const DiagramEntry& entry, const ParsedArgs& args, std::ostream& out) {
  const ParameterValues values = ParseParameterValues(entry, args.sets, args.params_file).values;
  const std::unique_ptr<CliModel> model = MakeModel(entry, values);
  out << GetGraphvizString(model->get_system());
  return 0;
}

}  // namespace

int RunCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return RunCli(GetBuiltinEntries(), args, out, err);
}

namespace {
int RunCommand(const DiagramRegistry& registry, const std::vector<std::string>& args,
               std::ostream& out, std::ostream& err) {
  try {
    const ParsedArgs parsed = Parse(args);
    if (parsed.command.empty() || (parsed.command == "help" && parsed.name.empty())) {
      out << kUsage;
      return 0;
    }
    if (parsed.command == "help") {
      out << CommandUsage(registry, parsed.name);
      return 0;
    }
    if (parsed.help) {
      out << CommandUsage(registry, parsed.command);
      const DiagramEntry* entry = registry.Find(parsed.name);
      if (entry != nullptr && parsed.command != "list" && parsed.command != "gait-check")
        out << "\nparameters of " << entry->name << ":\n" << FormatParameters(*entry);
      return 0;
    }
    if (parsed.command == "list") {
      if (!parsed.name.empty()) throw UsageError{"list takes no diagram name"};
      return CommandList(registry, parsed, out);
    }
    if (parsed.command == "gait-check") {
      if (parsed.name.empty())
        throw UsageError{"gait-check needs a gait name; the gaits are " + registry.ListGaitNames()};
      return CommandGaitCheck(registry, parsed, out);
    }
    if (parsed.name.empty())
      throw UsageError{parsed.command + " needs a diagram name; the diagrams are " +
                       registry.ListNames()};
    const DiagramEntry* entry = registry.Find(parsed.name);
    if (entry == nullptr)
      throw UsageError{"unknown diagram '" + parsed.name + "'; the diagrams are " +
                       registry.ListNames()};
    if (parsed.command == "simulate") return CommandSimulate(*entry, parsed, out);
    if (parsed.command == "limit-cycle") return CommandLimitCycle(*entry, parsed, out);
    if (parsed.command == "sweep") return CommandSweep(*entry, parsed, out);
    return CommandGraph(*entry, parsed, out);
  } catch (const Interrupted& e) {
    out.flush();
    err << "poincare: " << OneLine(e.message) << "\n";
    return 128 + e.signal_number;
  } catch (const std::exception&) {
    return ReportCurrentException("poincare", err);  // UsageError: 2, the others: 1
  }
}
}  // namespace

int RunCli(const DiagramRegistry& registry, const std::vector<std::string>& args,
           std::ostream& out, std::ostream& err) {
  const int status = RunCommand(registry, args, out, err);
  // A result that did not reach its reader is a failure (a full disk, a closed pipe).
  out.flush();
  if (!out) {
    err << "poincare: writing the output failed (" << (errno != 0 ? std::strerror(errno) : "an I/O error")
        << "); the results are incomplete\n";
    return status == 0 ? 1 : status;
  }
  return status;
}

}  // namespace poincare::cli
