#pragma once
/// @file
/// VirtualConstraintController: makes a mechanical plant follow virtual holonomic
/// constraints q_S = phi(theta) (systems/virtual_constraint.h), one constraint family per
/// phase of a gait, by computed torque (partial feedback linearization, the second seed's
/// eqs. (2.17)-(2.23)) with PD (and optional I) action on the output y = q_S - phi(theta),
/// or by PID on y alone (the seed's Appendix A.3: P = 800, I = 0.1, D = 10).
///
/// Computed torque, derived here in the seed's notation. With theta = c^T q,
/// y = S q - phi(theta) and y' = J v, J = S - phi'(theta) c^T, so
///     y'' = J v' - phi''(theta) theta'^2,   v' = M^-1 (B u - C v - G),
///     y'' = N u + R,   N = J M^-1 B,   R = -J M^-1 (C v + G) - phi'' theta'^2,
/// which are (2.21)-(2.22) written without the change of coordinates (2.19)-(2.20) (the
/// seed's L(theta, y) with the last coordinate eliminated; here theta is kept and q is
/// used directly). u = N^-1 (w - R) (2.23) gives y'' = w exactly, and with
/// w = -Kp y - Kd y' - Ki int y the output obeys y'' + Kd y' + Kp y (+ Ki int y) = 0,
/// channel by channel. N is (n-1) x m; for m > n - 1 the minimum-norm u is used.
///
/// PID: u = -(S B)^-1 (Kp y + Ki int y + Kd y') (channel k acts on the actuator of the k-th
/// constrained coordinate; S B must be invertible).
///
/// PID on a reference in time (kPidOnTimeReference): each phase has a nominal solution
/// theta*(t) of its reduced dynamics, t the time since the phase began (the `phase_time`
/// input); the constrained coordinates track q_ref(t) = phi(theta*(t)) joint by joint:
///     e = S q - phi(theta*),  e' = S v - phi'(theta*) theta*',
///     u = u*(t) - (S B)^-1 (Kp e + Ki int e + Kd e'),
/// with an optional feedforward u*(t) per phase (the nominal motion's torques).
/// The measured theta does not enter the reference, so near the constraint
/// e'' = S M^-1 B u + ..., and decentralised high-gain PD is stable when S M^-1 B has
/// eigenvalues with positive real parts (the joint-space inverse inertia seen by the
/// actuators; for a plant with B = [0; I] it is a principal block of M^-1, positive
/// definite). The PID on y above sees J M^-1 B instead, J = S - phi' c^T, which need not be.
///
/// Units: SI (rad, rad/s, N m); gains Kp [1/s^2], Kd [1/s], Ki [1/s^3] for computed torque
/// (they shape y''), Kp [N m/rad], Kd [N m s/rad], Ki [N m/(rad s)] for PID.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/framework/guard.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/systems/manipulator_dynamics.h"
#include "poincare/systems/manipulator_terms.h"
#include "poincare/systems/virtual_constraint.h"

namespace poincare {

/// How VirtualConstraintController computes the torques.
enum class VirtualConstraintControlLaw {
  /// Partial feedback linearization (2.17)-(2.23) plus PD/PID on y; needs M, C v, G.
  kComputedTorque,
  /// PID on y alone (Appendix A.3); needs only B.
  kPid,
  /// PID on the error against phi(theta*(t)), a nominal theta*(t) per phase in time (see
  /// the file comment); needs only B, the references and the `phase_time` input.
  kPidOnTimeReference,
};

/// theta*(t) and theta*'(t) of one phase at time t [s] since the phase began [rad, rad/s].
using ThetaReference = std::function<void(double phase_time_sec, double* theta,
                                          double* theta_dot)>;

/// Where the controller's current phase comes from.
enum class VirtualConstraintPhaseSource {
  /// The `phase` input port (size 1: the phase index as a double, rounded to the nearest
  /// integer), e.g. from the plant's own mode.
  kInputPort,
  /// The controller's own state, switched by its transitions (guards on the plant state).
  kOwnLogic,
};

/// A switch of the controller's own phase (kOwnLogic).
struct VirtualConstraintTransition {
  /// Also the name of its guard ("phase1_to_phase2"); unique in the controller.
  std::string name;
  int from_phase = -1;
  int to_phase = -1;
  /// The switching function g(q, v) of the plant state; the transition fires when g crosses
  /// zero in `direction` while the phase is from_phase (guard.h semantics).
  std::function<double(const Eigen::VectorXd& q, const Eigen::VectorXd& v)> switching_function;
  CrossingDirection direction = CrossingDirection::kFalling;
  /// Zero the integral of y when the transition fires.
  bool reset_integral = true;
};

/// The settings of a VirtualConstraintController.
struct VirtualConstraintControllerOptions {
  VirtualConstraintControlLaw law = VirtualConstraintControlLaw::kComputedTorque;
  /// Gains on y (one per constrained coordinate, dim n - 1), or empty for the scalar
  /// default below on every channel. Units in the file comment.
  Eigen::VectorXd kp;
  Eigen::VectorXd kd;
  Eigen::VectorXd ki;
  /// Scalar defaults used when the vectors above are empty.
  double kp_default = 100.0;
  double kd_default = 20.0;
  double ki_default = 0.0;
  VirtualConstraintPhaseSource phase_source = VirtualConstraintPhaseSource::kOwnLogic;
  /// The phase of a new context (kOwnLogic).
  int initial_phase = 0;
  /// kInputPort: restart the Ki terms' integral whenever the `phase` input changes (checked
  /// after every step and event; the integral state keeps running and its value at the
  /// change is recorded in a discrete group, so the law sees int over the current phase).
  bool restart_integral_on_input_phase_change = true;
  /// The switches of the own phase (kOwnLogic); none for a single-phase controller.
  std::vector<VirtualConstraintTransition> transitions;
  /// kPidOnTimeReference: theta*(t) of each phase (one per phase, all set).
  std::vector<ThetaReference> theta_references;
  /// kPidOnTimeReference: optional feedforward torques u*(t) of each phase, added to the PID
  /// (one per phase, or empty for none) [N m]; e.g. the inputs that the nominal motion
  /// takes (ReducedDynamics::CalcConstrainedMotion()).
  std::vector<std::function<void(double phase_time_sec, Eigen::VectorXd* u)>> feedforward;
  /// kComputedTorque: read M, C v, G and the factorization of M from the abstract input
  /// `manipulator_terms` (a ManipulatorTerms, e.g. SemiQuadWalkerPlant's or SimbodyPlant's
  /// output of that name, evaluated at the same state) instead of calling the plant's
  /// functions, so that plant and controller evaluate them once per derivative. The torque
  /// is then the same to the bit as with the functions (the same M, C v, G and the same
  /// LDLT of M). CalcTorque() without a context still calls the functions; the functions
  /// are optional then (only num_positions and actuation_matrix are required).
  bool manipulator_terms_input = false;
};

/// A virtual-constraint controller for a plant with n coordinates and m actuators (see the
/// file comment for the laws).
///
/// @system
/// name: VirtualConstraintController
/// input_ports:
/// - state
/// - phase (only with VirtualConstraintPhaseSource::kInputPort)
/// - phase_time (only with kPidOnTimeReference)
/// - manipulator_terms (only with manipulator_terms_input)
/// output_ports:
/// - torque
/// - output
/// - phase
/// - reference
/// @endsystem
///
/// - Ports: `state` (2n: q then v) from the plant. `phase` (1) with kInputPort. `torque` (m,
///   the actuator inputs u) depends directly on `state` and `phase`. `output` (2(n-1): y then
///   y') depends directly on them too. `phase` (1) is the current phase index.
///   `phase_time` (1) [s]: the time since the current phase began (kPidOnTimeReference).
///   `manipulator_terms` (abstract, a ManipulatorTerms: M (n x n), C v, G (n) at the
///   `state` input's (q, v), with the LDLT of M; manipulator_terms_input): where computed
///   torque takes them from; `torque` depends directly on it. Without it the `torque`
///   port calls the ManipulatorDynamics functions (the plant's M, C v, G are then computed
///   twice per derivative when the plant needs them too).
///   `reference` (2(n-1)): what the constrained coordinates are asked to follow and its
///   rate, (S q_ref, S v_ref): phi(theta), phi'(theta) theta' at the measured theta, or
///   phi(theta*(t)), phi'(theta*) theta*' for kPidOnTimeReference.
/// - State: continuous int y dt (int e dt for kPidOnTimeReference; n - 1 elements,
///   "integral_y0" ...), zero by default, used by the Ki terms; discrete group 0 = the phase
///   index (kOwnLogic only); with kInputPort and restart_integral_on_input_phase_change, a
///   group (last phase seen, the integral's value when it began) updated after every step
///   and event, so that the law uses the integral over the current phase.
/// - Parameters: `kp`, `kd`, `ki` (dim n - 1 each).
/// - Guards: one per VirtualConstraintTransition, named after it; its reset sets the phase
///   (and zeroes the integral if asked). In other phases its function is a constant on the
///   pre-crossing side (+1 for kFalling and kBoth, -1 for kRising).
class VirtualConstraintController final : public LeafSystem {
 public:
  /// @param phases the constraint family of each phase (all on the plant's n coordinates).
  /// @param plant M, C v, G (computed torque) and B (both laws). For kPid, and for
  ///        computed torque with manipulator_terms_input, only num_positions and
  ///        actuation_matrix are needed (CalcTorque() without a context then needs the
  ///        functions too, and throws if they are missing).
  /// @throws std::exception if there is no phase, the sizes disagree, a gain has the wrong
  ///         size or is not finite, the plant is invalid for the law, S B is singular (kPid),
  ///         or a transition names a phase that does not exist.
  VirtualConstraintController(std::vector<VirtualConstraint> phases, ManipulatorDynamics plant,
                              VirtualConstraintControllerOptions options = {});
  VirtualConstraintController(const VirtualConstraintController&) = delete;
  VirtualConstraintController& operator=(const VirtualConstraintController&) = delete;

  int num_phases() const { return static_cast<int>(phases_.size()); }
  const VirtualConstraint& get_phase_constraint(int phase) const { return phases_.at(phase); }
  VirtualConstraintControlLaw law() const { return law_; }
  VirtualConstraintPhaseSource phase_source() const { return phase_source_; }

  const InputPort& state_input_port() const { return get_input_port(0); }
  /// @throws std::exception unless the phase source is kInputPort.
  const InputPort& phase_input_port() const;
  const OutputPort& torque_output_port() const { return get_output_port(0); }
  const OutputPort& output_output_port() const { return get_output_port(1); }
  const OutputPort& phase_output_port() const { return get_output_port(2); }
  const OutputPort& reference_output_port() const { return get_output_port(3); }
  /// @throws std::exception unless the law is kPidOnTimeReference.
  const InputPort& phase_time_input_port() const;
  /// @throws std::exception unless the controller was made with manipulator_terms_input.
  const InputPort& manipulator_terms_input_port() const;

  /// The phase in `context` (the controller's, or a diagram's containing it).
  /// @throws std::exception if the phase input holds no valid phase index.
  int GetPhase(const Context& context) const;
  /// Sets the own phase (kOwnLogic). @throws std::exception for another source or a bad
  /// index.
  void SetPhase(Context* context, int phase) const;

  /// The torques u for plant state (q, v) in `phase` with integral z, without a context:
  /// what the `torque` port computes; `phase_time_sec` is used by kPidOnTimeReference only.
  /// @param[out] u dim m.
  void CalcTorque(int phase, double phase_time_sec, const Eigen::Ref<const Eigen::VectorXd>& q,
                  const Eigen::Ref<const Eigen::VectorXd>& v,
                  const Eigen::Ref<const Eigen::VectorXd>& integral, const Eigen::VectorXd& kp,
                  const Eigen::VectorXd& kd, const Eigen::VectorXd& ki, Eigen::VectorXd* u) const;

 private:
  // CalcTorque() with M, C v, G and the LDLT of M given (computed torque reads them).
  void CalcTorqueFromTerms(int phase, double phase_time_sec,
                           const Eigen::Ref<const Eigen::VectorXd>& q,
                           const Eigen::Ref<const Eigen::VectorXd>& v,
                           const Eigen::Ref<const Eigen::VectorXd>& integral,
                           const Eigen::VectorXd& kp, const Eigen::VectorXd& kd,
                           const Eigen::VectorXd& ki, const ManipulatorTerms* terms,
                           Eigen::VectorXd* u) const;
  int ReadPhase(const LeafContext& context) const;
  // The reference (S q_ref, S v_ref) of `phase` at (q, v) and phase time.
  void CalcReference(int phase, double phase_time_sec, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::VectorXd* q_ref,
                     Eigen::VectorXd* v_ref) const;
  double ReadPhaseTime(const LeafContext& context) const;
  // The integral over the current phase (see restart_integral_on_input_phase_change).
  Eigen::VectorXd ReadIntegral(const LeafContext& context) const;
  void DoCalcTimeDerivatives(const LeafContext& context, DerivativeOutput* derivatives) const final;

  std::vector<VirtualConstraint> phases_;
  ManipulatorDynamics plant_;
  VirtualConstraintControlLaw law_;
  VirtualConstraintPhaseSource phase_source_;
  int n_ = 0;
  int m_ = 0;
  std::vector<Eigen::MatrixXd> pid_maps_;  // (S B)^-1 per phase (kPid, kPidOnTimeReference)
  std::vector<ThetaReference> theta_references_;
  std::vector<std::function<void(double, Eigen::VectorXd*)>> feedforward_;
  InputPortIndex phase_time_port_;
  InputPortIndex terms_port_;
  DiscreteStateIndex integral_origin_group_;  // (phase seen, integral at its start)
};

}  // namespace poincare
