#include "poincare/models/hopper_analytic.h"

// Derivations (docs/seeds/klavins_koditschek.md has them in full, with the simulations that
// confirm each one to 1e-12).
//
// Decompression from the bottom (x_b, 0), omega_2 = omega tau, beta_2 = beta:
//   x(t)  = x_b e^(-beta theta) (cos theta + beta sin theta),        theta = omega_2 t,
//   x'(t) = -x_b omega_2 (1 + beta^2) e^(-beta theta) sin theta.
// It ends at x = 0, where tan theta = -1/beta, i.e. theta = pi - theta_l; so
//   t_d = (pi - theta_l) / (omega tau),
//   v   = -x_b omega tau sqrt(1 + beta^2) e^(-beta (pi - theta_l))   (sin theta_l = 1/sqrt(1+beta^2))
// and with tau = (1 - k) e^(beta pi) / (1 - x_b):
//   t_d = a (1 - x_b) / (1 - k),   v = -omega (1 - k) sqrt(1 + beta^2) e^(beta theta_l) x_b / (1 - x_b).
// Flight: t_f = 2 v / gravity; touchdown at -v.
// Compression from (0, -v): x(t) = -(v / omega) e^(-beta omega t) sin(omega t), which has
// x' = 0 at omega t = theta_l: t_c = theta_l / omega and the next bottom
//   -(v / omega) e^(-beta theta_l) / sqrt(1 + beta^2) = (1 - k) x_b / (1 - x_b) = f_k(x_b).
// The period is s_k(x_b) = t_d + t_f + t_c. The printed eq. (14) has (pi - theta_l) e^(+beta pi)
// in place of (pi - theta_l) e^(-beta pi) / omega in its first term.

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "poincare/framework/error.h"

namespace poincare::models {
namespace {

constexpr double kPi = std::numbers::pi;

// Slack for the alternation checks, which compare computed phases with 1.
constexpr double kPhaseSlack = 1e-12;

void CheckParams(const char* function, const HopperParams& params) {
  if (!(std::isfinite(params.omega) && params.omega > 0.0)) {
    internal::ThrowInvalidArgument(function, "HopperParams::omega = " + FormatNumber(params.omega) +
                                                 " rad/s must be positive and finite.");
  }
  if (!(std::isfinite(params.beta) && params.beta >= 0.0)) {
    internal::ThrowInvalidArgument(
        function, "HopperParams::beta = " + FormatNumber(params.beta) +
                      " must be finite and >= 0 (the spring damping is 2 omega beta).");
  }
  if (!(std::isfinite(params.gravity) && params.gravity > 0.0)) {
    internal::ThrowInvalidArgument(function,
                                   "HopperParams::gravity = " + FormatNumber(params.gravity) +
                                       " m/s^2 must be positive and finite.");
  }
}

void CheckSetPoint(const char* function, double k, const char* name) {
  if (!(std::isfinite(k) && k < 1.0)) {
    internal::ThrowInvalidArgument(
        function, std::string("set-point ") + name + " = " + FormatNumber(k) +
                      " m is not below 1 m: the thrust factor tau = (1 - k) e^(beta pi) / "
                      "(1 - x_b) would be <= 0, so the decompression spring omega tau would have "
                      "zero (k = 1) or negative frequency and non-positive stiffness. Use k < 1 "
                      "(k < 0 for a hopping set-point).");
  }
}

void CheckBottom(const char* function, double x_b) {
  if (!std::isfinite(x_b)) {
    internal::ThrowInvalidArgument(
        function, "bottom x_b = " + FormatNumber(x_b) + " m must be finite and < 0.");
  }
  if (x_b == 0.0) {
    internal::ThrowInvalidArgument(
        function,
        "bottom x_b = 0 m: decompression from the rest state (0, 0) never ends (the "
        "leg stays at x = 0 and never lifts off); a bottom needs x_b < 0.");
  }
  if (x_b > 0.0) {
    internal::ThrowInvalidArgument(
        function, "x_b = " + FormatNumber(x_b) +
                      " m is not a bottom point: x > 0 is flight; a bottom has x_b < 0.");
  }
}

void CheckPhase(const char* function, double phase, const char* name) {
  if (!(std::isfinite(phase) && phase >= 0.0 && phase < 1.0)) {
    internal::ThrowInvalidArgument(function, std::string(name) + " = " + FormatNumber(phase) +
                                                 " is not a phase; phases are in [0, 1).");
  }
}

void CheckCoupling(const char* function, const HopperCoupling& coupling) {
  if (!(std::isfinite(coupling.k_b) && coupling.k_b < 0.0)) {
    internal::ThrowInvalidArgument(function, "HopperCoupling::k_b = " + FormatNumber(coupling.k_b) +
                                                 " m is not a hopping set-point; it must be < 0.");
  }
  if (!(std::isfinite(coupling.k_s) && coupling.k_b + std::abs(coupling.k_s) < 1.0)) {
    internal::ThrowInvalidArgument(
        function, "HopperCoupling::k_s = " + FormatNumber(coupling.k_s) +
                      " m with k_b = " + FormatNumber(coupling.k_b) +
                      " m lets R(phi) = k_b - k_s sin(2 pi phi) reach k_b + |k_s| >= 1 m, where "
                      "the thrust factor is <= 0; use |k_s| < 1 - k_b = " +
                      FormatNumber(1.0 - coupling.k_b) + " m.");
  }
}

void CheckLandingVelocity(const char* function, double landing_velocity) {
  if (!(std::isfinite(landing_velocity) && landing_velocity < 0.0)) {
    internal::ThrowInvalidArgument(
        function, "landing_velocity = " + FormatNumber(landing_velocity) +
                      " m/s must be finite and < 0 (the leg touches down falling).");
  }
}

// ---- Unchecked closed forms. Arguments are valid when these are called. ----

struct Model {
  double a, b, c;  // the period constants
};

Model MakeModel(const HopperParams& p) {
  const double theta_l = std::atan2(1.0, p.beta);
  return {(kPi - theta_l) * std::exp(-p.beta * kPi) / p.omega,
          2.0 * p.omega * std::sqrt(1.0 + p.beta * p.beta) * std::exp(p.beta * theta_l) / p.gravity,
          theta_l / p.omega};
}

// s_k(x) and its partial derivatives.
double S(const Model& m, double k, double x) {
  return m.a * (1.0 - x) / (1.0 - k) - m.b * (1.0 - k) * x / (1.0 - x) + m.c;
}
double SdX(const Model& m, double k, double x) {
  return -m.a / (1.0 - k) - m.b * (1.0 - k) / ((1.0 - x) * (1.0 - x));
}
double SdK(const Model& m, double k, double x) {
  return m.a * (1.0 - x) / ((1.0 - k) * (1.0 - k)) + m.b * x / (1.0 - x);
}
// f_k(x) and its partial derivatives.
double F(double k, double x) { return (1.0 - k) * x / (1.0 - x); }
double FdX(double k, double x) { return (1.0 - k) / ((1.0 - x) * (1.0 - x)); }
double FdK(double x) { return -x / (1.0 - x); }

double MinPeriod(const Model& m, double k) { return m.a / (1.0 - k) + m.c; }

// s_k^{-1}(T): s = A u - B / u + B + c with u = 1 - x, A = a/(1-k), B = b(1-k); the quadratic
// A u^2 - (T - B - c) u - B = 0 has one positive root (the product of its roots is -B/A < 0).
double SInverse(const Model& m, double k, double period) {
  const double A = m.a / (1.0 - k);
  const double B = m.b * (1.0 - k);
  const double p = period - B - m.c;
  const double disc = std::sqrt(p * p + 4.0 * A * B);
  // Both forms of the positive root; the second avoids cancellation when p < 0.
  const double u = p >= 0.0 ? (p + disc) / (2.0 * A) : 2.0 * B / (disc - p);
  return 1.0 - u;
}

void CheckPeriod(const char* function, const Model& m, double k, double period,
                 const char* name) {
  const double min_period = MinPeriod(m, k);
  if (!(std::isfinite(period) && period > min_period)) {
    internal::ThrowInvalidArgument(
        function, std::string(name) + " = " + FormatNumber(period) +
                      " s is not the period of any cycle with set-point k = " + FormatNumber(k) +
                      " m: s_k maps bottoms x_b < 0 onto (" + FormatNumber(min_period) +
                      ", inf) s.");
  }
}

// G(k_old, k_new, T) = s_{k_new}(f_{k_old}(s_{k_old}^{-1}(T))) and its partial derivatives.
struct PeriodUpdate {
  double value;
  double d_period;  // dG/dT
  double d_k_old;   // dG/dk_old
  double d_k_new;   // dG/dk_new
};

PeriodUpdate G(const Model& m, double k_old, double k_new, double period) {
  const double x = SInverse(m, k_old, period);  // bottom that started the cycle just ended
  const double y = F(k_old, x);                  // the bottom reached now
  const double s_y = SdX(m, k_new, y);
  const double s_x = SdX(m, k_old, x);
  PeriodUpdate out;
  out.value = S(m, k_new, y);
  out.d_period = s_y * FdX(k_old, x) / s_x;
  // d/dk_old of f(k_old, x(k_old, T)), with dx/dk_old = -s_k(k_old, x) / s_x(k_old, x).
  out.d_k_old = s_y * (FdK(x) - FdX(k_old, x) * SdK(m, k_old, x) / s_x);
  out.d_k_new = SdK(m, k_new, y);
  return out;
}

double SetPoint(const HopperCoupling& q, double phase) {
  return q.k_b - q.k_s * std::sin(2.0 * kPi * phase);
}
double SetPointDerivative(const HopperCoupling& q, double phase) {
  return -2.0 * kPi * q.k_s * std::cos(2.0 * kPi * phase);
}

void CheckAlternation(const char* function, double c_1, double phase_next) {
  if (c_1 > 1.0 + kPhaseSlack) {
    internal::ThrowLogicError(
        function,
        "resets do not alternate at this state: hopper 1 completes its next cycle "
        "before hopper 2 reaches its bottom (hopper 1's phase at hopper 2's reset "
        "would be C_1 = " +
            FormatNumber(c_1) +
            " > 1). The map assumes one reset of hopper 2 between two resets of "
            "hopper 1.");
  }
  if (phase_next > 1.0 + kPhaseSlack) {
    internal::ThrowLogicError(
        function,
        "resets do not alternate at this state: hopper 2 completes a second cycle "
        "before hopper 1 returns to its bottom (phi_2' = " +
            FormatNumber(phase_next) +
            " > 1). The map assumes one reset of hopper 2 between two resets of "
            "hopper 1.");
  }
}

// Eq. (19) for given constants.
Eigen::Matrix3d Jacobian19(const Model& m, const HopperCoupling& q) {
  const double kb = q.k_b;
  const double T = m.a - m.b * kb + m.c;
  const double d = kb * q.k_s * kPi * m.b / ((1.0 - kb) * T);
  const double mu = 1.0 / (1.0 - kb);
  Eigen::Matrix3d J;
  J << mu, 2.0 * T * d, 0.0,                                                    //
      (2.0 + d) / (2.0 * T * (1.0 - kb)), 1.0 + 3.0 * d + d * d,                  //
      (2.0 - kb + d * (1.0 - kb)) / (2.0 * T * (kb - 1.0)),                      //
      d / (kb - 1.0), -2.0 * T * d * (1.0 + d), mu + d;
  return J;
}

}  // namespace

double CalcCompressionAngle(const HopperParams& params) {
  CheckParams("CalcCompressionAngle", params);
  return std::atan2(1.0, params.beta);
}

double CalcThrustFactor(const HopperParams& params, double k, double x_b) {
  CheckParams("CalcThrustFactor", params);
  CheckSetPoint("CalcThrustFactor", k, "k");
  CheckBottom("CalcThrustFactor", x_b);
  return (1.0 - k) * std::exp(params.beta * kPi) / (1.0 - x_b);
}

double CalcDecompressionTime(const HopperParams& params, double k, double x_b) {
  CheckParams("CalcDecompressionTime", params);
  CheckSetPoint("CalcDecompressionTime", k, "k");
  CheckBottom("CalcDecompressionTime", x_b);
  // t_d = (pi - theta_l) / (omega tau) = a (1 - x_b) / (1 - k).
  return MakeModel(params).a * (1.0 - x_b) / (1.0 - k);
}

double CalcTakeoffVelocity(const HopperParams& params, double k, double x_b) {
  CheckParams("CalcTakeoffVelocity", params);
  CheckSetPoint("CalcTakeoffVelocity", k, "k");
  CheckBottom("CalcTakeoffVelocity", x_b);
  const double theta_l = std::atan2(1.0, params.beta);
  return -params.omega * (1.0 - k) * std::sqrt(1.0 + params.beta * params.beta) *
         std::exp(params.beta * theta_l) * x_b / (1.0 - x_b);
}

double CalcFlightTime(const HopperParams& params, double k, double x_b) {
  CheckParams("CalcFlightTime", params);
  CheckSetPoint("CalcFlightTime", k, "k");
  CheckBottom("CalcFlightTime", x_b);
  // 2 v / gravity = -b (1 - k) x_b / (1 - x_b).
  return -MakeModel(params).b * (1.0 - k) * x_b / (1.0 - x_b);
}

double CalcCompressionTime(const HopperParams& params, double landing_velocity) {
  CheckParams("CalcCompressionTime", params);
  CheckLandingVelocity("CalcCompressionTime", landing_velocity);
  return std::atan2(1.0, params.beta) / params.omega;
}

double CalcCompressionBottom(const HopperParams& params, double landing_velocity) {
  CheckParams("CalcCompressionBottom", params);
  CheckLandingVelocity("CalcCompressionBottom", landing_velocity);
  const double theta_l = std::atan2(1.0, params.beta);
  return landing_velocity * std::exp(-params.beta * theta_l) /
         (params.omega * std::sqrt(1.0 + params.beta * params.beta));
}

double CalcTimeToApex(const HopperParams& params, double k, double x_b) {
  CheckParams("CalcTimeToApex", params);
  CheckSetPoint("CalcTimeToApex", k, "k");
  CheckBottom("CalcTimeToApex", x_b);
  const Model m = MakeModel(params);
  // t_d + v / gravity = t_d + t_f / 2.
  return m.a * (1.0 - x_b) / (1.0 - k) - 0.5 * m.b * (1.0 - k) * x_b / (1.0 - x_b);
}

double CalcApexHeight(const HopperParams& params, double k, double x_b) {
  CheckParams("CalcApexHeight", params);
  CheckSetPoint("CalcApexHeight", k, "k");
  CheckBottom("CalcApexHeight", x_b);
  const double v = CalcTakeoffVelocity(params, k, x_b);
  return v * v / (2.0 * params.gravity);
}

double CalcBottomReturnMap(double k, double x_b) {
  CheckSetPoint("CalcBottomReturnMap", k, "k");
  CheckBottom("CalcBottomReturnMap", x_b);
  return F(k, x_b);
}

HopperPeriodConstants CalcPeriodConstants(const HopperParams& params) {
  CheckParams("CalcPeriodConstants", params);
  const Model m = MakeModel(params);
  return {m.a, m.b, m.c};
}

HopperPeriodConstants CalcPrintedPeriodConstants(const HopperParams& params) {
  CheckParams("CalcPrintedPeriodConstants", params);
  const Model m = MakeModel(params);
  const double theta_l = std::atan2(1.0, params.beta);
  return {(kPi - theta_l) * std::exp(params.beta * kPi), m.b, m.c};
}

double CalcPeriod(const HopperParams& params, double k, double x_b) {
  CheckParams("CalcPeriod", params);
  CheckSetPoint("CalcPeriod", k, "k");
  CheckBottom("CalcPeriod", x_b);
  return S(MakeModel(params), k, x_b);
}

double CalcPrintedPeriod(const HopperParams& params, double k, double x_b) {
  CheckParams("CalcPrintedPeriod", params);
  CheckSetPoint("CalcPrintedPeriod", k, "k");
  CheckBottom("CalcPrintedPeriod", x_b);
  const Model m = MakeModel(params);
  const double theta_l = std::atan2(1.0, params.beta);
  const double printed_a = (kPi - theta_l) * std::exp(params.beta * kPi);
  return printed_a * (1.0 - x_b) / (1.0 - k) - m.b * (1.0 - k) * x_b / (1.0 - x_b) + m.c;
}

double CalcMinimumPeriod(const HopperParams& params, double k) {
  CheckParams("CalcMinimumPeriod", params);
  CheckSetPoint("CalcMinimumPeriod", k, "k");
  return MinPeriod(MakeModel(params), k);
}

double CalcPeriodInverse(const HopperParams& params, double k, double period) {
  CheckParams("CalcPeriodInverse", params);
  CheckSetPoint("CalcPeriodInverse", k, "k");
  const Model m = MakeModel(params);
  CheckPeriod("CalcPeriodInverse", m, k, period, "period");
  return SInverse(m, k, period);
}

double CalcConjugateMap(const HopperParams& params, double k_old, double k_new, double period) {
  CheckParams("CalcConjugateMap", params);
  CheckSetPoint("CalcConjugateMap", k_old, "k_old");
  CheckSetPoint("CalcConjugateMap", k_new, "k_new");
  const Model m = MakeModel(params);
  CheckPeriod("CalcConjugateMap", m, k_old, period, "period");
  return G(m, k_old, k_new, period).value;
}

double CalcSetPointReset(const HopperCoupling& coupling, double phase) {
  CheckCoupling("CalcSetPointReset", coupling);
  if (!std::isfinite(phase)) {
    internal::ThrowInvalidArgument("CalcSetPointReset",
                                   "phase = " + FormatNumber(phase) + " is not finite.");
  }
  return SetPoint(coupling, phase);
}

double CalcFixedPointPeriod(const HopperParams& params, double k_b) {
  CheckParams("CalcFixedPointPeriod", params);
  if (!(std::isfinite(k_b) && k_b < 0.0)) {
    internal::ThrowInvalidArgument(
        "CalcFixedPointPeriod",
        "k_b = " + FormatNumber(k_b) + " m is not a hopping set-point; it must be < 0.");
  }
  const Model m = MakeModel(params);
  return m.a - m.b * k_b + m.c;  // s_{k_b}(k_b)
}

Eigen::Vector3d CalcCoupledFixedPoint(const HopperParams& params, const HopperCoupling& coupling) {
  CheckCoupling("CalcCoupledFixedPoint", coupling);
  const double T = CalcFixedPointPeriod(params, coupling.k_b);
  return {T, 0.5, T};
}

Eigen::Vector3d CalcCoupledReturnMap(const HopperParams& params, const HopperCoupling& coupling,
                                     const Eigen::Vector3d& state) {
  const char* fn = "CalcCoupledReturnMap";
  CheckParams(fn, params);
  CheckCoupling(fn, coupling);
  CheckPhase(fn, state(1), "phi_2 = state(1)");
  const Model m = MakeModel(params);
  const double k1 = SetPoint(coupling, state(1));
  CheckPeriod(fn, m, k1, state(0), "T_1 = state(0)");
  const double x_next = G(m, k1, k1, state(0)).value;
  const double c_1 = state(2) * (1.0 - state(1)) / x_next;
  const double k2 = SetPoint(coupling, c_1);
  CheckPeriod(fn, m, k2, state(2), "T_2 = state(2)");
  const double z_next = G(m, k2, k2, state(2)).value;
  const double y_next = x_next * (1.0 - c_1) / z_next;
  CheckAlternation(fn, c_1, y_next);
  return {x_next, y_next, z_next};
}

Eigen::Matrix3d CalcCoupledReturnMapJacobian(const HopperParams& params,
                                             const HopperCoupling& coupling,
                                             const Eigen::Vector3d& state) {
  const char* fn = "CalcCoupledReturnMapJacobian";
  CheckParams(fn, params);
  CheckCoupling(fn, coupling);
  CheckPhase(fn, state(1), "phi_2 = state(1)");
  const Model m = MakeModel(params);
  const double x = state(0), y = state(1), z = state(2);
  // x' = g(R(y), x), with dg/dk = dG/dk_old + dG/dk_new for the paper's g_k.
  const double k1 = SetPoint(coupling, y);
  CheckPeriod(fn, m, k1, x, "T_1 = state(0)");
  const PeriodUpdate g1 = G(m, k1, k1, x);
  const double xn = g1.value;
  const Eigen::RowVector3d d_xn(g1.d_period, (g1.d_k_old + g1.d_k_new) *
                                                 SetPointDerivative(coupling, y), 0.0);
  // C_1 = z (1 - y) / x'.
  const double c_1 = z * (1.0 - y) / xn;
  const Eigen::RowVector3d d_c = Eigen::RowVector3d(0.0, -z / xn, (1.0 - y) / xn) - c_1 / xn * d_xn;
  // z' = g(R(C_1), z).
  const double k2 = SetPoint(coupling, c_1);
  CheckPeriod(fn, m, k2, z, "T_2 = state(2)");
  const PeriodUpdate g2 = G(m, k2, k2, z);
  const double zn = g2.value;
  const Eigen::RowVector3d d_zn = Eigen::RowVector3d(0.0, 0.0, g2.d_period) +
                                  (g2.d_k_old + g2.d_k_new) * SetPointDerivative(coupling, c_1) * d_c;
  // y' = x' (1 - C_1) / z'.
  const double yn = xn * (1.0 - c_1) / zn;
  CheckAlternation(fn, c_1, yn);
  const Eigen::RowVector3d d_yn = ((1.0 - c_1) * d_xn - xn * d_c) / zn - yn / zn * d_zn;
  Eigen::Matrix3d J;
  J.row(0) = d_xn;
  J.row(1) = d_yn;
  J.row(2) = d_zn;
  return J;
}

Eigen::Matrix3d CalcPrintedJacobian(const HopperParams& params, const HopperCoupling& coupling) {
  CheckParams("CalcPrintedJacobian", params);
  CheckCoupling("CalcPrintedJacobian", coupling);
  const HopperPeriodConstants p = CalcPrintedPeriodConstants(params);
  return Jacobian19({p.a, p.b, p.c}, coupling);
}

Eigen::Vector4d CalcCoupledCharacteristicPolynomial(const HopperParams& params,
                                                    const HopperCoupling& coupling) {
  CheckParams("CalcCoupledCharacteristicPolynomial", params);
  CheckCoupling("CalcCoupledCharacteristicPolynomial", coupling);
  const Model m = MakeModel(params);
  const double kb = coupling.k_b;
  const double T = m.a - m.b * kb + m.c;
  const double d = kb * coupling.k_s * kPi * m.b / ((1.0 - kb) * T);
  const double mu = 1.0 / (1.0 - kb);
  return {-1.0, d * d + 4.0 * d + 2.0 * mu + 1.0, -(d * d + 4.0 * mu * d + mu * mu + 2.0 * mu),
          mu * mu};
}

double CalcSynchronizationGain(const HopperParams& params, double k_b) {
  const double T = CalcFixedPointPeriod(params, k_b);  // checks params and k_b < 0
  const Model m = MakeModel(params);
  return T * (2.0 * k_b - 2.0 + std::sqrt(1.0 - 4.0 * k_b + 3.0 * k_b * k_b)) /
         (m.b * kPi * k_b);
}

double CalcMaxStableSynchronizationGain(const HopperParams& params, double k_b) {
  const double T = CalcFixedPointPeriod(params, k_b);  // checks params and k_b < 0
  const Model m = MakeModel(params);
  return (2.0 - k_b) * T / (kPi * m.b * -k_b);
}

Vector5d CalcExactCoupledReturnMap(const HopperParams& params, const HopperCoupling& coupling,
                                   const Vector5d& state) {
  const char* fn = "CalcExactCoupledReturnMap";
  CheckParams(fn, params);
  CheckCoupling(fn, coupling);
  CheckPhase(fn, state(1), "phi_2 = state(1)");
  CheckSetPoint(fn, state(3), "k_1 = state(3)");
  CheckSetPoint(fn, state(4), "k_2 = state(4)");
  const Model m = MakeModel(params);
  CheckPeriod(fn, m, state(3), state(0), "T_1 = state(0)");
  CheckPeriod(fn, m, state(4), state(2), "T_2 = state(2)");
  const double k1n = SetPoint(coupling, state(1));
  const double t1n = G(m, state(3), k1n, state(0)).value;
  const double c_1 = (1.0 - state(1)) * state(2) / t1n;
  const double k2n = SetPoint(coupling, c_1);
  const double t2n = G(m, state(4), k2n, state(2)).value;
  const double p2n = (1.0 - c_1) * t1n / t2n;
  CheckAlternation(fn, c_1, p2n);
  Vector5d out;
  out << t1n, p2n, t2n, k1n, k2n;
  return out;
}

Matrix5d CalcExactCoupledReturnMapJacobian(const HopperParams& params,
                                           const HopperCoupling& coupling, const Vector5d& state) {
  const char* fn = "CalcExactCoupledReturnMapJacobian";
  CheckParams(fn, params);
  CheckCoupling(fn, coupling);
  CheckPhase(fn, state(1), "phi_2 = state(1)");
  CheckSetPoint(fn, state(3), "k_1 = state(3)");
  CheckSetPoint(fn, state(4), "k_2 = state(4)");
  const Model m = MakeModel(params);
  CheckPeriod(fn, m, state(3), state(0), "T_1 = state(0)");
  CheckPeriod(fn, m, state(4), state(2), "T_2 = state(2)");
  using Row = Eigen::Matrix<double, 1, 5>;
  const double t1 = state(0), p2 = state(1), t2 = state(2), k1 = state(3), k2 = state(4);
  // k_1' = R(phi_2).
  const double k1n = SetPoint(coupling, p2);
  Row d_k1n = Row::Zero();
  d_k1n(1) = SetPointDerivative(coupling, p2);
  // T_1' = G(k_1, k_1', T_1).
  const PeriodUpdate g1 = G(m, k1, k1n, t1);
  Row d_t1n = g1.d_k_new * d_k1n;
  d_t1n(0) += g1.d_period;
  d_t1n(3) += g1.d_k_old;
  // C_1 = (1 - phi_2) T_2 / T_1'.
  const double c_1 = (1.0 - p2) * t2 / g1.value;
  Row d_c = -c_1 / g1.value * d_t1n;
  d_c(1) += -t2 / g1.value;
  d_c(2) += (1.0 - p2) / g1.value;
  // k_2' = R(C_1), T_2' = G(k_2, k_2', T_2).
  const double k2n = SetPoint(coupling, c_1);
  const Row d_k2n = SetPointDerivative(coupling, c_1) * d_c;
  const PeriodUpdate g2 = G(m, k2, k2n, t2);
  Row d_t2n = g2.d_k_new * d_k2n;
  d_t2n(2) += g2.d_period;
  d_t2n(4) += g2.d_k_old;
  // phi_2' = (1 - C_1) T_1' / T_2'.
  const double p2n = (1.0 - c_1) * g1.value / g2.value;
  CheckAlternation(fn, c_1, p2n);
  const Row d_p2n = ((1.0 - c_1) * d_t1n - g1.value * d_c) / g2.value - p2n / g2.value * d_t2n;
  Matrix5d J;
  J.row(0) = d_t1n;
  J.row(1) = d_p2n;
  J.row(2) = d_t2n;
  J.row(3) = d_k1n;
  J.row(4) = d_k2n;
  return J;
}

}  // namespace poincare::models
