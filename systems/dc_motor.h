#pragma once
/// @file
/// DcMotor: a geared permanent-magnet DC motor driving one joint, after eq. (3.8) of the
/// second seed (B. Breivik's SemiQuad thesis, section 3.3): voltage, current or torque
/// commanded, with back-EMF, an optional armature inductance (the current is then a state),
/// and a torque limit. Its rotor inertia is not simulated here but belongs to the plant's
/// mass matrix, as explained in the class comment.
///
/// Units: SI (V, A, ohm, H, N m, rad/s, kg m^2).

#include <limits>
#include <string>

#include "poincare/framework/context.h"
#include "poincare/framework/leaf_system.h"

namespace poincare {

/// What the DcMotor's command input is, chosen at construction.
enum class DcMotorCommand {
  /// The armature voltage V [V]: an amplifier in voltage mode. Needs the torque constant
  /// and the armature resistance; reads the joint speed for the back-EMF.
  kVoltage,
  /// The armature current i [A]: an ideal current-controlled drive (the current follows the
  /// command at once; resistance, inductance and back-EMF play no part). Needs the torque
  /// constant.
  kCurrent,
  /// The joint torque [N m]: an ideal torque source, only saturated. Needs nothing but the
  /// gear ratio (for the limit).
  kTorque,
};

/// The motor and gearbox data. Fields not needed by the chosen command may stay NaN.
struct DcMotorParams {
  /// n = rotor speed / joint speed [-], > 0 (50 for the SemiQuad's motors, Table 3.4).
  double gear_ratio{1.0};
  /// J_m, the rotor inertia on the motor side of the gearbox [kg m^2], >= 0. Seen at the
  /// joint as n^2 J_m; see the DcMotor class comment.
  double rotor_inertia_kg_m2{0.0};
  /// k_t: motor torque per armature current, T = k_t i [N m/A], > 0.
  double torque_constant_N_m_per_A{std::numeric_limits<double>::quiet_NaN()};
  /// k_e: back-EMF per rotor speed, e = k_e omega_m [V s/rad], >= 0. NaN: equal to k_t
  /// (the two are the same number in SI units for an ideal motor).
  double back_emf_constant_V_s_per_rad{std::numeric_limits<double>::quiet_NaN()};
  /// R, the armature resistance [ohm], > 0 (kVoltage).
  double armature_resistance_ohm{std::numeric_limits<double>::quiet_NaN()};
  /// L, the armature inductance [H], >= 0. With kVoltage and L > 0 the current is a
  /// continuous state (second-order electro-mechanics); L = 0 makes the current algebraic.
  double armature_inductance_H{0.0};
  /// T_max, the largest motor torque [N m] (motor side, before the gearbox), > 0; infinity
  /// for none. The joint torque is limited to n T_max.
  double motor_torque_limit_N_m{std::numeric_limits<double>::infinity()};

  /// n^2 J_m [kg m^2], the rotor inertia reflected to the joint.
  double reflected_inertia_kg_m2() const { return gear_ratio * gear_ratio * rotor_inertia_kg_m2; }
  /// n T_max [N m].
  double joint_torque_limit_N_m() const { return gear_ratio * motor_torque_limit_N_m; }
  /// k_e as used (k_t if back_emf_constant_V_s_per_rad is NaN).
  double back_emf_constant() const;
  /// True if the fields that `command` needs are valid; otherwise says which and why in
  /// `why` (if not null).
  bool IsValid(DcMotorCommand command, std::string* why) const;
};

/// A geared DC motor that turns a command into the torque on one joint.
///
/// Equations (motor side: rotor speed omega_m = n omega, motor torque T = k_t i):
///
///     L di/dt = V - R i - k_e n omega          (kVoltage, L > 0; i is a state)
///           i = (V - k_e n omega) / R          (kVoltage, L = 0)
///           i = i_command                      (kCurrent)
///         tau = clamp(n k_t i, -n T_max, n T_max)   (kVoltage, kCurrent)
///         tau = clamp(tau_command, -n T_max, n T_max)  (kTorque)
///
/// with omega the joint speed [rad/s] and tau the joint torque [N m]. The gearbox is ideal
/// (no losses, no backlash). The limit saturates the delivered torque only: the `current`
/// output and state are the armature's, unclamped (a drive's current limit would also
/// clamp them; model that with a kCurrent motor behind a Saturation if it matters).
///
/// @system
/// name: DcMotor
/// input_ports:
/// - voltage | current_command | torque_command (by DcMotorCommand)
/// - joint_speed (kVoltage only)
/// output_ports:
/// - joint_torque
/// - current (kVoltage and kCurrent only)
/// @endsystem
///
/// - Inputs: the command (dim 1): `voltage` [V], `current_command` [A] or
///   `torque_command` [N m, joint side]; `joint_speed` omega [rad/s] (dim 1), usually one
///   element of a SimbodyPlant's `v` output through a Demux.
/// - Outputs: `joint_torque` tau [N m] (dim 1), for one element of the plant's `actuation`
///   input; `current` i [A] (dim 1). With kVoltage and L > 0 both read only the state (no
///   direct feedthrough, so a loop through the plant is fine); otherwise they depend
///   directly on the inputs (the plant's `v` output has no feedthrough, so the loop
///   motor -> plant -> motor is still not algebraic).
/// - State: the armature current i [A], named "current", default 0, only for kVoltage with
///   L > 0.
/// - Parameters: the DcMotorParams, fixed at construction.
///
/// **Eq. (3.8) and the rotor inertia.** The thesis writes the motor dynamics, referred to
/// the load, as (J_m / n^2 + J_L) omegadot_L = T / n - T_e. That is the standard relation
/// with n read as joint speed / rotor speed (1/50 here); with the thesis's n = 50 = rotor
/// speed / joint speed (Table 3.4's "Gearbox Ratio") it reads
///
///     (n^2 J_m + J_L) omegadot_L = n T - T_e,
///
/// which is what this class and SimbodyPlant implement: n T is this motor's output, J_L
/// (the configuration-dependent load inertia the thesis builds with the parallel-axis
/// theorem, eq. 3.9) and T_e (the load torque, eqs. 3.10-3.11) are the plant's M(q), C v
/// and G(q) -- exactly, with the coupling between joints that the per-motor reduction
/// leaves out -- and n^2 J_m is an extra term on the diagonal of M at this joint's
/// coordinate. The motor has no mechanical state of its own.
///
/// **Does the plant already include n^2 J_m?** Compare Table 3.1 with Table 3.4:
/// haunch motor 50^2 x 3.25e-5 = 0.08125 kg m^2 against I_2 = I_4 = 0.0837 kg m^2 (thighs);
/// knee motor 50^2 x 2.26e-5 = 0.0565 kg m^2 against I_1 = I_5 = 0.0589 kg m^2 (shins).
/// Without rotors these inertias would be implausible: a body of the thigh's 3.211 kg whose
/// mass lies along its 0.15 m has at most m l^2 / 4 = 0.018 kg m^2 about its mass centre (a
/// uniform rod 0.0060), the shin's 0.404 kg at most 0.0023 kg m^2 (rod 0.00076), yet
/// I_2 = 0.0837 and I_1 = 0.0589. What is left after subtracting n^2 J_m, 0.00245 and
/// 0.0024 kg m^2, is of the size of those bounds. So the makers' inertias almost certainly
/// contain n^2 J_m already, lumped into the links. Lumped is not the same model, though. A rotor behind a gearbox
/// spins at n times the *relative* joint rate, so n^2 J_m multiplies the joint coordinate's
/// acceleration (a diagonal term of M for the relative coordinate q_i); inside a link
/// inertia it multiplies the link's *absolute* angular acceleration (qdot_1 + ... + qdot_i
/// in the SemiQuad's coordinates) and couples into every row of M for the joints inboard.
/// For the stance shin, whose knee motor acts on q2, the lumped reading puts 0.0565 kg m^2
/// on the stance ankle angle q1 instead. Three consistent choices:
///  1. Use the links as given (the thesis's model; n^2 J_m lumped) and add nothing.
///  2. Subtract n^2 J_m from the link inertias (0.0837 - 0.08125 = 0.00245 and
///     0.0589 - 0.0565 = 0.0024 kg m^2) and add it at the joints: with
///     SimbodyPlant::AddReflectedRotorInertia(joint, params.reflected_inertia_kg_m2()), or
///     JointDescription::reflected_inertia in the model (not both).
///  3. If the link inertias are known to exclude the rotors, add it at the joints only.
/// The SemiQuad model's options (models/semiquad_model.h) offer these readings.
class DcMotor final : public LeafSystem {
 public:
  /// @throws std::exception if `params` are invalid for `command` (the message names the
  ///         field, its value and the accepted range).
  DcMotor(DcMotorCommand command, const DcMotorParams& params);

  DcMotor(const DcMotor&) = delete;
  DcMotor& operator=(const DcMotor&) = delete;
  DcMotor(DcMotor&&) = delete;
  DcMotor& operator=(DcMotor&&) = delete;
  ~DcMotor() final;

  DcMotorCommand command() const { return command_; }
  const DcMotorParams& params() const { return params_; }
  /// n^2 J_m [kg m^2]: what to add to the plant at this motor's joint when its link inertias
  /// do not include the rotor (see the class comment).
  double reflected_inertia() const { return params_.reflected_inertia_kg_m2(); }
  /// True for kVoltage with L > 0 (the current is the continuous state).
  bool has_current_state() const { return num_continuous_states() == 1; }

  /// The command input: `voltage`, `current_command` or `torque_command`.
  const InputPort& command_input_port() const { return get_input_port(0); }
  /// @throws std::exception unless the command is kVoltage.
  const InputPort& joint_speed_input_port() const;
  const OutputPort& joint_torque_output_port() const { return get_output_port(0); }
  /// @throws std::exception for kTorque (which has no current).
  const OutputPort& current_output_port() const;

  /// Sets the armature current i [A] in `context` (this motor's context or a diagram's
  /// that contains it).
  /// @throws std::exception if the motor has no current state.
  void SetCurrent(Context* context, double current_A) const;

 private:
  void DoCalcTimeDerivatives(const LeafContext& context,
                             DerivativeOutput* derivatives) const final;
  double CalcCurrent(const LeafContext& context) const;
  double Saturate(double joint_torque) const;

  const DcMotorCommand command_;
  const DcMotorParams params_;
  const double back_emf_;  // k_e as used
};

}  // namespace poincare
