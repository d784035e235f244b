#pragma once
/// @file
/// The determinism checks: runs that must agree bit for bit. Two simulations from copies of one
/// context must (a system may read nothing but its context), and so must a simulation with
/// caching on, one with caching off and one without the diagram's evaluation plan (a cached
/// value read after what it depends on changed, or a kernel that computes something else,
/// makes them differ).
///
///   EXPECT_TRUE(CheckSimulationDeterministic(*diagram, *context));
///   EXPECT_TRUE(CheckSameResultsWithoutCaching(*diagram, *context));
///
/// The checks follow the conventions of consistency_checks.h, which includes every family: a
/// failure with the reason, not an exception, when the property does not hold; random
/// points, where a check takes any, from a seeded generator; the cost stated on each check;
/// SI units.

#include <gtest/gtest.h>

#include "poincare/framework/context.h"
#include "poincare/framework/simulator.h"
#include "poincare/framework/system.h"

namespace poincare::testing {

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

}  // namespace poincare::testing
