#pragma once
/// @file
/// A user's own hybrid system, written against poincare's framework: a ball bouncing on a
/// table that oscillates sinusoidally (Holmes, "The dynamics of repeated impacts with a
/// sinusoidally vibrating table", J. Sound Vib. 84(2), 1982, without the small-amplitude
/// approximation). ball_on_table_test.cc tests it with poincare::testing; docs/testing.md
/// walks through the tests.
///
/// Units: SI (m, s, rad).

#include <cmath>
#include <memory>
#include <numbers>

#include <Eigen/Core>

#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/testing/provides_state_jacobian.h"

namespace ball_on_table {

constexpr double kGravity = 9.81;  // [m/s^2]

/// The table's surface, driven by time: s(t) = A sin(omega t).
///
/// @system
///   output "surface": (s, s_dot) [m, m/s]; reads only time and parameters.
/// Parameters: "amplitude" A [m] (default 0.05), "frequency" omega [rad/s] (default 4 pi,
/// a period of 0.5 s).
class SinusoidalTable final : public poincare::LeafSystem {
 public:
  SinusoidalTable() {
    DeclareNumericParameter("amplitude", Eigen::VectorXd::Constant(1, 0.05));
    DeclareNumericParameter("frequency", Eigen::VectorXd::Constant(1, 4.0 * std::numbers::pi));
    DeclareVectorOutputPort(
        "surface", 2,
        [](const poincare::LeafContext& c, Eigen::VectorXd* y) {
          const double a = c.get_numeric_parameter(0)[0], w = c.get_numeric_parameter(1)[0];
          const double t = c.get_time();
          *y = Eigen::Vector2d(a * std::sin(w * t), a * w * std::cos(w * t));
        },
        poincare::Prerequisites::Of({poincare::Source::kTime, poincare::Source::kParameters}),
        {"s", "s_dot"});
  }
};

/// A ball in vertical flight above the table: y'' = -g.
///
/// @system
///   input "surface": (s, s_dot) [m, m/s], the table's height and velocity.
///   output "height": y [m]; reads only the state (no direct feedthrough).
///   output "gap": y - s [m]; reads the state and the surface.
/// State: "y" [m], "v" [m/s] (default 0.3 m, at rest).
/// Parameters: "restitution" e [-] (default 0.8).
/// Guards: "impact", falling, g = y - s; the reset applies Newton's law of restitution
/// relative to the table: v+ - s_dot = -e (v- - s_dot), y unchanged.
class BouncingBall final : public poincare::LeafSystem,
                           public poincare::testing::ProvidesStateJacobian {
 public:
  BouncingBall() {
    DeclareVectorInputPort("surface", 2, {"s", "s_dot"});
    DeclareContinuousState(Eigen::Vector2d(0.3, 0.0), {"y", "v"});
    DeclareNumericParameter("restitution", Eigen::VectorXd::Constant(1, 0.8));
    DeclareVectorOutputPort(
        "height", 1,
        [](const poincare::LeafContext& c, Eigen::VectorXd* y) {
          *y = c.get_continuous_state().head(1);
        },
        poincare::Prerequisites::Of({poincare::Source::kContinuousState}));
    DeclareVectorOutputPort(
        "gap", 1,
        [this](const poincare::LeafContext& c, Eigen::VectorXd* y) {
          *y = Eigen::VectorXd::Constant(1, Gap(c));
        },
        poincare::Prerequisites::Of({poincare::Source::kContinuousState}).AndInput(0));
    DeclareGuard(
        "impact", poincare::CrossingDirection::kFalling,
        [this](const poincare::LeafContext& c) { return Gap(c); },
        [this](poincare::LeafContext* c) {
          const double e = c->get_numeric_parameter(0)[0];
          const double table_velocity = get_input_port(0).Eval(*c)[1];
          double& v = c->GetMutableContinuousState()[1];
          v = -e * v + (1.0 + e) * table_velocity;
        });
  }

  /// df/dx for x = (y, v): f = (v, -g).
  void CalcStateJacobian(const poincare::Context&, Eigen::MatrixXd* dfdx) const final {
    *dfdx << 0.0, 1.0, 0.0, 0.0;
  }

 private:
  double Gap(const poincare::LeafContext& c) const {
    return c.get_continuous_state()[0] - get_input_port(0).Eval(c)[0];
  }
  void DoCalcTimeDerivatives(const poincare::LeafContext& c,
                             poincare::DerivativeOutput* xdot) const final {
    (*xdot)[0] = c.get_continuous_state()[1];
    (*xdot)[1] = -kGravity;
  }
};

/// The diagram "ball_on_table": table.surface -> ball.surface; exports the ball's height.
inline std::unique_ptr<poincare::Diagram> MakeBallOnTable() {
  poincare::DiagramBuilder builder;
  auto* table = builder.AddNamedSystem("table", std::make_unique<SinusoidalTable>());
  auto* ball = builder.AddNamedSystem("ball", std::make_unique<BouncingBall>());
  builder.Connect(table->GetOutputPort("surface"), ball->GetInputPort("surface"));
  builder.ExportOutput(ball->GetOutputPort("height"), "height");
  return builder.Build("ball_on_table");
}

}  // namespace ball_on_table
