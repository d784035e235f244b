#pragma once
/// @file
/// SimbodyPlant: a LeafSystem around a MultibodyModel. The model (Simbody, behind
/// poincare/systems/multibody/multibody_model.h) computes accelerations; poincare owns time,
/// state, integration and events. This header includes no Simbody header.
///
/// Units: SI (m, kg, s, rad, N, N m). Frames as in multibody_model.h: W is the world, a point
/// P fixed on link L is given by p_LoP_L (measured from the link origin Lo, expressed in L),
/// and results are expressed in W.

#include <atomic>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/framework/context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/systems/context_workspace.h"
#include "poincare/systems/manipulator_terms.h"
#include "poincare/systems/multibody/multibody_model.h"

namespace poincare {

class LeafContext;

/// A point fixed on a link whose world position and velocity the plant outputs.
struct SimbodyPlantPoint {
  /// The output ports are named `<name>_position` and `<name>_velocity`.
  std::string name;
  /// A link of the model (not the world).
  std::string link;
  /// The point P, measured from the link origin Lo, expressed in the link frame L [m].
  Eigen::Vector3d p_LoP_L{Eigen::Vector3d::Zero()};
};

/// A gear-reflected rotor inertia n^2 J_m that the plant adds to the mass-matrix diagonal
/// entry of a joint's coordinate (see SimbodyPlant::AddReflectedRotorInertia()).
struct SimbodyPlantReflectedInertia {
  /// A joint with a coordinate.
  std::string joint;
  /// n^2 J_m [kg m^2 for a revolute joint, kg for a prismatic one], >= 0.
  double reflected_inertia{0.0};
};

/// Construction options of SimbodyPlant. Every field has a usable default (an unactuated
/// plant with the state outputs only).
struct SimbodyPlantOptions {
  /// The joints the `actuation` input drives, in the order of its elements: element k is
  /// the generalized force [N m or N] on the coordinate of actuated_joints[k]. Empty: the
  /// plant has no `actuation` input.
  std::vector<std::string> actuated_joints;
  /// Declare the input `applied_generalized_force` (dim nv), added to the actuation (an
  /// external disturbance, friction computed elsewhere, a contact model...).
  bool declare_applied_generalized_force_input{false};
  /// Points whose position and velocity are outputs (also: AddPointOutput()).
  std::vector<SimbodyPlantPoint> points;
  /// Reflected rotor inertias added to M (also: AddReflectedRotorInertia()).
  std::vector<SimbodyPlantReflectedInertia> reflected_rotor_inertias;
};

/// The continuous dynamics of a rigid multibody tree,
///
///     M(q) vdot + C(q, v) v + G(q) = B u + tau_applied,   qdot = N(q) v,
///
/// with M, C v and G from the MultibodyModel (plus the plant's reflected rotor inertias on
/// the diagonal of M, see below), B the actuation matrix of the chosen joints, u the
/// `actuation` input and tau_applied the optional `applied_generalized_force` input. N = I
/// unless the model has a 3-D floating base (quaternion rates).
///
/// @system
/// name: SimbodyPlant
/// input_ports:
/// - actuation (only if actuated_joints is not empty)
/// - applied_generalized_force (only if declared)
/// output_ports:
/// - state
/// - q
/// - v
/// - generalized_acceleration
/// - base_reaction_force
/// - manipulator_terms
/// - <point>_position (one per declared point)
/// - <point>_velocity (one per declared point)
/// @endsystem
///
/// - Inputs: `actuation` (dim nu = actuated_joints.size()), element k a generalized force
///   [N m or N] on joint actuated_joints[k]'s coordinate (element names: the joint names).
///   `applied_generalized_force` (dim nv, element names: the velocity names), in v order.
///   In a diagram every declared input must be connected; in a context of the bare plant an
///   `applied_generalized_force` without a value counts as zero, while `actuation` must be
///   fixed (FixInputPortValue).
/// - Outputs: `state` = (q, v) (dim nq + nv); `q` (dim nq); `v` (dim nv); these and the point
///   outputs read only the state: no direct feedthrough. `generalized_acceleration` = vdot
///   (dim nv) and `base_reaction_force` = f_W (dim 3, see CalcBaseReactionForce()) depend
///   directly on the inputs (they are computed from the forward dynamics).
///   `<name>_position` = p_WoP_W [m] and `<name>_velocity` = v_WP_W [m/s] (dim 3 each,
///   elements x, y, z) for each declared point. `manipulator_terms` (abstract, a
///   ManipulatorTerms; nq = nv only): M(q) + diag(reflected_rotor_inertia), C(q, v) v and
///   G(q) at the state and the LDLT factorization of that M, computed once per state and
///   parameter value (no feedthrough), for a controller on this plant
///   (VirtualConstraintController with manipulator_terms_input) so that it does not
///   evaluate them again. The forward dynamics do not use it (they call Simbody's O(n)
///   forward dynamics, or, with reflected inertias, the inverse dynamics for C v + G in one
///   call), so v' computed from it differs from `generalized_acceleration` in the last bits.
/// - State: continuous x = (q, v), elements named by the model's position_names() then
///   velocity_names(), a velocity name getting the suffix "_dot" when it equals a position
///   name (then v_i = dq_i/dt: "q2" and "q2_dot"). Default: zero (set it with
///   set_default_positions() and set_default_velocities() before making contexts). No
///   abstract state: the Simbody workspace is a scratch entry of each context (made on its
///   first use; a copy of a context gets a fresh one).
/// - Parameters: `reflected_rotor_inertia` (dim nv) [kg m^2 or kg], added to the diagonal of
///   M; default from the options and AddReflectedRotorInertia(), zero elsewhere. A sweep may
///   change it in a context (LeafContext::SetNumericParameter()).
/// - Units: SI; angles [rad], angular rates [rad/s], torques [N m].
///
/// **Caching.** The forward dynamics vdot is one cache entry per context, with
/// prerequisites: continuous state, parameters and the inputs. The time derivatives, the
/// `generalized_acceleration` and `base_reaction_force` outputs and CalcBaseReactionForce()
/// share it: one Simbody solve per new (state, input, parameter) value.
///
/// **Thread safety.** A SimbodyPlant is immutable after construction; the mutable Simbody
/// scratch (MultibodyWorkspace) lives in each context, made on the context's first use. Any
/// number of threads may use one plant (or one diagram containing it) at the same time, each
/// with its own context; a context is used by one thread at a time, as everywhere in
/// poincare.
///
/// **Reflected rotor inertia.** A motor with gear ratio n (rotor speed = n times joint
/// speed) and rotor inertia J_m adds n^2 J_m to the inertia seen by its joint's coordinate;
/// in the equations of motion it is a term n^2 J_m vdot_i on the diagonal of M (the rotor's
/// gyroscopic coupling, of order J_m, is neglected: Drake's JointActuator and Spong's
/// treatment make the same approximation). If the link inertias of the model already
/// include it, add nothing; if they do not, add it here, or in the model's description
/// (JointDescription::reflected_inertia): both add to the same diagonal, so use one. See
/// DcMotor (poincare/systems/dc_motor.h) for the SemiQuad's numbers and why lumping the
/// rotor into a link inertia is not the same model.
///
/// @note The model's joint limits, contacts and the ground are not part of the plant: a
///       pinned base (the stance foot) stays pinned. CalcBaseReactionForce() gives the force
///       the pin must supply, which is how to check that a gait keeps its foot on the ground.
class SimbodyPlant final : public LeafSystem {
 public:
  /// Wraps `model` (copied; copies share the immutable internals).
  /// @throws std::exception if an actuated joint is not a joint with a coordinate of the model
  ///         (the message lists the valid names) or appears twice; if a point's link is
  ///         unknown (lists the links), its name is empty or used twice, or its offset is not
  ///         finite; or if a reflected inertia names an unknown joint or is negative or not
  ///         finite.
  explicit SimbodyPlant(MultibodyModel model, SimbodyPlantOptions options = {});

  SimbodyPlant(const SimbodyPlant&) = delete;
  SimbodyPlant& operator=(const SimbodyPlant&) = delete;
  SimbodyPlant(SimbodyPlant&&) = delete;
  SimbodyPlant& operator=(SimbodyPlant&&) = delete;
  ~SimbodyPlant() final;

  // ------------------------------------------------------------------------------------
  /// @name Declarations (before any context is made and before the plant is added to a
  /// DiagramBuilder)

  /// Declares the outputs `<name>_position` and `<name>_velocity` of the point P fixed on
  /// `link` at p_LoP_L [m] (in the link frame). Returns the index of the position output;
  /// the velocity output is the next index.
  /// @throws std::exception if a context of this plant was already made, `link` is not a
  ///         link of the model (the message lists them), `name` is empty or already used,
  ///         or p_LoP_L is not finite.
  int AddPointOutput(const std::string& name, const std::string& link,
                     const Eigen::Vector3d& p_LoP_L);

  /// Adds `reflected_inertia` = n^2 J_m [kg m^2; kg for a prismatic joint] to the default of
  /// the parameter `reflected_rotor_inertia` at `joint`'s coordinate: the forward dynamics
  /// then solve (M(q) + diag(reflected_rotor_inertia)) vdot = tau - C v - G, and
  /// CalcMassMatrix() and the kinetic energy include it. Calls add up.
  /// @throws std::exception if a context was already made, `joint` is not a joint with a
  ///         coordinate (lists them), or `reflected_inertia` is negative or not finite.
  void AddReflectedRotorInertia(const std::string& joint, double reflected_inertia);

  /// Sets the default q (dim nq) or v (dim nv) of contexts made later.
  /// @throws std::exception on a size mismatch, a non-finite element, or if a context was
  ///         already made.
  void set_default_positions(const Eigen::Ref<const Eigen::VectorXd>& q);
  void set_default_velocities(const Eigen::Ref<const Eigen::VectorXd>& v);

  // ------------------------------------------------------------------------------------
  /// @name The model and sizes

  /// The wrapped model (without the plant's reflected rotor inertias).
  const MultibodyModel& model() const { return model_; }
  int num_positions() const { return nq_; }
  int num_velocities() const { return nv_; }
  /// nu, the size of `actuation` (0 if the plant has no actuation input).
  int num_actuators() const { return static_cast<int>(actuated_joints_.size()); }
  /// The actuated joints in `actuation` order.
  const std::vector<std::string>& actuated_joint_names() const { return actuated_joints_; }
  /// B (nv x nu): the generalized force of `actuation` = u is B u.
  const Eigen::MatrixXd& actuation_matrix() const { return B_; }
  /// The default of the parameter `reflected_rotor_inertia` (dim nv).
  const Eigen::VectorXd& default_reflected_rotor_inertia() const;
  NumericParameterIndex reflected_rotor_inertia_parameter_index() const { return 0; }
  /// The total mass of the links [kg].
  double total_mass() const { return model_.total_mass(); }

  // ------------------------------------------------------------------------------------
  /// @name Ports

  /// @throws std::exception if the plant has no actuated joints.
  const InputPort& actuation_input_port() const;
  /// @throws std::exception if the input was not declared (see SimbodyPlantOptions).
  const InputPort& applied_generalized_force_input_port() const;
  bool has_actuation_input_port() const { return actuation_port_ >= 0; }
  bool has_applied_generalized_force_input_port() const { return applied_port_ >= 0; }
  const OutputPort& state_output_port() const { return get_output_port(0); }
  const OutputPort& q_output_port() const { return get_output_port(1); }
  const OutputPort& v_output_port() const { return get_output_port(2); }
  const OutputPort& generalized_acceleration_output_port() const { return get_output_port(3); }
  const OutputPort& base_reaction_force_output_port() const { return get_output_port(4); }
  /// M, C v, G and the LDLT of M (see the class comment).
  const OutputPort& manipulator_terms_output_port() const { return get_output_port(5); }
  /// The outputs of a declared point, O(number of points).
  /// @throws std::exception if no point has this name (the message lists them).
  const OutputPort& GetPointPositionOutputPort(const std::string& point) const;
  const OutputPort& GetPointVelocityOutputPort(const std::string& point) const;

  // ------------------------------------------------------------------------------------
  /// @name State in a context
  /// Each takes a context of this plant or of a diagram that contains it (such as
  /// Simulator::get_context()) and throws std::exception naming both systems otherwise.

  Eigen::VectorXd GetPositions(const Context& context) const;
  Eigen::VectorXd GetVelocities(const Context& context) const;
  /// @throws std::exception on a size mismatch (expected nq, resp. nv).
  void SetPositions(Context* context, const Eigen::Ref<const Eigen::VectorXd>& q) const;
  void SetVelocities(Context* context, const Eigen::Ref<const Eigen::VectorXd>& v) const;

  // ------------------------------------------------------------------------------------
  /// @name Dynamics and kinematics in a context (for analysis and controllers)
  /// Each reads q, v (and, where said, the inputs and parameters) of the context, which is
  /// a context of this plant or of a diagram containing it. Cost: one MultibodyModel call
  /// (about 1-8 us for the 5-link SemiQuad, see docs/simbody_plant.md) unless cached.

  /// vdot from the forward dynamics, cached (see the class comment). Reads the inputs.
  /// @throws std::exception if `actuation` has no value (connect it or fix it).
  const Eigen::VectorXd& EvalForwardDynamics(const Context& context) const;
  /// The generalized force B u + tau_applied of the inputs (dim nv).
  void CalcGeneralizedForce(const Context& context, Eigen::VectorXd* tau) const;
  /// M(q) + diag(reflected_rotor_inertia) (nv x nv), symmetric positive definite.
  void CalcMassMatrix(const Context& context, Eigen::MatrixXd* M) const;
  /// C(q, v) v (dim nv), with the sign of the equations of motion above.
  void CalcBiasTerm(const Context& context, Eigen::VectorXd* Cv) const;
  /// G(q) (dim nv): tau = G(q) holds the plant still.
  void CalcGravityTerm(const Context& context, Eigen::VectorXd* G) const;
  /// 1/2 v^T (M(q) + diag(reflected_rotor_inertia)) v [J].
  double CalcKineticEnergy(const Context& context) const;
  /// The gravitational potential energy [J] (zero with the centre of mass at Wo).
  double CalcPotentialEnergy(const Context& context) const;
  /// p_WoP_W [m] of the point P = p_LoP_L fixed on `link`.
  void CalcPointPositionInWorld(const Context& context, const std::string& link,
                                const Eigen::Vector3d& p_LoP_L, Eigen::Vector3d* p_WoP_W) const;
  /// v_WP_W [m/s] of that point.
  void CalcPointVelocityInWorld(const Context& context, const std::string& link,
                                const Eigen::Vector3d& p_LoP_L, Eigen::Vector3d* v_WP_W) const;
  /// J_WP (3 x nv) with v_WP_W = J_WP v.
  void CalcPointJacobian(const Context& context, const std::string& link,
                         const Eigen::Vector3d& p_LoP_L, Eigen::MatrixXd* J_WP) const;
  /// p_WoScm_W [m], the system's centre of mass.
  void CalcCenterOfMassPositionInWorld(const Context& context, Eigen::Vector3d* p_WoScm_W) const;
  /// v_WScm_W [m/s].
  void CalcCenterOfMassVelocityInWorld(const Context& context, Eigen::Vector3d* v_WScm_W) const;
  /// The force f_W [N] that the world exerts on the mechanism through its joints to the
  /// world, f_W = m_total (a_WScm - g), with a_WScm from EvalForwardDynamics() (so it reads
  /// the inputs). For a planar robot pinned at its stance foot, f_W.z() is the ground's
  /// normal force (it must stay > 0 for the foot to stay down) and f_W.x() the friction
  /// force. The moment at the pin is not computed.
  void CalcBaseReactionForce(const Context& context, Eigen::Vector3d* f_W) const;

 private:
  void DoCalcTimeDerivatives(const LeafContext& context,
                             DerivativeOutput* derivatives) const final;
  void AdjustDefaultContext(LeafContext* context) const final;

  struct Scratch;  // the Simbody workspace and the forward dynamics' buffers
  const LeafContext& GetMyContext(const Context& context, const char* function) const;
  MultibodyWorkspace* GetWorkspace(const LeafContext& context) const;
  void CalcForwardDynamicsValue(const LeafContext& context, Eigen::VectorXd* vdot) const;
  void CalcInputForce(const LeafContext& context, Eigen::VectorXd* tau) const;
  void ThrowIfContextMade(const char* function) const;
  int FindJointVelocityIndex(const std::string& joint, const char* function,
                             const char* what) const;

  MultibodyModel model_;
  int nq_{0};
  int nv_{0};
  std::vector<std::string> actuated_joints_;
  std::vector<int> actuated_v_index_;
  Eigen::MatrixXd B_;
  InputPortIndex actuation_port_;
  InputPortIndex applied_port_;
  ScratchIndex<ContextWorkspace<Scratch>> scratch_;
  CacheEntryIndex forward_dynamics_cache_;
  std::vector<SimbodyPlantPoint> points_;
  std::vector<int> point_output_;  // index of each point's position output
  mutable std::atomic<bool> context_made_{false};
};

}  // namespace poincare
