#pragma once
/// @file
/// Consistency checks for a user's System: each compares what a system declares or claims
/// with what it does, and returns a ::testing::AssertionResult whose failure message says
/// what disagrees, where (system, port, guard, element, time, state), by how much against
/// which tolerance, and what to change. Use them as
///
///   EXPECT_TRUE(CheckDirectFeedthrough(ball));
///   EXPECT_TRUE(CheckStateJacobian(pendulum, *context));
///   EXPECT_TRUE(CheckGuardReset(*diagram, *context, "impact"));
///   EXPECT_TRUE(CheckEnergyConserved(pendulum, *context, energy));
///   EXPECT_TRUE(CheckMassMatrixSymmetricPositiveDefinite(2, mass_matrix));
///   EXPECT_TRUE(CheckSimulationDeterministic(*diagram, *context));
///   EXPECT_TRUE(CheckPeriodicOrbit(*diagram, *orbit_context, claim));
///
/// A check never throws for a property that does not hold, nor when the user's code throws
/// or a simulation fails during the check: those are failures with the reason in the
/// message. It throws std::exception only for a misuse of the check itself (an unknown
/// guard name, a context of another system, invalid options). Random sample points come
/// from a generator seeded by the options, so every check is repeatable.
///
/// Cost is stated on each check; "a simulation" means one Simulator run over the stated
/// horizon with the options' tolerances. Units: SI (seconds; energy in the units of the
/// user's energy function).

#include <complex>
#include <functional>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "poincare/framework/context.h"
#include "poincare/framework/simulator.h"
#include "poincare/framework/system.h"
#include "poincare/testing/provides_state_jacobian.h"

namespace poincare::testing {

/// Simulator options with Dormand-Prince relative and absolute tolerances of 1e-12 and
/// the default event time tolerance (1e-12 s): what the simulating checks use by default.
SimulatorOptions TightSimulatorOptions();

// ---------------------------------------------------------------------------------------
/// @name Direct feedthrough
/// @{

/// Options of CheckDirectFeedthrough().
struct FeedthroughCheckOptions {
  /// Random sample points; at each, every vector input is set to a uniform random value in
  /// [-input_scale, input_scale] and then changed, one input at a time, to another.
  int num_samples = 5;
  double input_scale = 1.0;
  /// The continuous state is offset by uniform random values in
  /// [-state_perturbation, state_perturbation] at every sample but the first.
  double state_perturbation = 0.5;
  /// An output "changed" if an element moved by more than this (0: any change in the bits
  /// of the value; outputs are recomputed in fresh contexts, so equal inputs give equal
  /// outputs).
  double tolerance = 0.0;
  unsigned seed = 5489u;
};

/// Checks that every vector output declared to have no direct feedthrough from a vector
/// input (System::HasDirectFeedthrough(i, j) false, decided from the declared
/// prerequisites) does not change when only that input changes. Each output is computed
/// in a fresh copy of the context, so the cache cannot hide a dependence. Pairs that are
/// declared to have feedthrough but never changed are reported as information in the
/// success message (declaring them without feedthrough would break fewer algebraic loops);
/// they are not failures. Abstract ports are not perturbed.
///
/// Failure, for example:
///   CheckDirectFeedthrough(): system 'leaky' declares that output port 'y' has no direct
///   feedthrough from input port 'u', but y changed when only u changed: at sample 0 of 5
///   (t = 0 s), u went from [-0.729] to [0.670] and y from [-0.458] to [2.340] (largest
///   change 2.798 in element 0; tolerance 0).
///   A context caches such an output without watching the input, so it goes stale when the
///   input changes, and DiagramBuilder::Build() cannot see an algebraic loop through it.
///   Fix: add the input to the output's prerequisites (Prerequisites::Of({...}).AndInput(
///   index)), or declare it with Prerequisites::All().
///
/// @param[in] context the base point (default: the system's default context). Inputs that
///            are not perturbed (abstract ones) keep the values fixed there, or their model
///            values.
/// Cost: num_samples * num_inputs * num_outputs output evaluations in fresh contexts.
::testing::AssertionResult CheckDirectFeedthrough(const System& system,
                                                  const FeedthroughCheckOptions& options = {});
::testing::AssertionResult CheckDirectFeedthrough(const System& system, const Context& context,
                                                  const FeedthroughCheckOptions& options = {});
/// @}

// ---------------------------------------------------------------------------------------
/// @name Jacobians against central differences
/// @{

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
/// @}

// ---------------------------------------------------------------------------------------
/// @name Guard resets
/// @{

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
/// @}

// ---------------------------------------------------------------------------------------
/// @name Mechanics
/// @{

/// The total energy of a plant in `context` (kinetic plus potential, in consistent units).
using EnergyFunction = std::function<double(const Context& context)>;

/// Options of CheckEnergyConserved().
struct EnergyCheckOptions {
  double duration_sec = 10.0;
  /// The worst |E(t) - E(0)| / scale over the run must not exceed this.
  double relative_tolerance = 1e-8;
  /// The scale of the relative drift; 0 means |E(0)|, or 1 if E(0) is 0.
  double energy_scale = 0.0;
  SimulatorOptions simulator = TightSimulatorOptions();
};

/// Simulates `system` from `context` with every vector input that has no value fixed to
/// zero (unforced; inputs fixed in `context` keep their values), evaluates `energy` after
/// every accepted step and every event, and checks the worst relative drift.
///
/// Failure, for example:
///   CheckEnergyConserved(): system 'pendulum' does not conserve energy: E went from
///   4.6346 at t = 0 s to 4.2162 at t = 10 s, a relative drift of 0.0903 (scale 4.6346),
///   more than the allowed 1e-08, over 10 s with unconnected inputs at zero (1794 samples).
///   Look for damping, friction, a force term with the wrong sign, or an energy function
///   that misses a term. ...
/// Cost: one simulation over duration_sec, one energy evaluation per step.
::testing::AssertionResult CheckEnergyConserved(const System& system, const Context& context,
                                                const EnergyFunction& energy,
                                                const EnergyCheckOptions& options = {});

/// The mass matrix M(q) of a mechanical plant at generalized positions q.
/// @param[out] mass_matrix resized by the callee to nq x nq.
using MassMatrixFunction =
    std::function<void(const Eigen::VectorXd& q, Eigen::MatrixXd* mass_matrix)>;

/// Options of CheckMassMatrixSymmetricPositiveDefinite().
struct MassMatrixCheckOptions {
  int num_samples = 20;
  /// q is uniform in [q_lower, q_upper] elementwise; empty means [-pi, pi] (rad).
  Eigen::VectorXd q_lower;
  Eigen::VectorXd q_upper;
  /// |M(i, j) - M(j, i)| <= symmetry_tolerance * max |M|.
  double symmetry_tolerance = 1e-12;
  /// The smallest eigenvalue must exceed this times the largest.
  double min_eigenvalue_ratio = 1e-12;
  unsigned seed = 5489u;
};

/// Checks that M(q) is nq x nq, finite, symmetric and positive definite at random q.
///
/// Failure, for example:
///   CheckMassMatrixSymmetricPositiveDefinite(): M(q) is not positive definite at sample 2,
///   q = [-1.2053, 0.2967]: its smallest eigenvalue is -0.5523 (eigenvalues [-0.5523,
///   6.4649]; it must exceed 1e-12 times the largest). M = [4.91262, 2.91262; 2.91262, 1].
///   Look for a negative or missing mass or inertia, or a wrong sign in a coupling term.
/// Cost: num_samples evaluations of M(q) and as many nq x nq symmetric eigensolves.
::testing::AssertionResult CheckMassMatrixSymmetricPositiveDefinite(
    int num_positions, const MassMatrixFunction& mass_matrix,
    const MassMatrixCheckOptions& options = {});
/// @}

// ---------------------------------------------------------------------------------------
/// @name Determinism
/// @{

/// Options of CheckSimulationDeterministic().
struct DeterminismCheckOptions {
  double duration_sec = 1.0;
  int num_runs = 2;
  SimulatorOptions simulator{};
};

/// Runs num_runs simulations from copies of `context` and checks that they agree bit for
/// bit: the status (reason and time), the final time, the continuous and discrete state,
/// and the event log (times, guards, states before and after).
///
/// Failure, for example:
///   CheckSimulationDeterministic(): runs 1 (A) and 2 (B) of system 'counter' from one
///   context differ over 1 s: the final continuous state element 0 ('counter/x') is 0.36907
///   in run A and 0.37124 in run B (bits differ). Look for global or static variables,
///   caches kept in mutable members of the system, random numbers not seeded from the
///   context, or reads of the wall clock: every value a system reads must come from its
///   context.
/// Cost: num_runs simulations over duration_sec.
::testing::AssertionResult CheckSimulationDeterministic(
    const System& system, const Context& context, const DeterminismCheckOptions& options = {});

/// Options of CheckSameResultsWithoutCaching().
struct CachingCheckOptions {
  double duration_sec = 1.0;
  SimulatorOptions simulator{};
};

/// Simulates from a copy of `context` with caching on and from another with caching off
/// (Context::set_caching_enabled(false): every evaluation recomputes) and checks that
/// they agree bit for bit, as CheckSimulationDeterministic() does; and a third time with
/// caching on and the diagram's evaluation plan off
/// (Context::set_evaluation_plan_enabled(false)), which must agree too. A difference means a
/// cached value was read after something it depends on changed: a prerequisite missing
/// from a declaration (an output, a cache entry, or an input it reads).
///
/// Failure, for example:
///   CheckSameResultsWithoutCaching(): system 'lagged' with caching (A) and without (B)
///   differs over 1 s: the final continuous state element 0 ('lagged/lag/x') is ... .
///   Some cached value is read stale: check that the prerequisites of every output and
///   cache entry include everything its calculation reads.
/// Cost: three simulations over duration_sec, the second with every value recomputed.
::testing::AssertionResult CheckSameResultsWithoutCaching(const System& system,
                                                          const Context& context,
                                                          const CachingCheckOptions& options = {});
/// @}

// ---------------------------------------------------------------------------------------
/// @name Periodic orbits
/// @{

/// A user's claim about a periodic orbit through the point in a context.
struct PeriodicOrbitClaim {
  /// The section: a guard of the system (with or without a reset), by name as in
  /// StopAtGuard(); or, if section_function is set, the name given to that witness.
  std::string guard;
  /// A section the system does not declare: a scalar function of the root context whose
  /// crossings in section_direction are counted (added to each run with
  /// Simulator::AddWitness()).
  std::function<double(const Context& context)> section_function;
  CrossingDirection section_direction = CrossingDirection::kRising;
  /// The orbit returns to the point at this crossing of the guard.
  int crossings = 1;
  /// The return time [s]; negative: not checked.
  double expected_period_sec = -1.0;
  /// The nontrivial multipliers (eigenvalues of the return-map Jacobian); empty: not
  /// checked. Each is paired with a computed one; the computed ones left over must be
  /// trivial (|mu| <= trivial_multiplier_tolerance: the directions the section removes).
  Eigen::VectorXcd expected_multipliers;
};

/// Options of CheckPeriodicOrbit().
struct PeriodicOrbitCheckOptions {
  /// True if the claimed point is just after the guard's reset (the return map then applies
  /// the reset at the last crossing); false if it is on the section before the reset.
  bool apply_reset = true;
  /// For a system driven with period T by time (a sinusoidal source): T [s]. Time is then a
  /// coordinate of the return map, compared modulo T. 0: the system is autonomous.
  double time_period_sec = 0.0;
  /// max_i |P(x*)_i - x*_i| must not exceed this.
  double fixed_point_tolerance = 1e-8;
  double period_tolerance_sec = 1e-8;
  /// |computed - expected| for each paired multiplier.
  double multiplier_tolerance = 1e-5;
  double trivial_multiplier_tolerance = 1e-5;
  /// Central differences of the return map with step relative_step * max(1, |x_j|).
  double relative_step = 1e-6;
  /// Crossings of the section within this time [s] of a start are the start's own crossing
  /// (a perturbed start just before the section) and are not counted.
  double start_crossing_window_sec = 1e-4;
  /// The longest a return may take [s].
  double max_time_sec = 100.0;
  SimulatorOptions simulator = TightSimulatorOptions();
};

/// What CheckPeriodicOrbit() computed: the return map P at the claimed point, its
/// Jacobian by central differences and the multipliers. Map coordinates are the continuous
/// state, followed by time modulo time_period_sec for a driven system.
struct ReturnMapEstimate {
  Eigen::VectorXd start;           ///< x* (the claimed point).
  Eigen::VectorXd end;             ///< P(x*).
  double return_time_sec = -1.0;   ///< The time the return took [s].
  Eigen::MatrixXd jacobian;        ///< dP/dx at x*.
  Eigen::VectorXcd multipliers;    ///< Eigenvalues of `jacobian`, by decreasing modulus.
  /// max |multipliers|; 0 if none were computed.
  double spectral_radius() const;
  /// True if every multiplier has modulus < 1 (the orbit is asymptotically stable; the
  /// trivial multipliers are near 0 and do not matter).
  bool is_stable() const { return multipliers.size() > 0 && spectral_radius() < 1.0; }
};

/// Checks that the continuous state in `claimed` (at its time) is a fixed point of the
/// return map to crossing claim.crossings of claim.guard, that the return takes
/// claim.expected_period_sec if given, and that the multipliers of the map match
/// claim.expected_multipliers if given. Written against the Simulator alone: each return is
/// a run with StopAtGuard(); the Jacobian is by central differences of those runs.
///
/// Failure, for example:
///   CheckPeriodicOrbit(): the claimed point of system 'hopf' is not a fixed point of its
///   return map to crossing 1 of guard 'hopf/section': max |P(x*) - x*| = 0.0743 exceeds
///   1e-08 (worst element 0, 'hopf/x': 1.0257 after the return vs 1.1 claimed; the return
///   took 6.2832 s). x* = [1.1, 0], P(x*) = [1.0257, 3.5e-13]. If the point is right, the
///   orbit may have another period (try crossings = 2) or the point may be on the other
///   side of the reset (apply_reset). The multipliers were not checked.
/// or
///   CheckPeriodicOrbit(): the claimed orbit of system 'hopf' (x* = [1, 0], crossing 1 of
///   guard 'hopf/section') is a fixed point (residual 8.6e-13) but the multipliers
///   [0.28461, 4.631e-07] do not match the expected [0.5] within 1e-05: expected [0.5] is
///   best paired with [0.28461] (distance 0.2154). The Jacobian by central differences is
///   [...].
/// @param[out] estimate if not null, receives the map, Jacobian and multipliers (also on a
///             failure, as far as they were computed).
/// Cost: 2n + 1 simulations of one return (n = map coordinates) when multipliers are
/// claimed or `estimate` is given, one otherwise.
::testing::AssertionResult CheckPeriodicOrbit(const System& system, const Context& claimed,
                                              const PeriodicOrbitClaim& claim,
                                              const PeriodicOrbitCheckOptions& options = {},
                                              ReturnMapEstimate* estimate = nullptr);
/// @}

}  // namespace poincare::testing
