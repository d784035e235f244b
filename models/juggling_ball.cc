#include "poincare/models/juggling_ball.h"

#include <cmath>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"

namespace poincare::models {

namespace {
void CheckState(double b, double v, const char* function) {
  POINCARE_THROW_UNLESS(std::isfinite(b) && std::isfinite(v) && b >= 0.0 && !(b == 0.0 && v <= 0.0),
                        function, ": the ball state (b, b') = (", FormatNumber(b), ", ",
                        FormatNumber(v), ") must be finite with b >= 0 [m], and moving up if "
                        "b = 0 (a ball in flight above the paddle).");
}
}  // namespace

JugglingBall::JugglingBall() : JugglingBall(Params{}) {}

JugglingBall::JugglingBall(const Params& params) : params_(params) {
  POINCARE_THROW_UNLESS(params.restitution >= 0.0 && params.restitution <= 1.0,
                        "JugglingBall::JugglingBall(): restitution must be in [0, 1]; it is ",
                        FormatNumber(params.restitution), ".");
  POINCARE_THROW_UNLESS(std::isfinite(params.gravity) && params.gravity > 0.0,
                        "JugglingBall::JugglingBall(): gravity must be finite and > 0 [m/s^2]; "
                        "it is ", FormatNumber(params.gravity), ".");
  DeclareContinuousState(Eigen::Vector2d(1.0, 0.0), {"b", "bdot"});
  DeclareNumericParameter("restitution", Eigen::VectorXd::Constant(1, params.restitution));
  DeclareNumericParameter("gravity", Eigen::VectorXd::Constant(1, params.gravity));
  DeclareVectorInputPort("paddle_velocity", 1, {"pdot"});
  DeclareStateOutputPort("state", 0, 2, {"b", "bdot"});
  DeclareStateOutputPort("height", 0, 1, {"b"});
  DeclareVectorOutputPort(
      "period", 1,
      [](const LeafContext& c, Eigen::VectorXd* y) {
        const auto& x = c.get_continuous_state();
        (*y)[0] = CalcFlightTime({.restitution = c.get_numeric_parameter(0)[0],
                                  .gravity = c.get_numeric_parameter(1)[0]},
                                 std::max(x[0], 0.0), x[1]);
      },
      Prerequisites::Of({Source::kContinuousState, Source::kParameters}), {"period"});
  DeclareGuard(
      "impact", CrossingDirection::kFalling,
      [](const LeafContext& c) { return c.get_continuous_state()[0]; },
      [this](LeafContext* c) {
        // Read the paddle first: its command depends on the ball's incoming velocity.
        const double pdot = get_input_port(0).Eval(*c)[0];
        const double alpha = c->get_numeric_parameter(0)[0];
        const double v = c->get_continuous_state()[1];
        const double v_new = -alpha * v + (1.0 + alpha) * pdot;
        POINCARE_THROW_RUNTIME_UNLESS(v_new > 0.0, "JugglingBall: guard 'impact' of system '",
                                      GetPathName(), "' at t = ", FormatNumber(c->get_time()),
                                      " s: the rebound velocity -alpha b' + (1 + alpha) p' = ",
                                      FormatNumber(v_new), " m/s (b' = ", FormatNumber(v),
                                      " m/s, p' = ", FormatNumber(pdot),
                                      " m/s from input 'paddle_velocity') must be > 0, or the ball "
                                      "stays on the paddle.");
        c->GetMutableContinuousState()[1] = v_new;
      });
}

void JugglingBall::set_default_state(double height, double velocity) {
  CheckState(height, velocity, "JugglingBall::set_default_state()");
  set_default_continuous_state(Eigen::Vector2d(height, velocity));
}

double JugglingBall::CalcFlightTime(const Params& p, double b, double v) {
  return 2.0 * std::sqrt(v * v + 2.0 * p.gravity * b) / p.gravity;
}

double JugglingBall::CalcTimeSinceImpact(const Params& p, double b, double v) {
  CheckState(b, v, "JugglingBall::CalcTimeSinceImpact()");
  return (std::sqrt(v * v + 2.0 * p.gravity * b) - v) / p.gravity;
}

void JugglingBall::DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const {
  (*xdot)[0] = c.get_continuous_state()[1];
  (*xdot)[1] = -c.get_numeric_parameter(1)[0];
}

}  // namespace poincare::models
