#pragma once
/// @file
/// Internal to poincare::testing: giving a value to every input a context leaves without
/// one, so that the harness and the checks can evaluate and simulate a system whose inputs
/// the user did not fix (an unforced plant).

#include "poincare/framework/context.h"
#include "poincare/framework/system.h"

namespace poincare::testing::internal {

/// Fixes every input of the root context that has no value: vector inputs to zero, abstract
/// inputs to their model values. Inputs that have a value keep it.
void FixMissingInputsToZero(const System& system, Context* context);

}  // namespace poincare::testing::internal
