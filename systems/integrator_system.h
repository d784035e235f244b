#pragma once
/// @file
/// IntegratorSystem: the block x' = u, y = x. (The name avoids poincare::Integrator, the
/// numerical ODE integrator in framework/integrator.h.) Units: SI; [x] = [u] * s.

#include <Eigen/Core>

#include "poincare/framework/leaf_system.h"

namespace poincare {

/// Integrates its input: x' = u, y = x.
///
/// @system
/// name: IntegratorSystem
/// input_ports:
/// - u
/// output_ports:
/// - y
/// @endsystem
///
/// - Ports: `u`, `y` (size n). `y` reads only the state, so there is no direct
///   feedthrough: an IntegratorSystem breaks algebraic loops.
/// - State: continuous x (n elements, named "x0" ... "x<n-1>"); its default (the
///   initial value of a fresh context) is set by the constructor or
///   set_default_integral_value().
/// - Parameters: none.
/// - Units: [y] = [x] = [u] * s.
class IntegratorSystem final : public LeafSystem {
 public:
  /// An integrator of dimension `size` >= 1 starting at x = 0.
  /// @throws std::exception if size < 1.
  explicit IntegratorSystem(int size);
  /// An integrator starting at x = `initial_value` (dim n >= 1).
  /// @throws std::exception if `initial_value` is empty.
  explicit IntegratorSystem(const Eigen::VectorXd& initial_value);

  const InputPort& input_port() const { return get_input_port(0); }
  const OutputPort& output_port() const { return get_output_port(0); }

  /// Sets the state that contexts made from now on start with (dim n).
  /// @throws std::exception on a size mismatch.
  void set_default_integral_value(const Eigen::VectorXd& value);
  /// Sets x in `context` (this system's context, or one of a diagram containing it).
  /// @throws std::exception on a size mismatch or a context of another system.
  void SetIntegralValue(Context* context, const Eigen::VectorXd& value) const;
};

}  // namespace poincare
