#include "poincare/testing/tight_simulator_options.h"

namespace poincare::testing {

SimulatorOptions TightSimulatorOptions() {
  SimulatorOptions options;
  options.integrator.relative_tolerance = 1e-12;
  options.integrator.absolute_tolerance = 1e-12;
  return options;
}

}  // namespace poincare::testing
