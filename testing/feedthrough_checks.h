#pragma once
/// @file
/// The direct-feedthrough check: whether what a system declares about which outputs read
/// which inputs (the outputs' prerequisites, from which System::HasDirectFeedthrough() is
/// decided) matches what its outputs do when one input changes alone. A dependence that is
/// not declared makes a cached output go stale and hides algebraic loops from
/// DiagramBuilder::Build().
///
///   EXPECT_TRUE(CheckDirectFeedthrough(ball));
///
/// The check follows the conventions of consistency_checks.h, which includes every family: a
/// failure with the reason, not an exception, when the property does not hold; random
/// points, where a check takes any, from a seeded generator; the cost stated on each check;
/// SI units.

#include <gtest/gtest.h>

#include "poincare/framework/context.h"
#include "poincare/framework/system.h"

namespace poincare::testing {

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

}  // namespace poincare::testing
