// The tutorial's program (docs/tutorial.md): builds the clock of kicked_oscillator.h,
// simulates and logs it, finds its limit cycle and sweeps the escapement's gain. The
// tutorial quotes the marked regions of this file; the test tutorial_doc_snippets checks
// that the quotes match.
//
//   tutorial [--csv FILE] [--graph FILE]
//     --csv FILE    writes the logged state (time_sec, oscillator/x, oscillator/v)
//     --graph FILE  writes the diagram in Graphviz's dot language
#include <cstdio>
#include <exception>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <string>

#include "kicked_oscillator.h"
#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/analysis/parameter_sweep.h"
#include "poincare/analysis/system_paths.h"
#include "poincare/framework/graphviz.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/output_file.h"
#include "poincare/framework/simulator.h"

namespace kicked_oscillator {
namespace {

// [snippet:simulate]
void SimulateAndLog(const poincare::Diagram& clock, const std::string& csv_path) {
  poincare::Simulator simulator(clock, {.integrator = {.relative_tolerance = 1e-12,
                                                       .absolute_tolerance = 1e-12}});
  simulator.EnableStateLogging();                                     // every state element
  const int kick_log = simulator.AddLoggedPort(clock.GetOutputPort("kick"));  // one port
  const poincare::SimulatorStatus status = simulator.AdvanceTo(10.0);  // [s]
  std::cout << status.FormatMessage() << '\n';

  const poincare::SignalLog& states = simulator.get_state_log();
  std::printf("logged %d samples of", states.num_samples());
  for (const std::string& name : states.column_names()) std::printf(" %s", name.c_str());
  std::printf(" and %d of the kick\n", simulator.get_signal_log(kick_log).num_samples());
  if (!csv_path.empty()) states.WriteCsv(csv_path);

  // Every firing of the guard is in the event log, with the whole state before and after
  // its reset (here (x, v) of the oscillator, the diagram's only state).
  std::printf("kick   t [s]       v before [m/s]  v after [m/s]\n");
  const std::vector<poincare::EventRecord> kicks = simulator.get_event_log().Filter("crossing");
  for (int k = 0; k < 6; ++k)
    std::printf("%4d   %-10.6f  %-14.10f  %.10f\n", k + 1, kicks[k].time_sec,
                kicks[k].state_before[1], kicks[k].state_after[1]);
}
// [/snippet:simulate]

// [snippet:limit_cycle]
// The section is "just after a kick". Its one coordinate is the speed: x = 0 there, and
// the template context (the first crossing of a run from the default state) supplies it.
poincare::PoincareSection AfterEachKick() {
  return poincare::PoincareSection::AtGuard("crossing").AddContinuousCoordinate("oscillator/v");
}

void FindTheCycle(const poincare::Diagram& clock) {
  poincare::LimitCycleFinderOptions options;
  options.section = AfterEachKick();
  const poincare::LimitCycleSummary summary =
      poincare::FindLimitCycle(clock, *clock.CreateDefaultContext(), options);
  std::cout << summary.BriefReport() << '\n';
  if (!summary.converged) throw std::runtime_error(summary.message);

  const ClockCycle expected = CalcClockCycle(2.0 * std::numbers::pi, 0.05, 0.5, 1.0);
  std::printf("v*     %.12f m/s   closed form %.12f\n", summary.fixed_point[0], expected.speed);
  std::printf("period %.12f s     closed form %.12f\n", summary.period_sec, expected.period_sec);
  std::printf("mu     %.12f       closed form %.12f\n", summary.multipliers[0].real(),
              expected.multiplier);
}
// [/snippet:limit_cycle]

// [snippet:sweep]
void SweepTheGain(const poincare::Diagram& clock) {
  poincare::ParameterSweepOptions options;
  options.axes = {{.name = "escapement/gain",
                   .values = poincare::SweepAxis::Linspace(0.25, 3.0, 12)}};
  options.finder.section = AfterEachKick();
  options.num_threads = 1;  // each point starts from the previous point's cycle
  const poincare::ParameterSweepResult result =
      poincare::SweepParameters(clock, *clock.CreateDefaultContext(), options);

  std::printf("gain K  v* [m/s]  mu        stable\n");
  for (const poincare::SweepPoint& point : result.points)
    std::printf("%-6.2f  %-8.5f  %-8.5f  %s\n", point.values[0], point.summary.fixed_point[0],
                point.summary.multipliers[0].real(), point.summary.is_stable() ? "yes" : "no");
}
// [/snippet:sweep]

// [snippet:two_swings]
void FindTheTwoSwingCycle(const poincare::Diagram& clock) {
  // A parameter is found by name and set in a context: the system itself is immutable.
  std::unique_ptr<poincare::Context> context = clock.CreateDefaultContext();
  const poincare::ParameterLocator gain = poincare::FindNumericParameter(clock, "escapement/gain");
  context->GetMutableLeafContext(gain.leaf.leaf_index)
      .SetNumericParameter(gain.parameter_index, Eigen::VectorXd::Constant(1, 2.5));
  poincare::LimitCycleFinderOptions options;
  options.section = AfterEachKick();
  options.crossings_per_period = 2;  // the orbit returns to the section every second crossing
  options.warmup_crossings = 20;     // start from where a simulation has settled
  const poincare::LimitCycleSummary summary = poincare::FindLimitCycle(clock, *context, options);
  std::cout << summary.BriefReport() << '\n';
  std::printf("v just after the kicked swing's kick: %.6f m/s\n", summary.fixed_point[0]);
}
// [/snippet:two_swings]

int DoMain(int argc, char** argv) {
  std::string csv_path, graph_path;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--csv" && i + 1 < argc) {
      csv_path = argv[++i];
    } else if (arg == "--graph" && i + 1 < argc) {
      graph_path = argv[++i];
    } else {
      throw std::invalid_argument("usage: tutorial [--csv FILE] [--graph FILE]; unexpected '" +
                                  arg + "'");
    }
  }
  const std::unique_ptr<poincare::Diagram> clock = MakeClock();
  if (!graph_path.empty()) {
    poincare::WriteTextFile(graph_path, poincare::GetGraphvizString(*clock), "tutorial --graph");
  }
  std::cout << "--- simulate and log\n";
  SimulateAndLog(*clock, csv_path);
  std::cout << "--- limit cycle\n";
  FindTheCycle(*clock);
  std::cout << "--- sweep of the gain\n";
  SweepTheGain(*clock);
  std::cout << "--- beyond the stability limit\n";
  FindTheTwoSwingCycle(*clock);
  return 0;
}

}  // namespace
}  // namespace kicked_oscillator

int main(int argc, char** argv) {
  try {
    return kicked_oscillator::DoMain(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "tutorial: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tutorial: %s\n", e.what());
    return 1;
  }
}
