#pragma once
/// @file
/// The SemiQuad's joint motors as DcMotor presets: Table 3.4 ("Parameters of actuators") of
/// the second seed, B. Breivik's thesis, section 3.3, which takes them from the robot's
/// makers. See poincare/systems/dc_motor.h for the motor model, eq. (3.8), and how the
/// reflected rotor inertia n^2 J_m relates to the link inertias of Table 3.1.
///
/// Table 3.4:
///
///     DC motor  Length (m)  Mass (kg)  Gearbox ratio  Inertia (kg m^2)  Torque (N m)
///     Haunch    0.23        2.82       50             3.25e-5           0.114
///     Knee      0.23        2.82       50             2.26e-5           0.086
///
/// What the table does not say, and how the presets read it:
/// - "Inertia" is read as the rotor inertia J_m on the motor side (with n = 50 it gives
///   n^2 J_m = 0.08125 and 0.0565 kg m^2, close to Table 3.1's I_2 and I_1).
/// - "Torque" is read as the motor-side torque limit T_max (joint limit n T_max = 5.7 and
///   4.3 N m). Whether it is a continuous, peak or stall torque is not stated; the thesis's
///   simulations do not report a saturation. Set motor_torque_limit_N_m to infinity for an
///   unlimited motor.
/// - The torque constant, back-EMF constant, resistance and inductance are not given: the
///   presets leave them NaN, so they serve DcMotorCommand::kTorque as they are; fill them
///   in (from a datasheet) for kVoltage or kCurrent.
/// - Length and mass describe the motor's housing, which sits in the links (Table 3.1's
///   masses); they are informative only.
///
/// Units: SI.

#include <array>

#include "poincare/systems/dc_motor.h"
#include "poincare/systems/simbody_plant.h"

namespace poincare::models {

/// Table 3.4, haunch (hip) motor: n = 50, J_m = 3.25e-5 kg m^2, T_max = 0.114 N m.
DcMotorParams MakeSemiQuadHaunchMotorParams();
/// Table 3.4, knee motor: n = 50, J_m = 2.26e-5 kg m^2, T_max = 0.086 N m.
DcMotorParams MakeSemiQuadKneeMotorParams();

/// Table 3.4's "Length (m)" and "Mass (kg)" of both motors.
inline constexpr double kSemiQuadMotorLength_m = 0.23;
inline constexpr double kSemiQuadMotorMass_kg = 2.82;

/// Which motor drives which SemiQuad joint (coordinate names of models/semiquad_model.h):
/// knee motors drive the knees q2 (stance) and q5 (swing), haunch motors the hips q3 and
/// q4 (thesis section 3.1.1 and Figure 3.1: the actuated joints are q2..q5).
enum class SemiQuadMotorKind { kHaunch, kKnee };
struct SemiQuadMotorSlot {
  const char* joint;
  SemiQuadMotorKind kind;
};
inline constexpr std::array<SemiQuadMotorSlot, 4> kSemiQuadMotorSlots = {{
    {"q2", SemiQuadMotorKind::kKnee},
    {"q3", SemiQuadMotorKind::kHaunch},
    {"q4", SemiQuadMotorKind::kHaunch},
    {"q5", SemiQuadMotorKind::kKnee},
}};

/// The preset of a motor kind.
DcMotorParams MakeSemiQuadMotorParams(SemiQuadMotorKind kind);

/// Where the joint-torque limits of the DC motors come from (SemiQuadWalkerOptions::motors).
enum class SemiQuadMotorTorqueLimit {
  /// No limit: Table 3.4's "Torque" read as a rated torque, not a bound (the gait needs
  /// 20 N m at the stance knee and 36 N m at the stance hip; docs/semiquad_gait.md).
  kNone,
  /// n T_max of Table 3.4 (4.3 N m knee, 5.7 N m haunch): the robot cannot hold the gait.
  kTable34,
};

/// Adds each motor's n^2 J_m at its joint (q2..q5) with
/// SimbodyPlant::AddReflectedRotorInertia(): for a SemiQuad model whose link inertias do not
/// already contain the rotors (see DcMotor's class comment; not for Table 3.1 used as is).
/// @throws std::exception if the plant has no joint q2..q5 or already made a context.
void AddSemiQuadReflectedRotorInertias(SimbodyPlant* plant);

}  // namespace poincare::models
