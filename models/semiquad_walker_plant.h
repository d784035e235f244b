#pragma once
/// @file
/// SemiQuadWalkerPlant: the SemiQuad (models/semiquad_model.h) pinned at its stance foot,
/// walking the Appendix B gait of Breivik's thesis (section 3.6) as a hybrid system: the
/// four phases, their switching surfaces (3.4) and relabelling maps (3.5)-(3.7), and a
/// double support between phases 2 and 3 (prescribed, as dynamics, or a jump).
/// docs/semiquad_gait.md describes the gait and its readings.
///
/// Units: SI (rad, rad/s, s, N m, N).

#include <Eigen/Core>

#include "poincare/framework/leaf_system.h"
#include "poincare/models/semiquad_model.h"
#include "poincare/systems/context_workspace.h"
#include "poincare/systems/hybrid_system.h"
#include "poincare/systems/manipulator_dynamics.h"
#include "poincare/systems/manipulator_terms.h"
#include "poincare/systems/multibody/multibody_model.h"

namespace poincare::models {

/// The modes of SemiQuadWalkerPlant, the HybridSystem mode indices (mode k < 4 is gait
/// phase k + 1; the mode names are "phase1" .. "phase4" and "double_support").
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
  /// No time on two feet: the phase-2 landing jumps to the relabelled pose moved by the
  /// fixed displacement SemiQuadWalkerPlantOptions::double_support_displacement, at rest,
  /// and phase 3 starts at once, so a landing error reaches the next step (the orbit of
  /// studies/semiquad_transverse.h). The mode kDoubleSupport is never entered.
  kJump,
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
  /// kJump: Delta [rad], added to the relabelled phase-2 landing pose:
  /// q+ = F q- + pi e_1 + Delta, v+ = 0.
  SemiQuadVector double_support_displacement = SemiQuadVector::Zero();
};

/// Plant options for the double support as dynamics that the Appendix B gait can walk
/// with: kDynamic, the rear foot held (kBilateral: it pulls, about 12 N at the end of a 2 s
/// reconfiguration), `duration_sec` long (1.5 s or more; at 1 s the front foot's normal
/// force falls to zero). docs/semiquad_gait.md has the numbers.
SemiQuadWalkerPlantOptions MakeSemiQuadDynamicDoubleSupportOptions(double duration_sec = 2.0);

/// The theta at which the phase-3 constraint (B.9) puts the rear foot on the ground, next to
/// the printed phase-3 start 0.35 (where it is 2.8 mm up): 0.352748 [rad], by bisection on
/// the foot height. The rear foot is then 0.07 mm behind where the phase-2 landing put it.
double CalcSemiQuadPhase3GroundTheta();

/// The SemiQuad pinned at its stance foot, with the gait's modes.
///
/// @system
/// name: SemiQuadWalkerPlant
/// input_ports:
/// - torque
/// output_ports:
/// - mode
/// - state
/// - ground_reaction
/// - swing_foot_height
/// - mode_time
/// - rear_ground_reaction
/// - double_support_start
/// - manipulator_terms
/// @endsystem
///
/// Why not a SimbodyPlant: SimbodyPlant is a LeafSystem with one flow; this plant is a
/// HybridSystem (one flow per mode, transitions whose resets relabel the coordinates to the
/// other stance foot) and its double support is the constrained or prescribed motion of a
/// closed chain, which SimbodyPlant does not model. It is built from the same pieces
/// instead: the MultibodyModel, CalcManipulatorTerms() (M, C v, G and the LDLT of M, one
/// evaluation per state, the `manipulator_terms` output) in a per-context workspace, and
/// for functions without a context MakeSemiQuadDynamics() (MakeMultibodyManipulatorDynamics()).
/// This is the one forward-dynamics path of the SemiQuad: the walker diagram and the
/// transverse study's closed loops both simulate this plant.
///
/// - Ports: `torque` (4: tau2..tau5 on q2..q5 [N m]). `mode` (1, HybridSystem's: the
///   SemiQuadWalkerMode as a double), `state` = (q, v) (10) and `swing_foot_height` (1, the
///   function of (3.4) [m]) read only the state. `ground_reaction` = (f_x, f_z) [N] on the
///   stance foot from the forward dynamics (direct feedthrough from `torque`); in the dynamic
///   double support the stance foot's share, m (a_cm - g) - lambda; NaN in the kinematic
///   double support. `rear_ground_reaction` (2) [N]: lambda, the ground's force on the rear
///   foot in the dynamic double support; 0 in single support; NaN in the kinematic double
///   support. `mode_time` (1) [s]: the time since the current mode began (for references in
///   time). `double_support_start` (5): the pose at which the last double support began
///   [rad]. `manipulator_terms` (abstract, a ManipulatorTerms): M(q), C(q, v) v, G(q) of the
///   5-coordinate model at the state and the LDLT factorization of M, computed once per
///   state (it reads only the state: no feedthrough) and used by the plant's own forward
///   dynamics (single support: v' = LDLT(M).solve(B tau - C v - G); dynamic double support:
///   the constrained system of CalcSemiQuadDoubleSupportDynamics()), so a controller that
///   reads it (the walker's VirtualConstraintController and SemiQuadDoubleSupportController)
///   does not evaluate them again. In the kinematic double support the plant does not
///   evaluate it.
/// - State: continuous (q1..q5, v1..v5) in the coordinates of models/semiquad_model.h;
///   discrete group 0 = the mode (HybridSystem's; the default is phase 3); group 1 = the
///   double support's start time, start pose and rear-foot anchor p0 (8 numbers); group 2 =
///   the current mode's start time [s].
/// - Dynamics (the modes' flows): in the single-support modes M v' + C v + G = B tau. In the
///   dynamic double support the rear foot is held at the point where it landed
///   (CalcSemiQuadDoubleSupportDynamics()). In the kinematic double support (the default)
///   the motion is prescribed (the robot is a closed chain; its forces are not modelled):
///   q1..q3 move from the landing pose to the phase-3 start (0.35, 0.1, 2.4, from (B.7),
///   (B.9)) along s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, tau = time /
///   double_support_duration_sec, and q4, q5 follow by two-link inverse kinematics so that
///   the rear foot slides from where it is to where the phase-3 start puts it (2.8 mm up);
///   the state's derivative is the path's, the torque is ignored.
/// - Transitions (HybridSystem guards, each active only in its source mode):
///   - "phase1_to_phase2": theta' falls through 0 (Gamma^(1.2)); the state is kept.
///   - "phase2_to_double_support" (kDynamic, kKinematic): the swing-foot height falls
///     through 0 (Gamma^(2.3)); reset q+ = F q- + (pi, 0, 0, 0, 0) (3.5), v+ = 0 (a plastic
///     landing on both feet).
///   - "phase2_to_phase3" (kJump, instead): the same surface; q+ = F q- + pi e_1 + Delta,
///     v+ = 0.
///   - "double_support_to_phase3" (kDynamic, kKinematic): the reconfiguration time has
///     passed, or (dynamic, SemiQuadRearContact::kUnilateral) the rear normal force falls
///     through zero; the state is kept (dynamic) or reset to the phase-3 start at rest
///     (kinematic).
///   - "phase3_to_phase4": theta' rises through 0 (Gamma^(3.4)); the state is kept.
///   - "phase4_to_phase1": the swing-foot height falls through 0 (Gamma^(4.1)); reset
///     q+ = F q- + (-pi, 0, 0, 0, 0) (3.6), v+ = 0 or F v- (3.7) (SemiQuadLandingVelocity).
///   Every transition restarts `mode_time`.
class SemiQuadWalkerPlant final : public HybridSystem {
 public:
  /// @throws std::exception if double_support_duration_sec <= 0,
  ///         contact_stabilization_rate_per_sec < 0, the displacement is not finite or the
  ///         model options are invalid.
  explicit SemiQuadWalkerPlant(const SemiQuadOptions& model_options,
                               SemiQuadWalkerPlantOptions options = {});
  SemiQuadWalkerPlant(const SemiQuadWalkerPlant&) = delete;
  SemiQuadWalkerPlant& operator=(const SemiQuadWalkerPlant&) = delete;
  ~SemiQuadWalkerPlant() override;

  const MultibodyModel& model() const { return model_; }
  /// M, C v, G, B of the single-support model as functions of (q, v) without a context
  /// (MakeSemiQuadDynamics(): thread-safe, pooled workspaces), for analyses and standalone
  /// controllers. The plant itself uses a workspace per context (a scratch entry).
  const ManipulatorDynamics& manipulator_dynamics() const { return dynamics_; }
  const InputPort& torque_input_port() const { return get_input_port(0); }
  // mode_output_port() is HybridSystem's.
  const OutputPort& state_output_port() const { return get_output_port(state_port_); }
  const OutputPort& ground_reaction_output_port() const { return get_output_port(state_port_ + 1); }
  const OutputPort& swing_foot_height_output_port() const {
    return get_output_port(state_port_ + 2);
  }
  const OutputPort& mode_time_output_port() const { return get_output_port(state_port_ + 3); }
  const OutputPort& rear_ground_reaction_output_port() const {
    return get_output_port(state_port_ + 4);
  }
  const OutputPort& double_support_start_output_port() const {
    return get_output_port(state_port_ + 5);
  }
  const OutputPort& manipulator_terms_output_port() const {
    return get_output_port(state_port_ + 6);
  }
  const SemiQuadWalkerPlantOptions& options() const { return options_; }
  /// Where phase 3 starts from rest: theta = 0.35 of (B.7) with the kinematic double
  /// support (and the jump); with the dynamic one CalcSemiQuadPhase3GroundTheta()
  /// (0.352748), the nearest pose of the phase-3 constraint with the rear foot on the
  /// ground [rad].
  double phase3_start_theta() const { return phase3_start_theta_; }
  /// Phi_3(phase3_start_theta()): where the double support ends [rad].
  const Eigen::VectorXd& phase3_start() const { return phase3_start_; }

  /// The mode in `context` (the plant's, or a diagram's containing it) as a
  /// SemiQuadWalkerMode (HybridSystem::GetMode() gives its index).
  SemiQuadWalkerMode GetMode(const Context& context) const;
  /// Sets q, v and the mode in `context`, and starts the mode at the context's time (in
  /// the double support, from pose q).
  /// @throws std::exception if q or v is not of dim 5, or the mode is kDoubleSupport with
  ///         the double support as a jump (kJump has no such mode to be in).
  void SetState(Context* context, SemiQuadWalkerMode mode, const Eigen::VectorXd& q,
                const Eigen::VectorXd& v) const;
  /// q and q' = dq/dt of the kinematic double support's path at `time_sec` after its
  /// start, from the landing pose `q_start` (exposed for tests and the peer comparison).
  void CalcDoubleSupportPath(const Eigen::VectorXd& q_start, double time_sec,
                             Eigen::VectorXd* q, Eigen::VectorXd* qdot) const;

 private:
  // The flows, as plain functions (HybridSystem::ModeFlowFunction).
  static void CalcMechanicalFlow(const HybridSystem& system, const LeafContext& context,
                                 DerivativeOutput* xdot);
  static void CalcKinematicDoubleSupportFlow(const HybridSystem& system,
                                             const LeafContext& context, DerivativeOutput* xdot);
  void DeclareTransitions();
  bool InDynamicDoubleSupport(const LeafContext& context) const;
  MultibodyWorkspace& Workspace(const LeafContext& context) const;
  // (v', lambda) of the current mode (the cache entry's calculation).
  void CalcAcceleration(const LeafContext& context, Eigen::VectorXd* out) const;

  MultibodyModel model_;
  ManipulatorDynamics dynamics_;
  SemiQuadWalkerPlantOptions options_;
  double phase3_start_theta_;
  Eigen::VectorXd phase3_start_;  // Phi_3(phase3_start_theta_)
  ScratchIndex<ContextWorkspace<MultibodyWorkspace>> workspace_;
  CacheIndex<ManipulatorTerms> terms_cache_;  // the manipulator_terms output's entry
  CacheEntryIndex vdot_cache_;  // (v', lambda): 7 numbers
  OutputPortIndex state_port_;  // the outputs after HybridSystem's `mode`, in @system order
};

}  // namespace poincare::models
