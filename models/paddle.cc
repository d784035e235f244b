#include "poincare/models/paddle.h"

#include <cmath>
#include <string>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"

namespace poincare::models {

namespace {
int CheckIndex(int i, const char* function) {
  POINCARE_THROW_UNLESS(i == 1 || i == 2, function, ": the ball index must be 1 or 2; it is ", i,
                        ".");
  return i - 1;
}
}  // namespace

Paddle::Paddle() : Paddle(Params{}) {}

Paddle::Paddle(const Params& params) {
  POINCARE_THROW_UNLESS(params.restitution >= 0.0 && params.restitution <= 1.0 &&
                            std::isfinite(params.gravity) && params.gravity > 0.0,
                        "Paddle::Paddle(): need restitution in [0, 1] and gravity > 0; they are ",
                        FormatNumber(params.restitution), " and ", FormatNumber(params.gravity),
                        ".");
  DeclareNumericParameter("restitution", Eigen::VectorXd::Constant(1, params.restitution));
  DeclareNumericParameter("gravity", Eigen::VectorXd::Constant(1, params.gravity));
  for (int i = 1; i <= 2; ++i) {
    DeclareVectorInputPort("ball_state_" + std::to_string(i), 2, {"b", "bdot"});
    DeclareVectorInputPort("phase_velocity_command_" + std::to_string(i), 1, {"phase_velocity"});
  }
  for (int i = 1; i <= 2; ++i) {
    const int state_port = 2 * (i - 1), command_port = 2 * (i - 1) + 1;
    DeclareVectorOutputPort(
        "impact_velocity_" + std::to_string(i), 1,
        [this, state_port, command_port](const LeafContext& c, Eigen::VectorXd* y) {
          const double command = get_input_port(command_port).Eval(c)[0];
          POINCARE_THROW_RUNTIME_UNLESS(std::isfinite(command) && command > 0.0, "Paddle: system '",
                                        GetPathName(), "' at t = ", FormatNumber(c.get_time()),
                                        " s: the phase velocity command ", FormatNumber(command),
                                        " 1/s on input '", get_input_port(command_port).get_name(),
                                        "' must be > 0 (a ball needs an upward rebound). For the "
                                        "field (7) with A = B = 1 keep 2 pi kappa_2 < kappa_1.");
          (*y)[0] = CalcImpactVelocity({.restitution = c.get_numeric_parameter(0)[0],
                                        .gravity = c.get_numeric_parameter(1)[0]},
                                       get_input_port(state_port).Eval(c)[1], command);
        },
        Prerequisites::Of({Source::kParameters}).AndInput(state_port).AndInput(command_port),
        {"pdot"});
  }
}

const InputPort& Paddle::ball_state_input_port(int i) const {
  return get_input_port(2 * CheckIndex(i, "Paddle::ball_state_input_port()"));
}
const InputPort& Paddle::phase_velocity_command_input_port(int i) const {
  return get_input_port(2 * CheckIndex(i, "Paddle::phase_velocity_command_input_port()") + 1);
}
const OutputPort& Paddle::impact_velocity_output_port(int i) const {
  return get_output_port(CheckIndex(i, "Paddle::impact_velocity_output_port()"));
}

double Paddle::CalcImpactVelocity(const Params& p, double ball_velocity, double command) {
  const double rebound = p.gravity / (2.0 * command);
  return (rebound + p.restitution * ball_velocity) / (1.0 + p.restitution);
}

}  // namespace poincare::models
