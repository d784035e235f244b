#pragma once
/// @file
/// SemiQuadDoubleSupportController: the joint torques of the SemiQuad's dynamic double
/// support (SemiQuadDoubleSupport::kDynamic of models/semiquad_walker_plant.h), designed in
/// docs/semiquad_gait.md. It needs the SemiQuad's closed-chain kinematics and dynamics, so
/// it lives beside the plant rather than among the generic systems.
///
/// Units: SI (rad, rad/s, s, N m, N).

#include <Eigen/Core>

#include "poincare/framework/leaf_system.h"
#include "poincare/models/semiquad_walker_plant.h"
#include "poincare/systems/context_workspace.h"
#include "poincare/systems/multibody/multibody_model.h"

namespace poincare::models {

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
/// - Ports: `state` (10), `mode` (1, a SemiQuadWalkerMode index), `mode_time` (1) [s],
///   `double_support_start` (5) from SemiQuadWalkerPlant; `single_support_torque` (4)
///   [N m]; `manipulator_terms` (a ManipulatorTerms, the plant's output of that name: M,
///   C v, G at the state, read only in the dynamic double support); `torque` (4) [N m];
///   `reference` (6): q_ref, q_ref' of q1..q3 in double support (NaN otherwise).
class SemiQuadDoubleSupportController final : public LeafSystem {
 public:
  /// @param kp, kd the PD gains on q1..q3 [1/s^2], [1/s].
  /// @throws std::exception unless kp and kd are finite and > 0.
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
  // The torque in the dynamic double support.
  void CalcDoubleSupportTorque(const LeafContext& context, Eigen::VectorXd* u) const;
  bool InDoubleSupport(const LeafContext& context) const;

  MultibodyModel model_;  // for the ground reaction
  Eigen::MatrixXd actuation_matrix_;
  ScratchIndex<ContextWorkspace<MultibodyWorkspace>> workspace_;
  double duration_sec_;
  double rate_per_sec_;
  Eigen::Vector3d target_;
  double kp_, kd_;
};

}  // namespace poincare::models
