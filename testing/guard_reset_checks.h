#pragma once
/// @file
/// The guard-reset checks: whether the reset of a guard, at a crossing found by simulation or
/// given by the user, agrees with the event semantics of framework/guard.h, so that the
/// simulator sees the guard's next crossing: the state after the reset is not left on the
/// pre-crossing side within the re-arm band, and the guard does not fire again at once.
///
///   EXPECT_TRUE(CheckGuardReset(*diagram, *context, "impact"));
///   EXPECT_TRUE(CheckAllGuardResets(*diagram, *context));
///
/// The checks follow the conventions of consistency_checks.h, which includes every family: a
/// failure with the reason, not an exception, when the property does not hold; random
/// points, where a check takes any, from a seeded generator; the cost stated on each check;
/// SI units.

#include <string_view>

#include <gtest/gtest.h>

#include "poincare/framework/context.h"
#include "poincare/framework/simulator.h"
#include "poincare/framework/system.h"
#include "poincare/testing/tight_simulator_options.h"

namespace poincare::testing {

/// Options of the guard-reset checks.
struct GuardResetCheckOptions {
  /// How long [s] to simulate from the given context to find the crossing.
  double max_time_sec = 10.0;
  /// The simulations; their guard_rearm_band is the band the check applies.
  SimulatorOptions simulator = TightSimulatorOptions();
  /// After the reset the guard must not fire again within this time [s]: a fresh simulation
  /// from the post-reset state is run for this long.
  double retrigger_window_sec = 1e-6;
  /// For CheckGuardResetAtCrossing(): the given context is at a crossing if |g| <= this.
  double crossing_tolerance = 1e-8;
};

/// Simulates from `context` to the first crossing of guard `guard` (by name, as in
/// SystemHarness and Simulator::StopAtGuard()), then checks its reset there: see
/// CheckGuardResetAtCrossing().
/// Cost: one simulation up to the crossing, one over retrigger_window_sec.
::testing::AssertionResult CheckGuardReset(const System& system, const Context& context,
                                           std::string_view guard,
                                           const GuardResetCheckOptions& options = {});

/// Checks the reset of guard `guard` at `crossing`, a context on the guard's surface
/// (|g| <= crossing_tolerance) before the reset, against the semantics of guard.h:
///  - after the reset the state must not be on the pre-crossing side of the guard within
///    the re-arm band (0 < g <= band for a falling guard; -band <= g < 0 for a rising one;
///    for kBoth, the side the flow comes from), where the simulator would disarm the guard
///    and miss its next crossing within the band;
///  - a fresh simulation from the post-reset state must not fire the guard again within
///    retrigger_window_sec.
/// Landing on the far side, on the surface, or on the pre-crossing side outside the band
/// (a jump back across the section, as a phase wrap does) all pass.
///
/// Failure, for example:
///   CheckGuardReset(): the reset of guard 'floor' of system 'ball' lands on the
///   pre-crossing side of the guard within the re-arm band: g = 1e-12 after the reset, 0
///   before it, at t = 0.4515 s (falling guard: the pre-crossing side is g > 0;
///   SimulatorOptions::guard_rearm_band = 1e-10). The simulator disarms the guard until
///   |g| > 1e-10, so a crossing that follows at once is missed. State before the reset:
///   [0, -4.429], after: [1e-12, 3.987]. Fix: make the reset land on the surface or the far
///   side (g <= 0), or clearly outside the band.
/// or, for a reset that flows straight back:
///   CheckGuardReset(): guard 'floor' of system 'ball' fires again 2.26e-10 s after its
///   reset, within the re-trigger window of 1e-06 s: ...
/// @throws std::exception if there is no such guard or it has no reset.
::testing::AssertionResult CheckGuardResetAtCrossing(const System& system,
                                                     const Context& crossing,
                                                     std::string_view guard,
                                                     const GuardResetCheckOptions& options = {});

/// CheckGuardReset() for every guard with a reset that crosses within max_time_sec of
/// `context`; guards that did not cross are listed as information in the success message.
::testing::AssertionResult CheckAllGuardResets(const System& system, const Context& context,
                                               const GuardResetCheckOptions& options = {});

}  // namespace poincare::testing
