#pragma once
/// @file
/// Pid: a continuous-time PID controller acting elementwise on n channels, whose
/// derivative term reads the error rate from its own input port (no numerical
/// differentiation). Units: SI; see the class comment.

#include <Eigen/Core>

#include "poincare/framework/leaf_system.h"

namespace poincare {

/// PID control, per channel i = 0 ... n-1:
///
///     control_i = kp_i e_i + ki_i ∫₀ᵗ e_i dτ + kd_i ė_i
///
/// where e = `error` (the caller forms it, usually desired − measured) and ė = `error_rate`
/// (the caller forms it too, usually desired rate − measured rate, e.g. −q̇ for a constant
/// set point). The integral is a continuous state, x' = e, x(0) = 0, so the
/// integral term is exact to the integrator's tolerance. There is no derivative filter and
/// no anti-windup: put a Saturation after the output and mind the integral gain. (The
/// second seed's SemiQuad controller is kp = 800, ki = 0.1, kd = 10 on joint errors whose
/// rates are known.)
///
/// @system
/// name: Pid
/// input_ports:
/// - error
/// - error_rate
/// output_ports:
/// - control
/// @endsystem
///
/// - Ports: `error`, `error_rate`, `control` (size n each). `control` depends directly on
///   both inputs (through kp and kd).
/// - State: continuous x = ∫ e dt (n elements, named "integral0" ... "integral<n-1>"),
///   default 0.
/// - Parameters: `kp`, `ki`, `kd` (n elements each, one gain per channel); sweeps set them
///   in a context by name, e.g.
///   `leaf.SetNumericParameter(pid.GetNumericParameterIndex("kp"), kp)`.
/// - Units: [control] = [kp][e] = [ki][e]·s = [kd][e]/s; for a joint angle error [rad] and
///   a torque [N·m]: kp [N·m/rad], ki [N·m/(rad·s)], kd [N·m·s/rad].
class Pid final : public LeafSystem {
 public:
  /// The same gains on each of `size` channels.
  /// @throws std::exception if size < 1 or a gain is not finite.
  Pid(double kp, double ki, double kd, int size);
  /// One gain per channel (dim n >= 1 each).
  /// @throws std::exception if the sizes differ or are 0, or a gain is not finite.
  Pid(const Eigen::VectorXd& kp, const Eigen::VectorXd& ki, const Eigen::VectorXd& kd);

  const InputPort& error_input_port() const { return get_input_port(0); }
  const InputPort& error_rate_input_port() const { return get_input_port(1); }
  const OutputPort& control_output_port() const { return get_output_port(0); }
  NumericParameterIndex kp_parameter_index() const { return 0; }
  NumericParameterIndex ki_parameter_index() const { return 1; }
  NumericParameterIndex kd_parameter_index() const { return 2; }

 private:
  void DoCalcTimeDerivatives(const LeafContext& context,
                             DerivativeOutput* derivatives) const final;
};

}  // namespace poincare
