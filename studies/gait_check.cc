#include "poincare/studies/gait_check.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>

#include <Eigen/Dense>

#include "poincare/systems/multibody_manipulator.h"
#include "poincare/diagrams/semiquad_walker.h"
#include "poincare/framework/error.h"

namespace poincare {
namespace {

using models::SemiQuadGaitPhase;
using models::SemiQuadVector;

std::vector<std::string> ActuatedJoints() {
  std::vector<std::string> names;
  for (const char* name : models::kSemiQuadActuatedJoints) names.emplace_back(name);
  return names;
}

SemiQuadVector ToSemiQuadVector(const Eigen::VectorXd& x) {
  SemiQuadVector v;
  for (int i = 0; i < 5; ++i) v[i] = x[i];
  return v;
}

// The SemiQuad with its stance foot free: a planar floating base (pitch = q1, x, z at the
// stance foot) instead of the pinned joint q1. Coordinates (q1, x, z, q2, q3, q4, q5).
MultibodyModel MakeFreeFootModel(const models::SemiQuadOptions& options) {
  MultibodyDescription d = models::MakeSemiQuadDescription(options);
  for (auto it = d.joints.begin(); it != d.joints.end(); ++it) {
    if (it->parent_link == kWorldLinkName) {
      d.joints.erase(it);
      break;
    }
  }
  d.base = BaseJoint::kFloating;
  d.planar = true;
  return MultibodyModel(d);
}

// Phase-4 end state (q-, q'-) in the phase-4 coordinates.
void PhaseFourEndState(double theta_minus, double theta_dot_minus, SemiQuadVector* q,
                       SemiQuadVector* v) {
  const VirtualConstraint c = MakeSemiQuadGaitConstraint(models::GetSemiQuadGaitPhase(4));
  Eigen::VectorXd qx, dq;
  c.CalcConfiguration(theta_minus, &qx, &dq, nullptr);
  *q = ToSemiQuadVector(qx);
  *v = ToSemiQuadVector(dq * theta_dot_minus);
}

double Cross(const Eigen::Vector2d& r, const Eigen::Vector2d& p) {
  return r.x() * p.y() - r.y() * p.x();  // positive: x turns towards z
}

}  // namespace

const char* to_string(SemiQuadPhase1Start start) {
  switch (start) {
    case SemiQuadPhase1Start::kFromRest: return "from_rest";
    case SemiQuadPhase1Start::kCarriedVelocity: return "carried_velocity";
    case SemiQuadPhase1Start::kRigidImpactOnConstraint: return "rigid_impact_on_constraint";
    case SemiQuadPhase1Start::kRigidImpactPassiveJoints: return "rigid_impact_passive_joints";
  }
  return "unknown";
}

const char* to_string(models::SemiQuadMassCentreFrom from) {
  switch (from) {
    case models::SemiQuadMassCentreFrom::kProximalEnd: return "proximal_end";
    case models::SemiQuadMassCentreFrom::kDistalEnd: return "distal_end";
    case models::SemiQuadMassCentreFrom::kFootEnd: return "foot_end";
    case models::SemiQuadMassCentreFrom::kBodyEnd: return "body_end";
  }
  return "unknown";
}

std::string DescribeSemiQuadInertiaReading(const models::SemiQuadOptions& options) {
  if (options.inertia_includes_rotor) {
    return options.rotor_as_joint_inertia ? "table_minus_rotor_plus_joint_rotor"
                                          : "table_as_given";
  }
  return options.rotor_as_joint_inertia ? "table_plus_joint_rotor" : "table_plus_rotor_lumped";
}

VirtualConstraint MakeSemiQuadGaitConstraint(const SemiQuadGaitPhase& phase) {
  return diagrams::MakeSemiQuadPhaseConstraint(phase);
}

ReducedDynamics MakeSemiQuadReducedDynamics(const MultibodyModel& model,
                                            const SemiQuadGaitPhase& phase) {
  return ReducedDynamics(MakeMultibodyManipulatorDynamics(model, ActuatedJoints()),
                         MakeSemiQuadGaitConstraint(phase));
}

double CalcSemiQuadPhase1StartVelocity(const models::SemiQuadOptions& model_options,
                                       SemiQuadPhase1Start start, double theta_minus,
                                       double theta_dot_minus) {
  if (start == SemiQuadPhase1Start::kFromRest) return 0.0;
  SemiQuadVector q_minus, v_minus;
  PhaseFourEndState(theta_minus, theta_dot_minus, &q_minus, &v_minus);
  if (start == SemiQuadPhase1Start::kCarriedVelocity) {
    SemiQuadVector v_plus;
    models::CalcSemiQuadVelocityRelabelling(v_minus, &v_plus);  // (3.7)
    return v_plus[0];
  }
  const MultibodyModel model(models::MakeSemiQuadDescription(model_options));
  if (start == SemiQuadPhase1Start::kRigidImpactOnConstraint) {
    // Angular momentum about the impact point P (the swing foot) before the impact:
    // H_P = H_O - P x p, H_O = e_1^T M(q-) q'- (about the stance foot O, the origin).
    const auto ws = model.MakeWorkspace();
    Eigen::MatrixXd M;
    model.CalcMassMatrix(ws.get(), q_minus, &M);
    const double H_O = M.row(0).dot(v_minus);
    Eigen::Vector3d v_cm;
    model.CalcCenterOfMassVelocityInWorld(ws.get(), q_minus, v_minus, &v_cm);
    const Eigen::Vector2d p = model.total_mass() * Eigen::Vector2d(v_cm.x(), v_cm.z());
    Eigen::Matrix<double, 2, 6> P;
    models::CalcSemiQuadJointPositions(q_minus, &P);
    const double H_P = H_O - Cross(P.col(5), p);
    // After: pinned at P, on the phase-1 constraint: H_P = alpha_1(theta+) theta'+.
    SemiQuadVector q_plus;
    models::CalcSemiQuadRelabelling(q_minus, models::SemiQuadImpact::kPhase4To1, &q_plus);
    const ReducedDynamics phase1 =
        MakeSemiQuadReducedDynamics(model, models::GetSemiQuadGaitPhase(1));
    return H_P / phase1.CalcCoefficients(q_plus[0]).alpha;
  }
  // kRigidImpactPassiveJoints: M_e (v+ - v-) = J^T Lambda, J v+ = 0 at the swing foot, in
  // the free-foot model; then theta'+ = q1'+ + ... + q5'+ (first row of (3.7)).
  const MultibodyModel free_model = MakeFreeFootModel(model_options);
  const auto ws = free_model.MakeWorkspace();
  Eigen::VectorXd qe(7), ve(7);
  qe << q_minus[0], 0.0, 0.0, q_minus[1], q_minus[2], q_minus[3], q_minus[4];
  ve << v_minus[0], 0.0, 0.0, v_minus[1], v_minus[2], v_minus[3], v_minus[4];
  Eigen::MatrixXd Me, J3;
  free_model.CalcMassMatrix(ws.get(), qe, &Me);
  free_model.CalcPointJacobian(ws.get(), qe, models::kSemiQuadSwingFootFrame,
                               Eigen::Vector3d::Zero(), &J3);
  Eigen::MatrixXd J(2, 7);
  J.row(0) = J3.row(0);
  J.row(1) = J3.row(2);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(9, 9);
  K.topLeftCorner(7, 7) = Me;
  K.topRightCorner(7, 2) = -J.transpose();
  K.bottomLeftCorner(2, 7) = J;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(9);
  rhs.head(7) = Me * ve;
  const Eigen::VectorXd sol = K.fullPivLu().solve(rhs);
  const Eigen::VectorXd v_plus = sol.head(7);
  return v_plus[0] + v_plus[3] + v_plus[4] + v_plus[5] + v_plus[6];
}

std::string SemiQuadGaitCheck::FormatTable() const {
  std::string out = internal::StrCat("SemiQuad Appendix B gait, reduced dynamics (mass centre: ",
                                     mass_centre_reading, ", inertia: ", inertia_reading,
                                     ", phase 1: ", phase1_start, ")\n");
  char line[256];
  std::snprintf(line, sizeof(line), "%5s %11s %11s %11s %11s %9s %10s %9s %10s  %s\n", "phase",
                "theta0", "thetadot0", "theta1", "thetadot1", "time[s]", "minN[N]",
                "max|f/N|", "max|I|", "ending");
  out += line;
  for (const SemiQuadGaitCheckPhase& p : phases) {
    std::snprintf(line, sizeof(line),
                  "%5d %11.6f %11.6f %11.6f %11.6f %9.5f %10.3f %9.4f %10.2e  %s\n", p.phase,
                  p.theta_start, p.thetadot_start, p.theta_end, p.thetadot_end, p.duration,
                  p.min_normal_force, p.max_abs_friction_ratio, p.max_abs_integral,
                  p.ending.c_str());
    out += line;
  }
  out += message + "\n";
  return out;
}

SemiQuadGaitCheck CheckSemiQuadGait(const SemiQuadGaitCheckOptions& options) {
  const char* fn = "CheckSemiQuadGait()";
  POINCARE_THROW_UNLESS(options.friction_coefficient >= 0.0, fn, ": friction_coefficient = ",
                        options.friction_coefficient, "; expected mu >= 0.");
  POINCARE_THROW_UNLESS(options.sample_period_sec > 0.0 && options.max_phase_duration_sec > 0.0,
                        fn, ": sample_period_sec = ", options.sample_period_sec,
                        " and max_phase_duration_sec = ", options.max_phase_duration_sec,
                        "; expected both > 0.");
  const MultibodyModel model(models::MakeSemiQuadDescription(options.model));
  SemiQuadGaitCheck check;
  check.mass_centre_reading = to_string(options.model.mass_centre_from);
  check.inertia_reading = DescribeSemiQuadInertiaReading(options.model);
  check.phase1_start = to_string(options.phase1_start);
  check.friction_coefficient = options.friction_coefficient;
  check.phases.resize(4);

  auto run = [&](int number, double theta0, double theta_dot0) {
    const SemiQuadGaitPhase& data = models::GetSemiQuadGaitPhase(number);
    const ReducedDynamics dynamics = MakeSemiQuadReducedDynamics(model, data);
    ReducedSimulationOptions sim;
    sim.max_duration_sec = options.max_phase_duration_sec;
    sim.sample_period_sec = options.sample_period_sec;
    sim.simulator = options.simulator;
    const bool ends_at_rest = number == 1 || number == 3;
    sim.stop_at_rest = ends_at_rest;
    if (!ends_at_rest) {
      if (options.swing_phases_end_at_contact) {
        sim.switching_function = [](const Eigen::VectorXd& q) {
          return models::CalcSemiQuadSwingFootHeight(ToSemiQuadVector(q));  // (3.4)
        };
      } else {
        sim.stop_at_theta = data.theta_end_rad;
      }
    }
    const ReducedTrajectory trajectory = SimulateReducedDynamics(dynamics, theta0, theta_dot0, sim);
    SemiQuadGaitCheckPhase& p = check.phases[number - 1];
    p.phase = number;
    p.theta_start = theta0;
    p.thetadot_start = theta_dot0;
    p.theta_end = trajectory.theta_end;
    p.thetadot_end = trajectory.theta_dot_end;
    p.duration = trajectory.duration_sec;
    p.ending = to_string(trajectory.ending);
    // I along the phase, at the samples that move on from the previous one (at a rest the
    // last samples may repeat theta to rounding).
    std::vector<double> thetas, theta_dots;
    double last = theta0;
    double direction = 0.0;
    for (std::size_t k = 0; k < trajectory.theta.size(); ++k) {
      const double step = trajectory.theta[k] - last;
      if (step == 0.0) continue;
      if (direction == 0.0) direction = step > 0.0 ? 1.0 : -1.0;
      if (step * direction <= 0.0) continue;
      thetas.push_back(trajectory.theta[k]);
      theta_dots.push_back(trajectory.theta_dot[k]);
      last = trajectory.theta[k];
    }
    const Eigen::VectorXd I =
        dynamics.CalcIntegralOfMotionAlong(thetas, theta_dots, theta0, theta_dot0);
    p.max_abs_integral = I.size() > 0 ? I.cwiseAbs().maxCoeff() : 0.0;
    if (I.size() > 0 && !I.allFinite()) p.max_abs_integral = std::nan("");
    const GroundReactionReport reaction =
        CalcGroundReactionReport(dynamics, trajectory, options.friction_coefficient);
    p.min_normal_force = reaction.min_normal_force_N;
    p.max_abs_friction_ratio = reaction.max_abs_friction_ratio;
    p.feasible = reaction.feasible;
    return trajectory;
  };

  // Phase 3 from rest at (B.7) after the double support; phase 4 from its rest.
  const ReducedTrajectory t3 = run(3, models::GetSemiQuadGaitPhase(3).theta_begin_rad, 0.0);
  const ReducedTrajectory t4 = run(4, t3.theta_end, 0.0);
  // Phase 1 from the relabelled phase-4 end (3.5); theta' by the reading.
  SemiQuadVector q_minus, v_minus, q_plus;
  PhaseFourEndState(t4.theta_end, t4.theta_dot_end, &q_minus, &v_minus);
  models::CalcSemiQuadRelabelling(q_minus, models::SemiQuadImpact::kPhase4To1, &q_plus);
  const double theta_dot_plus = CalcSemiQuadPhase1StartVelocity(
      options.model, options.phase1_start, t4.theta_end, t4.theta_dot_end);
  const double theta1_start = options.phase1_starts_at_appendix_b_theta
                                  ? models::GetSemiQuadGaitPhase(1).theta_begin_rad
                                  : q_plus[0];
  const ReducedTrajectory t1 = run(1, theta1_start, theta_dot_plus);
  run(2, t1.theta_end, 0.0);

  check.single_support_duration = 0.0;
  check.ok = true;
  for (const SemiQuadGaitCheckPhase& p : check.phases) {
    check.single_support_duration += p.duration;
    const bool at_rest = p.phase == 1 || p.phase == 3;
    const bool ended_as_designed =
        at_rest ? p.ending == "rest"
                : p.ending == (options.swing_phases_end_at_contact ? "switching surface"
                                                                   : "theta reached");
    check.ok = check.ok && ended_as_designed && p.feasible;
  }
  check.message = internal::StrCat(
      fn, ": ", check.ok ? "ok" : "not ok", ": phase 1 ends at theta = ",
      FormatNumber(check.phases[0].theta_end), " (thesis 2.9369), phase 3 at ",
      FormatNumber(check.phases[2].theta_end), " (thesis 0.2374); min normal force ",
      FormatNumber(std::min({check.phases[0].min_normal_force, check.phases[1].min_normal_force,
                             check.phases[2].min_normal_force,
                             check.phases[3].min_normal_force})),
      " N.");
  return check;
}

}  // namespace poincare
