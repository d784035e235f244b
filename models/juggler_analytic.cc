#include "poincare/models/juggler_analytic.h"

// Derivations (docs/seeds/klavins_koditschek.md, section "Juggling").
//
// Map (10). On {phi_1 = 0} ball 1 is hit and gets phi_1' = R(x). Between hits phases advance
// linearly, so ball 2 reaches phi_2 = 1 after (1 - x) / z, when ball 1 is at
// C_1 = R(x) (1 - x) / z. Ball 2 gets phi_2' = R(C_1); ball 1 reaches phase 1 after
// (1 - C_1) / R(x), when ball 2 is at x' = R(C_1) (1 - C_1) / R(x).
//
// Fixed points: R(1/2) = R(0) = kappa_1, so (1/2, kappa_1) gives C_1 = 1/2, x' = 1/2,
// z' = kappa_1, and (0, kappa_1) gives C_1 = 1, x' = 0, z' = kappa_1.
//
// Linearization at (1/2, kappa_1), with R'(1/2) = 4 pi^2 kappa_2 = 2 kappa_1 q:
//   dC_1/dx = q - 1, dC_1/dz = -1 / (2 kappa_1), dx'/dC_1 = q - 1, dx'/dx|_C = -q, so
//   J = [[q^2 - 3q + 1, (1 - q)/(2 kappa_1)], [2 kappa_1 q (q - 1), -q]],
//   trace q^2 - 4q + 1, det q^2. Jury: |det| < 1 <=> q < 1; 1 - tr + det = 4q > 0;
//   1 + tr + det = 2 (q - 1)^2 > 0 for q != 1. Stable <=> 0 < q < 1.
// At (0, kappa_1), R'(0) = -2 kappa_1 q: J = [[1 + 2q, 1/kappa_1], [2 kappa_1 q (1 + 2q), 2q]],
//   det 0, trace 1 + 4q: multipliers 0 and 1 + 4q.

#include <cmath>
#include <stdexcept>
#include <string>

#include "poincare/framework/error.h"

namespace poincare::models {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kPhaseSlack = 1e-12;

void CheckField(const char* function, const JugglingFieldParams& p) {
  if (!(std::isfinite(p.kappa1) && p.kappa1 > 0.0)) {
    internal::ThrowInvalidArgument(function,
                                   "JugglingFieldParams::kappa1 = " + FormatNumber(p.kappa1) +
                                       " 1/s must be positive and finite.");
  }
  if (!std::isfinite(p.kappa2)) {
    internal::ThrowInvalidArgument(
        function, "JugglingFieldParams::kappa2 = " + FormatNumber(p.kappa2) + " must be finite.");
  }
  if (!(std::isfinite(p.a) && p.a > 0.0 && std::isfinite(p.b) && p.b > 0.0)) {
    internal::ThrowInvalidArgument(
        function, "JugglingFieldParams::a = " + FormatNumber(p.a) + ", b = " + FormatNumber(p.b) +
                      ": the frequency ratio A:B of eq. (5) must be positive.");
  }
}

void CheckOneToOne(const char* function, const JugglingFieldParams& p) {
  CheckField(function, p);
  if (p.a != 1.0 || p.b != 1.0) {
    internal::ThrowInvalidArgument(
        function,
        "the phase-velocity reset R(phi) and map (10) are for A = B = 1, but "
        "JugglingFieldParams has a = " +
            FormatNumber(p.a) + ", b = " + FormatNumber(p.b) + ".");
  }
}

void CheckGravity(const char* function, double gravity) {
  if (!(std::isfinite(gravity) && gravity > 0.0)) {
    internal::ThrowInvalidArgument(
        function, "gravity = " + FormatNumber(gravity) + " m/s^2 must be positive and finite.");
  }
}

void CheckRestitution(const char* function, double alpha) {
  if (!(std::isfinite(alpha) && alpha >= 0.0 && alpha <= 1.0)) {
    internal::ThrowInvalidArgument(
        function, "restitution alpha = " + FormatNumber(alpha) + " must be in [0, 1].");
  }
}

double Reset(const JugglingFieldParams& p, double phase) {
  return p.kappa1 - 2.0 * kPi * p.kappa2 * std::sin(2.0 * kPi * phase);
}
double ResetDerivative(const JugglingFieldParams& p, double phase) {
  return -4.0 * kPi * kPi * p.kappa2 * std::cos(2.0 * kPi * phase);
}

// R(phase), checked to give an upward rebound.
double PositiveReset(const char* function, const JugglingFieldParams& p, double phase) {
  const double r = Reset(p, phase);
  if (!(r > 0.0)) {
    internal::ThrowLogicError(
        function, "the reset phase velocity R(" + FormatNumber(phase) + ") = " + FormatNumber(r) +
                      " 1/s is not positive, so no rebound realizes it; keep "
                      "2 pi |kappa2| < kappa1 (here kappa1 = " +
                      FormatNumber(p.kappa1) + ", kappa2 = " + FormatNumber(p.kappa2) + ").");
  }
  return r;
}

struct MapPoint {
  double c_1, r_x, r_c, x_next;
};

MapPoint Evaluate(const char* function, const JugglingFieldParams& p, double x, double z) {
  CheckOneToOne(function, p);
  if (!(std::isfinite(x) && x >= 0.0 && x < 1.0)) {
    internal::ThrowInvalidArgument(
        function, "phi_2 = " + FormatNumber(x) + " is not a phase; phases are in [0, 1).");
  }
  if (!(std::isfinite(z) && z > 0.0)) {
    internal::ThrowInvalidArgument(
        function, "phi_2' = " + FormatNumber(z) + " 1/s must be positive and finite.");
  }
  MapPoint m;
  m.r_x = PositiveReset(function, p, x);
  m.c_1 = m.r_x * (1.0 - x) / z;
  m.r_c = PositiveReset(function, p, m.c_1);
  m.x_next = m.r_c * (1.0 - m.c_1) / m.r_x;
  if (m.c_1 > 1.0 + kPhaseSlack) {
    internal::ThrowLogicError(function,
                              "hits do not alternate at this state: ball 1 would be hit again "
                              "before ball 2 (ball 1's phase at ball 2's hit C_1 = " +
                                  FormatNumber(m.c_1) + " > 1).");
  }
  if (m.x_next > 1.0 + kPhaseSlack) {
    internal::ThrowLogicError(function,
                              "hits do not alternate at this state: ball 2 would be hit twice "
                              "before ball 1 (phi_2' = " +
                                  FormatNumber(m.x_next) + " > 1).");
  }
  return m;
}

// Partial derivatives of (x', z') with respect to (x, z).
Eigen::Matrix2d ReducedJacobian(const JugglingFieldParams& p, double x, double z,
                                const MapPoint& m) {
  const double dr_x = ResetDerivative(p, x);
  const double dr_c = ResetDerivative(p, m.c_1);
  const double dc_dx = (dr_x * (1.0 - x) - m.r_x) / z;
  const double dc_dz = -m.c_1 / z;
  const double dxn_dc = (dr_c * (1.0 - m.c_1) - m.r_c) / m.r_x;
  const double dxn_dx_direct = -m.x_next * dr_x / m.r_x;
  Eigen::Matrix2d J;
  J << dxn_dc * dc_dx + dxn_dx_direct, dxn_dc * dc_dz,  //
      dr_c * dc_dx, dr_c * dc_dz;
  return J;
}

}  // namespace

double CalcFieldPotential(const JugglingFieldParams& params, double phi_1, double phi_2) {
  CheckField("CalcFieldPotential", params);
  return std::cos(2.0 * kPi * (params.a * phi_2 - params.b * phi_1));
}

Eigen::Vector2d CalcReferenceField(const JugglingFieldParams& params, double phi_1,
                                   double phi_2) {
  CheckField("CalcReferenceField", params);
  const double sine = std::sin(2.0 * kPi * (params.a * phi_2 - params.b * phi_1));
  const Eigen::Vector2d grad_v = 2.0 * kPi * sine * Eigen::Vector2d(params.b, -params.a);
  return params.kappa1 * Eigen::Vector2d(params.a, params.b) - params.kappa2 * grad_v;
}

double CalcPhaseVelocityReset(const JugglingFieldParams& params, double other_phase) {
  CheckOneToOne("CalcPhaseVelocityReset", params);
  if (!std::isfinite(other_phase)) {
    internal::ThrowInvalidArgument(
        "CalcPhaseVelocityReset", "other_phase = " + FormatNumber(other_phase) + " is not finite.");
  }
  return PositiveReset("CalcPhaseVelocityReset", params, other_phase);
}

Eigen::Vector2d CalcBallPhaseCoordinates(double gravity, double height, double velocity) {
  CheckGravity("CalcBallPhaseCoordinates", gravity);
  if (!(std::isfinite(height) && height >= 0.0 && std::isfinite(velocity)) ||
      (height == 0.0 && velocity == 0.0)) {
    internal::ThrowInvalidArgument(
        "CalcBallPhaseCoordinates",
        "(b, b') = (" + FormatNumber(height) + ", " + FormatNumber(velocity) +
            ") is not a ball in flight: need finite b >= 0 m above the paddle and "
            "(b, b') != (0, 0).");
  }
  const double b0 = std::sqrt(velocity * velocity + 2.0 * gravity * height);
  return {(b0 - velocity) / (2.0 * b0), gravity / (2.0 * b0)};
}

Eigen::Vector2d CalcBallStateFromPhase(double gravity, double phase, double phase_velocity) {
  CheckGravity("CalcBallStateFromPhase", gravity);
  if (!(std::isfinite(phase) && phase >= 0.0 && phase <= 1.0)) {
    internal::ThrowInvalidArgument(
        "CalcBallStateFromPhase",
        "phase = " + FormatNumber(phase) + " must be in [0, 1] (1 = just before the hit).");
  }
  if (!(std::isfinite(phase_velocity) && phase_velocity > 0.0)) {
    internal::ThrowInvalidArgument(
        "CalcBallStateFromPhase",
        "phase_velocity = " + FormatNumber(phase_velocity) + " 1/s must be positive and finite.");
  }
  const double b0 = gravity / (2.0 * phase_velocity);
  const double v = b0 * (1.0 - 2.0 * phase);
  return {(b0 * b0 - v * v) / (2.0 * gravity), v};
}

double CalcImpactVelocity(double restitution, double ball_velocity, double paddle_velocity) {
  CheckRestitution("CalcImpactVelocity", restitution);
  return -restitution * ball_velocity + (1.0 + restitution) * paddle_velocity;
}

double CalcPaddleVelocityForRebound(double restitution, double ball_velocity,
                                    double rebound_velocity) {
  CheckRestitution("CalcPaddleVelocityForRebound", restitution);
  return (rebound_velocity + restitution * ball_velocity) / (1.0 + restitution);
}

double CalcReboundVelocity(double gravity, double phase_velocity) {
  CheckGravity("CalcReboundVelocity", gravity);
  if (!(std::isfinite(phase_velocity) && phase_velocity > 0.0)) {
    internal::ThrowInvalidArgument(
        "CalcReboundVelocity",
        "phase_velocity = " + FormatNumber(phase_velocity) + " 1/s must be positive and finite.");
  }
  return gravity / (2.0 * phase_velocity);
}

Eigen::Vector3d CalcJugglingReturnMap(const JugglingFieldParams& params,
                                      const Eigen::Vector3d& state) {
  const MapPoint m = Evaluate("CalcJugglingReturnMap", params, state(0), state(2));
  return {m.x_next, m.r_x, m.r_c};
}

Eigen::Matrix3d CalcJugglingReturnMapJacobian(const JugglingFieldParams& params,
                                              const Eigen::Vector3d& state) {
  const MapPoint m = Evaluate("CalcJugglingReturnMapJacobian", params, state(0), state(2));
  const Eigen::Matrix2d r = ReducedJacobian(params, state(0), state(2), m);
  Eigen::Matrix3d J;
  J << r(0, 0), 0.0, r(0, 1),                          //
      ResetDerivative(params, state(0)), 0.0, 0.0,  //
      r(1, 0), 0.0, r(1, 1);
  return J;
}

Eigen::Vector2d CalcReducedJugglingReturnMap(const JugglingFieldParams& params,
                                             const Eigen::Vector2d& state) {
  const MapPoint m = Evaluate("CalcReducedJugglingReturnMap", params, state(0), state(1));
  return {m.x_next, m.r_c};
}

Eigen::Matrix2d CalcReducedJugglingReturnMapJacobian(const JugglingFieldParams& params,
                                                     const Eigen::Vector2d& state) {
  const MapPoint m =
      Evaluate("CalcReducedJugglingReturnMapJacobian", params, state(0), state(1));
  return ReducedJacobian(params, state(0), state(1), m);
}

Eigen::Vector2d CalcInPhaseFixedPoint(const JugglingFieldParams& params) {
  CheckOneToOne("CalcInPhaseFixedPoint", params);
  return {0.0, params.kappa1};
}

Eigen::Vector2d CalcOutOfPhaseFixedPoint(const JugglingFieldParams& params) {
  CheckOneToOne("CalcOutOfPhaseFixedPoint", params);
  return {0.5, params.kappa1};
}

double CalcJugglingCouplingNumber(const JugglingFieldParams& params) {
  CheckField("CalcJugglingCouplingNumber", params);
  return 2.0 * kPi * kPi * params.kappa2 / params.kappa1;
}

Eigen::Vector2cd CalcOutOfPhaseMultipliers(const JugglingFieldParams& params) {
  CheckOneToOne("CalcOutOfPhaseMultipliers", params);
  const double q = 2.0 * kPi * kPi * params.kappa2 / params.kappa1;
  const double trace = q * q - 4.0 * q + 1.0;
  // Discriminant trace^2 - 4 q^2 = (q^2 - 6q + 1)(q - 1)^2.
  const std::complex<double> root = std::sqrt(std::complex<double>(trace * trace - 4.0 * q * q));
  return {0.5 * (trace + root), 0.5 * (trace - root)};
}

Eigen::Vector2d CalcInPhaseMultipliers(const JugglingFieldParams& params) {
  CheckOneToOne("CalcInPhaseMultipliers", params);
  const double q = 2.0 * kPi * kPi * params.kappa2 / params.kappa1;
  return {0.0, 1.0 + 4.0 * q};
}

bool IsOutOfPhaseJugglingStable(const JugglingFieldParams& params) {
  CheckOneToOne("IsOutOfPhaseJugglingStable", params);
  const double ratio = params.kappa2 / params.kappa1;
  return ratio > 0.0 && ratio < kMaxStableJugglingGainRatio;
}

}  // namespace poincare::models
