#pragma once
/// @file
/// The SemiQuad's Appendix B gait as a hybrid periodic orbit for transverse linearization and
/// periodic LQR (docs/transverse_linearization.md, section 5), and its closed loops.
///
/// Why not the walker's orbit as it is. The walker's kinematic double support
/// (models/semiquad_walker_plant.h) ends the phase-2 landing in a motion that puts the state
/// exactly at the phase-3 start at rest, whatever the landing was. Its step-to-step map is
/// then constant: every multiplier is zero for any controller that keeps the robot on its
/// feet, so orbital stabilization has nothing to act on. The orbit used here keeps
/// everything else of the gait and makes the double support a jump that moves the joints by
/// the nominal reconfiguration (a fixed displacement) instead of to a fixed pose, so landing
/// errors propagate to the next step:
///
///  - phase 3 starts from rest at theta = 0.35 under the Appendix B line (B.7)-(B.9) and
///    ends at rest, theta' = 0 (Gamma^(3.4));
///  - phase 4 starts from rest there under the Appendix B slope (B.12) through the phase-3
///    rest pose (the printed lines meet to 1e-4 only, the data's rounding; the transverse
///    linearization needs the resets to land on the next constraint exactly) and ends when
///    the swing foot reaches the ground (3.4);
///  - the landing relabels, q+ = F q- - pi e_1 (3.6), and the robot stops, v+ = 0 (the
///    reading that reproduces the thesis's 2.9369, docs/semiquad_gait.md);
///  - phase 1 starts from rest there under the Appendix B slope through that pose, ends at
///    rest (Gamma^(1.2)); phase 2 likewise through the phase-1 rest pose, ends at the
///    front-foot landing;
///  - the landing relabels (3.5), stops the robot, and the double support moves q by the
///    constant Delta that takes the nominal landing pose to the phase-3 start: q+ = F q- +
///    pi e_1 + Delta, v+ = 0.
/// Each half step starts from rest, as in the thesis; a perturbed landing pose gives a
/// perturbed next half step.
///
/// The closed loops simulate the walker's plant, models::SemiQuadWalkerPlant, with this double
/// support (SemiQuadDoubleSupport::kJump, the displacement Delta, SemiQuadLandingVelocity::kStop):
/// the same modes, switching surfaces and forward dynamics as the walker. Its mode k is gait
/// phase k + 1 (SemiQuadWalkerMode); the linearization's phase k is the same phase, and
/// CalcSemiQuadTransverseSwitch() and CalcSemiQuadTransverseReset() are the plant's guards
/// and resets as functions of (q, v), the form TransverseLinearization takes.
///
/// Units: SI (rad, rad/s, s, N m).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/analysis/periodic_riccati.h"
#include "poincare/analysis/transverse_linearization.h"
#include "poincare/framework/diagram.h"
#include "poincare/models/semiquad_model.h"
#include "poincare/models/semiquad_walker_plant.h"
#include "poincare/systems/manipulator_dynamics.h"
#include "poincare/systems/transverse_feedback_controller.h"
#include "poincare/systems/virtual_constraint.h"

namespace poincare {

/// The orbit's constraints and switching points (file comment).
struct SemiQuadTransverseGait {
  /// Gait phases 1..4 (index 0..3): theta = q1, q2..q5 on lines with Appendix B's slopes.
  std::vector<VirtualConstraint> constraints;
  /// theta where each phase starts and ends [rad] (every phase starts from rest).
  std::vector<double> theta_start;
  std::vector<double> theta_end;
  /// theta' at the end of each phase [rad/s] (0 for phases 1 and 3).
  std::vector<double> theta_dot_end;
  /// Delta of the double-support jump [rad] (dim 5).
  Eigen::VectorXd double_support_displacement;
};

/// Builds the orbit by running the reduced dynamics phase after phase from rest at the
/// phase-3 start (file comment). Cost: four reduced-dynamics simulations.
/// @throws std::exception if a phase does not reach its switching surface.
SemiQuadTransverseGait MakeSemiQuadTransverseGait(const ManipulatorDynamics& dynamics);

/// The guard of gait phase `phase` (0..3) as a function of (q, v): theta' for phases 1 and 3
/// (falling and rising), the swing-foot height (3.4) for phases 2 and 4 (falling).
double CalcSemiQuadTransverseSwitch(int phase, const Eigen::VectorXd& q, const Eigen::VectorXd& v);
/// The reset at the end of gait phase `phase` (0..3) into the next (file comment).
void CalcSemiQuadTransverseReset(const SemiQuadTransverseGait& gait, int phase,
                                 const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                 Eigen::VectorXd* q_plus, Eigen::VectorXd* v_plus);

/// The four phases for TransverseLinearization (phase 0 = gait phase 1 from rest).
std::vector<TransversePhase> MakeSemiQuadTransversePhases(const ManipulatorDynamics& dynamics,
                                                          const SemiQuadTransverseGait& gait);

/// Which feedback closes the loop (both through u = N^-1 (v - R)).
enum class SemiQuadTransverseControl {
  kTransverseLqr,  ///< v = K(tau) x_perp with K of the periodic Riccati solution.
  kPdOnY,          ///< v = -Kp y - Kd y' (computed torque on the constraint; I free).
};

/// What MakeSemiQuadTransverseStudy() builds.
struct SemiQuadTransverseStudyOptions {
  models::SemiQuadOptions model{};
  /// Samples per arc of the linearization (and of the controller's schedule).
  int samples_per_phase = 401;
  /// Riccati weights on (I, y, y') and v: Q = diag(q_integral, q_y 1_4, q_ydot 1_4), R =
  /// r 1_4.
  double q_integral = 10.0;
  double q_y = 100.0;
  double q_ydot = 1.0;
  double r = 0.01;
  /// PD gains for kPdOnY [1/s^2, 1/s]: a double pole at -20 1/s, the walker's default.
  double kp = 400.0;
  double kd = 40.0;
};

/// The orbit, its linearization and the periodic Riccati solution.
struct SemiQuadTransverseStudy {
  /// models::MakeSemiQuadDynamics(options.model).
  ManipulatorDynamics dynamics;
  SemiQuadTransverseGait gait;
  std::unique_ptr<TransverseLinearization> linearization;
  std::unique_ptr<PeriodicRiccati> riccati;
  SemiQuadTransverseStudyOptions options;

  /// The gain function of `control` (LQR: the Riccati K(t); PD: [0, -Kp I, -Kd I]).
  TransverseGainFunction MakeGain(SemiQuadTransverseControl control) const;
};

/// Builds the study. Cost: the linearization (four arcs, under a second) and the Riccati
/// solve (two backward sweeps of 164 equations over the 2.59 s period, each right-hand side
/// 40 evaluations of M, C v, G by central differences): 10-20 s in Release.
/// @throws std::exception if the orbit or the linearization cannot be built.
std::unique_ptr<SemiQuadTransverseStudy> MakeSemiQuadTransverseStudy(
    const SemiQuadTransverseStudyOptions& options = {});

/// The closed loop: plant -> controller (state, mode) -> plant, with a context at the start of
/// the orbit (phase 1 from rest) and the limit-cycle finder's options (section: after the
/// landing that ends phase 4, coordinates q1..q5; the velocities are zero there). The plant
/// is the walker's with the orbit's double support as a jump (file comment).
struct SemiQuadTransverseLoop {
  std::unique_ptr<Diagram> diagram;
  models::SemiQuadWalkerPlant* plant = nullptr;
  TransverseFeedbackController* controller = nullptr;
  std::unique_ptr<Context> context;
  LimitCycleFinderOptions finder;
};

/// The entry point for `poincare limit-cycle semiquad-walker --set controller=transverse`
/// (kTransverseLqr) or the PD comparison (kPdOnY): FindLimitCycle(*loop.diagram,
/// *loop.context, loop.finder).
SemiQuadTransverseLoop MakeSemiQuadTransverseLoop(const SemiQuadTransverseStudy& study,
                                                  SemiQuadTransverseControl control);

/// The check of the linearization against the nonlinear closed loop (both with the same
/// feedback): from x_perp(0) = eps d lifted by (2.43) at the start of phase 1, the linear
/// prediction against x_perp of the simulated diagram, sampled 400 times a period.
struct TransversePredictionCheck {
  /// max over the samples of |x_perp nonlinear - x_perp linear|_inf / eps.
  double error_over_amplitude = -1.0;
  /// Samples compared, and skipped because they fell within half a sample period of a jump
  /// or the nonlinear run was in another phase (its jump came earlier or later).
  int compared = 0;
  int skipped = 0;
  bool simulation_succeeded = false;
};
TransversePredictionCheck CheckSemiQuadLinearPrediction(const SemiQuadTransverseStudy& study,
                                                        SemiQuadTransverseControl control,
                                                        const Eigen::VectorXd& direction,
                                                        double eps, double duration_sec);

/// A push in the middle of phase 4 (the back leg's swing): the nominal state there with every
/// velocity scaled by `velocity_scale`, then `steps` full steps of the closed loop.
struct SemiQuadPushResponse {
  /// The run made `steps` landings at the end of phase 4 within 2 steps' time each.
  bool completed = false;
  /// |q - q*|_inf [rad] after each phase-4 landing (q* the orbit's phase-1 start).
  std::vector<double> landing_errors;
  /// completed and the last landing error below 1e-3 rad.
  bool recovered = false;
  /// How the run ended (the simulator's status).
  std::string message;
};
SemiQuadPushResponse SimulateSemiQuadPush(const SemiQuadTransverseStudy& study,
                                          SemiQuadTransverseControl control,
                                          double velocity_scale, int steps);

}  // namespace poincare
