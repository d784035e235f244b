#pragma once
/// @file
/// The tutorial's systems (docs/tutorial.md): a damped oscillator kept swinging by an
/// escapement, as the pendulum of a clock is. Each time the oscillator passes its centre
/// moving up, the escapement gives it a velocity kick that depends on how fast it is going.
/// tutorial.cc simulates the diagram, finds its limit cycle and sweeps the escapement's gain;
/// kicked_oscillator_test.cc unit-tests it with poincare::testing.
///
/// Units: SI (m, s, rad).

#include <cmath>
#include <memory>
#include <numbers>

#include <Eigen/Core>

#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/systems/saturation.h"

namespace kicked_oscillator {

// [snippet:oscillator]
/// A damped linear oscillator, x'' + 2 zeta omega x' + omega^2 x = 0, that receives a
/// velocity kick each time it passes x = 0 moving up.
///
/// @system
///   input "kick": Delta v [m/s], the kick to give at the next crossing.
///   output "state": (x, v) [m, m/s]; reads only the state (no direct feedthrough).
/// State: "x" [m], "v" [m/s] (default 0.1 m, at rest).
/// Parameters: "omega" [rad/s] (default 2 pi), "damping" zeta [-] (default 0.05).
/// Guards: "crossing", rising, g = x; the reset adds the kick, v+ = v- + Delta v.
class KickedOscillator final : public poincare::LeafSystem {
 public:
  KickedOscillator() {
    DeclareVectorInputPort("kick", 1);
    DeclareContinuousState(Eigen::Vector2d(0.1, 0.0), {"x", "v"});
    DeclareNumericParameter("omega", Eigen::VectorXd::Constant(1, 2.0 * std::numbers::pi));
    DeclareNumericParameter("damping", Eigen::VectorXd::Constant(1, 0.05));
    DeclareVectorOutputPort(
        "state", 2,
        [](const poincare::LeafContext& c, Eigen::VectorXd* y) { *y = c.get_continuous_state(); },
        poincare::Prerequisites::Of({poincare::Source::kContinuousState}), {"x", "v"});
    DeclareGuard(
        "crossing", poincare::CrossingDirection::kRising,
        [](const poincare::LeafContext& c) { return c.get_continuous_state()[0]; },
        [this](poincare::LeafContext* c) {
          const double kick = get_input_port(0).Eval(*c)[0];
          c->GetMutableContinuousState()[1] += kick;
        });
  }

 private:
  void DoCalcTimeDerivatives(const poincare::LeafContext& c,
                             poincare::DerivativeOutput* xdot) const final {
    const double omega = c.get_numeric_parameter(0)[0];
    const double zeta = c.get_numeric_parameter(1)[0];
    const auto& x = c.get_continuous_state();
    (*xdot)[0] = x[1];
    (*xdot)[1] = -2.0 * zeta * omega * x[1] - omega * omega * x[0];
  }
};
// [/snippet:oscillator]

// [snippet:escapement]
/// The escapement's regulator: it asks for the kick that would bring the speed to a
/// target, scaled by a gain: Delta v = K (v_target - v).
///
/// @system
///   input "state": (x, v) [m, m/s].
///   output "kick": Delta v [m/s]; reads the input (direct feedthrough) and the parameters.
/// Parameters: "gain" K [-] (default 0.5), "target_speed" v_target [m/s] (default 1).
class Escapement final : public poincare::LeafSystem {
 public:
  Escapement() {
    DeclareVectorInputPort("state", 2, {"x", "v"});
    DeclareNumericParameter("gain", Eigen::VectorXd::Constant(1, 0.5));
    DeclareNumericParameter("target_speed", Eigen::VectorXd::Constant(1, 1.0));
    DeclareVectorOutputPort(
        "kick", 1,
        [this](const poincare::LeafContext& c, Eigen::VectorXd* y) {
          const double gain = c.get_numeric_parameter(0)[0];
          const double target = c.get_numeric_parameter(1)[0];
          (*y)[0] = gain * (target - get_input_port(0).Eval(c)[1]);
        },
        poincare::Prerequisites::Of({poincare::Source::kParameters}).AndInput(0));
  }
};
// [/snippet:escapement]

// [snippet:diagram]
/// The diagram "clock": oscillator.state -> escapement -> pawl -> oscillator.kick, where the
/// pawl (the library's Saturation) can push but not pull: it clamps the kick to [0, 1] m/s.
/// Exports the oscillator's state and the kick it receives.
inline std::unique_ptr<poincare::Diagram> MakeClock() {
  poincare::DiagramBuilder builder;
  auto* oscillator = builder.AddNamedSystem("oscillator", std::make_unique<KickedOscillator>());
  auto* escapement = builder.AddNamedSystem("escapement", std::make_unique<Escapement>());
  auto* pawl = builder.AddNamedSystem("pawl", std::make_unique<poincare::Saturation>(1, 0.0, 1.0));
  builder.Connect(oscillator->GetOutputPort("state"), escapement->GetInputPort("state"));
  builder.Connect(escapement->GetOutputPort("kick"), pawl->input_port());
  builder.Connect(pawl->output_port(), oscillator->GetInputPort("kick"));
  builder.ExportOutput(oscillator->GetOutputPort("state"), "state");
  builder.ExportOutput(pawl->output_port(), "kick");
  return builder.Build("clock");  // throws: an unconnected input, an algebraic loop, ...
}
// [/snippet:diagram]

// [snippet:closed_form]
/// The clock's period-one orbit in closed form, while the pawl does not clamp. From x = 0
/// going up with speed v, the oscillator returns to x = 0 going up after one damped period
/// T_d = 2 pi / (omega sqrt(1 - zeta^2)) with speed a v, a = exp(-zeta omega T_d). The kick
/// then makes it a v + K (v_target - a v). So the speed just after a kick obeys the linear
/// map v' = (1 - K) a v + K v_target, whose fixed point is v* = K v_target / (1 - (1 - K) a)
/// and whose multiplier is mu = (1 - K) a: stable for 1 - 1/a < K < 1 + 1/a.
struct ClockCycle {
  double period_sec;  ///< T_d [s].
  double speed;       ///< v*, just after the kick [m/s].
  double multiplier;  ///< mu [-].
};

inline ClockCycle CalcClockCycle(double omega, double zeta, double gain, double target_speed) {
  const double period = 2.0 * std::numbers::pi / (omega * std::sqrt(1.0 - zeta * zeta));
  const double a = std::exp(-zeta * omega * period);
  return {.period_sec = period,
          .speed = gain * target_speed / (1.0 - (1.0 - gain) * a),
          .multiplier = (1.0 - gain) * a};
}
// [/snippet:closed_form]

}  // namespace kicked_oscillator
