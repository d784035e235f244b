// The short program of the README: the tutorial's clock (kicked_oscillator.h) simulated
// and its limit cycle found. The README quotes the marked region; the test
// tutorial_doc_snippets checks that the quote matches.
// [snippet:readme_main]
#include <iostream>

#include "kicked_oscillator.h"  // the systems and MakeClock(), a DiagramBuilder at work
#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/framework/simulator.h"

int main() {
  const std::unique_ptr<poincare::Diagram> clock = kicked_oscillator::MakeClock();

  poincare::Simulator simulator(*clock);
  simulator.EnableStateLogging();
  std::cout << simulator.AdvanceTo(10.0).FormatMessage() << '\n';  // [s]

  poincare::LimitCycleFinderOptions options;  // the cycle as a fixed point of a return map
  options.section =
      poincare::PoincareSection::AtGuard("crossing").AddContinuousCoordinate("oscillator/v");
  const poincare::LimitCycleSummary cycle =
      poincare::FindLimitCycle(*clock, simulator.get_context(), options);
  std::cout << cycle.BriefReport() << '\n';
  return cycle.is_stable() ? 0 : 1;
}
// [/snippet:readme_main]
