#pragma once
/// @file
/// Constant: a source whose output is a constant vector. Units: SI, those of the value.

#include <Eigen/Core>

#include "poincare/framework/leaf_system.h"

namespace poincare {

/// Outputs a constant vector, y = value.
///
/// @system
/// name: Constant
/// output_ports:
/// - y
/// @endsystem
///
/// - Ports: `y` (size n) = value. No inputs, so no direct feedthrough.
/// - State: none.
/// - Parameters: `value` (n elements), the output; a sweep may change it in a context.
/// - Units: those of the value.
class Constant final : public LeafSystem {
 public:
  /// @param[in] value the output (dim n >= 1).
  /// @throws std::exception if `value` is empty or not finite.
  explicit Constant(const Eigen::VectorXd& value);
  /// A scalar constant (n = 1).
  explicit Constant(double value);

  const OutputPort& output_port() const { return get_output_port(0); }
  /// The index of the parameter `value`.
  NumericParameterIndex value_parameter_index() const { return 0; }
};

}  // namespace poincare
