#include "poincare/analysis/transverse_linearization.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include <Eigen/Dense>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/simulator.h"

namespace poincare {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The cubic Hermite interpolant of (p0, m0) at s = 0 and (p1, m1) at s = 1 on a cell of
// width h (m0, m1 are derivatives with respect to the cell's own variable).
double Hermite(double s, double h, double p0, double m0, double p1, double m1) {
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * h * m0 + (-2 * s3 + 3 * s2) * p1 +
         (s3 - s2) * h * m1;
}

// Fourth-order central difference of f at x along unit direction i with step h.
template <typename F>
Eigen::VectorXd CentralDifference(const F& f, const Eigen::VectorXd& x, int i, double h) {
  Eigen::VectorXd xp2 = x, xp1 = x, xm1 = x, xm2 = x;
  xp2[i] += 2 * h;
  xp1[i] += h;
  xm1[i] -= h;
  xm2[i] -= 2 * h;
  return (-f(xp2) + 8.0 * f(xp1) - 8.0 * f(xm1) + f(xm2)) / (12.0 * h);
}

std::string PhaseName(const TransversePhase& phase, int j) {
  return phase.name.empty() ? internal::StrCat("phase ", j)
                            : internal::StrCat("phase ", j, " ('", phase.name, "')");
}

}  // namespace

bool TransverseLinearizationOptions::IsValid(std::string* why) const {
  auto fail = [why](std::string message) {
    if (why != nullptr) *why = std::move(message);
    return false;
  };
  if (!(integrator.relative_tolerance > 0.0 && integrator.absolute_tolerance > 0.0))
    return fail(internal::StrCat("integrator tolerances must be > 0; they are ",
                                 integrator.relative_tolerance, " and ",
                                 integrator.absolute_tolerance));
  if (!(std::isfinite(max_arc_duration_sec) && max_arc_duration_sec > 0.0))
    return fail(internal::StrCat("max_arc_duration_sec = ", max_arc_duration_sec,
                                 "; expected finite and > 0"));
  if (samples_per_phase < 3)
    return fail(internal::StrCat("samples_per_phase = ", samples_per_phase, "; expected >= 3"));
  if (theta_grid_points < 3)
    return fail(internal::StrCat("theta_grid_points = ", theta_grid_points, "; expected >= 3"));
  if (!(std::isfinite(theta_margin_fraction) && theta_margin_fraction > 0.0))
    return fail(internal::StrCat("theta_margin_fraction = ", theta_margin_fraction,
                                 "; expected finite and > 0"));
  if (!(closure_tolerance > 0.0))
    return fail(internal::StrCat("closure_tolerance = ", closure_tolerance, "; expected > 0"));
  if (!(std::isfinite(finite_difference_step) && finite_difference_step > 0.0))
    return fail(internal::StrCat("finite_difference_step = ", finite_difference_step,
                                 "; expected finite and > 0"));
  return true;
}

TransverseLinearization::TransverseLinearization(std::vector<TransversePhase> phases,
                                                 TransverseLinearizationOptions options)
    : phases_(std::move(phases)), options_(std::move(options)) {
  const char* fn = "TransverseLinearization::TransverseLinearization()";
  std::string why;
  POINCARE_THROW_UNLESS(options_.IsValid(&why), fn, ": invalid options: ", why, ".");
  POINCARE_THROW_UNLESS(!phases_.empty(), fn, ": there is no phase; give at least one.");
  n_ = phases_[0].dynamics.plant().num_positions;
  POINCARE_THROW_UNLESS(n_ >= 2, fn, ": the plant has n = ", n_, " coordinates; expected >= 2.");
  hybrid_ = false;
  for (const TransversePhase& p : phases_) hybrid_ = hybrid_ || bool(p.switching_function);
  for (int j = 0; j < num_phases(); ++j) {
    const TransversePhase& p = phases_[j];
    const ManipulatorDynamics& plant = p.dynamics.plant();
    POINCARE_THROW_UNLESS(plant.num_positions == n_, fn, ": ", PhaseName(p, j), "'s plant has ",
                          plant.num_positions, " coordinates but phase 0's has ", n_,
                          "; expected the same.");
    POINCARE_THROW_UNLESS(plant.num_actuators() >= n_ - 1, fn, ": ", PhaseName(p, j),
                          "'s plant has ", plant.num_actuators(), " actuators; expected at least "
                          "n - 1 = ", n_ - 1, " (one degree of underactuation).");
    POINCARE_THROW_UNLESS(!hybrid_ || p.switching_function, fn, ": ", PhaseName(p, j),
                          " has no switching function, but another phase has one; every arc "
                          "of a hybrid motion must end at a switching surface.");
    // E of (a): q = Phi(theta) + E y.
    const VirtualConstraint& c = p.dynamics.constraint();
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n_, n_ - 1);
    const int free = c.free_index();
    for (int k = 0; k < n_ - 1; ++k) {
      const int i = c.constrained_indices()[k];
      E(i, k) = 1.0;
      E(free, k) = -c.theta_coefficients()[i] / c.theta_coefficients()[free];
    }
    E_.push_back(E);
  }
  POINCARE_THROW_UNLESS(hybrid_ || num_phases() == 1, fn, ": there are ", num_phases(),
                        " phases but no switching function; a smooth orbit is one phase, and a "
                        "motion of several phases needs a switching function on each.");

  arcs_.resize(phases_.size());
  Eigen::Vector2d start(phases_[0].theta_start, phases_[0].theta_dot_start);
  POINCARE_THROW_UNLESS(start.allFinite(), fn, ": phase 0 starts at (theta, theta') = (",
                        start[0], ", ", start[1], "); expected finite numbers.");
  double t0 = 0.0;
  for (int j = 0; j < num_phases(); ++j) {
    arcs_[j].start_time_sec = t0;
    ComputeArc(j, start);
    ComputeTable(j);
    t0 += arcs_[j].duration_sec;
    const Arc& arc = arcs_[j];
    if (!hybrid_) {
      closure_error_ = (arc.end - arc.start).cwiseAbs().maxCoeff();
      POINCARE_THROW_UNLESS(closure_error_ <= options_.closure_tolerance, fn,
                            ": the smooth orbit through (theta, theta') = (", arc.start[0], ", ",
                            arc.start[1], ") returns to (", arc.end[0], ", ", arc.end[1],
                            "), off by ", closure_error_, " > closure_tolerance = ",
                            options_.closure_tolerance, ".");
      break;
    }
    // The reset and the next start.
    const TransversePhase& p = phases_[j];
    Eigen::VectorXd q_minus, v_minus, q_plus, v_plus;
    CalcPlantState(j, arc.end[0], arc.end[1], &q_minus, &v_minus);
    if (p.reset) {
      p.reset(q_minus, v_minus, &q_plus, &v_plus);
      POINCARE_THROW_UNLESS(q_plus.size() == n_ && v_plus.size() == n_, fn, ": the reset of ",
                            PhaseName(p, j), " returned q+ and v+ of dims ", q_plus.size(),
                            " and ", v_plus.size(), "; expected n = ", n_, ".");
    } else {
      q_plus = q_minus;
      v_plus = v_minus;
    }
    const int next = (j + 1) % num_phases();
    const VirtualConstraint& c_next = phases_[next].dynamics.constraint();
    Eigen::VectorXd y, y_dot;
    c_next.CalcOutput(q_plus, v_plus, &y, &y_dot);
    const double off = std::max(y.cwiseAbs().maxCoeff(), y_dot.cwiseAbs().maxCoeff());
    closure_error_ = std::max(closure_error_, off);
    POINCARE_THROW_UNLESS(off <= options_.closure_tolerance, fn, ": the reset at the end of ",
                          PhaseName(p, j), " lands off the constraint of ",
                          PhaseName(phases_[next], next), ": max(|y+|, |y+'|) = ", off,
                          " > closure_tolerance = ", options_.closure_tolerance,
                          ". The constraints must be invariant under the reset.");
    const Eigen::Vector2d image(c_next.CalcTheta(q_plus),
                                c_next.theta_coefficients().dot(v_plus));
    if (next != 0) {
      start = image;
    } else {
      const double mismatch = (image - arcs_[0].start).cwiseAbs().maxCoeff();
      closure_error_ = std::max(closure_error_, mismatch);
      POINCARE_THROW_UNLESS(mismatch <= options_.closure_tolerance, fn, ": the motion does not "
                            "close: the last reset lands at (theta, theta') = (", image[0], ", ",
                            image[1], ") but phase 0 starts at (", arcs_[0].start[0], ", ",
                            arcs_[0].start[1], "), off by ", mismatch,
                            " > closure_tolerance = ", options_.closure_tolerance,
                            ". Start phase 0 on the periodic motion.");
    }
  }
  period_sec_ = t0;
  for (int j = 0; j < num_phases(); ++j) {
    if (!hybrid_) {
      arcs_[j].jump = Eigen::MatrixXd::Identity(transverse_dimension(), transverse_dimension());
    } else {
      const int next = (j + 1) % num_phases();
      arcs_[j].jump = ComputeJump(j, arcs_[next].start, next);
    }
  }
}

TransverseLinearization TransverseLinearization::MakeSmooth(
    ReducedDynamics dynamics, double theta0, double theta_dot0,
    InverseDynamicsDerivativesFunction calc_inverse_dynamics_derivatives,
    TransverseLinearizationOptions options) {
  std::vector<TransversePhase> phases;
  phases.push_back(TransversePhase{
      .name = "smooth",
      .dynamics = std::move(dynamics),
      .theta_start = theta0,
      .theta_dot_start = theta_dot0,
      .calc_inverse_dynamics_derivatives = std::move(calc_inverse_dynamics_derivatives)});
  return TransverseLinearization(std::move(phases), std::move(options));
}

void TransverseLinearization::CalcPlantState(int phase, double theta, double theta_dot,
                                             Eigen::VectorXd* q, Eigen::VectorXd* v) const {
  Eigen::VectorXd dq;
  phases_[phase].dynamics.constraint().CalcConfiguration(theta, q, &dq, nullptr);
  *v = dq * theta_dot;
}

void TransverseLinearization::ComputeArc(int j, const Eigen::Vector2d& start) {
  const char* fn = "TransverseLinearization::TransverseLinearization()";
  const TransversePhase& p = phases_[j];
  Arc& arc = arcs_[j];
  arc.start = start;

  // Pass 1: where and when the arc ends, with the simulator's event isolation.
  ReducedDynamicsSystem system(p.dynamics, {.rest_guard = false});
  auto context = system.CreateDefaultContext();
  system.SetThetaAndThetaDot(context.get(), start[0], start[1]);
  SimulatorOptions sim_options;
  sim_options.integrator = options_.integrator;
  sim_options.scheme = options_.scheme;
  sim_options.record_events = false;
  Simulator simulator(system, std::move(context), sim_options);
  if (p.switching_function) {
    simulator.AddWitness("arc_end", p.switching_direction, [this, j](const Context& c) {
      const Eigen::VectorXd x = c.CopyContinuousStateVector();
      Eigen::VectorXd q, v;
      CalcPlantState(j, x[0], x[1], &q, &v);
      return phases_[j].switching_function(q, v);
    });
  } else {
    // The line through the start normal to the flow there, crossed the way the flow crosses
    // it at the start: the first return to it closes the orbit.
    const double theta_ddot0 = p.dynamics.CalcThetaDDot(start[0], start[1]);
    POINCARE_THROW_UNLESS(std::isfinite(theta_ddot0) && (start[1] != 0.0 || theta_ddot0 != 0.0),
                          fn, ": ", PhaseName(p, j), " starts at (theta, theta') = (", start[0],
                          ", ", start[1], ") where theta'' = ", theta_ddot0,
                          ": an equilibrium or a singular point of (2.5), not on an orbit.");
    simulator.AddWitness("arc_end", CrossingDirection::kRising,
                         [start, theta_ddot0](const Context& c) {
                           const Eigen::VectorXd x = c.CopyContinuousStateVector();
                           return start[1] * (x[0] - start[0]) + theta_ddot0 * (x[1] - start[1]);
                         });
  }
  simulator.StopAtGuard("arc_end");
  const SimulatorStatus status = simulator.AdvanceTo(options_.max_arc_duration_sec);
  POINCARE_THROW_UNLESS(status.reason() == SimulatorStatus::Reason::kReachedGuard, fn, ": the arc "
                        "of ", PhaseName(p, j), " from (theta, theta') = (", start[0], ", ",
                        start[1], ") did not ",
                        p.switching_function ? "reach its switching surface" : "return to its start",
                        ": ", status.FormatMessage());
  arc.duration_sec = simulator.get_context().get_time();
  arc.end = simulator.get_context().CopyContinuousStateVector();
  POINCARE_THROW_UNLESS(arc.duration_sec > 0.0, fn, ": the arc of ", PhaseName(p, j),
                        " has zero duration.");

  // Pass 2: samples at uniform times, from the integrator's dense output.
  const int K = options_.samples_per_phase;
  arc.sample_step_sec = arc.duration_sec / (K - 1);
  arc.theta.resize(K);
  arc.theta_dot.resize(K);
  arc.theta_ddot.resize(K);
  OdeFunction f = [&p](double, const Eigen::VectorXd& x, Eigen::VectorXd* x_dot) {
    x_dot->resize(2);
    (*x_dot)[0] = x[1];
    (*x_dot)[1] = p.dynamics.CalcThetaDDot(x[0], x[1]);
  };
  auto integrator = Integrator::Make(options_.scheme, f, options_.integrator);
  integrator->Reset(0.0, start);
  arc.theta[0] = start[0];
  arc.theta_dot[0] = start[1];
  int k = 1;
  Eigen::VectorXd x;
  while (integrator->time() < arc.duration_sec) {
    const StepOutcome outcome = integrator->Step(arc.duration_sec);
    POINCARE_THROW_UNLESS(outcome == StepOutcome::kAccepted && integrator->state().allFinite(),
                          fn, ": integrating the arc of ", PhaseName(p, j), " failed at t = ",
                          integrator->time(), " s.");
    while (k < K - 1 && k * arc.sample_step_sec <= integrator->time()) {
      integrator->Interpolate(k * arc.sample_step_sec, &x);
      arc.theta[k] = x[0];
      arc.theta_dot[k] = x[1];
      ++k;
    }
  }
  arc.theta[K - 1] = arc.end[0];
  arc.theta_dot[K - 1] = arc.end[1];
  for (int i = 0; i < K; ++i)
    arc.theta_ddot[i] = p.dynamics.CalcThetaDDot(arc.theta[i], arc.theta_dot[i]);
}

void TransverseLinearization::ComputeTable(int j) {
  const char* fn = "TransverseLinearization::TransverseLinearization()";
  const TransversePhase& p = phases_[j];
  Arc& arc = arcs_[j];
  const double lo = arc.theta.minCoeff(), hi = arc.theta.maxCoeff();
  const double range = hi - lo;
  const double margin = std::max(options_.theta_margin_fraction * range, 1e-6);
  const int G = options_.theta_grid_points;
  const double first = lo - margin;
  const double step = (hi + margin - first) / (G - 1);
  const double theta_s = arc.start[0];
  const double alpha_s = p.dynamics.CalcCoefficients(theta_s).alpha;

  // dY/dtheta = -2 (beta/alpha) Y - 2 gamma/alpha; NaN where alpha has changed sign (the
  // table stops before the singular point).
  auto slope = [&](double theta, double y) {
    const ReducedCoefficients c = p.dynamics.CalcCoefficients(theta);
    if (!(c.alpha * alpha_s > 0.0)) return kNaN;
    return -2.0 * (c.beta / c.alpha) * y - 2.0 * c.gamma / c.alpha;
  };
  Eigen::VectorXd values = Eigen::VectorXd::Constant(G, kNaN);
  for (const double sign : {1.0, -1.0}) {
    // Integrate in s = sign (theta - theta_s) >= 0.
    OdeFunction f = [&](double s, const Eigen::VectorXd& y, Eigen::VectorXd* y_dot) {
      y_dot->resize(1);
      (*y_dot)[0] = sign * slope(theta_s + sign * s, y[0]);
    };
    auto integrator = Integrator::Make(options_.scheme, f, options_.integrator);
    integrator->Reset(0.0, Eigen::VectorXd::Constant(1, arc.start[1] * arc.start[1]));
    Eigen::VectorXd y;
    bool ok = true;
    for (int step_index = 0; step_index < G && ok; ++step_index) {
      const int i = sign > 0 ? step_index : G - 1 - step_index;
      const double s_target = sign * (first + i * step - theta_s);
      if (s_target < 0.0) continue;  // on the other side of the start
      while (ok && integrator->time() < s_target) {
        ok = integrator->Step(s_target) == StepOutcome::kAccepted &&
             integrator->state().allFinite();
      }
      if (!ok) break;
      values[i] = integrator->state()[0];
    }
  }
  // The valid block around the arc's range.
  const int i_lo = std::clamp(static_cast<int>(std::floor((lo - first) / step)), 0, G - 1);
  const int i_hi = std::clamp(static_cast<int>(std::ceil((hi - first) / step)), 0, G - 1);
  for (int i = i_lo; i <= i_hi; ++i)
    POINCARE_THROW_UNLESS(std::isfinite(values[i]), fn, ": the Y*(theta) table of ",
                          PhaseName(p, j), " could not be integrated at theta = ",
                          first + i * step, " inside the arc's range [", lo, ", ", hi,
                          "] (alpha vanishes there?).");
  int a = i_lo, b = i_hi;
  while (a > 0 && std::isfinite(values[a - 1])) --a;
  while (b < G - 1 && std::isfinite(values[b + 1])) ++b;
  Eigen::VectorXd table_values = values.segment(a, b - a + 1);
  Eigen::VectorXd slopes(table_values.size());
  for (int i = 0; i < slopes.size(); ++i)
    slopes[i] = slope(first + (a + i) * step, table_values[i]);
  // The end points may sit at the singular point's edge; drop any non-finite slope there.
  int keep_lo = 0, keep_hi = static_cast<int>(slopes.size()) - 1;
  while (keep_lo < keep_hi && !std::isfinite(slopes[keep_lo])) ++keep_lo;
  while (keep_hi > keep_lo && !std::isfinite(slopes[keep_hi])) --keep_hi;
  arc.table = IntegralOfMotionTable(first + (a + keep_lo) * step, step,
                                    table_values.segment(keep_lo, keep_hi - keep_lo + 1),
                                    slopes.segment(keep_lo, keep_hi - keep_lo + 1));
  for (int i = 0; i < arc.theta.size(); ++i)
    max_integral_on_nominal_ =
        std::max(max_integral_on_nominal_,
                 std::abs(arc.table.CalcIntegral(arc.theta[i], arc.theta_dot[i])));
}

Eigen::MatrixXd TransverseLinearization::ComputeJump(int j, const Eigen::Vector2d& next_start,
                                                     int next) const {
  const char* fn = "TransverseLinearization::TransverseLinearization()";
  const TransversePhase& p = phases_[j];
  const TransverseCoefficients minus = CalcCoefficients(j, arcs_[j].end[0], arcs_[j].end[1]);
  const TransverseCoefficients plus = CalcCoefficients(next, next_start[0], next_start[1]);
  const int n2 = 2 * n_;
  Eigen::VectorXd x(n2);
  x << minus.q, minus.v;
  const double h0 = options_.finite_difference_step;
  // The switching surface's normal m = ds/dx.
  auto surface = [&](const Eigen::VectorXd& z) {
    return Eigen::VectorXd::Constant(1, p.switching_function(z.head(n_), z.tail(n_)));
  };
  Eigen::RowVectorXd m(n2);
  for (int i = 0; i < n2; ++i)
    m[i] = CentralDifference(surface, x, i, h0 * std::max(1.0, std::abs(x[i])))[0];
  // The reset's Jacobian.
  Eigen::MatrixXd d_reset = Eigen::MatrixXd::Identity(n2, n2);
  if (p.reset) {
    auto reset = [&](const Eigen::VectorXd& z) {
      Eigen::VectorXd q_plus, v_plus;
      p.reset(z.head(n_), z.tail(n_), &q_plus, &v_plus);
      Eigen::VectorXd out(n2);
      out << q_plus, v_plus;
      return out;
    };
    for (int i = 0; i < n2; ++i)
      d_reset.col(i) = CentralDifference(reset, x, i, h0 * std::max(1.0, std::abs(x[i])));
  }
  const double m_flow = m.dot(minus.flow);
  POINCARE_THROW_UNLESS(std::abs(m_flow) > 1e-12 * m.norm() * minus.flow.norm(), fn,
                        ": the nominal of ", PhaseName(p, j), " meets its switching surface "
                        "tangentially (m . n = ", m_flow, "); the jump is not defined.");
  const Eigen::MatrixXd projection =
      options_.project_onto_switching_surface
          ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(n2, n2) - minus.flow * m / m_flow)
          : Eigen::MatrixXd(Eigen::MatrixXd::Identity(n2, n2));
  Eigen::MatrixXd lifted(n2, n2);
  lifted << minus.L, minus.flow.transpose();
  Eigen::MatrixXd selector = Eigen::MatrixXd::Zero(n2, n2 - 1);
  selector.topRows(n2 - 1).setIdentity();
  const Eigen::MatrixXd lift = lifted.fullPivLu().solve(selector);
  return plus.L * d_reset * projection * lift;
}

std::pair<int, double> TransverseLinearization::LocateTime(double t_sec) const {
  double t = std::fmod(t_sec, period_sec_);
  if (t < 0.0) t += period_sec_;
  for (int j = num_phases() - 1; j >= 0; --j)
    if (t >= arcs_[j].start_time_sec)
      return {j, std::min(t - arcs_[j].start_time_sec, arcs_[j].duration_sec)};
  return {0, 0.0};
}

Eigen::Vector2d TransverseLinearization::CalcNominalInPhase(int phase,
                                                           double time_in_phase_sec) const {
  const Arc& arc = arcs_.at(phase);
  const double t = std::clamp(time_in_phase_sec, 0.0, arc.duration_sec);
  if (t == 0.0) return arc.start;
  if (t == arc.duration_sec) return arc.end;
  const int last = static_cast<int>(arc.theta.size()) - 1;
  const double h = arc.sample_step_sec;
  const int k = std::clamp(static_cast<int>(t / h), 0, last - 1);
  const double s = std::clamp(t / h - k, 0.0, 1.0);
  return Eigen::Vector2d(
      Hermite(s, h, arc.theta[k], arc.theta_dot[k], arc.theta[k + 1], arc.theta_dot[k + 1]),
      Hermite(s, h, arc.theta_dot[k], arc.theta_ddot[k], arc.theta_dot[k + 1],
              arc.theta_ddot[k + 1]));
}

void TransverseLinearization::CalcInverseDynamicsDerivatives(
    int phase, const Eigen::Ref<const Eigen::VectorXd>& q,
    const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& a,
    Eigen::MatrixXd* dtau_dq, Eigen::MatrixXd* dtau_dv) const {
  const TransversePhase& p = phases_.at(phase);
  if (p.calc_inverse_dynamics_derivatives) {
    p.calc_inverse_dynamics_derivatives(q, v, a, dtau_dq, dtau_dv);
    POINCARE_THROW_UNLESS(dtau_dq->rows() == n_ && dtau_dq->cols() == n_ &&
                              dtau_dv->rows() == n_ && dtau_dv->cols() == n_,
                          "TransverseLinearization::CalcInverseDynamicsDerivatives(): the "
                          "closed form of ", PhaseName(p, phase), " returned ", dtau_dq->rows(),
                          " x ", dtau_dq->cols(), " and ", dtau_dv->rows(), " x ",
                          dtau_dv->cols(), "; expected ", n_, " x ", n_, " each.");
    return;
  }
  const ManipulatorDynamics& plant = p.dynamics.plant();
  const Eigen::VectorXd acc = a;
  auto tau = [&](const Eigen::VectorXd& qq, const Eigen::VectorXd& vv) {
    Eigen::MatrixXd M;
    Eigen::VectorXd Cv, G;
    plant.calc_mass_matrix(qq, &M);
    plant.calc_bias_term(qq, vv, &Cv);
    plant.calc_gravity_term(qq, &G);
    return Eigen::VectorXd(M * acc + Cv + G);
  };
  const Eigen::VectorXd q0 = q, v0 = v;
  const double h0 = options_.finite_difference_step;
  dtau_dq->resize(n_, n_);
  dtau_dv->resize(n_, n_);
  for (int i = 0; i < n_; ++i) {
    dtau_dq->col(i) = CentralDifference([&](const Eigen::VectorXd& z) { return tau(z, v0); }, q0,
                                        i, h0 * std::max(1.0, std::abs(q0[i])));
    dtau_dv->col(i) = CentralDifference([&](const Eigen::VectorXd& z) { return tau(q0, z); }, v0,
                                        i, h0 * std::max(1.0, std::abs(v0[i])));
  }
}

TransverseCoefficients TransverseLinearization::CalcCoefficients(int phase, double theta,
                                                                 double theta_dot) const {
  POINCARE_THROW_UNLESS(phase >= 0 && phase < num_phases(),
                        "TransverseLinearization::CalcCoefficients(): phase ", phase,
                        " does not exist; valid phases are 0 .. ", num_phases() - 1, ".");
  const TransversePhase& p = phases_[phase];
  const ReducedDynamics& rd = p.dynamics;
  const VirtualConstraint& constraint = rd.constraint();
  const Eigen::VectorXd& c = constraint.theta_coefficients();
  const int m = n_ - 1, d = 2 * n_ - 1;

  TransverseCoefficients out;
  out.phase = phase;
  out.theta = theta;
  out.theta_dot = theta_dot;
  out.reduced = rd.CalcCoefficients(theta);
  const ReducedCoefficients& r = out.reduced;
  out.theta_ddot = -(r.beta * theta_dot * theta_dot + r.gamma) / r.alpha;
  Eigen::VectorXd dq, ddq;
  constraint.CalcConfiguration(theta, &out.q, &dq, &ddq);
  out.v = dq * theta_dot;
  out.vdot = dq * out.theta_ddot + ddq * theta_dot * theta_dot;
  Eigen::VectorXd dphi, ddphi;
  constraint.CalcConstraint(theta, nullptr, &dphi, &ddphi);

  Eigen::MatrixXd M, dtau_dq, dtau_dv;
  rd.plant().calc_mass_matrix(out.q, &M);
  CalcInverseDynamicsDerivatives(phase, out.q, out.v, out.vdot, &dtau_dq, &dtau_dv);
  const Eigen::RowVectorXd& bp = rd.annihilator();
  const Eigen::MatrixXd& E = E_[phase];
  out.g_y = -bp * dtau_dq * E;
  out.g_y_dot = -bp * dtau_dv * E;
  out.g_v = -bp * M * E;

  const double k = 2.0 * theta_dot / r.alpha;
  out.A = Eigen::MatrixXd::Zero(d, d);
  out.A(0, 0) = -k * r.beta;
  out.A.block(0, 1, 1, m) = k * out.g_y;
  out.A.block(0, 1 + m, 1, m) = k * out.g_y_dot;
  out.A.block(1, 1 + m, m, m).setIdentity();
  out.B = Eigen::MatrixXd::Zero(d, m);
  out.B.row(0) = k * out.g_v;
  out.B.bottomRows(m).setIdentity();

  const Eigen::MatrixXd J = constraint.selection_matrix() - dphi * c.transpose();
  out.L = Eigen::MatrixXd::Zero(d, 2 * n_);
  out.L.block(0, 0, 1, n_) = -2.0 * out.theta_ddot * c.transpose();
  out.L.block(0, n_, 1, n_) = 2.0 * theta_dot * c.transpose();
  out.L.block(1, 0, m, n_) = J;
  out.L.block(1 + m, 0, m, n_) = -theta_dot * ddphi * c.transpose();
  out.L.block(1 + m, n_, m, n_) = J;
  out.flow.resize(2 * n_);
  out.flow << out.v, out.vdot;
  return out;
}

TransverseCoefficients TransverseLinearization::CalcCoefficientsInPhase(
    int phase, double time_in_phase_sec) const {
  POINCARE_THROW_UNLESS(phase >= 0 && phase < num_phases(),
                        "TransverseLinearization::CalcCoefficientsInPhase(): phase ", phase,
                        " does not exist; valid phases are 0 .. ", num_phases() - 1, ".");
  const Eigen::Vector2d x = CalcNominalInPhase(phase, time_in_phase_sec);
  return CalcCoefficients(phase, x[0], x[1]);
}

TransverseCoefficients TransverseLinearization::CalcCoefficientsAt(double t_sec) const {
  const auto [phase, t] = LocateTime(t_sec);
  return CalcCoefficientsInPhase(phase, t);
}

Eigen::VectorXd TransverseLinearization::CalcTransverseCoordinates(
    int phase, const Eigen::Ref<const Eigen::VectorXd>& q,
    const Eigen::Ref<const Eigen::VectorXd>& v) const {
  const char* fn = "TransverseLinearization::CalcTransverseCoordinates()";
  POINCARE_THROW_UNLESS(phase >= 0 && phase < num_phases(), fn, ": phase ", phase,
                        " does not exist; valid phases are 0 .. ", num_phases() - 1, ".");
  POINCARE_THROW_UNLESS(q.size() == n_ && v.size() == n_, fn, ": q and v have dims ", q.size(),
                        " and ", v.size(), "; expected n = ", n_, " each.");
  const VirtualConstraint& c = phases_[phase].dynamics.constraint();
  Eigen::VectorXd y, y_dot;
  c.CalcOutput(q, v, &y, &y_dot);
  Eigen::VectorXd x(transverse_dimension());
  x[0] = arcs_[phase].table.CalcIntegral(c.CalcTheta(q), c.theta_coefficients().dot(v));
  x.segment(1, n_ - 1) = y;
  x.tail(n_ - 1) = y_dot;
  return x;
}

Eigen::VectorXd TransverseLinearization::CalcStateFromTransverseCoordinates(
    int phase, double time_in_phase_sec, const Eigen::Ref<const Eigen::VectorXd>& x_perp) const {
  POINCARE_THROW_UNLESS(x_perp.size() == transverse_dimension(),
                        "TransverseLinearization::CalcStateFromTransverseCoordinates(): x_perp "
                        "has dim ", x_perp.size(), "; expected 2n - 1 = ", transverse_dimension(),
                        ".");
  const TransverseCoefficients point = CalcCoefficientsInPhase(phase, time_in_phase_sec);
  Eigen::MatrixXd lifted(2 * n_, 2 * n_);
  lifted << point.L, point.flow.transpose();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(2 * n_);
  rhs.head(transverse_dimension()) = x_perp;
  Eigen::VectorXd x(2 * n_);
  x << point.q, point.v;
  return x + lifted.fullPivLu().solve(rhs);
}

bool TransverseLinearization::IntegrateAlongArc(int phase, double t_from, double t_to,
                                                const Eigen::VectorXd& z_from,
                                                const ArcOdeFunction& f,
                                                const std::vector<double>& observe_times,
                                                const ArcObserver& observe,
                                                const IntegratorOptions& integrator_options,
                                                Eigen::VectorXd* z_end,
                                                std::string* message) const {
  const char* fn = "TransverseLinearization::IntegrateAlongArc()";
  POINCARE_THROW_UNLESS(phase >= 0 && phase < num_phases(), fn, ": phase ", phase,
                        " does not exist; valid phases are 0 .. ", num_phases() - 1, ".");
  const Arc& arc = arcs_[phase];
  const double slack = 1e-12 * (1.0 + arc.duration_sec);
  POINCARE_THROW_UNLESS(t_from >= -slack && t_from <= arc.duration_sec + slack &&
                            t_to >= -slack && t_to <= arc.duration_sec + slack,
                        fn, ": times ", t_from, " and ", t_to, " s are outside the arc [0, ",
                        arc.duration_sec, "] s of phase ", phase, ".");
  const double sigma = t_to < t_from ? -1.0 : 1.0;
  const double total = std::abs(t_to - t_from);
  const int nz = static_cast<int>(z_from.size());
  Eigen::VectorXd w(2 + nz);
  if (std::abs(t_from) <= slack) {
    w.head(2) = arc.start;
  } else if (std::abs(t_from - arc.duration_sec) <= slack) {
    w.head(2) = arc.end;
  } else {
    w.head(2) = CalcNominalInPhase(phase, t_from);
  }
  w.tail(nz) = z_from;
  bool ok = true;
  OdeFunction F = [&](double s, const Eigen::VectorXd& x, Eigen::VectorXd* x_dot) {
    const double t = t_from + sigma * s;
    const TransverseCoefficients point = CalcCoefficients(phase, x[0], x[1]);
    Eigen::VectorXd z_dot(nz);
    f(t, point, x.tail(nz), &z_dot);
    x_dot->resize(2 + nz);
    (*x_dot)[0] = sigma * x[1];
    (*x_dot)[1] = sigma * point.theta_ddot;
    x_dot->tail(nz) = sigma * z_dot;
  };
  std::size_t next = 0;
  auto emit = [&](double s, const Eigen::VectorXd& x) {
    if (observe) observe(t_from + sigma * s, CalcCoefficients(phase, x[0], x[1]), x.tail(nz));
  };
  auto s_of = [&](std::size_t i) { return std::clamp(sigma * (observe_times[i] - t_from), 0.0, total); };
  while (next < observe_times.size() && s_of(next) <= 0.0) {
    emit(0.0, w);
    ++next;
  }
  if (total > 0.0) {
    auto integrator = Integrator::Make(options_.scheme, F, integrator_options);
    integrator->Reset(0.0, w);
    Eigen::VectorXd x;
    while (ok && integrator->time() < total) {
      const StepOutcome outcome = integrator->Step(total);
      if (outcome != StepOutcome::kAccepted || !integrator->state().allFinite()) {
        if (message != nullptr)
          *message = internal::StrCat(fn, ": the integration along phase ", phase,
                                      " failed at t = ", t_from + sigma * integrator->time(),
                                      " s (",
                                      outcome == StepOutcome::kAccepted
                                          ? "a non-finite state"
                                          : outcome == StepOutcome::kStepSizeTooSmall
                                                ? "step size too small"
                                                : "a non-finite derivative",
                                      ").");
        return false;
      }
      while (next < observe_times.size() && s_of(next) <= integrator->time()) {
        const double s = s_of(next);
        if (s >= integrator->time()) {
          x = integrator->state();
        } else {
          integrator->Interpolate(s, &x);
        }
        emit(s, x);
        ++next;
      }
    }
    w = integrator->state();
  }
  while (next < observe_times.size()) {
    emit(total, w);
    ++next;
  }
  *z_end = w.tail(nz);
  return true;
}

TransverseTrajectory TransverseLinearization::SimulateLinearSystem(
    const Eigen::Ref<const Eigen::VectorXd>& x0, double duration_sec,
    const TransverseGainFunction& gain, double sample_period_sec) const {
  TransverseTrajectory out;
  const int d = transverse_dimension(), m = n_ - 1;
  if (x0.size() != d || !(duration_sec >= 0.0) || !(sample_period_sec > 0.0)) {
    out.message = internal::StrCat("TransverseLinearization::SimulateLinearSystem(): x0 has dim ",
                                   x0.size(), " (expected ", d, "), duration ", duration_sec,
                                   " s (expected >= 0), sample period ", sample_period_sec,
                                   " s (expected > 0).");
    return out;
  }
  Eigen::VectorXd x = x0;
  double t_abs = 0.0;
  int j = 0;
  const double slack = 1e-12 * (1.0 + duration_sec);
  long long k = 0;  // next sample index
  while (true) {
    const Arc& arc = arcs_[j];
    const double length = std::min(arc.duration_sec, duration_sec - t_abs);
    const bool final_segment = t_abs + arc.duration_sec >= duration_sec - slack;
    std::vector<double> times;
    while (true) {
      const double t = k * sample_period_sec;
      if (t > duration_sec + slack) break;
      if (!final_segment && t >= t_abs + arc.duration_sec) break;
      times.push_back(std::max(0.0, t - t_abs));
      ++k;
    }
    auto f = [&](double t, const TransverseCoefficients& point, const Eigen::VectorXd& z,
                 Eigen::VectorXd* z_dot) {
      if (gain) {
        *z_dot = (point.A + point.B * gain(j, t)) * z;
      } else {
        *z_dot = point.A * z;
      }
    };
    auto observe = [&](double t, const TransverseCoefficients&, const Eigen::VectorXd& z) {
      out.time_sec.push_back(t_abs + t);
      out.phase.push_back(j);
      out.x_perp.push_back(z);
    };
    std::string message;
    if (!IntegrateAlongArc(j, 0.0, std::max(length, 0.0), x, f, times, observe,
                           options_.integrator, &x, &message)) {
      out.message = message;
      return out;
    }
    t_abs += length;
    if (final_segment) break;
    if (hybrid_) {
      out.time_sec.push_back(t_abs);
      out.phase.push_back(j);
      out.x_perp.push_back(x);
      x = arc.jump * x;
      const int next = (j + 1) % num_phases();
      out.time_sec.push_back(t_abs);
      out.phase.push_back(next);
      out.x_perp.push_back(x);
    }
    j = (j + 1) % num_phases();
  }
  (void)m;
  out.succeeded = true;
  out.message = internal::StrCat("Simulated the transverse linear system for ", duration_sec,
                                 " s: ", out.time_sec.size(), " samples.");
  return out;
}

Eigen::MatrixXd TransverseLinearization::CalcMonodromy(const TransverseGainFunction& gain) const {
  const int d = transverse_dimension();
  Eigen::MatrixXd phi = Eigen::MatrixXd::Identity(d, d);
  for (int j = 0; j < num_phases(); ++j) {
    auto f = [&](double t, const TransverseCoefficients& point, const Eigen::VectorXd& z,
                 Eigen::VectorXd* z_dot) {
      const Eigen::MatrixXd a = gain ? Eigen::MatrixXd(point.A + point.B * gain(j, t)) : point.A;
      const Eigen::Map<const Eigen::MatrixXd> Z(z.data(), d, d);
      z_dot->resize(d * d);
      Eigen::Map<Eigen::MatrixXd>(z_dot->data(), d, d) = a * Z;
    };
    Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(phi.data(), d * d);
    std::string message;
    POINCARE_THROW_UNLESS(IntegrateAlongArc(j, 0.0, arcs_[j].duration_sec, z, f, {}, {},
                                            options_.integrator, &z, &message),
                          "TransverseLinearization::CalcMonodromy(): ", message);
    phi = arcs_[j].jump * Eigen::Map<const Eigen::MatrixXd>(z.data(), d, d);
  }
  return phi;
}

TransverseFeedbackSchedule MakeTransverseFeedbackSchedule(
    const TransverseLinearization& linearization, const TransverseGainFunction& gain,
    int samples_per_phase) {
  const char* fn = "MakeTransverseFeedbackSchedule()";
  const int K = samples_per_phase > 0 ? samples_per_phase
                                      : linearization.options().samples_per_phase;
  POINCARE_THROW_UNLESS(samples_per_phase >= 0 && K >= 3, fn, ": samples_per_phase = ",
                        samples_per_phase, "; expected 0 (the linearization's own) or >= 3.");
  POINCARE_THROW_UNLESS(bool(gain), fn, ": the gain function is empty.");
  const int m = linearization.num_inputs(), d = linearization.transverse_dimension();
  TransverseFeedbackSchedule schedule;
  schedule.periodic = !linearization.is_hybrid();
  for (int j = 0; j < linearization.num_phases(); ++j) {
    const ReducedDynamics& rd = linearization.phase(j).dynamics;
    TransverseOrbitPhase phase{.constraint = rd.constraint(),
                               .integral = linearization.integral_table(j),
                               .duration_sec = linearization.phase_duration_sec(j)};
    phase.theta.resize(K);
    phase.theta_dot.resize(K);
    phase.theta_ddot.resize(K);
    for (int k = 0; k < K; ++k) {
      const double t = phase.duration_sec * k / (K - 1);
      const Eigen::Vector2d x = linearization.CalcNominalInPhase(j, t);
      phase.theta[k] = x[0];
      phase.theta_dot[k] = x[1];
      phase.theta_ddot[k] = rd.CalcThetaDDot(x[0], x[1]);
      Eigen::MatrixXd K_k = gain(j, t);
      POINCARE_THROW_UNLESS(K_k.rows() == m && K_k.cols() == d, fn, ": the gain at phase ", j,
                            ", t = ", t, " s is ", K_k.rows(), " x ", K_k.cols(),
                            "; expected (n - 1) x (2n - 1) = ", m, " x ", d, ".");
      phase.gains.push_back(std::move(K_k));
    }
    schedule.phases.push_back(std::move(phase));
  }
  return schedule;
}

}  // namespace poincare
