#pragma once
/// @file
/// The SemiQuad walking the Appendix B gait of Breivik's thesis (section 3.6): the diagram
/// of the hybrid plant (models/semiquad_walker_plant.h), a VirtualConstraintController (PID
/// of Appendix A.3, or computed torque) that follows the phase's constraints, the
/// double-support controller (models/semiquad_double_support_controller.h) and, optionally,
/// the DC motors of Table 3.4. docs/semiquad_gait.md describes the gait and its readings.
///
/// Units: SI (rad, rad/s, s, N m, N).

#include <memory>
#include <vector>

#include "poincare/framework/context.h"
#include "poincare/framework/diagram.h"
#include "poincare/models/semiquad_double_support_controller.h"
#include "poincare/models/semiquad_model.h"
#include "poincare/models/semiquad_motors.h"
#include "poincare/models/semiquad_nominal_phase.h"
#include "poincare/models/semiquad_walker_plant.h"
#include "poincare/systems/virtual_constraint_controller.h"

namespace poincare::diagrams {

/// Options of SemiQuadWalker.
struct SemiQuadWalkerOptions {
  /// The reading of Table 3.1 that reproduces the thesis (docs/semiquad_gait.md).
  models::SemiQuadOptions model{.mass_centre_from = models::SemiQuadMassCentreFrom::kBodyEnd};
  models::SemiQuadWalkerPlantOptions plant{};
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
  /// that law; the studies layer computes them from the reduced dynamics
  /// (MakeSemiQuadNominalPhases() in studies/semiquad_walk.h). Unused by the other laws.
  std::vector<models::SemiQuadNominalPhase> nominal_phases;
  /// The double-support controller's PD on q1..q3 (kDynamic): a double pole at -20 1/s.
  double double_support_kp = 400.0;  ///< [1/s^2]
  double double_support_kd = 40.0;   ///< [1/s]
  /// Four DcMotor blocks (torque command, Table 3.4 via models/semiquad_motors.h) between
  /// the controllers and the plant. Their rotor inertia n^2 J_m is already in Table 3.1's
  /// link inertias (the reading that reproduces the gait), so they add none.
  bool motors = false;
  models::SemiQuadMotorTorqueLimit motor_torque_limit = models::SemiQuadMotorTorqueLimit::kNone;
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
  const models::SemiQuadWalkerPlant& get_plant() const { return *plant_; }
  const VirtualConstraintController& get_controller() const { return *controller_; }
  const models::SemiQuadDoubleSupportController& get_double_support_controller() const {
    return *double_support_;
  }
  const SemiQuadWalkerOptions& options() const { return options_; }
  /// The nominal phases 1..4 (index k - 1) of the options (empty if none were given).
  const std::vector<models::SemiQuadNominalPhase>& nominal_phases() const {
    return options_.nominal_phases;
  }

  /// Puts the robot at the start of gait phase `phase` (1..4) on that phase's constraint at
  /// (theta, theta'), in `root` (a context of get_diagram()).
  /// @throws std::exception if phase is not 1..4.
  void SetStateOnConstraint(Context* root, int phase, double theta, double theta_dot) const;

 private:
  SemiQuadWalkerOptions options_;
  std::unique_ptr<Diagram> diagram_;
  models::SemiQuadWalkerPlant* plant_ = nullptr;
  VirtualConstraintController* controller_ = nullptr;
  models::SemiQuadDoubleSupportController* double_support_ = nullptr;
};

}  // namespace poincare::diagrams
