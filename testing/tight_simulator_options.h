#pragma once
/// @file
/// The simulator options the simulating checks use by default: tolerances tight enough that
/// what a check measures (an energy drift, a Jacobian of a flow, a return map) is the
/// system's and not the integrator's.

#include "poincare/framework/simulator.h"

namespace poincare::testing {

/// Simulator options with Dormand-Prince relative and absolute tolerances of 1e-12 and
/// the default event time tolerance (1e-12 s): what the simulating checks use by default.
SimulatorOptions TightSimulatorOptions();

}  // namespace poincare::testing
