#pragma once
/// @file
/// The SemiQuad walking the Appendix B gait of Breivik's thesis (section 3.6): a hybrid
/// single-support plant with the four phases, their switching surfaces (3.4) and relabelling
/// maps (3.5)-(3.7), a double-support reconfiguration between phases 2 and 3, and a
/// VirtualConstraintController (PID of Appendix A.3, or computed torque) that follows the
/// phase's constraints. docs/semiquad_gait.md describes the gait and its readings.
///
/// Units: SI (rad, rad/s, s, N m, N).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/framework/diagram.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/models/semiquad_gait.h"
#include "poincare/models/semiquad_model.h"
#include "poincare/systems/context_workspace.h"
#include "poincare/systems/manipulator_dynamics.h"
#include "poincare/systems/manipulator_terms.h"
#include "poincare/systems/multibody/multibody_model.h"
#include "poincare/systems/virtual_constraint.h"
#include "poincare/systems/virtual_constraint_controller.h"

namespace poincare::diagrams {

/// The modes of SemiQuadWalkerPlant, as the index held in its discrete state. Mode k < 4 is
/// gait phase k + 1.
enum class SemiQuadWalkerMode {
  kPhase1 = 0,         ///< Front leg lifts, the robot leans back; ends at theta' = 0.
  kPhase2 = 1,         ///< Falls forward until the front foot lands (3.4).
  kPhase3 = 2,         ///< Back leg lifts; ends at theta' = 0.
  kPhase4 = 3,         ///< Back leg swings to the ground (3.4).
  kDoubleSupport = 4,  ///< Both feet down; the reconfiguration from the phase-2 landing to the
                       ///< phase-3 start.
};

/// What happens to the velocity when the back foot lands at the end of phase 4.
enum class SemiQuadLandingVelocity {
  /// The robot comes to rest on both feet and phase 1 starts from rest: the reading that
  /// reproduces the thesis's 2.9369 (docs/semiquad_gait.md).
  kStop,
  /// The velocity is carried through (3.7), v+ = F v- (no impact law).
  kCarry,
};

/// How SemiQuadWalkerPlant models the double support between phases 2 and 3.
enum class SemiQuadDoubleSupport {
  /// Both feet on the ground as dynamics: the 5-coordinate robot with the rear foot held by
  /// a holonomic contact constraint (2 contact forces), so 3 degrees of freedom driven by the
  /// 4 joint torques (SemiQuadDoubleSupportController).
  kDynamic,
  /// A prescribed path that ignores the torques and the forces of the closed chain, ending
  /// exactly at the phase-3 start (the step-to-step map is then constant). The default.
  kKinematic,
};

/// What the ground does to the rear foot in the dynamic double support.
enum class SemiQuadRearContact {
  /// The ground can only push: the double support ends (the rear foot lifts off) when the
  /// rear normal force falls through zero.
  kUnilateral,
  /// The ground holds the foot (it may pull) until the reconfiguration's time has passed.
  /// The Appendix B gait needs this: its phase-3 start has the mass centre 7.2 mm ahead of
  /// the front foot, which no motion on two unilateral point contacts reaches at rest
  /// (docs/semiquad_gait.md, "Why the phase-3 start cannot be reached on two feet").
  kBilateral,
};

/// Options of SemiQuadWalkerPlant.
struct SemiQuadWalkerPlantOptions {
  /// Duration of the double-support reconfiguration [s] (the thesis does not give it).
  double double_support_duration_sec = 0.5;
  SemiQuadLandingVelocity landing = SemiQuadLandingVelocity::kStop;
  SemiQuadDoubleSupport double_support = SemiQuadDoubleSupport::kKinematic;
  /// kDynamic: the contact constraint's drift is held by Baumgarte stabilization,
  /// p'' = -2 a p' - a^2 (p - p0) for the rear foot p, with this a [1/s].
  double contact_stabilization_rate_per_sec = 20.0;
  /// kDynamic: whether the rear foot lifts off when its normal force reaches zero.
  SemiQuadRearContact rear_contact = SemiQuadRearContact::kUnilateral;
};

/// Plant options for the double support as dynamics that the Appendix B gait can walk
/// with: kDynamic, the rear foot held (kBilateral: it pulls, about 12 N at the end of a 2 s
/// reconfiguration), `duration_sec` long (1.5 s or more; at 1 s the front foot's normal
/// force falls to zero). docs/semiquad_gait.md has the numbers.
SemiQuadWalkerPlantOptions MakeSemiQuadDynamicDoubleSupportOptions(double duration_sec = 2.0);

/// The rear ("swing") foot of the SemiQuad model (links 1..5 from the stance foot) in closed
/// form: its position p(q) (x, z) [m], the Jacobian J = dp/dq (2 x 5) and J'(q, v) v (2)
/// [m/s^2]. Any output may be null.
void CalcSemiQuadSwingFootKinematics(const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& v,
                                     Eigen::Vector2d* p, Eigen::Matrix<double, 2, 5>* J,
                                     Eigen::Vector2d* Jdot_v);

/// The theta at which the phase-3 constraint (B.9) puts the rear foot on the ground, next to
/// the printed phase-3 start 0.35 (where it is 2.8 mm up): 0.352748 [rad], by bisection on
/// the foot height. The rear foot is then 0.07 mm behind where the phase-2 landing put it.
double CalcSemiQuadPhase3GroundTheta();

/// The double support's dynamics as the affine map of the torques u (4) that they are:
/// v' = vdot0 + vdot_per_u u, lambda = lambda0 + lambda_per_u u
/// (CalcSemiQuadDoubleSupportDynamics() for one u).
struct SemiQuadDoubleSupportAffineMap {
  Eigen::Matrix<double, 5, 1> vdot0;
  Eigen::Matrix<double, 5, 4> vdot_per_u;
  Eigen::Vector2d lambda0;
  Eigen::Matrix<double, 2, 4> lambda_per_u;
};

/// The forward dynamics of the SemiQuad in double support (rear foot held):
///     M v' + C v + G = B u + J^T lambda,   J v' = -J' v - 2 a J v - a^2 (p - p0),
/// solved as one linear system for v' (5) and lambda (2, the ground's force on the rear foot
/// in the x-z plane [N]). With u = 0 gives the drift terms; the map from u is linear.
void CalcSemiQuadDoubleSupportDynamics(const ManipulatorDynamics& dynamics,
                                       const Eigen::Ref<const Eigen::VectorXd>& q,
                                       const Eigen::Ref<const Eigen::VectorXd>& v,
                                       const Eigen::Ref<const Eigen::VectorXd>& u,
                                       const Eigen::Vector2d& anchor, double rate_per_sec,
                                       Eigen::VectorXd* vdot, Eigen::Vector2d* lambda);

/// The same dynamics at (q, v) for every u at once: one evaluation of M, C v, G and one
/// factorization (what a controller choosing u needs).
void CalcSemiQuadDoubleSupportAffineMap(const ManipulatorDynamics& dynamics,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& v,
                                        const Eigen::Vector2d& anchor, double rate_per_sec,
                                        SemiQuadDoubleSupportAffineMap* map);
/// The same from M, C v and G already evaluated at (q, v) (`terms`, e.g. the plant's
/// `manipulator_terms` output; its factorization is not used: the map solves the 7 x 7
/// system of M and the contact Jacobian), with B = `actuation_matrix` (5 x 4).
void CalcSemiQuadDoubleSupportAffineMap(const ManipulatorTerms& terms,
                                        const Eigen::MatrixXd& actuation_matrix,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& v,
                                        const Eigen::Vector2d& anchor, double rate_per_sec,
                                        SemiQuadDoubleSupportAffineMap* map);

/// The SemiQuad pinned at its stance foot, with the gait's modes.
///
/// @system
/// name: SemiQuadWalkerPlant
/// input_ports:
/// - torque
/// output_ports:
/// - state
/// - mode
/// - ground_reaction
/// - swing_foot_height
/// - mode_time
/// - rear_ground_reaction
/// - double_support_start
/// - manipulator_terms
/// @endsystem
///
/// - Ports: `torque` (4: tau2..tau5 on q2..q5 [N m]). `state` = (q, v) (10), `mode` (1, a
///   SemiQuadWalkerMode as a double) and `swing_foot_height` (1, the function of (3.4) [m])
///   read only the state. `ground_reaction` = (f_x, f_z) [N] on the stance foot from the
///   forward dynamics (direct feedthrough from `torque`); in the dynamic double support the
///   stance foot's share, m (a_cm - g) - lambda; NaN in the kinematic double support.
///   `rear_ground_reaction` (2) [N]: lambda, the ground's force on the rear foot in the
///   dynamic double support; 0 in single support; NaN in the kinematic double support.
///   `mode_time` (1) [s]: the time since the current mode began (for references in time).
///   `double_support_start` (5): the pose at which the last double support began [rad].
///   `manipulator_terms` (abstract, a ManipulatorTerms): M(q), C(q, v) v, G(q) of the
///   5-coordinate model at the state and the LDLT factorization of M, computed once per
///   state (it reads only the state: no feedthrough) and used by the plant's own forward
///   dynamics (single support: v' = LDLT(M).solve(B tau - C v - G); dynamic double support:
///   the constrained system of CalcSemiQuadDoubleSupportDynamics()), so a controller that
///   reads it (the walker's VirtualConstraintController and SemiQuadDoubleSupportController)
///   does not evaluate them again. In the kinematic double support the plant does not
///   evaluate it.
/// - State: continuous (q1..q5, v1..v5) in the coordinates of models/semiquad_model.h;
///   discrete group 0 = the mode; group 1 = the double support's start time, start pose
///   and rear-foot anchor p0 (8 numbers); group 2 = the current mode's start time [s].
/// - Dynamics: in the single-support modes M v' + C v + G = B tau (the model of
///   models/semiquad_model.h, through MultibodyModel). In the dynamic double support the
///   rear foot is held at the point where it landed (CalcSemiQuadDoubleSupportDynamics()).
///   In the kinematic double support (the default) the motion is
///   prescribed (the robot is a closed chain; its forces are not modelled): q1..q3 move from
///   the landing pose to the phase-3 start (0.35, 0.1, 2.4, from (B.7), (B.9)) along
///   s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, tau = time / double_support_duration_sec, and
///   q4, q5 follow by two-link inverse kinematics so that the rear foot slides from where it
///   is to where the phase-3 start puts it (2.8 mm up); the state's derivative is the
///   path's, the torque is ignored.
/// - Guards (each active only in its mode; in other modes a constant on its pre-crossing
///   side):
///   - "phase1_to_phase2": theta' falls through 0 (Gamma^(1.2)); identity reset.
///   - "phase2_to_double_support": the swing-foot height falls through 0 (Gamma^(2.3));
///     reset q+ = F q- + (pi, 0, 0, 0, 0) (3.5), v+ = 0 (a plastic landing on both feet).
///   - "double_support_to_phase3": the reconfiguration time has passed, or (dynamic,
///     SemiQuadRearContact::kUnilateral) the rear normal force falls through zero; the state
///     is kept (dynamic) or reset to the phase-3 start at rest (kinematic).
///   - "phase3_to_phase4": theta' rises through 0 (Gamma^(3.4)); identity reset.
///   - "phase4_to_phase1": the swing-foot height falls through 0 (Gamma^(4.1)); reset
///     q+ = F q- + (-pi, 0, 0, 0, 0) (3.6), v+ = 0 or F v- (3.7) (SemiQuadLandingVelocity).
class SemiQuadWalkerPlant final : public LeafSystem {
 public:
  /// @throws std::exception if double_support_duration_sec <= 0 or the model options are
  ///         invalid.
  explicit SemiQuadWalkerPlant(const models::SemiQuadOptions& model_options,
                               SemiQuadWalkerPlantOptions options = {});
  SemiQuadWalkerPlant(const SemiQuadWalkerPlant&) = delete;
  SemiQuadWalkerPlant& operator=(const SemiQuadWalkerPlant&) = delete;
  ~SemiQuadWalkerPlant() override;

  const MultibodyModel& model() const { return model_; }
  /// M, C v, G, B of the single-support model as functions of (q, v) without a context
  /// (thread-safe: they draw workspaces from a pool), for analyses and standalone
  /// controllers. The plant itself uses a workspace per context (a scratch entry).
  const ManipulatorDynamics& manipulator_dynamics() const { return dynamics_; }
  const InputPort& torque_input_port() const { return get_input_port(0); }
  const OutputPort& state_output_port() const { return get_output_port(0); }
  const OutputPort& mode_output_port() const { return get_output_port(1); }
  const OutputPort& ground_reaction_output_port() const { return get_output_port(2); }
  const OutputPort& swing_foot_height_output_port() const { return get_output_port(3); }
  const OutputPort& mode_time_output_port() const { return get_output_port(4); }
  const OutputPort& rear_ground_reaction_output_port() const { return get_output_port(5); }
  const OutputPort& double_support_start_output_port() const { return get_output_port(6); }
  const OutputPort& manipulator_terms_output_port() const { return get_output_port(7); }
  const SemiQuadWalkerPlantOptions& options() const { return options_; }
  /// Where phase 3 starts from rest: theta = 0.35 of (B.7) with the kinematic double
  /// support; with the dynamic one CalcSemiQuadPhase3GroundTheta() (0.352748), the nearest
  /// pose of the phase-3 constraint with the rear foot on the ground [rad].
  double phase3_start_theta() const { return phase3_start_theta_; }
  /// Phi_3(phase3_start_theta()): where the double support ends [rad].
  const Eigen::VectorXd& phase3_start() const { return phase3_start_; }

  /// The mode in `context` (the plant's, or a diagram's containing it).
  SemiQuadWalkerMode GetMode(const Context& context) const;
  /// Sets q, v and the mode in `context`.
  void SetState(Context* context, SemiQuadWalkerMode mode, const Eigen::VectorXd& q,
                const Eigen::VectorXd& v) const;
  /// q and q' = dq/dt of the double-support path at `time_sec` after its start, from the
  /// landing pose `q_start` (exposed for tests).
  void CalcDoubleSupportPath(const Eigen::VectorXd& q_start, double time_sec,
                             Eigen::VectorXd* q, Eigen::VectorXd* qdot) const;

 private:
  void DoCalcTimeDerivatives(const LeafContext& context, DerivativeOutput* derivatives) const final;
  int ReadMode(const LeafContext& context) const;
  bool InDynamicDoubleSupport(const LeafContext& context) const;

  MultibodyWorkspace& Workspace(const LeafContext& context) const;

  MultibodyModel model_;
  ManipulatorDynamics dynamics_;
  SemiQuadWalkerPlantOptions options_;
  double phase3_start_theta_;
  Eigen::VectorXd phase3_start_;  // Phi_3(phase3_start_theta_)
  ScratchIndex<ContextWorkspace<MultibodyWorkspace>> workspace_;
  CacheIndex<ManipulatorTerms> terms_cache_;  // the manipulator_terms output's entry
  int vdot_cache_ = -1;  // (v', lambda): 7 numbers
};

/// A nominal solution theta*(t) of one phase's reduced dynamics (2.5), sampled, for
/// references in time. Between samples it is the cubic Hermite interpolant of (theta,
/// theta'), with theta'' from (2.5) for the slopes of theta' (error ~ h^4 for samples h
/// apart); before the start it is the start, after the end it holds the end at rest (a
/// swing phase whose foot has not landed yet keeps the landing pose until it does).
class SemiQuadNominalPhase {
 public:
  SemiQuadNominalPhase() = default;
  /// @throws std::exception unless the four vectors have the same size >= 2 and the times
  ///         increase.
  SemiQuadNominalPhase(int phase, std::vector<double> time_sec, std::vector<double> theta,
                       std::vector<double> theta_dot, std::vector<double> theta_ddot,
                       std::vector<Eigen::VectorXd> torque = {});
  int phase() const { return phase_; }
  double duration_sec() const { return time_.empty() ? 0.0 : time_.back(); }
  double theta_start() const { return theta_.front(); }
  double theta_end() const { return theta_.back(); }
  double theta_dot_end() const { return theta_dot_.back(); }
  const std::vector<double>& time_sec() const { return time_; }
  const std::vector<double>& theta() const { return theta_; }
  const std::vector<double>& theta_dot() const { return theta_dot_; }
  /// theta*(t), theta*'(t) at t [s] after the phase began.
  void Evaluate(double t_sec, double* theta, double* theta_dot) const;
  /// The joint torques u*(t) (4) [N m] the nominal motion takes, interpolated linearly
  /// (held beyond the ends); zero if none were given.
  void EvaluateTorque(double t_sec, Eigen::VectorXd* u) const;

 private:
  int phase_ = 0;
  std::vector<double> time_, theta_, theta_dot_, theta_ddot_;
  std::vector<Eigen::VectorXd> torque_;
};

/// The controller of the double support (SemiQuadDoubleSupport::kDynamic): computed torque
/// on the constrained dynamics with PD, designed in docs/semiquad_gait.md. In the other
/// modes it passes the single-support controller's torque through.
///
/// @system
/// name: SemiQuadDoubleSupportController
/// input_ports:
/// - state
/// - mode
/// - mode_time
/// - double_support_start
/// - single_support_torque
/// - manipulator_terms
/// output_ports:
/// - torque
/// - reference
/// @endsystem
///
/// - The path of the independent coordinates (q1, q2, q3): the straight line from the
///   landing pose to the plant's phase3_start() (Phi_3 at 0.352748, the rear foot on the
///   ground), rest to rest along
///   s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, tau = time / double_support_duration_sec; held
///   after the end. q4, q5 follow from the closed chain (the rear foot stays where it
///   landed). With a unilateral rear contact the rear foot lifts off before the end (83 % of
///   the way for 2 s), near where the mass centre passes over the front foot: the phase-3
///   start itself cannot be reached on two feet (docs/semiquad_gait.md).
/// - The law: the constrained dynamics give v' = a0 + A u and lambda = l0 + L u
///   (CalcSemiQuadDoubleSupportAffineMap()). Three equations
///   (A u)_{1..3} = w - a0_{1..3}, w = q_ref'' + Kd (q_ref' - q') + Kp (q_ref - q) on
///   q1..q3, fix the motion; the fourth sets the squeeze between the feet, the one direction
///   of the torques that does not move the robot: the rear foot's friction ratio
///   lambda_x / lambda_z is made the total force's, so both feet need the same friction and
///   the rear foot's tangential force vanishes with its normal force.
/// - Ports: `state` (10), `mode` (1), `mode_time` (1) [s], `double_support_start` (5) from
///   SemiQuadWalkerPlant; `single_support_torque` (4) [N m]; `manipulator_terms` (a
///   ManipulatorTerms, the plant's output of that name: M, C v, G at the state, read only
///   in the dynamic double support); `torque` (4) [N m];
///   `reference` (6): q_ref, q_ref' of q1..q3 in double support (NaN otherwise).
class SemiQuadDoubleSupportController final : public LeafSystem {
 public:
  /// @param kp, kd the PD gains on q1..q3 [1/s^2], [1/s].
  SemiQuadDoubleSupportController(const SemiQuadWalkerPlant& plant, double kp, double kd);
  SemiQuadDoubleSupportController(const SemiQuadDoubleSupportController&) = delete;
  SemiQuadDoubleSupportController& operator=(const SemiQuadDoubleSupportController&) = delete;

  const InputPort& state_input_port() const { return get_input_port(0); }
  const InputPort& mode_input_port() const { return get_input_port(1); }
  const InputPort& mode_time_input_port() const { return get_input_port(2); }
  const InputPort& double_support_start_input_port() const { return get_input_port(3); }
  const InputPort& single_support_torque_input_port() const { return get_input_port(4); }
  const InputPort& manipulator_terms_input_port() const { return get_input_port(5); }
  const OutputPort& torque_output_port() const { return get_output_port(0); }
  const OutputPort& reference_output_port() const { return get_output_port(1); }

  /// q_ref, q_ref', q_ref'' of q1..q3 at `time_sec` after a landing in pose `q_start`.
  void CalcPath(const Eigen::Ref<const Eigen::VectorXd>& q_start, double time_sec,
                Eigen::Vector3d* q, Eigen::Vector3d* qdot, Eigen::Vector3d* qddot) const;


 private:
  MultibodyModel model_;  // for the ground reaction
  Eigen::MatrixXd actuation_matrix_;
  ScratchIndex<ContextWorkspace<MultibodyWorkspace>> workspace_;
  double duration_sec_;
  double rate_per_sec_;
  Eigen::Vector3d target_;
  double kp_, kd_;
};

/// Where the joint-torque limits of the DC motors come from (SemiQuadWalkerOptions::motors).
enum class SemiQuadMotorTorqueLimit {
  /// No limit: Table 3.4's "Torque" read as a rated torque, not a bound (the gait needs
  /// 20 N m at the stance knee and 36 N m at the stance hip; docs/semiquad_gait.md).
  kNone,
  /// n T_max of Table 3.4 (4.3 N m knee, 5.7 N m haunch): the robot cannot hold the gait.
  kTable34,
};

/// Options of SemiQuadWalker.
struct SemiQuadWalkerOptions {
  /// The reading of Table 3.1 that reproduces the thesis (docs/semiquad_gait.md).
  models::SemiQuadOptions model{.mass_centre_from = models::SemiQuadMassCentreFrom::kBodyEnd};
  SemiQuadWalkerPlantOptions plant{};
  /// The single-support control law and its gains; MakeSemiQuadWalkerOptions() sets the
  /// gains that go with each law. The default is computed torque with y'' + 40 y' +
  /// 400 y = 0 (a double pole at -20 1/s) [1/s^2, 1/s^3, 1/s].
  /// - kPidOnTimeReference: the thesis's PID (Appendix A.3: kp = 800, ki = 0.1, kd = 10
  ///   [N m/rad, N m/(rad s), N m s/rad]) on each joint's error against phi(theta*(t)),
  ///   theta*(t) the phase's nominal solution (nominal_phases), restarted at each mode
  ///   switch: it walks (docs/semiquad_gait.md).
  /// - kPid: the same PID on y = q_a - phi(theta) at the measured theta. Unstable on this
  ///   model: with u = -(Kp y + Kd y'), y'' = -N (Kp y + Kd y') + ..., and N = J M^-1 B has
  ///   eigenvalues -17.9 and -0.27 at the phase-3 start (a complex pair with real part
  ///   -1.75 in phase 1), so y grows at about sqrt(17.9 x 800) = 120 1/s.
  VirtualConstraintControlLaw law = VirtualConstraintControlLaw::kComputedTorque;
  double kp = 400.0;
  double ki = 0.0;
  double kd = 40.0;
  /// kPidOnTimeReference: add the nominal motion's joint torques u*(t) to the PID. Without
  /// them P = 800 must build a 0.045 rad error to hold the stance hip's 36 N m, and the
  /// robot falls in the first step (docs/semiquad_gait.md).
  bool feedforward = true;
  /// kPidOnTimeReference: the nominal solutions of phases 1..4 (index k - 1), required with
  /// that law; the analysis layer computes them from the reduced dynamics
  /// (MakeSemiQuadNominalPhases() in semiquad_walk.h). Unused by the other laws.
  std::vector<SemiQuadNominalPhase> nominal_phases;
  /// The double-support controller's PD on q1..q3 (kDynamic): a double pole at -20 1/s.
  double double_support_kp = 400.0;  ///< [1/s^2]
  double double_support_kd = 40.0;   ///< [1/s]
  /// Four DcMotor blocks (torque command, Table 3.4 via models/semiquad_motors.h) between
  /// the controllers and the plant. Their rotor inertia n^2 J_m is already in Table 3.1's
  /// link inertias (the reading that reproduces the gait), so they add none.
  bool motors = false;
  SemiQuadMotorTorqueLimit motor_torque_limit = SemiQuadMotorTorqueLimit::kNone;
};

/// SemiQuadWalkerOptions with the gains that go with `law`: computed torque 400, 0, 40
/// (a double pole at -20 1/s); kPid and kPidOnTimeReference 800, 0.1, 10 (Appendix A.3).
SemiQuadWalkerOptions MakeSemiQuadWalkerOptions(VirtualConstraintControlLaw law,
                                                bool motors = false);

/// The walker diagram: plant -> controller (state and mode) -> double-support controller
/// -> (DC motors) -> plant (torque). With computed torque both controllers read the plant's
/// `manipulator_terms` output, so M, C v and G are evaluated once per derivative.
class SemiQuadWalker {
 public:
  /// @throws std::exception if options.law is kPidOnTimeReference and
  ///         options.nominal_phases is not phases 1..4 in this order.
  explicit SemiQuadWalker(const SemiQuadWalkerOptions& options = {});
  SemiQuadWalker(const SemiQuadWalker&) = delete;
  SemiQuadWalker& operator=(const SemiQuadWalker&) = delete;
  ~SemiQuadWalker();

  const Diagram& get_diagram() const { return *diagram_; }
  const SemiQuadWalkerPlant& get_plant() const { return *plant_; }
  const VirtualConstraintController& get_controller() const { return *controller_; }
  const SemiQuadDoubleSupportController& get_double_support_controller() const {
    return *double_support_;
  }
  const SemiQuadWalkerOptions& options() const { return options_; }
  /// The nominal phases 1..4 (index k - 1) of the options (empty if none were given).
  const std::vector<SemiQuadNominalPhase>& nominal_phases() const {
    return options_.nominal_phases;
  }

  /// Puts the robot at the start of gait phase `phase` (1..4) on that phase's constraint at
  /// (theta, theta'), in `root` (a context of get_diagram()).
  /// @throws std::exception if phase is not 1..4.
  void SetStateOnConstraint(Context* root, int phase, double theta, double theta_dot) const;

 private:
  SemiQuadWalkerOptions options_;
  std::unique_ptr<Diagram> diagram_;
  SemiQuadWalkerPlant* plant_ = nullptr;
  VirtualConstraintController* controller_ = nullptr;
  SemiQuadDoubleSupportController* double_support_ = nullptr;
};

/// The constraint of an Appendix B phase (theta = q1; q2..q5 on the phase's lines, extended
/// linearly).
VirtualConstraint MakeSemiQuadPhaseConstraint(const models::SemiQuadGaitPhase& phase);

}  // namespace poincare::diagrams
