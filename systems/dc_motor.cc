#include "poincare/systems/dc_motor.h"

#include <algorithm>
#include <cmath>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/systems/context_lookup.h"

namespace poincare {

namespace {

const char* CommandName(DcMotorCommand command) {
  switch (command) {
    case DcMotorCommand::kVoltage:
      return "kVoltage";
    case DcMotorCommand::kCurrent:
      return "kCurrent";
    case DcMotorCommand::kTorque:
      return "kTorque";
  }
  return "?";
}

const char* CommandPortName(DcMotorCommand command) {
  switch (command) {
    case DcMotorCommand::kVoltage:
      return "voltage";
    case DcMotorCommand::kCurrent:
      return "current_command";
    case DcMotorCommand::kTorque:
      return "torque_command";
  }
  return "?";
}

// Fails `why` with "DcMotorParams::<field> = <value>; expected <range> (needed by <command>)."
bool Fail(std::string* why, const char* field, double value, const char* expected,
          DcMotorCommand command) {
  if (why != nullptr)
    *why = internal::StrCat("DcMotorParams::", field, " = ", value, "; expected ", expected,
                            " (needed by DcMotorCommand::", CommandName(command), ").");
  return false;
}

}  // namespace

double DcMotorParams::back_emf_constant() const {
  return std::isnan(back_emf_constant_V_s_per_rad) ? torque_constant_N_m_per_A
                                                   : back_emf_constant_V_s_per_rad;
}

bool DcMotorParams::IsValid(DcMotorCommand command, std::string* why) const {
  if (!(std::isfinite(gear_ratio) && gear_ratio > 0.0))
    return Fail(why, "gear_ratio", gear_ratio, "a finite n > 0", command);
  if (!(std::isfinite(rotor_inertia_kg_m2) && rotor_inertia_kg_m2 >= 0.0))
    return Fail(why, "rotor_inertia_kg_m2", rotor_inertia_kg_m2, "a finite J_m >= 0 [kg m^2]",
                command);
  if (!(motor_torque_limit_N_m > 0.0))  // also rejects NaN; +infinity means no limit
    return Fail(why, "motor_torque_limit_N_m", motor_torque_limit_N_m,
                "T_max > 0 [N m] (infinity for no limit)", command);
  if (command == DcMotorCommand::kTorque) return true;
  if (!(std::isfinite(torque_constant_N_m_per_A) && torque_constant_N_m_per_A > 0.0))
    return Fail(why, "torque_constant_N_m_per_A", torque_constant_N_m_per_A,
                "a finite k_t > 0 [N m/A]", command);
  if (command == DcMotorCommand::kCurrent) return true;
  if (!std::isnan(back_emf_constant_V_s_per_rad) &&
      !(std::isfinite(back_emf_constant_V_s_per_rad) && back_emf_constant_V_s_per_rad >= 0.0))
    return Fail(why, "back_emf_constant_V_s_per_rad", back_emf_constant_V_s_per_rad,
                "a finite k_e >= 0 [V s/rad], or NaN for k_e = k_t", command);
  if (!(std::isfinite(armature_resistance_ohm) && armature_resistance_ohm > 0.0))
    return Fail(why, "armature_resistance_ohm", armature_resistance_ohm, "a finite R > 0 [ohm]",
                command);
  if (!(std::isfinite(armature_inductance_H) && armature_inductance_H >= 0.0))
    return Fail(why, "armature_inductance_H", armature_inductance_H,
                "a finite L >= 0 [H] (0 for an algebraic current)", command);
  return true;
}

DcMotor::DcMotor(DcMotorCommand command, const DcMotorParams& params)
    : command_(command), params_(params), back_emf_(params.back_emf_constant()) {
  std::string why;
  POINCARE_THROW_UNLESS(params_.IsValid(command_, &why), "DcMotor::DcMotor(): ", why);
  DeclareVectorInputPort(CommandPortName(command_), 1);
  const bool voltage = command_ == DcMotorCommand::kVoltage;
  const bool current_state = voltage && params_.armature_inductance_H > 0.0;
  if (voltage) DeclareVectorInputPort("joint_speed", 1);
  if (current_state) DeclareContinuousState(Eigen::VectorXd::Zero(1), {"current"});

  // With a current state the outputs read the state only; otherwise the inputs.
  Prerequisites prerequisites = current_state ? Prerequisites::Of({Source::kContinuousState})
                                              : Prerequisites().AndInput(0);
  if (voltage && !current_state) prerequisites.AndInput(1);
  DeclareVectorOutputPort(
      "joint_torque", 1,
      [this](const LeafContext& context, Eigen::VectorXd* tau) {
        const double demand = command_ == DcMotorCommand::kTorque
                                  ? command_input_port().Eval(context)[0]
                                  : params_.gear_ratio * params_.torque_constant_N_m_per_A *
                                        CalcCurrent(context);
        *tau = Eigen::VectorXd::Constant(1, Saturate(demand));
      },
      prerequisites);
  if (command_ != DcMotorCommand::kTorque)
    DeclareVectorOutputPort(
        "current", 1,
        [this](const LeafContext& context, Eigen::VectorXd* i) {
          *i = Eigen::VectorXd::Constant(1, CalcCurrent(context));
        },
        prerequisites);
}

DcMotor::~DcMotor() = default;

const InputPort& DcMotor::joint_speed_input_port() const {
  POINCARE_THROW_UNLESS(command_ == DcMotorCommand::kVoltage,
                        "DcMotor::joint_speed_input_port(): motor '", GetPathName(),
                        "' is commanded by DcMotorCommand::", CommandName(command_),
                        " and has no joint_speed input; only kVoltage reads the joint speed "
                        "(for the back-EMF).");
  return get_input_port(1);
}

const OutputPort& DcMotor::current_output_port() const {
  POINCARE_THROW_UNLESS(command_ != DcMotorCommand::kTorque,
                        "DcMotor::current_output_port(): motor '", GetPathName(),
                        "' is commanded by DcMotorCommand::kTorque and has no current output; "
                        "use kVoltage or kCurrent.");
  return get_output_port(1);
}

void DcMotor::SetCurrent(Context* context, double current_A) const {
  const char* fn = "DcMotor::SetCurrent()";
  POINCARE_THROW_UNLESS(has_current_state(), fn, ": motor '", GetPathName(),
                        "' has no current state (it has one only with DcMotorCommand::kVoltage "
                        "and armature_inductance_H > 0).");
  internal::FindMutableLeafContext(*this, context, fn)
      .SetContinuousState(Eigen::VectorXd::Constant(1, current_A));
}

double DcMotor::CalcCurrent(const LeafContext& context) const {
  if (command_ == DcMotorCommand::kCurrent) return command_input_port().Eval(context)[0];
  if (has_current_state()) return context.get_continuous_state()[0];
  const double V = command_input_port().Eval(context)[0];
  const double omega = get_input_port(1).Eval(context)[0];
  return (V - back_emf_ * params_.gear_ratio * omega) / params_.armature_resistance_ohm;
}

double DcMotor::Saturate(double joint_torque) const {
  const double limit = params_.joint_torque_limit_N_m();
  if (std::isnan(joint_torque)) return joint_torque;  // propagate, do not clamp silently
  return std::clamp(joint_torque, -limit, limit);
}

void DcMotor::DoCalcTimeDerivatives(const LeafContext& context,
                                    DerivativeOutput* derivatives) const {
  if (!has_current_state()) return;  // no continuous state: nothing to compute
  // L di/dt = V - R i - k_e n omega.
  const double i = context.get_continuous_state()[0];
  const double V = command_input_port().Eval(context)[0];
  const double omega = get_input_port(1).Eval(context)[0];
  (*derivatives)[0] = (V - params_.armature_resistance_ohm * i -
                       back_emf_ * params_.gear_ratio * omega) /
                      params_.armature_inductance_H;
}

}  // namespace poincare
