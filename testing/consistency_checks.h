#pragma once
/// @file
/// Every consistency check of poincare::testing: this header only includes the header of
/// each check family (one line each), so that code including
/// "poincare/testing/consistency_checks.h" keeps working; include a family's header to use
/// that family alone.
///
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

#include "poincare/testing/determinism_checks.h"
#include "poincare/testing/feedthrough_checks.h"
#include "poincare/testing/guard_reset_checks.h"
#include "poincare/testing/jacobian_checks.h"
#include "poincare/testing/mechanics_checks.h"
#include "poincare/testing/periodic_orbit_checks.h"
#include "poincare/testing/provides_state_jacobian.h"
#include "poincare/testing/tight_simulator_options.h"
