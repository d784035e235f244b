#include "poincare/diagrams/semiquad_walker.h"

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/error.h"
#include "poincare/models/semiquad_gait.h"
#include "poincare/systems/dc_motor.h"
#include "poincare/systems/demux.h"
#include "poincare/systems/mux.h"
#include "poincare/systems/virtual_constraint.h"

namespace poincare::diagrams {

using models::MakeSemiQuadPhaseConstraint;
using models::SemiQuadNominalPhase;
using models::SemiQuadWalkerMode;

SemiQuadWalkerOptions MakeSemiQuadWalkerOptions(VirtualConstraintControlLaw law, bool motors) {
  SemiQuadWalkerOptions o;
  o.law = law;
  o.motors = motors;
  if (law == VirtualConstraintControlLaw::kComputedTorque) {
    o.kp = 400.0;  // y'' + 40 y' + 400 y = 0 [1/s^2, 1/s]
    o.ki = 0.0;
    o.kd = 40.0;
  } else {
    o.kp = 800.0;  // Appendix A.3 [N m/rad]
    o.ki = 0.1;    // [N m/(rad s)]
    o.kd = 10.0;   // [N m s/rad]
  }
  return o;
}

SemiQuadWalker::~SemiQuadWalker() = default;

SemiQuadWalker::SemiQuadWalker(const SemiQuadWalkerOptions& options) : options_(options) {
  DiagramBuilder builder;
  plant_ = builder.AddNamedSystem("semiquad",
                                  std::make_unique<models::SemiQuadWalkerPlant>(options.model, options.plant));
  const std::vector<SemiQuadNominalPhase>& nominal_phases = options_.nominal_phases;
  if (options.law == VirtualConstraintControlLaw::kPidOnTimeReference) {
    bool phases_1_to_4 = nominal_phases.size() == 4;
    for (std::size_t k = 0; phases_1_to_4 && k < 4; ++k)
      phases_1_to_4 = nominal_phases[k].phase() == static_cast<int>(k) + 1;
    POINCARE_THROW_UNLESS(phases_1_to_4, "SemiQuadWalker::SemiQuadWalker(): the law "
                          "kPidOnTimeReference follows references in time and needs "
                          "SemiQuadWalkerOptions::nominal_phases = phases 1..4 (", nominal_phases.size(),
                          " given); MakeSemiQuadNominalPhases() (studies/semiquad_walk.h) "
                          "computes them.");
  }
  std::vector<VirtualConstraint> phases;
  for (int k = 1; k <= 4; ++k) phases.push_back(MakeSemiQuadPhaseConstraint(models::GetSemiQuadGaitPhase(k)));
  phases.push_back(MakeSemiQuadPhaseConstraint(models::GetSemiQuadGaitPhase(3)));  // double support
  VirtualConstraintControllerOptions c;
  c.law = options.law;
  c.kp_default = options.kp;
  c.ki_default = options.ki;
  c.kd_default = options.kd;
  c.phase_source = VirtualConstraintPhaseSource::kInputPort;
  c.manipulator_terms_input = options.law == VirtualConstraintControlLaw::kComputedTorque;
  if (options.law == VirtualConstraintControlLaw::kPidOnTimeReference) {
    for (int k = 0; k < 4; ++k) {
      const SemiQuadNominalPhase* nominal = &nominal_phases[k];
      c.theta_references.push_back([nominal](double t, double* theta, double* theta_dot) {
        nominal->Evaluate(t, theta, theta_dot);
      });
    }
    // The double support's slot: hold the phase-3 start (its torque is not used there).
    const double theta3 = nominal_phases[2].theta_start();
    c.theta_references.push_back([theta3](double, double* theta, double* theta_dot) {
      *theta = theta3;
      *theta_dot = 0.0;
    });
    if (options.feedforward) {
      for (int k = 0; k < 5; ++k) {
        const SemiQuadNominalPhase* nominal = &nominal_phases[k == 4 ? 2 : k];
        c.feedforward.push_back(
            [nominal](double t, Eigen::VectorXd* u) { nominal->EvaluateTorque(t, u); });
      }
    }
  }
  controller_ = builder.AddNamedSystem(
      "controller", std::make_unique<VirtualConstraintController>(
                        std::move(phases), plant_->manipulator_dynamics(), c));
  double_support_ = builder.AddNamedSystem(
      "double_support", std::make_unique<models::SemiQuadDoubleSupportController>(
                            *plant_, options.double_support_kp, options.double_support_kd));
  builder.Connect(plant_->state_output_port(), controller_->state_input_port());
  builder.Connect(plant_->mode_output_port(), controller_->phase_input_port());
  if (options.law == VirtualConstraintControlLaw::kPidOnTimeReference)
    builder.Connect(plant_->mode_time_output_port(), controller_->phase_time_input_port());
  builder.Connect(plant_->state_output_port(), double_support_->state_input_port());
  builder.Connect(plant_->mode_output_port(), double_support_->mode_input_port());
  builder.Connect(plant_->mode_time_output_port(), double_support_->mode_time_input_port());
  builder.Connect(plant_->double_support_start_output_port(),
                  double_support_->double_support_start_input_port());
  builder.Connect(controller_->torque_output_port(), double_support_->single_support_torque_input_port());
  builder.Connect(plant_->manipulator_terms_output_port(),
                  double_support_->manipulator_terms_input_port());
  if (options.law == VirtualConstraintControlLaw::kComputedTorque)
    builder.Connect(plant_->manipulator_terms_output_port(),
                    controller_->manipulator_terms_input_port());
  if (!options.motors) {
    builder.Connect(double_support_->torque_output_port(), plant_->torque_input_port());
  } else {
    auto* split = builder.AddNamedSystem("torque_split",
                                         std::make_unique<Demux>(std::vector<int>{1, 1, 1, 1}));
    auto* join = builder.AddNamedSystem("motor_torques",
                                        std::make_unique<Mux>(std::vector<int>{1, 1, 1, 1}));
    builder.Connect(double_support_->torque_output_port(), split->input_port());
    for (int i = 0; i < 4; ++i) {
      const models::SemiQuadMotorSlot& slot = models::kSemiQuadMotorSlots[i];
      DcMotorParams params = models::MakeSemiQuadMotorParams(slot.kind);
      if (options.motor_torque_limit == models::SemiQuadMotorTorqueLimit::kNone)
        params.motor_torque_limit_N_m = std::numeric_limits<double>::infinity();
      auto* motor = builder.AddNamedSystem(std::string("motor_") + slot.joint,
                                           std::make_unique<DcMotor>(DcMotorCommand::kTorque, params));
      builder.Connect(split->output_port(i), motor->command_input_port());
      builder.Connect(motor->joint_torque_output_port(), join->input_port(i));
    }
    builder.Connect(join->output_port(), plant_->torque_input_port());
  }
  diagram_ = builder.Build("semiquad_walker");
}

void SemiQuadWalker::SetStateOnConstraint(Context* root, int phase, double theta,
                                          double theta_dot) const {
  const models::SemiQuadGaitPhase& data = models::GetSemiQuadGaitPhase(phase);  // throws
  Eigen::VectorXd q, dq;
  MakeSemiQuadPhaseConstraint(data).CalcConfiguration(theta, &q, &dq, nullptr);
  plant_->SetState(root, static_cast<SemiQuadWalkerMode>(phase - 1), q, dq * theta_dot);
}

}  // namespace poincare::diagrams
