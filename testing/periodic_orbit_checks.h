#pragma once
/// @file
/// The periodic-orbit check: whether a claimed point is a fixed point of the return map to a
/// section (a guard, or a function of the context), with the claimed period and Floquet
/// multipliers, computed with the Simulator alone (the return map's Jacobian by central
/// differences of simulated returns), independently of the analysis library.
///
///   EXPECT_TRUE(CheckPeriodicOrbit(*diagram, *orbit_context, claim));
///
/// The check follows the conventions of consistency_checks.h, which includes every family: a
/// failure with the reason, not an exception, when the property does not hold; random
/// points, where a check takes any, from a seeded generator; the cost stated on each check;
/// SI units.

#include <complex>
#include <functional>
#include <string>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "poincare/framework/context.h"
#include "poincare/framework/simulator.h"
#include "poincare/framework/system.h"
#include "poincare/testing/tight_simulator_options.h"

namespace poincare::testing {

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

}  // namespace poincare::testing
