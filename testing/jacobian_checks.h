#pragma once
/// @file
/// The Jacobian checks: a system's analytic derivatives (provides_state_jacobian.h: df/dx,
/// df/du, the Jacobian of a reset, the sensitivity of the flow) against central differences
/// of what the system computes (its time derivatives, its reset map, its simulated flow), at
/// the given context and at random points around it.
///
///   EXPECT_TRUE(CheckStateJacobian(pendulum, *context));
///   EXPECT_TRUE(CheckResetJacobian(ball, *context, "impact", reset_jacobian));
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
#include "poincare/testing/provides_state_jacobian.h"
#include "poincare/testing/tight_simulator_options.h"

namespace poincare::testing {

/// Options of the Jacobian checks.
struct JacobianCheckOptions {
  /// Central differences with step h_j = relative_step * max(1, |x_j|); the truncation
  /// error is O(h^2) and the rounding error O(eps / h), so 1e-6 suits smooth functions of
  /// order-one variables.
  double relative_step = 1e-6;
  /// Element (i, j) agrees if |analytic - numeric| <= absolute_tolerance +
  /// relative_tolerance * |numeric|.
  double absolute_tolerance = 1e-6;
  double relative_tolerance = 1e-6;
  /// Points besides the given context: its continuous state offset by uniform random values
  /// in [-state_perturbation, state_perturbation].
  int num_random_points = 3;
  double state_perturbation = 0.1;
  unsigned seed = 5489u;
  /// For CheckFlowJacobian(): the simulations (the relative step and tolerances above
  /// apply to the flow, whose accuracy is bounded by these).
  SimulatorOptions simulator = TightSimulatorOptions();
};

/// Checks a user's df/dx against central differences of System::CalcTimeDerivatives() at
/// `context` and at options.num_random_points perturbed states. Inputs must have values in
/// `context` (fixed, or connected in a diagram).
///
/// Failure, for example:
///   CheckStateJacobian(): the state Jacobian df/dx of system 'pendulum' disagrees with
///   central differences at point 0 (the given context; t = 0 s, x = [0.3, -0.2]): worst
///   element (1, 0), d xdot[1] ('pendulum/omega') / d x[0] ('pendulum/theta'), is 9.3719
///   analytic vs -9.3719 numeric: |difference| 18.74 exceeds the allowed 1.04e-05
///   (absolute_tolerance + relative_tolerance * |numeric|).
///   Analytic: [0, 1; 9.37185, -0]
///   Numeric:  [0, 1; -9.37185, 0]
/// Cost: 2n + 1 derivative evaluations per point.
::testing::AssertionResult CheckStateJacobian(const System& system, const Context& context,
                                              const StateJacobianFunction& jacobian,
                                              const JacobianCheckOptions& options = {});
/// As above, with the Jacobian from the system's ProvidesStateJacobian mixin; fails if the
/// system does not derive from it.
::testing::AssertionResult CheckStateJacobian(const System& system, const Context& context,
                                              const JacobianCheckOptions& options = {});

/// Checks a user's df/du (u: vector input `input_port` of `system`, fixed in `context`)
/// against central differences. @throws std::exception if there is no such vector input.
::testing::AssertionResult CheckInputJacobian(const System& system, const Context& context,
                                              std::string_view input_port,
                                              const InputJacobianFunction& jacobian,
                                              const JacobianCheckOptions& options = {});

/// Checks a user's Jacobian of the reset of guard `guard` (by name, as in SystemHarness)
/// against central differences of the reset map on the whole continuous state, at
/// `context` (a pre-reset state; it need not be at a crossing) and perturbed points.
/// @throws std::exception if there is no such guard or it has no reset.
::testing::AssertionResult CheckResetJacobian(const System& system, const Context& context,
                                              std::string_view guard,
                                              const ResetJacobianFunction& jacobian,
                                              const JacobianCheckOptions& options = {});

/// Checks a user's flow sensitivity dx(t0 + T)/dx(t0) (for example from variational
/// equations) against central differences of simulations over `duration_sec` from
/// `context` and perturbed points. The number of events must not change between the
/// perturbed runs (it is compared; a change is reported as a failure).
/// Cost: 2n + 1 simulations over duration_sec per point.
::testing::AssertionResult CheckFlowJacobian(const System& system, const Context& context,
                                             double duration_sec,
                                             const FlowJacobianFunction& jacobian,
                                             const JacobianCheckOptions& options = {});

}  // namespace poincare::testing
