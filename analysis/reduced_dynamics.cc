#include "poincare/analysis/reduced_dynamics.h"

#include <cmath>
#include <memory>
#include <utility>

#include <Eigen/SVD>

#include "poincare/framework/error.h"
#include "poincare/framework/integrator.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/systems/context_lookup.h"

namespace poincare {
namespace {

Eigen::RowVectorXd MakeAnnihilator(const Eigen::MatrixXd& B, Eigen::RowVectorXd given) {
  const char* fn = "ReducedDynamics::ReducedDynamics()";
  const Eigen::Index n = B.rows();
  if (given.size() > 0) {
    POINCARE_THROW_UNLESS(given.size() == n, fn, ": the annihilator has dim ", given.size(),
                          "; expected n = ", n, ".");
    const double scale = given.norm() * std::max(1.0, B.norm());
    POINCARE_THROW_UNLESS(given.norm() > 0.0 && (given * B).norm() <= 1e-12 * scale, fn,
                          ": the annihilator does not annihilate B: |B_perp B| = ",
                          (given * B).norm(), "; expected 0 (B_perp B = 0, B_perp != 0).");
    return given;
  }
  if (B.cols() == 0) {
    POINCARE_THROW_UNLESS(n == 1, fn, ": B has no column and n = ", n,
                          "; with no actuator every direction is unactuated. Give the "
                          "annihilator B_perp explicitly.");
    return Eigen::RowVectorXd::Ones(1);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(B.transpose(), Eigen::ComputeFullV);
  const Eigen::Index rank = svd.rank();
  POINCARE_THROW_UNLESS(n - rank == 1, fn, ": B (", n, " x ", B.cols(), ") has rank ", rank,
                        ", so it leaves ", n - rank,
                        " unactuated directions; expected exactly one (or give the annihilator "
                        "B_perp explicitly).");
  Eigen::RowVectorXd a = svd.matrixV().col(n - 1).transpose();
  Eigen::Index k = 0;
  a.cwiseAbs().maxCoeff(&k);
  if (a[k] < 0.0) a = -a;
  // Snap rounding noise of exact zeros (B a selection matrix gives a unit vector).
  for (Eigen::Index i = 0; i < n; ++i)
    if (std::abs(a[i]) < 1e-15) a[i] = 0.0;
  return a / a.norm();
}

// Accumulates A = int 2 beta/alpha and J = int e^A 2 gamma/alpha from theta0 along the
// direction of the targets; calls visit(k, A, J) at each target in order.
template <typename Visit>
bool AccumulateIntegrals(const ReducedDynamics& dynamics, double theta0,
                         const std::vector<double>& targets, const QuadratureOptions& options,
                         bool need_j, Visit visit) {
  double sign = 1.0;
  for (double t : targets)
    if (t != theta0) {
      sign = t > theta0 ? 1.0 : -1.0;
      break;
    }
  // Integrate in tau = sign (theta - theta0) >= 0, so the integrator runs forward.
  OdeFunction f = [&](double tau, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
    const ReducedCoefficients c = dynamics.CalcCoefficients(theta0 + sign * tau);
    xdot->resize(2);
    (*xdot)[0] = sign * 2.0 * c.beta / c.alpha;
    (*xdot)[1] = need_j ? sign * std::exp(x[0]) * 2.0 * c.gamma / c.alpha : 0.0;
  };
  IntegratorOptions integrator_options;
  integrator_options.relative_tolerance = options.relative_tolerance;
  integrator_options.absolute_tolerance = options.absolute_tolerance;
  auto integrator = Integrator::Make(IntegrationScheme::kDormandPrince, f, integrator_options);
  integrator->Reset(0.0, Eigen::Vector2d::Zero());
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const double tau_target = sign * (targets[k] - theta0);
    while (integrator->time() < tau_target) {
      if (integrator->Step(tau_target) != StepOutcome::kAccepted) return false;
      if (!integrator->state().allFinite()) return false;
    }
    visit(k, integrator->state()[0], integrator->state()[1]);
  }
  return true;
}

}  // namespace

ReducedDynamics::ReducedDynamics(ManipulatorDynamics plant, VirtualConstraint constraint,
                                 Eigen::RowVectorXd annihilator)
    : plant_(std::move(plant)), constraint_(std::move(constraint)) {
  std::string why;
  POINCARE_THROW_UNLESS(plant_.IsValid(&why), "ReducedDynamics::ReducedDynamics(): the plant is "
                        "invalid: ", why);
  POINCARE_THROW_UNLESS(constraint_.num_positions() == plant_.num_positions,
                        "ReducedDynamics::ReducedDynamics(): the constraint has ",
                        constraint_.num_positions(), " coordinates but the plant has ",
                        plant_.num_positions, "; expected the same.");
  annihilator_ = MakeAnnihilator(plant_.actuation_matrix, std::move(annihilator));
}

ReducedCoefficients ReducedDynamics::CalcCoefficients(double theta) const {
  Eigen::VectorXd q, dq, ddq;
  constraint_.CalcConfiguration(theta, &q, &dq, &ddq);
  Eigen::MatrixXd M;
  Eigen::VectorXd Cv, G;
  plant_.calc_mass_matrix(q, &M);
  plant_.calc_bias_term(q, dq, &Cv);  // C(q, Phi') Phi'
  plant_.calc_gravity_term(q, &G);
  const Eigen::VectorXd M_dq = M * dq;
  ReducedCoefficients c;
  c.alpha = annihilator_.dot(M_dq);
  c.beta = annihilator_.dot(M * ddq + Cv);
  c.gamma = annihilator_.dot(G);
  return c;
}

double ReducedDynamics::CalcThetaDDot(double theta, double theta_dot) const {
  const ReducedCoefficients c = CalcCoefficients(theta);
  return -(c.beta * theta_dot * theta_dot + c.gamma) / c.alpha;
}

double ReducedDynamics::CalcPsi(double theta_a, double theta_b,
                                const QuadratureOptions& options) const {
  double psi = std::numeric_limits<double>::quiet_NaN();
  AccumulateIntegrals(*this, theta_a, {theta_b}, options, false,
                      [&](std::size_t, double A, double) { psi = std::exp(-A); });
  return psi;
}

double ReducedDynamics::CalcIntegralOfMotion(double theta, double theta_dot, double theta0,
                                             double theta_dot0,
                                             const QuadratureOptions& options) const {
  return CalcIntegralOfMotionAlong({theta}, {theta_dot}, theta0, theta_dot0, options)[0];
}

Eigen::VectorXd ReducedDynamics::CalcIntegralOfMotionAlong(const std::vector<double>& thetas,
                                                           const std::vector<double>& theta_dots,
                                                           double theta0, double theta_dot0,
                                                           const QuadratureOptions& options) const {
  const char* fn = "ReducedDynamics::CalcIntegralOfMotionAlong()";
  POINCARE_THROW_UNLESS(thetas.size() == theta_dots.size(), fn, ": ", thetas.size(),
                        " thetas and ", theta_dots.size(), " theta_dots; expected as many.");
  double sign = 0.0;
  double previous = theta0;
  for (std::size_t k = 0; k < thetas.size(); ++k) {
    const double step = thetas[k] - previous;
    if (step != 0.0) {
      if (sign == 0.0) sign = step > 0.0 ? 1.0 : -1.0;
      POINCARE_THROW_UNLESS(step * sign > 0.0, fn, ": thetas[", k, "] = ", thetas[k],
                            " turns back after ", previous,
                            "; expected thetas monotone away from theta0 = ", theta0,
                            " (split a motion at its rests).");
    }
    previous = thetas[k];
  }
  Eigen::VectorXd I = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(thetas.size()),
                                                std::numeric_limits<double>::quiet_NaN());
  AccumulateIntegrals(*this, theta0, thetas, options, true,
                      [&](std::size_t k, double A, double J) {
                        I[k] = theta_dots[k] * theta_dots[k] -
                               std::exp(-A) * (theta_dot0 * theta_dot0 - J);
                      });
  return I;
}

ConstrainedMotion ReducedDynamics::CalcConstrainedMotion(double theta, double theta_dot) const {
  ConstrainedMotion m;
  m.theta = theta;
  m.theta_dot = theta_dot;
  m.theta_ddot = CalcThetaDDot(theta, theta_dot);
  Eigen::VectorXd dq, ddq;
  constraint_.CalcConfiguration(theta, &m.q, &dq, &ddq);
  m.v = dq * theta_dot;
  m.vdot = dq * m.theta_ddot + ddq * theta_dot * theta_dot;
  Eigen::MatrixXd M;
  Eigen::VectorXd Cv, G;
  plant_.calc_mass_matrix(m.q, &M);
  plant_.calc_bias_term(m.q, m.v, &Cv);
  plant_.calc_gravity_term(m.q, &G);
  m.generalized_force = M * m.vdot + Cv + G;
  const Eigen::MatrixXd& B = plant_.actuation_matrix;
  m.actuator_input = B.cols() == 0 ? Eigen::VectorXd()
                                   : Eigen::VectorXd(B.jacobiSvd(Eigen::ComputeThinU |
                                                                 Eigen::ComputeThinV)
                                                         .solve(m.generalized_force));
  m.unactuated_residual =
      B.cols() == 0 ? m.generalized_force.norm()
                    : (m.generalized_force - B * m.actuator_input).norm();
  return m;
}

Eigen::Vector2d ReducedDynamics::CalcGroundReaction(double theta, double theta_dot) const {
  POINCARE_THROW_UNLESS(static_cast<bool>(plant_.calc_ground_reaction),
                        "ReducedDynamics::CalcGroundReaction(): the plant has no "
                        "calc_ground_reaction; set ManipulatorDynamics::calc_ground_reaction "
                        "(MakeMultibodyManipulatorDynamics() does).");
  const ConstrainedMotion m = CalcConstrainedMotion(theta, theta_dot);
  Eigen::Vector2d f;
  plant_.calc_ground_reaction(m.q, m.v, m.vdot, &f);
  return f;
}

// ---------------------------------------------------------------------------------------

ReducedDynamicsSystem::ReducedDynamicsSystem(const ReducedDynamics& dynamics,
                                             ReducedDynamicsSystemOptions options)
    : dynamics_(&dynamics) {
  DeclareContinuousState(Eigen::Vector2d::Zero(), {"theta", "theta_dot"});
  DeclareVectorOutputPort(
      "state", 2,
      [](const LeafContext& context, Eigen::VectorXd* out) {
        *out = context.get_continuous_state();
      },
      Prerequisites::Of({Source::kContinuousState}), {"theta", "theta_dot"});
  if (options.rest_guard) {
    DeclareGuard("rest", CrossingDirection::kBoth, [](const LeafContext& context) {
      return context.get_continuous_state()[1];
    });
  }
  if (options.theta_target.has_value()) {
    const double target = *options.theta_target;
    DeclareGuard("theta_reached", CrossingDirection::kBoth, [target](const LeafContext& context) {
      return context.get_continuous_state()[0] - target;
    });
  }
  if (options.switching_function) {
    DeclareGuard("switching_surface", CrossingDirection::kFalling,
                 [this, h = options.switching_function](const LeafContext& context) {
                   Eigen::VectorXd q;
                   dynamics_->constraint().CalcConfiguration(context.get_continuous_state()[0],
                                                             &q, nullptr, nullptr);
                   return h(q);
                 });
  }
}

void ReducedDynamicsSystem::SetThetaAndThetaDot(Context* context, double theta,
                                                double theta_dot) const {
  LeafContext& leaf = internal::FindMutableLeafContext(
      *this, context, "ReducedDynamicsSystem::SetThetaAndThetaDot()");
  leaf.SetContinuousState(Eigen::Vector2d(theta, theta_dot));
}

void ReducedDynamicsSystem::DoCalcTimeDerivatives(const LeafContext& context,
                                                  DerivativeOutput* derivatives) const {
  const auto& x = context.get_continuous_state();
  (*derivatives)[0] = x[1];
  (*derivatives)[1] = dynamics_->CalcThetaDDot(x[0], x[1]);
}

// ---------------------------------------------------------------------------------------

const char* to_string(ReducedTrajectory::Ending ending) {
  switch (ending) {
    case ReducedTrajectory::Ending::kRest: return "rest";
    case ReducedTrajectory::Ending::kThetaReached: return "theta reached";
    case ReducedTrajectory::Ending::kSwitchingSurface: return "switching surface";
    case ReducedTrajectory::Ending::kMaxDuration: return "max duration";
    case ReducedTrajectory::Ending::kFailed: return "failed";
  }
  return "unknown";
}

ReducedTrajectory SimulateReducedDynamics(const ReducedDynamics& dynamics, double theta0,
                                          double theta_dot0,
                                          const ReducedSimulationOptions& options) {
  const char* fn = "SimulateReducedDynamics()";
  POINCARE_THROW_UNLESS(options.stop_at_rest || options.stop_at_theta.has_value() ||
                            static_cast<bool>(options.switching_function),
                        fn, ": no stop condition; set stop_at_rest, stop_at_theta or "
                        "switching_function.");
  POINCARE_THROW_UNLESS(options.max_duration_sec > 0.0 && options.sample_period_sec >= 0.0, fn,
                        ": max_duration_sec = ", options.max_duration_sec,
                        " and sample_period_sec = ", options.sample_period_sec,
                        "; expected > 0 and >= 0.");
  ReducedDynamicsSystem system(dynamics, {.rest_guard = options.stop_at_rest,
                                          .theta_target = options.stop_at_theta,
                                          .switching_function = options.switching_function});
  // Two runs. The first finds the end, sampling every step; the second, with no guard,
  // samples the same solution at the requested period up to that end (so the samples are
  // those of an unbroken run and the end is the crossing's state from the event log).
  SimulatorOptions sim_options = options.simulator;
  sim_options.log_period_sec = 0.0;
  sim_options.record_events = true;
  auto context = system.CreateDefaultContext();
  system.SetThetaAndThetaDot(context.get(), theta0, theta_dot0);
  Simulator simulator(system, std::move(context), sim_options);
  if (options.sample_period_sec == 0.0) simulator.EnableStateLogging();
  simulator.set_stop_predicate(
      [&simulator](const Context&) { return simulator.get_event_log().size() > 0; });
  const SimulatorStatus status = simulator.AdvanceTo(options.max_duration_sec);
  const double t_stop = simulator.get_event_log().size() > 0
                            ? simulator.get_event_log()[0].time_sec
                            : simulator.get_context().get_time();
  ReducedDynamicsSystem sampler_system(dynamics, {.rest_guard = false});
  std::unique_ptr<Simulator> sampler;
  if (options.sample_period_sec > 0.0) {
    SimulatorOptions sampler_options = options.simulator;
    sampler_options.log_period_sec = options.sample_period_sec;
    auto sampler_context = sampler_system.CreateDefaultContext();
    sampler_system.SetThetaAndThetaDot(sampler_context.get(), theta0, theta_dot0);
    sampler = std::make_unique<Simulator>(sampler_system, std::move(sampler_context),
                                          sampler_options);
    sampler->EnableStateLogging();
    if (t_stop > 0.0) sampler->AdvanceTo(t_stop);
  }

  ReducedTrajectory result;
  result.theta_start = theta0;
  result.theta_dot_start = theta_dot0;
  // The end: the first stop event's crossing (the simulator may have gone on within the
  // step that found it), else where the run stopped.
  const bool stopped_at_event = simulator.get_event_log().size() > 0;
  Eigen::VectorXd x_end = simulator.get_context().CopyContinuousStateVector();
  double t_end = simulator.get_context().get_time();
  if (stopped_at_event) {
    x_end = simulator.get_event_log()[0].state_before;
    t_end = simulator.get_event_log()[0].time_sec;
  }
  const SignalLog& log = sampler ? sampler->get_state_log() : simulator.get_state_log();
  for (int i = 0; i < log.num_samples(); ++i) {
    const double t = log.times()[i];
    if (t > t_end) break;
    if (!result.time_sec.empty() && t <= result.time_sec.back()) continue;
    result.time_sec.push_back(t);
    result.theta.push_back(log.sample(i)[0]);
    result.theta_dot.push_back(log.sample(i)[1]);
  }
  if (!result.time_sec.empty() && result.time_sec.back() == t_end) {
    result.theta.back() = x_end[0];
    result.theta_dot.back() = x_end[1];
  } else {
    result.time_sec.push_back(t_end);
    result.theta.push_back(x_end[0]);
    result.theta_dot.push_back(x_end[1]);
  }
  result.theta_end = x_end[0];
  result.theta_dot_end = x_end[1];
  result.duration_sec = t_end;
  if (simulator.get_event_log().size() > 0) {
    const std::string& guard = simulator.get_event_log()[0].guard_name;
    result.ending = guard == "rest"            ? ReducedTrajectory::Ending::kRest
                    : guard == "theta_reached" ? ReducedTrajectory::Ending::kThetaReached
                                               : ReducedTrajectory::Ending::kSwitchingSurface;
  } else if (status.reason() == SimulatorStatus::Reason::kReachedEndTime) {
    result.ending = ReducedTrajectory::Ending::kMaxDuration;
  } else {
    result.ending = ReducedTrajectory::Ending::kFailed;
  }
  result.message = internal::StrCat(
      fn, ": from theta = ", FormatNumber(theta0), " rad, theta' = ", FormatNumber(theta_dot0),
      " rad/s: ", to_string(result.ending), " at t = ", FormatNumber(t_end),
      " s, theta = ", FormatNumber(result.theta_end), " rad, theta' = ",
      FormatNumber(result.theta_dot_end), " rad/s",
      result.ending == ReducedTrajectory::Ending::kFailed ? " (" + status.FormatMessage() + ")"
                                                          : std::string(),
      ".");
  return result;
}

GroundReactionReport CalcGroundReactionReport(const ReducedDynamics& dynamics,
                                              const ReducedTrajectory& trajectory,
                                              double friction_coefficient) {
  const char* fn = "CalcGroundReactionReport()";
  POINCARE_THROW_UNLESS(friction_coefficient >= 0.0, fn, ": friction_coefficient = ",
                        friction_coefficient, "; expected mu >= 0.");
  POINCARE_THROW_UNLESS(!trajectory.theta.empty(), fn,
                        ": the trajectory has no sample; simulate it first.");
  GroundReactionReport report;
  report.friction_coefficient = friction_coefficient;
  report.min_normal_force_N = std::numeric_limits<double>::infinity();
  report.max_abs_friction_ratio = 0.0;
  for (std::size_t k = 0; k < trajectory.theta.size(); ++k) {
    const Eigen::Vector2d f =
        dynamics.CalcGroundReaction(trajectory.theta[k], trajectory.theta_dot[k]);
    const double ratio = f.x() / f.y();
    report.normal_force_N.push_back(f.y());
    report.friction_ratio.push_back(ratio);
    if (f.y() < report.min_normal_force_N) {
      report.min_normal_force_N = f.y();
      report.theta_at_min_normal_force = trajectory.theta[k];
      report.time_at_min_normal_force_sec = trajectory.time_sec[k];
    }
    if (!(std::abs(ratio) <= report.max_abs_friction_ratio)) {
      report.max_abs_friction_ratio = std::abs(ratio);
      report.theta_at_max_friction_ratio = trajectory.theta[k];
    }
  }
  report.normal_force_positive = report.min_normal_force_N > 0.0;
  report.within_friction_cone =
      report.normal_force_positive && report.max_abs_friction_ratio < friction_coefficient;
  report.feasible = report.normal_force_positive && report.within_friction_cone;
  report.message = internal::StrCat(
      fn, ": ", report.feasible ? "feasible" : "infeasible", ": min normal force ",
      FormatNumber(report.min_normal_force_N), " N at theta = ",
      FormatNumber(report.theta_at_min_normal_force), " rad; max |f_x / f_z| ",
      FormatNumber(report.max_abs_friction_ratio), " at theta = ",
      FormatNumber(report.theta_at_max_friction_ratio), " rad (mu = ",
      FormatNumber(friction_coefficient), ").");
  return report;
}

}  // namespace poincare
