// VirtualConstraintController (systems/virtual_constraint_controller.h): on an acrobot (a
// hand-written 2-link plant with one actuator at the elbow), computed torque makes
// y = q2 - phi(q1) obey y'' + Kd y' + Kp y = 0 exactly, so y decays at the rate Kd / 2 of
// the closed form; PID torques as in the second seed's Appendix A.3; own phase logic and a
// phase input; ports, feedthrough and errors.

#include "poincare/systems/virtual_constraint_controller.h"

#include <cmath>
#include <memory>
#include <numbers>

#include <Eigen/Dense>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/simulator.h"
#include "poincare/systems/manipulator_terms.h"
#include "common/acrobot.h"
#include "poincare/testing/matchers.h"

namespace poincare {
namespace {

using poincare::testing::IsNear;
using poincare::testing::ThrowsWithMessage;

using test::Acrobot;  // tests/common/acrobot.h
using test::AcrobotPlant;

VirtualConstraint MakeCubicConstraint() {
  const double a = -std::numbers::pi / 2 - 1.0, b = -std::numbers::pi / 2 + 1.0;
  return VirtualConstraint::MakeWithThetaCoordinate(
      2, 0, {ConstraintCurve::Bezier(a, b, {0.3, 0.1, 0.5, 0.2})});
}

VirtualConstraint MakeConstantConstraint(double q2) {
  return VirtualConstraint::MakeWithThetaCoordinate(2, 0, {ConstraintCurve::Polynomial(0.0, {q2})});
}

struct ClosedLoop {
  std::unique_ptr<Diagram> diagram;
  AcrobotPlant* plant = nullptr;
  VirtualConstraintController* controller = nullptr;
};

ClosedLoop MakeClosedLoop(const Acrobot& a, std::vector<VirtualConstraint> phases,
                          VirtualConstraintControllerOptions options) {
  DiagramBuilder builder;
  ClosedLoop loop;
  loop.plant = builder.AddNamedSystem("acrobot", std::make_unique<AcrobotPlant>(a));
  loop.controller = builder.AddNamedSystem(
      "controller",
      std::make_unique<VirtualConstraintController>(std::move(phases), a.MakeDynamics(), options));
  builder.Connect(loop.plant->GetOutputPort("state"), loop.controller->state_input_port());
  builder.Connect(loop.controller->torque_output_port(), loop.plant->GetInputPort("torque"));
  loop.diagram = builder.Build("closed_loop");
  return loop;
}

TEST(VirtualConstraintControllerTest, ComputedTorqueGivesTheClosedFormDecayOfY) {
  // Kp = 25, Kd = 6: y'' + 6 y' + 25 y = 0, roots -3 +- 4i, so
  //   y(t) = e^(-3t) (y0 cos 4t + (y0' + 3 y0)/4 sin 4t)
  // and r(t) = sqrt(y^2 + ((y' + 3 y)/4)^2) = e^(-3t) r(0) exactly: the decay rate is Kd/2.
  const Acrobot a;
  const VirtualConstraint c = MakeCubicConstraint();
  VirtualConstraintControllerOptions options;
  options.kp_default = 25.0;
  options.kd_default = 6.0;
  ClosedLoop loop = MakeClosedLoop(a, {c}, options);
  const double theta0 = -std::numbers::pi / 2 - 0.3, theta_dot0 = 0.5;
  const double y0 = 0.2, y_dot0 = -0.4;
  double phi, dphi;
  c.curves()[0].CalcValueAndDerivatives(theta0, &phi, &dphi, nullptr);
  auto context = loop.diagram->CreateDefaultContext();
  context->GetMutableLeafContext(0).SetContinuousState(
      Eigen::Vector4d(theta0, phi + y0, theta_dot0, dphi * theta_dot0 + y_dot0));
  Simulator simulator(*loop.diagram, std::move(context),
                      {.integrator = {.relative_tolerance = 1e-12, .absolute_tolerance = 1e-12},
                       .log_period_sec = 0.01});
  const int log = simulator.AddLoggedPort(loop.controller->output_output_port());
  ASSERT_TRUE(simulator.AdvanceTo(3.0).succeeded());
  const SignalLog& y_log = simulator.get_signal_log(log);
  ASSERT_GT(y_log.num_samples(), 250);
  double worst = 0.0;
  for (int k = 0; k < y_log.num_samples(); ++k) {
    const double t = y_log.times()[k];
    const double expected = std::exp(-3 * t) * (y0 * std::cos(4 * t) + (y_dot0 + 3 * y0) / 4 * std::sin(4 * t));
    worst = std::max(worst, std::abs(y_log.sample(k)[0] - expected));
  }
  // The integrator's tolerance is 1e-12 on a state of size ~1: the error stays near 1e-10.
  EXPECT_LT(worst, 1e-8);
  const Eigen::VectorXd& end = y_log.sample(y_log.num_samples() - 1);
  const double t_end = y_log.times().back();
  const double r0 = std::hypot(y0, (y_dot0 + 3 * y0) / 4);
  const double r_end = std::hypot(end[0], (end[1] + 3 * end[0]) / 4);
  const double measured_rate = -std::log(r_end / r0) / t_end;
  EXPECT_NEAR(measured_rate, 3.0, 1e-5);  // Kd / 2 = 3 [1/s]; r_end ~ 1e-4 r0
}

TEST(VirtualConstraintControllerTest, ComputedTorqueHoldsTheConstraintInvariant) {
  // Started on the constraint, y stays zero (the reduced dynamics (2.5) then govern q1).
  const Acrobot a;
  const VirtualConstraint c = MakeCubicConstraint();
  ClosedLoop loop = MakeClosedLoop(a, {c}, {});
  Eigen::VectorXd q, dq;
  c.CalcConfiguration(-std::numbers::pi / 2 - 0.4, &q, &dq, nullptr);
  auto context = loop.diagram->CreateDefaultContext();
  context->GetMutableLeafContext(0).SetContinuousState(
      (Eigen::Vector4d() << q, dq * 0.3).finished());
  Simulator simulator(*loop.diagram, std::move(context),
                      {.integrator = {.relative_tolerance = 1e-12, .absolute_tolerance = 1e-12}});
  ASSERT_TRUE(simulator.AdvanceTo(2.0).succeeded());
  const Eigen::VectorXd& out =
      loop.controller->output_output_port().Eval(loop.diagram->GetSubsystemContext(
          *loop.controller, simulator.get_context()));
  EXPECT_THAT(out, IsNear(Eigen::Vector2d::Zero(), 1e-9));
}

TEST(VirtualConstraintControllerTest, PidTorqueIsAppendixA3OnTheOutput) {
  // u = -(P y + I int y + D y') with P = 800, I = 0.1, D = 10 (Appendix A.3).
  const Acrobot a;
  VirtualConstraintControllerOptions options;
  options.law = VirtualConstraintControlLaw::kPid;
  options.kp_default = 800.0;
  options.ki_default = 0.1;
  options.kd_default = 10.0;
  ManipulatorDynamics only_b;
  only_b.num_positions = 2;
  only_b.actuation_matrix = Eigen::Vector2d(0.0, 1.0);
  const VirtualConstraintController controller({MakeConstantConstraint(0.25)}, only_b, options);
  auto context = controller.CreateDefaultContext();
  context->FixInputPortValue(0, Eigen::Vector4d(-1.0, 0.3, 0.4, -0.2));  // y = 0.05, y' = -0.2
  context->SetContinuousStateVector(Eigen::VectorXd::Constant(1, 2.0));   // int y = 2
  EXPECT_NEAR(controller.torque_output_port().Eval(*context)[0],
              -(800 * 0.05 + 0.1 * 2.0 + 10 * -0.2), 1e-12);
  Eigen::VectorXd ydot_int;
  controller.CalcTimeDerivatives(*context, &ydot_int);
  EXPECT_NEAR(ydot_int[0], 0.05, 1e-15);  // d/dt int y = y
}

TEST(VirtualConstraintControllerTest, OwnPhaseLogicSwitchesConstraintAndResetsIntegral) {
  // Phase 0 holds q2 = 0, phase 1 holds q2 = 0.3; the switch fires when q1 rises through
  // -pi/2 (the link swings past the bottom).
  const Acrobot a;
  VirtualConstraintControllerOptions options;
  options.ki_default = 1.0;
  options.transitions.push_back(
      {.name = "past_bottom",
       .from_phase = 0,
       .to_phase = 1,
       .switching_function = [](const Eigen::VectorXd& q,
                                const Eigen::VectorXd&) { return q[0] + std::numbers::pi / 2; },
       .direction = CrossingDirection::kRising,
       .reset_integral = true});
  ClosedLoop loop =
      MakeClosedLoop(a, {MakeConstantConstraint(0.0), MakeConstantConstraint(0.3)}, options);
  auto context = loop.diagram->CreateDefaultContext();
  context->GetMutableLeafContext(0).SetContinuousState(
      Eigen::Vector4d(-std::numbers::pi / 2 - 0.5, 0.0, 0.0, 0.0));
  Simulator simulator(*loop.diagram, std::move(context));
  simulator.StopAtGuard("past_bottom");
  ASSERT_EQ(simulator.AdvanceTo(5.0).reason(), SimulatorStatus::Reason::kReachedGuard);
  EXPECT_EQ(loop.controller->GetPhase(simulator.get_context()), 1);
  const Context& cc = loop.diagram->GetSubsystemContext(*loop.controller, simulator.get_context());
  EXPECT_EQ(cc.CopyContinuousStateVector()[0], 0.0);  // integral reset
  // Now y = q2 - 0.3 = -0.3 (q2 was held at 0).
  EXPECT_NEAR(loop.controller->output_output_port().Eval(cc)[0], -0.3, 1e-8);
  EXPECT_EQ(loop.controller->phase_output_port().Eval(cc)[0], 1.0);
}

TEST(VirtualConstraintControllerTest, PhaseInputSelectsTheConstraint) {
  const Acrobot a;
  VirtualConstraintControllerOptions options;
  options.phase_source = VirtualConstraintPhaseSource::kInputPort;
  const VirtualConstraintController controller(
      {MakeConstantConstraint(0.0), MakeConstantConstraint(0.3)}, a.MakeDynamics(), options);
  auto context = controller.CreateDefaultContext();
  context->FixInputPortValue(0, Eigen::Vector4d(-1.0, 0.5, 0.0, 0.0));
  context->FixInputPortValue(controller.phase_input_port().get_index(),
                             Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_NEAR(controller.output_output_port().Eval(*context)[0], 0.2, 1e-15);
  context->FixInputPortValue(1, Eigen::VectorXd::Constant(1, 0.0));
  EXPECT_NEAR(controller.output_output_port().Eval(*context)[0], 0.5, 1e-15);
  context->FixInputPortValue(1, Eigen::VectorXd::Constant(1, 2.0));
  EXPECT_THAT([&] { controller.output_output_port().Eval(*context); },
              ThrowsWithMessage("has phase value 2; expected an index 0 .. 1"));
  EXPECT_THAT([&] { controller.SetPhase(context.get(), 0); },
              ThrowsWithMessage("reads its phase from its 'phase' input"));
}

TEST(VirtualConstraintControllerTest, TorqueDependsDirectlyOnStateAndPortsAreNamed) {
  const Acrobot a;
  const VirtualConstraintController controller({MakeCubicConstraint()}, a.MakeDynamics());
  EXPECT_TRUE(controller.HasDirectFeedthrough(0, 0));
  EXPECT_EQ(controller.state_input_port().get_name(), "state");
  EXPECT_EQ(controller.torque_output_port().get_name(), "torque");
  EXPECT_EQ(controller.torque_output_port().size(), 1);
  EXPECT_EQ(controller.output_output_port().size(), 2);
  EXPECT_THAT([&] { controller.phase_input_port(); }, ThrowsWithMessage("has no 'phase' input"));
}

TEST(VirtualConstraintControllerTest, ConstructorRejectsWhatCannotWork) {
  const Acrobot a;
  VirtualConstraintControllerOptions pid;
  pid.law = VirtualConstraintControlLaw::kPid;
  // A pendubot (shoulder actuated) cannot drive q2 = phi(q1) by PID on the elbow.
  EXPECT_THAT(
      [&] { VirtualConstraintController({MakeCubicConstraint()}, a.MakeDynamics({1.0, 0.0}), pid); },
      ThrowsWithMessage("S B \\(1 x 1\\) is not invertible"));
  EXPECT_THAT([&] { VirtualConstraintController({}, a.MakeDynamics()); },
              ThrowsWithMessage("no phase"));
  VirtualConstraintControllerOptions bad_gain;
  bad_gain.kp = Eigen::Vector3d::Ones();
  EXPECT_THAT([&] { VirtualConstraintController({MakeCubicConstraint()}, a.MakeDynamics(), bad_gain); },
              ThrowsWithMessage("kp has dim 3; expected n - 1 = 1"));
  ManipulatorDynamics no_mass = a.MakeDynamics();
  no_mass.calc_mass_matrix = nullptr;
  EXPECT_THAT([&] { VirtualConstraintController({MakeCubicConstraint()}, no_mass); },
              ThrowsWithMessage("calc_mass_matrix is not set"));
}

// ---------------------------------------------------------------------------------------
// M, C v and G from an input (the plant's manipulator_terms output).

// The acrobot's terms at (q, v) from its functions, factored as the controller does.
ManipulatorTerms AcrobotTerms(const ManipulatorDynamics& d, const Eigen::VectorXd& q,
                              const Eigen::VectorXd& v) {
  ManipulatorTerms terms;
  d.calc_mass_matrix(q, &terms.mass_matrix);
  d.calc_bias_term(q, v, &terms.bias_term);
  d.calc_gravity_term(q, &terms.gravity_term);
  terms.mass_matrix_ldlt.compute(terms.mass_matrix);
  return terms;
}

// The torque of `controller` at (q, v), with `terms` on its manipulator_terms input if given.
Eigen::VectorXd TorqueAt(const VirtualConstraintController& controller, const Eigen::Vector2d& q,
                         const Eigen::Vector2d& v, const ManipulatorTerms* terms) {
  auto context = controller.CreateDefaultContext();
  context->FixInputPortValue(0, (Eigen::Vector4d() << q, v).finished());
  if (terms != nullptr)
    context->FixInputPortAbstractValue(controller.manipulator_terms_input_port().get_index(),
                                       *terms);
  return controller.torque_output_port().Eval(*context);
}

TEST(VirtualConstraintControllerTest, TermsInputGivesTheTorqueOfTheFunctionsToTheBit) {
  const Acrobot a;
  VirtualConstraintControllerOptions options;
  options.manipulator_terms_input = true;
  ManipulatorDynamics counted = a.MakeDynamics();
  auto calls = std::make_shared<int>(0);
  const ManipulatorDynamics::MassMatrixFunction mass = counted.calc_mass_matrix;
  counted.calc_mass_matrix = [mass, calls](const Eigen::Ref<const Eigen::VectorXd>& q,
                                           Eigen::MatrixXd* M) {
    ++*calls;
    mass(q, M);
  };
  const VirtualConstraintController with_input({MakeCubicConstraint()}, counted, options);
  const VirtualConstraintController with_functions({MakeCubicConstraint()}, a.MakeDynamics());
  const Eigen::Vector2d q(-std::numbers::pi / 2 - 0.3, 0.4), v(0.5, -0.2);
  const ManipulatorTerms terms = AcrobotTerms(a.MakeDynamics(), q, v);
  // The same M, C v, G and the same LDLT of M: the same torque, not just a close one.
  EXPECT_THAT(TorqueAt(with_input, q, v, &terms),
              IsNear(TorqueAt(with_functions, q, v, nullptr), 0.0));
  EXPECT_EQ(*calls, 0);  // the port read the input, not the plant's functions
  EXPECT_TRUE(with_input.HasDirectFeedthrough(
      with_input.manipulator_terms_input_port().get_index(),
      with_input.torque_output_port().get_index()));
}

TEST(VirtualConstraintControllerTest, TermsInputNeedsOnlyTheSizesAndTheActuationMatrix) {
  const Acrobot a;
  ManipulatorDynamics sizes_only;  // no functions: the terms come from the input
  sizes_only.num_positions = 2;
  sizes_only.actuation_matrix = Eigen::Vector2d(0.0, 1.0);
  VirtualConstraintControllerOptions options;
  options.manipulator_terms_input = true;
  const VirtualConstraintController controller({MakeCubicConstraint()}, sizes_only, options);
  const VirtualConstraintController reference({MakeCubicConstraint()}, a.MakeDynamics());
  const Eigen::Vector2d q(-1.2, 0.3), v(0.2, 0.1);
  const ManipulatorTerms terms = AcrobotTerms(a.MakeDynamics(), q, v);
  EXPECT_THAT(TorqueAt(controller, q, v, &terms), IsNear(TorqueAt(reference, q, v, nullptr), 0.0));
  // Without a context there is no input to read.
  Eigen::VectorXd u;
  EXPECT_THAT([&] {
    controller.CalcTorque(0, 0.0, q, v, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1),
                          Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1), &u);
  }, ThrowsWithMessage("cannot compute them without a context: calc_mass_matrix is not set"));
}

TEST(VirtualConstraintControllerTest, TermsInputOfTheWrongSizeIsAClearError) {
  const Acrobot a;
  VirtualConstraintControllerOptions options;
  options.manipulator_terms_input = true;
  const VirtualConstraintController controller({MakeCubicConstraint()}, a.MakeDynamics(), options);
  auto context = controller.CreateDefaultContext();
  context->FixInputPortValue(0, Eigen::Vector4d(-1.0, 0.4, 0.5, -0.2));
  context->FixInputPortAbstractValue(controller.manipulator_terms_input_port().get_index(),
                                     ManipulatorTerms{});
  EXPECT_THAT([&] { controller.torque_output_port().Eval(*context); },
              ThrowsWithMessage("the manipulator_terms input has M 0 x 0, C v of dim 0 and G of "
                                "dim 0; expected n = 2"));
}

TEST(VirtualConstraintControllerTest, TermsInputIsOnlyForComputedTorque) {
  const Acrobot a;
  VirtualConstraintControllerOptions options;
  options.law = VirtualConstraintControlLaw::kPid;
  options.manipulator_terms_input = true;
  EXPECT_THAT([&] { VirtualConstraintController({MakeCubicConstraint()}, a.MakeDynamics(), options); },
              ThrowsWithMessage("only computed torque reads M, C v and G"));
  const VirtualConstraintController without({MakeCubicConstraint()}, a.MakeDynamics());
  EXPECT_THAT([&] { without.manipulator_terms_input_port(); },
              ThrowsWithMessage("has no 'manipulator_terms' input"));
}

}  // namespace
}  // namespace poincare
