#pragma once
/// @file
/// JugglingBall: a ball in vertical ballistic flight above a paddle that strikes it at
/// b = 0 with the impact law (8) of Klavins & Koditschek, section 2.2.
///
/// Units: SI. Height b in m (the paddle meets the ball at b = 0), velocities in m/s,
/// gravity in m/s^2, restitution dimensionless, periods in s.

#include <Eigen/Core>

#include "poincare/framework/leaf_system.h"

namespace poincare::models {

/// b'' = -gravity in flight; at b = 0 (falling) the paddle, moving at p' (the
/// `paddle_velocity` input), hits it:
///
///     b'_new = -alpha b' + (1 + alpha) p'     (eq. 8).
///
/// @system
/// name: JugglingBall
/// input_ports:
/// - paddle_velocity
/// output_ports:
/// - state
/// - height
/// - period
/// @endsystem
///
/// - Ports: `paddle_velocity` (1) [m/s], read only by the `impact` reset (no output depends
///   on it); `state` (2) = (b [m], b' [m/s]); `height` (1) = b, whose falling zero crossings
///   are the impacts (the section for a PhaseEstimator); `period` (1) [s] = 2 b_0 / gravity
///   with b_0 = sqrt(b'^2 + 2 gravity b), the flight time of the current flight (constant
///   along it): the model period of eq. (9), phi = t^- / s = (b_0 - b') / (2 b_0).
/// - State: continuous (b, b'). No discrete or abstract state.
/// - Parameters (numeric): `restitution` alpha [-] in [0, 1], `gravity` [m/s^2] > 0.
/// - Guards: `impact`, b falling through 0; reset b' <- -alpha b' + (1 + alpha) p'.
///   @throws std::exception (out of Simulator::AdvanceTo()) if the new velocity is not
///   > 0: the ball would not leave the paddle.
class JugglingBall final : public LeafSystem {
 public:
  struct Params {
    double restitution = 0.8;  ///< alpha [-].
    double gravity = 9.81;     ///< [m/s^2].
  };

  /// @throws std::exception if restitution is outside [0, 1] or gravity is not > 0.
  explicit JugglingBall(const Params& params);
  JugglingBall();

  const InputPort& paddle_velocity_input_port() const { return get_input_port(0); }
  const OutputPort& state_output_port() const { return get_output_port(0); }
  const OutputPort& height_output_port() const { return get_output_port(1); }
  const OutputPort& period_output_port() const { return get_output_port(2); }
  const Params& get_default_params() const { return params_; }

  /// The default state (b [m] >= 0, b' [m/s]), not (0, 0).
  void set_default_state(double height, double velocity);
  /// The time [s] since the last impact of a ball at (b, b') in flight: (b_0 - b') / gravity.
  static double CalcTimeSinceImpact(const Params& params, double height, double velocity);
  /// The flight time [s] 2 b_0 / gravity of the flight through (b, b').
  static double CalcFlightTime(const Params& params, double height, double velocity);

 private:
  void DoCalcTimeDerivatives(const LeafContext& context, DerivativeOutput* xdot) const final;
  Params params_;
};

}  // namespace poincare::models
