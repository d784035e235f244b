#pragma once
/// @file
/// The engine of `poincare gait-check semiquad`: the reduced dynamics (2.5) of the SemiQuad's
/// Appendix B gait (Breivik's thesis, section 3.6), phase by phase, with the integral of
/// motion (2.8) and the ground reaction (section 3.2) along each phase.
///
/// The gait (models/semiquad_gait.h): phases 1 and 3 end at rest (Gamma^(1.2), Gamma^(3.4):
/// theta' = 0), phases 2 and 4 when the swing foot reaches the ground (Gamma^(2.3),
/// Gamma^(4.1), the foot height of (3.4)). The check runs
///   phase 3 from rest at theta = 0.35 (B.7), after the double-support reconfiguration;
///   phase 4 from where phase 3 came to rest (identity update);
///   phase 1 from theta = 2.7900 (B.1) or from the relabelled phase-4 end (3.5), F^(4.1),
///     with a theta' chosen by SemiQuadPhase1Start (the thesis says neither);
///   phase 2 from where phase 1 came to rest.
/// The thesis prints the phase boundaries 0.2374 (B.10: where phase 3 comes to rest) and
/// 2.9369 (B.4: where phase 1 comes to rest); docs/semiquad_gait.md says which readings of
/// Table 3.1 and of the phase-1 start reproduce them.
///
/// Units: SI (rad, rad/s, s, N).

#include <string>
#include <vector>

#include "poincare/analysis/reduced_dynamics.h"
#include "poincare/framework/simulator.h"
#include "poincare/models/semiquad_gait.h"
#include "poincare/models/semiquad_model.h"
#include "poincare/systems/virtual_constraint.h"

namespace poincare {

/// How phase 1 starts after the impact that ends phase 4 (the thesis does not say).
enum class SemiQuadPhase1Start {
  /// theta' = 0 at the relabelled configuration: the robot stands on both feet and starts
  /// again from rest, as phase 3 does after its double support (section 3.6: "the
  /// configuration itself would create torque around the stance foot").
  kFromRest,
  /// theta'+ = first row of the velocity relabelling (3.7) applied to the phase-4 end
  /// velocity q'- = Phi_4'(theta-) theta'-: theta'+ = sum_i q'_i-. No impact: the velocity
  /// is carried through the relabelling as the thesis's (3.7) is written.
  kCarriedVelocity,
  /// A rigid (plastic) impact at the swing foot with impulsive joint torques that put the
  /// velocity on the phase-1 constraint at once: the angular momentum about the impact point
  /// is conserved, H_P = alpha_1(theta+) theta'+ (the standard impact of virtual-constraint
  /// walkers).
  kRigidImpactOnConstraint,
  /// A rigid (plastic) impact at the swing foot with no impulsive joint torques (the joints
  /// are passive during the impact): the impact map of the robot with a free stance foot,
  /// then theta'+ = first row of (3.7) applied to the post-impact joint velocities.
  kRigidImpactPassiveJoints,
};

/// "from_rest", "carried_velocity", "rigid_impact_on_constraint",
/// "rigid_impact_passive_joints".
const char* to_string(SemiQuadPhase1Start start);

/// What CheckSemiQuadGait() does.
struct SemiQuadGaitCheckOptions {
  /// The reading of Table 3.1 (mass centres, rotor inertias) and gravity. The default is
  /// the reading that reproduces the thesis's phase boundaries (docs/semiquad_gait.md): s_i
  /// measured from each leg link's end nearer the platform, inertias as printed.
  models::SemiQuadOptions model{.mass_centre_from = models::SemiQuadMassCentreFrom::kBodyEnd};
  /// How phase 1 starts (see SemiQuadPhase1Start). The default, with the next field, is
  /// the reading that reproduces the thesis's 2.9369 (docs/semiquad_gait.md): from rest at
  /// theta = 2.7900.
  SemiQuadPhase1Start phase1_start = SemiQuadPhase1Start::kFromRest;
  /// Phase 1 starts at theta = 2.7900 of (B.1) (true) or at the relabelled phase-4 end,
  /// F^(4.1) of (3.5) applied to the configuration where phase 4 hit the ground (false).
  bool phase1_starts_at_appendix_b_theta = true;
  /// Phases 2 and 4 end at the swing-foot contact of (3.4) (true) or when theta reaches the
  /// theta_end of Appendix B (false).
  bool swing_phases_end_at_contact = true;
  /// The friction coefficient mu for the friction-cone check (the thesis gives none).
  double friction_coefficient = 1.0;
  /// Samples of each phase [s] (the ground reaction and I are evaluated at each).
  double sample_period_sec = 1e-3;
  /// A phase that has not ended after this long [s] is reported with ending "max duration".
  double max_phase_duration_sec = 5.0;
  /// The reduced dynamics' simulator settings.
  SimulatorOptions simulator{.integrator = {.relative_tolerance = 1e-12,
                                            .absolute_tolerance = 1e-12}};
};

/// One phase of the gait as the reduced dynamics ran it.
struct SemiQuadGaitCheckPhase {
  int phase = 0;                   ///< 1..4
  double theta_start{};            ///< [rad]
  double thetadot_start{};         ///< [rad/s]
  double theta_end{};              ///< [rad]
  double thetadot_end{};           ///< [rad/s]
  double duration{};               ///< [s]
  double min_normal_force{};       ///< min f_z over the phase [N]
  double max_abs_friction_ratio{};  ///< max |f_x / f_z| over the phase [-]
  /// max |I(theta, theta', theta_start, theta'_start)| over the samples [rad^2/s^2]: zero
  /// up to the integration and quadrature tolerances.
  double max_abs_integral{};
  /// How the phase ended: "rest", "switching surface", "theta reached", "max duration",
  /// "failed".
  std::string ending;
  /// min_normal_force > 0 and max_abs_friction_ratio < mu.
  bool feasible = false;
};

/// The result of CheckSemiQuadGait().
struct SemiQuadGaitCheck {
  /// Phases 1, 2, 3, 4 in this order.
  std::vector<SemiQuadGaitCheckPhase> phases;
  /// The readings used, as words ("proximal_end", "table_as_given", "from_rest", ...).
  std::string mass_centre_reading;
  std::string inertia_reading;
  std::string phase1_start;
  double friction_coefficient{};
  /// Sum of the phase durations [s] (single support only; the double-support
  /// reconfiguration has no duration in the reduced dynamics).
  double single_support_duration{};
  /// Every phase ended as designed (phases 1, 3 at rest; 2, 4 at the switching surface or
  /// theta_end) and is feasible.
  bool ok = false;
  /// One line: the phase boundaries and the verdict.
  std::string message = "CheckSemiQuadGait() was not called.";

  /// A fixed-width table, one row per phase, for the command-line tool.
  std::string FormatTable() const;
};

/// Runs the reduced dynamics of the Appendix B gait phase by phase (see the file comment).
/// Cost: four reduced simulations and, per sample, one ground reaction (M, C v, G and the
/// centre-of-mass acceleration of the 5-link model) and one step of the I quadrature.
/// Expected outcomes (a phase that does not end, a singular alpha) are reported in the
/// result, not thrown.
/// @throws std::exception if the options are invalid (mu < 0, a period or duration <= 0).
SemiQuadGaitCheck CheckSemiQuadGait(const SemiQuadGaitCheckOptions& options = {});

/// The constraint of one Appendix B phase as a VirtualConstraint on the SemiQuad's
/// coordinates: theta = q1, q2..q5 = ConstraintCurve::Linear() through the phase's two
/// columns (extended linearly beyond them, as models/semiquad_gait.h does).
VirtualConstraint MakeSemiQuadGaitConstraint(const models::SemiQuadGaitPhase& phase);

/// The reduced dynamics of `model` (a SemiQuad model, q1 unactuated, q2..q5 actuated) under
/// the constraint of `phase`, with the ground reaction on the stance foot.
ReducedDynamics MakeSemiQuadReducedDynamics(const MultibodyModel& model,
                                            const models::SemiQuadGaitPhase& phase);

/// theta'+ at the start of phase 1 from the phase-4 end (theta-, theta'-) under the
/// reading `start` (see SemiQuadPhase1Start); `model_options` gives the model.
double CalcSemiQuadPhase1StartVelocity(const models::SemiQuadOptions& model_options,
                                       SemiQuadPhase1Start start, double theta_minus,
                                       double theta_dot_minus);

/// "proximal_end", "distal_end", "foot_end", "body_end".
const char* to_string(models::SemiQuadMassCentreFrom from);

/// The inertia reading as a word: "table_as_given" (I_i include the rotors, lumped in the
/// links), "table_minus_rotor_plus_joint_rotor", "table_plus_rotor_lumped",
/// "table_plus_joint_rotor".
std::string DescribeSemiQuadInertiaReading(const models::SemiQuadOptions& options);

}  // namespace poincare
