#include "poincare/studies/semiquad_transverse.h"

#include <cmath>
#include <numbers>
#include <utility>

#include <Eigen/Dense>

#include "poincare/analysis/reduced_dynamics.h"
#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/error.h"
#include "poincare/framework/simulator.h"
#include "poincare/models/semiquad_gait.h"

namespace poincare {
namespace {

models::SemiQuadVector ToSemiQuad(const Eigen::VectorXd& x) { return x.head(5); }

// q2..q5 on lines through (theta_anchor, q_anchor) with the Appendix B slopes of `phase`.
VirtualConstraint MakeAnchoredLine(const models::SemiQuadGaitPhase& phase, double theta_anchor,
                                   const Eigen::VectorXd& q_anchor) {
  const double dtheta = phase.theta_end_rad - phase.theta_begin_rad;
  std::vector<ConstraintCurve> curves;
  for (int i = 0; i < 4; ++i) {
    const double slope = (phase.phi_end_rad[i] - phase.phi_begin_rad[i]) / dtheta;
    curves.push_back(ConstraintCurve::Linear(theta_anchor, theta_anchor + 1.0, q_anchor[i + 1],
                                             q_anchor[i + 1] + slope));
  }
  return VirtualConstraint::MakeWithThetaCoordinate(5, 0, std::move(curves));
}

// Runs phase `index` (0..3) from rest at theta0 to its switching surface.
ReducedTrajectory RunPhase(const ManipulatorDynamics& dynamics, const VirtualConstraint& c,
                           int index, double theta0) {
  ReducedSimulationOptions options;
  options.sample_period_sec = 0.0;
  options.max_duration_sec = 5.0;
  if (index == 1 || index == 3) {
    options.stop_at_rest = false;
    options.switching_function = [](const Eigen::VectorXd& q) {
      return models::CalcSemiQuadSwingFootHeight(ToSemiQuad(q));
    };
  }
  ReducedTrajectory run = SimulateReducedDynamics(ReducedDynamics(dynamics, c), theta0, 0.0, options);
  const bool ok = run.ending == (index == 1 || index == 3 ? ReducedTrajectory::Ending::kSwitchingSurface
                                                          : ReducedTrajectory::Ending::kRest);
  POINCARE_THROW_UNLESS(ok, "MakeSemiQuadTransverseGait(): phase ", index + 1, " from rest at ",
                        theta0, ": ", run.message);
  return run;
}

}  // namespace

SemiQuadTransverseGait MakeSemiQuadTransverseGait(const ManipulatorDynamics& dynamics) {
  SemiQuadTransverseGait gait;
  gait.constraints.resize(4, MakeAnchoredLine(models::GetSemiQuadGaitPhase(3), 0.0,
                                              Eigen::VectorXd::Zero(5)));
  gait.theta_start.assign(4, 0.0);
  gait.theta_end.assign(4, 0.0);
  gait.theta_dot_end.assign(4, 0.0);
  // Phase 3: the Appendix B line from rest at (B.7).
  const models::SemiQuadGaitPhase& p3 = models::GetSemiQuadGaitPhase(3);
  Eigen::VectorXd q_anchor(5);
  q_anchor << p3.theta_begin_rad, p3.phi_begin_rad[0], p3.phi_begin_rad[1], p3.phi_begin_rad[2],
      p3.phi_begin_rad[3];
  const Eigen::VectorXd phase3_start = q_anchor;
  double theta = p3.theta_begin_rad;
  // Phases 3, 4, 1, 2 in turn, each through the previous end (after its reset).
  for (const int index : {2, 3, 0, 1}) {
    gait.constraints[index] =
        MakeAnchoredLine(models::GetSemiQuadGaitPhase(index + 1), theta, q_anchor);
    const ReducedTrajectory run = RunPhase(dynamics, gait.constraints[index], index, theta);
    gait.theta_start[index] = theta;
    gait.theta_end[index] = run.theta_end;
    gait.theta_dot_end[index] = index == 1 || index == 3 ? run.theta_dot_end : 0.0;
    Eigen::VectorXd q_end;
    gait.constraints[index].CalcConfiguration(run.theta_end, &q_end, nullptr, nullptr);
    if (index == 3) {  // landing (3.6): the next phase starts at the relabelled pose
      models::SemiQuadVector q_plus;
      models::CalcSemiQuadRelabelling(ToSemiQuad(q_end), models::SemiQuadImpact::kPhase4To1,
                                      &q_plus);
      q_anchor = q_plus;
    } else if (index == 1) {  // landing (3.5), then the double support to the phase-3 start
      models::SemiQuadVector q_plus;
      models::CalcSemiQuadRelabelling(ToSemiQuad(q_end), models::SemiQuadImpact::kPhase2To3,
                                      &q_plus);
      gait.double_support_displacement = phase3_start - Eigen::VectorXd(q_plus);
    } else {
      q_anchor = q_end;
    }
    theta = q_anchor[0];
  }
  return gait;
}

double CalcSemiQuadTransverseSwitch(int phase, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  if (phase == 0 || phase == 2) return v[0];
  return models::CalcSemiQuadSwingFootHeight(ToSemiQuad(q));
}

void CalcSemiQuadTransverseReset(const SemiQuadTransverseGait& gait, int phase,
                                 const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                 Eigen::VectorXd* q_plus, Eigen::VectorXd* v_plus) {
  if (phase == 0 || phase == 2) {
    *q_plus = q;
    *v_plus = v;
    return;
  }
  models::SemiQuadVector relabelled;
  models::CalcSemiQuadRelabelling(ToSemiQuad(q),
                                  phase == 1 ? models::SemiQuadImpact::kPhase2To3
                                             : models::SemiQuadImpact::kPhase4To1,
                                  &relabelled);
  *q_plus = relabelled;
  if (phase == 1) *q_plus += gait.double_support_displacement;
  *v_plus = Eigen::VectorXd::Zero(5);
}

std::vector<TransversePhase> MakeSemiQuadTransversePhases(const ManipulatorDynamics& dynamics,
                                                          const SemiQuadTransverseGait& gait) {
  std::vector<TransversePhase> phases;
  for (int j = 0; j < 4; ++j) {
    phases.push_back(TransversePhase{
        .name = "phase" + std::to_string(j + 1),
        .dynamics = ReducedDynamics(dynamics, gait.constraints[j]),
        .theta_start = gait.theta_start[j],
        .theta_dot_start = 0.0,
        .switching_function = [j](const Eigen::VectorXd& q,
                                  const Eigen::VectorXd& v) {
          return CalcSemiQuadTransverseSwitch(j, q, v);
        },
        .switching_direction = j == 2 ? CrossingDirection::kRising : CrossingDirection::kFalling,
        .reset = [gait, j](const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                           Eigen::VectorXd* qp, Eigen::VectorXd* vp) {
          CalcSemiQuadTransverseReset(gait, j, q, v, qp, vp);
        },
        .calc_inverse_dynamics_derivatives = {}});
  }
  return phases;
}

TransverseGainFunction SemiQuadTransverseStudy::MakeGain(SemiQuadTransverseControl control) const {
  if (control == SemiQuadTransverseControl::kTransverseLqr) return riccati->MakeGainFunction();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(4, 9);
  K.block(0, 1, 4, 4) = -options.kp * Eigen::MatrixXd::Identity(4, 4);
  K.block(0, 5, 4, 4) = -options.kd * Eigen::MatrixXd::Identity(4, 4);
  return [K](int, double) { return K; };
}

std::unique_ptr<SemiQuadTransverseStudy> MakeSemiQuadTransverseStudy(
    const SemiQuadTransverseStudyOptions& options) {
  auto study = std::make_unique<SemiQuadTransverseStudy>();
  study->options = options;
  study->dynamics = models::MakeSemiQuadDynamics(options.model);
  study->gait = MakeSemiQuadTransverseGait(study->dynamics);
  TransverseLinearizationOptions lin_options;
  lin_options.samples_per_phase = options.samples_per_phase;
  lin_options.theta_grid_points = options.samples_per_phase;
  study->linearization = std::make_unique<TransverseLinearization>(
      MakeSemiQuadTransversePhases(study->dynamics, study->gait), lin_options);
  PeriodicRiccatiOptions riccati;
  Eigen::VectorXd q(9);
  q << options.q_integral, Eigen::VectorXd::Constant(4, options.q_y),
      Eigen::VectorXd::Constant(4, options.q_ydot);
  riccati.state_weight = q.asDiagonal();
  riccati.input_weight = options.r * Eigen::MatrixXd::Identity(4, 4);
  riccati.tolerance = 1e-10;
  riccati.integrator = {.relative_tolerance = 1e-8, .absolute_tolerance = 1e-8};
  study->riccati = std::make_unique<PeriodicRiccati>(*study->linearization, riccati);
  return study;
}

SemiQuadTransverseLoop MakeSemiQuadTransverseLoop(const SemiQuadTransverseStudy& study,
                                                  SemiQuadTransverseControl control) {
  SemiQuadTransverseLoop loop;
  DiagramBuilder builder;
  models::SemiQuadWalkerPlantOptions plant;
  plant.double_support = models::SemiQuadDoubleSupport::kJump;
  plant.double_support_displacement = study.gait.double_support_displacement;
  plant.landing = models::SemiQuadLandingVelocity::kStop;
  loop.plant = builder.AddNamedSystem(
      "plant", std::make_unique<models::SemiQuadWalkerPlant>(study.options.model, plant));
  loop.controller = builder.AddNamedSystem(
      "controller", std::make_unique<TransverseFeedbackController>(
                        study.dynamics,
                        MakeTransverseFeedbackSchedule(*study.linearization,
                                                       study.MakeGain(control))));
  builder.Connect(loop.plant->state_output_port(), loop.controller->state_input_port());
  builder.Connect(loop.plant->mode_output_port(), loop.controller->phase_input_port());
  builder.Connect(loop.controller->torque_output_port(), loop.plant->torque_input_port());
  loop.diagram = builder.Build(control == SemiQuadTransverseControl::kTransverseLqr
                                   ? "semiquad_transverse_lqr"
                                   : "semiquad_pd_on_y");
  loop.context = loop.diagram->CreateDefaultContext();
  Eigen::VectorXd q_start;  // the orbit's start: phase 1 from rest
  study.gait.constraints[0].CalcConfiguration(study.gait.theta_start[0], &q_start, nullptr,
                                              nullptr);
  loop.plant->SetState(loop.context.get(), models::SemiQuadWalkerMode::kPhase1, q_start,
                       Eigen::VectorXd::Zero(5));
  loop.finder.section = PoincareSection::AtGuard("plant/phase4_to_phase1");
  for (int i = 0; i < 5; ++i) loop.finder.section.AddContinuousCoordinate(i);  // q1..q5
  loop.finder.template_on_section = false;
  loop.finder.max_return_time_sec = 10.0;
  return loop;
}

TransversePredictionCheck CheckSemiQuadLinearPrediction(const SemiQuadTransverseStudy& study,
                                                        SemiQuadTransverseControl control,
                                                        const Eigen::VectorXd& direction,
                                                        double eps, double duration_sec) {
  const TransverseLinearization& lin = *study.linearization;
  const TransverseGainFunction gain = study.MakeGain(control);
  SemiQuadTransverseLoop loop = MakeSemiQuadTransverseLoop(study, control);
  const Eigen::VectorXd x0 = lin.CalcStateFromTransverseCoordinates(0, 0.0, eps * direction);
  const Eigen::VectorXd x_perp0 = lin.CalcTransverseCoordinates(0, x0.head(5), x0.tail(5));
  const double dt = lin.period_sec() / 400.0;
  const TransverseTrajectory linear = lin.SimulateLinearSystem(x_perp0, duration_sec, gain, dt);
  TransversePredictionCheck check;
  if (!linear.succeeded) return check;
  std::vector<double> jumps;
  for (double t0 = 0.0; t0 < duration_sec + lin.period_sec(); t0 += lin.period_sec()) {
    for (int j = 0; j < lin.num_phases(); ++j) {
      jumps.push_back(t0 + lin.phase_start_time_sec(j) + lin.phase_duration_sec(j));
    }
  }
  loop.plant->SetState(loop.context.get(), models::SemiQuadWalkerMode::kPhase1, x0.head(5),
                       x0.tail(5));
  Simulator simulator(*loop.diagram, std::move(loop.context),
                      {.integrator = {.relative_tolerance = 1e-10, .absolute_tolerance = 1e-10}});
  double worst = 0.0;
  check.simulation_succeeded = true;
  for (std::size_t k = 0; k < linear.time_sec.size(); ++k) {
    const double t = linear.time_sec[k];
    bool near_jump = false;
    for (const double tj : jumps) near_jump = near_jump || std::abs(t - tj) < 0.5 * dt;
    if (near_jump) {
      ++check.skipped;
      continue;
    }
    if (t > simulator.get_context().get_time() && !simulator.AdvanceTo(t).succeeded()) {
      check.simulation_succeeded = false;
      break;
    }
    const Context& c = loop.diagram->GetSubsystemContext(*loop.controller, simulator.get_context());
    const int phase = static_cast<int>(loop.controller->orbit_time_output_port().Eval(c)[0]);
    if (phase != linear.phase[k]) {
      ++check.skipped;
      continue;
    }
    const Eigen::VectorXd& x_perp = loop.controller->transverse_coordinates_output_port().Eval(c);
    worst = std::max(worst, (x_perp - linear.x_perp[k]).cwiseAbs().maxCoeff());
    ++check.compared;
  }
  check.error_over_amplitude = worst / eps;
  return check;
}

SemiQuadPushResponse SimulateSemiQuadPush(const SemiQuadTransverseStudy& study,
                                          SemiQuadTransverseControl control,
                                          double velocity_scale, int steps) {
  const TransverseLinearization& lin = *study.linearization;
  SemiQuadTransverseLoop loop = MakeSemiQuadTransverseLoop(study, control);
  const TransverseCoefficients mid = lin.CalcCoefficientsInPhase(3, 0.5 * lin.phase_duration_sec(3));
  loop.plant->SetState(loop.context.get(), models::SemiQuadWalkerMode::kPhase4, mid.q,
                       velocity_scale * mid.v);
  Eigen::VectorXd q_star;
  study.gait.constraints[0].CalcConfiguration(study.gait.theta_start[0], &q_star, nullptr, nullptr);
  Simulator simulator(*loop.diagram, std::move(loop.context),
                      {.integrator = {.relative_tolerance = 1e-10, .absolute_tolerance = 1e-10}});
  simulator.StopAtGuard("plant/phase4_to_phase1", steps);
  const SimulatorStatus status = simulator.AdvanceTo(2.0 * steps * lin.period_sec());
  SemiQuadPushResponse response;
  response.message = status.FormatMessage();
  for (const EventRecord& e : simulator.get_event_log().records()) {
    if (e.guard_name != "phase4_to_phase1") continue;
    response.landing_errors.push_back((e.state_after.head(5) - q_star).cwiseAbs().maxCoeff());
  }
  response.completed = static_cast<int>(response.landing_errors.size()) == steps;
  response.recovered = response.completed && response.landing_errors.back() < 1e-3;
  return response;
}

}  // namespace poincare
