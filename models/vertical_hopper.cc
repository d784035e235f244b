#include "poincare/models/vertical_hopper.h"

#include <cmath>
#include <numbers>

#include "poincare/framework/error.h"
#include "poincare/models/hopper_analytic.h"

namespace poincare::models {

namespace {
constexpr double kPi = std::numbers::pi;

void CheckParams(const VerticalHopper::Params& p, const char* function) {
  POINCARE_THROW_UNLESS(std::isfinite(p.omega) && p.omega > 0.0, function,
                        ": omega must be finite and > 0 [rad/s]; it is ", p.omega, ".");
  POINCARE_THROW_UNLESS(std::isfinite(p.beta) && p.beta >= 0.0, function,
                        ": beta must be finite and >= 0; it is ", p.beta, ".");
  POINCARE_THROW_UNLESS(std::isfinite(p.gravity) && p.gravity > 0.0, function,
                        ": gravity must be finite and > 0 [m/s^2]; it is ", p.gravity, ".");
}

// theta_l = atan(1/beta): omega t swept from touchdown to the bottom.
double CompressionAngle(const VerticalHopper::Params& p) { return std::atan2(1.0, p.beta); }

double ThrustFactor(const VerticalHopper::Params& p, double k, double x_b) {
  return (1.0 - k) * std::exp(p.beta * kPi) / (1.0 - x_b);
}

// Lift-off speed after decompression from (x_b, 0) with set-point k:
// v = -K x_b / (1 - x_b), K = omega (1 - k) sqrt(1 + beta^2) e^(beta theta_l).
double LiftoffSpeedScale(const VerticalHopper::Params& p, double k) {
  return p.omega * (1.0 - k) * std::sqrt(1.0 + p.beta * p.beta) *
         std::exp(p.beta * CompressionAngle(p));
}
}  // namespace

VerticalHopper::VerticalHopper() : VerticalHopper(Params{}) {}

VerticalHopper::VerticalHopper(const Params& params) : params_(params) {
  CheckParams(params, "VerticalHopper::VerticalHopper()");
  DeclareContinuousState(Eigen::Vector2d(1.0, 0.0), {"x", "xdot"});
  DeclareDiscreteState(Eigen::Vector4d::Zero());  // group 1: x_b, t_b, tau, k
  omega_param_ = DeclareNumericParameter("omega", Eigen::VectorXd::Constant(1, params.omega));
  beta_param_ = DeclareNumericParameter("beta", Eigen::VectorXd::Constant(1, params.beta));
  gravity_param_ =
      DeclareNumericParameter("gravity", Eigen::VectorXd::Constant(1, params.gravity));
  set_point_port_ = DeclareVectorInputPort("set_point", 1, {"k_b"}).get_index();

  const Prerequisites state_and_mode =
      Prerequisites::Of({Source::kContinuousState, Source::kDiscreteState});
  state_port_ = DeclareStateOutputPort("state", 0, 2, {"x", "xdot"}).get_index();
  cycle_port_ = DeclareVectorOutputPort(
                    "cycle", 4,
                    [](const LeafContext& c, Eigen::VectorXd* y) { *y = c.get_discrete_state(1); },
                    Prerequisites::Of({Source::kDiscreteState}),
                    {"bottom_height", "bottom_time", "thrust_factor", "set_point"})
                    .get_index();
  period_port_ = DeclareVectorOutputPort(
                     "period", 1,
                     [this](const LeafContext& c, Eigen::VectorXd* y) {
                       const Eigen::VectorXd& cycle = c.get_discrete_state(1);
                       (*y)[0] = CalcPeriod(ReadParams(c), cycle[3], cycle[0]);
                     },
                     Prerequisites::Of({Source::kDiscreteState, Source::kParameters}), {"period"})
                     .get_index();
  DeclareMode("flight", &CalcFlightFlow);
  DeclareMode("compression", &CalcCompressionFlow);
  DeclareMode("decompression", &CalcDecompressionFlow);
  auto height = [](const LeafContext& c) { return c.get_continuous_state()[0]; };
  DeclareTransition("touchdown", "flight", "compression", CrossingDirection::kFalling, height);
  const Transition& bottom = DeclareTransition(
      "bottom", "compression", "decompression", CrossingDirection::kRising,
      [](const LeafContext& c) { return c.get_continuous_state()[1]; },
      [this](LeafContext* c) { ApplyBottomReset(c); });
  DeclareTransition("liftoff", "decompression", "flight", CrossingDirection::kRising, height);
  // The section is the bottom guard's value (x' in compression, -1 elsewhere), so that a
  // phase estimator's guard on it is evaluated with the bottom guard, once.
  section_port_ =
      DeclareGuardOutputPort("section", *bottom.guard, state_and_mode, {"section"}).get_index();
  set_default_state(default_state_);
}

void VerticalHopper::CalcFlightFlow(const HybridSystem& system, const LeafContext& c,
                                    DerivativeOutput* xdot) {
  const auto& self = static_cast<const VerticalHopper&>(system);
  (*xdot)[0] = c.get_continuous_state()[1];
  (*xdot)[1] = -c.get_numeric_parameter(self.gravity_param_)[0];
}

void VerticalHopper::CalcCompressionFlow(const HybridSystem& system, const LeafContext& c,
                                         DerivativeOutput* xdot) {
  const auto& self = static_cast<const VerticalHopper&>(system);
  const double w = c.get_numeric_parameter(self.omega_param_)[0];
  const double b = c.get_numeric_parameter(self.beta_param_)[0];
  const auto& x = c.get_continuous_state();
  (*xdot)[0] = x[1];
  (*xdot)[1] = -w * w * (1.0 + b * b) * x[0] - 2.0 * w * b * x[1];
}

// Decompression at the frequency omega tau of the cycle record (x_b, t_b, tau, k).
void VerticalHopper::CalcDecompressionFlow(const HybridSystem& system, const LeafContext& c,
                                           DerivativeOutput* xdot) {
  const auto& self = static_cast<const VerticalHopper&>(system);
  const double w2 = c.get_numeric_parameter(self.omega_param_)[0] * c.get_discrete_state(1)[2];
  const double b = c.get_numeric_parameter(self.beta_param_)[0];
  const auto& x = c.get_continuous_state();
  (*xdot)[0] = x[1];
  (*xdot)[1] = -w2 * w2 * (1.0 + b * b) * x[0] - 2.0 * w2 * b * x[1];
}

VerticalHopper::Params VerticalHopper::ReadParams(const LeafContext& c) const {
  return {.omega = c.get_numeric_parameter(omega_param_)[0],
          .beta = c.get_numeric_parameter(beta_param_)[0],
          .gravity = c.get_numeric_parameter(gravity_param_)[0]};
}

VerticalHopper::Params VerticalHopper::GetParams(const Context& context) const {
  return ReadParams(GetMyLeafContext(context, "VerticalHopper::GetParams()"));
}

void VerticalHopper::ApplyBottomReset(LeafContext* c) const {
  const double k = set_point_input_port().Eval(*c)[0];
  const double x_b = c->get_continuous_state()[0];
  const double t = c->get_time();
  POINCARE_THROW_RUNTIME_UNLESS(
      std::isfinite(k) && k < 1.0, "VerticalHopper: guard 'bottom' of system '", GetPathName(),
      "' at t = ", FormatNumber(t), " s: the set-point k_b = ", FormatNumber(k),
      " read from input port 'set_point' must be finite and < 1 (the decompression frequency "
      "omega_2 = omega (1 - k_b) e^(beta pi) / (1 - x_b) would be zero or negative). Keep the "
      "set-point below 1 (for the coupler of eq. 16: k_b + |k_s| < 1).");
  POINCARE_THROW_RUNTIME_UNLESS(
      x_b < 0.0, "VerticalHopper: guard 'bottom' of system '", GetPathName(), "' at t = ",
      FormatNumber(t), " s: the bottom is at x_b = ", FormatNumber(x_b),
      " m, but a bottom must have x_b < 0 (from x_b = 0 decompression never ends: the "
      "hopping height is zero). Start the hopper with a nonzero hopping height.");
  const Params p = ReadParams(*c);
  c->SetDiscreteState(1, Eigen::Vector4d(x_b, t, ThrustFactor(p, k, x_b), k));
}

double VerticalHopper::CalcPeriod(const Params& p, double k, double x_b) {
  // The corrected eq. (14), s = t_d + t_f + t_c (models/hopper_analytic.h).
  return models::CalcPeriod({.omega = p.omega, .beta = p.beta, .gravity = p.gravity}, k, x_b);
}

VerticalHopper::CycleRecord VerticalHopper::ReconstructCycle(const Params& p,
                                                             const InitialState& s,
                                                             double t) {
  const char* function = "VerticalHopper::SetState()";
  CheckParams(p, function);
  const double x = s.height, v = s.velocity, k = s.set_point;
  POINCARE_THROW_UNLESS(std::isfinite(x) && std::isfinite(v), function,
                        ": the state (x, x') = (", FormatNumber(x), ", ", FormatNumber(v), ") must be finite.");
  POINCARE_THROW_UNLESS(std::isfinite(k) && k < 1.0, function, ": the set-point ", FormatNumber(k),
                        " m must be finite and < 1 (the decompression frequency "
                        "omega (1 - k) e^(beta pi) / (1 - x_b) must be positive).");
  CycleRecord r;
  r.set_point = k;
  if (x < 0.0 && v == 0.0) {  // at a bottom: decompression starts now
    r.mode = kDecompression;
    r.bottom_height = x;
    r.bottom_time_sec = t;
    r.thrust_factor = ThrustFactor(p, k, x);
    r.period_sec = CalcPeriod(p, k, x);
    return r;
  }
  POINCARE_THROW_UNLESS(!(x < 0.0 && v > 0.0), function, ": (x, x') = (", FormatNumber(x), ", ", FormatNumber(v),
                        ") is a decompression state, which this function does not "
                        "reconstruct; start from the bottom it came from (x_b < 0, x' = 0).");
  POINCARE_THROW_UNLESS(!(x == 0.0 && v == 0.0), function,
                        ": (x, x') = (0, 0) is the rest state at zero hopping height; it is "
                        "no state of a hopping cycle.");
  double liftoff_speed = 0.0, time_since_liftoff = 0.0;
  if (x > 0.0 || (x == 0.0 && v > 0.0)) {
    r.mode = kFlight;
    liftoff_speed = std::sqrt(v * v + 2.0 * p.gravity * x);
    time_since_liftoff = (liftoff_speed - v) / p.gravity;
  } else {
    // Compression since touchdown: x = D e^(-beta omega t) sin(omega t), so
    // x'/x = omega (cot(omega t) - beta).
    r.mode = kCompression;
    double angle = 0.0, touchdown_velocity = v;
    if (x < 0.0) {
      angle = std::atan2(1.0, v / (p.omega * x) + p.beta);
      touchdown_velocity = p.omega * x * std::exp(p.beta * angle) / std::sin(angle);
    }
    liftoff_speed = -touchdown_velocity;
    time_since_liftoff = 2.0 * liftoff_speed / p.gravity + angle / p.omega;
  }
  const double K = LiftoffSpeedScale(p, k);
  POINCARE_THROW_UNLESS(liftoff_speed < K, function, ": no bottom leads to (x, x') = (", FormatNumber(x),
                        ", ", FormatNumber(v), ") with set-point ", FormatNumber(k),
                        ": its lift-off speed ", FormatNumber(liftoff_speed), " m/s is not below omega (1 - k) sqrt(1 + beta^2) "
                        "e^(beta theta_l) = ", K,
                        " m/s, the limit as x_b -> -inf. Lower the set-point or the energy.");
  r.bottom_height = -liftoff_speed / (K - liftoff_speed);
  r.thrust_factor = ThrustFactor(p, k, r.bottom_height);
  const double t_d = (kPi - CompressionAngle(p)) / (p.omega * r.thrust_factor);
  r.bottom_time_sec = t - time_since_liftoff - t_d;
  r.period_sec = CalcPeriod(p, k, r.bottom_height);
  return r;
}

void VerticalHopper::WriteState(LeafContext* c, const InitialState& s) const {
  const CycleRecord r = ReconstructCycle(ReadParams(*c), s, c->get_time());
  c->SetContinuousState(Eigen::Vector2d(s.height, s.velocity));
  c->SetDiscreteState(0, Eigen::VectorXd::Constant(1, r.mode));
  c->SetDiscreteState(1, Eigen::Vector4d(r.bottom_height, r.bottom_time_sec, r.thrust_factor,
                                         r.set_point));
}

void VerticalHopper::SetState(Context* context, const InitialState& state) const {
  WriteState(&GetMyMutableLeafContext(context, "VerticalHopper::SetState()"), state);
}

void VerticalHopper::set_default_state(const InitialState& state) {
  ReconstructCycle(params_, state, 0.0);  // validates
  default_state_ = state;
}

void VerticalHopper::AdjustDefaultContext(LeafContext* context) const {
  WriteState(context, default_state_);
}

VerticalHopper::CycleRecord VerticalHopper::GetCycle(const Context& context) const {
  const LeafContext& c = GetMyLeafContext(context, "VerticalHopper::GetCycle()");
  const Eigen::VectorXd& d = c.get_discrete_state(1);
  CycleRecord r;
  r.mode = GetMode(c);
  r.bottom_height = d[0];
  r.bottom_time_sec = d[1];
  r.thrust_factor = d[2];
  r.set_point = d[3];
  r.period_sec = CalcPeriod(ReadParams(c), d[3], d[0]);
  return r;
}

}  // namespace poincare::models
