#pragma once
/// @file
/// Saturation: clamps each element of its input between a lower and an upper limit.
/// Units: SI; the limits carry the unit of the input.

#include <Eigen/Core>

#include "poincare/framework/leaf_system.h"

namespace poincare {

/// Elementwise saturation: y_i = min(max(u_i, lower_i), upper_i).
///
/// @system
/// name: Saturation
/// input_ports:
/// - u
/// output_ports:
/// - y
/// @endsystem
///
/// - Ports: `u`, `y` (size n); `y` depends directly on `u`. A NaN input element gives a
///   NaN output element (it is not silently clamped).
/// - State: none.
/// - Parameters: `lower` and `upper` (n elements each); -infinity or +infinity leaves that
///   side open. Sweeps may change them in a context, but lower <= upper must still hold
///   (the output calculation checks it).
/// - Units: those of the input.
class Saturation final : public LeafSystem {
 public:
  /// @param[in] lower, upper the limits (dim n >= 1 each).
  /// @throws std::exception if the sizes differ or are 0, if a limit is NaN, or if
  ///         lower_i > upper_i for some i (the message names i and both values).
  Saturation(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);
  /// The same limits on every element of a size-n signal.
  Saturation(int size, double lower, double upper);

  const InputPort& input_port() const { return get_input_port(0); }
  const OutputPort& output_port() const { return get_output_port(0); }
  NumericParameterIndex lower_parameter_index() const { return 0; }
  NumericParameterIndex upper_parameter_index() const { return 1; }
};

}  // namespace poincare
