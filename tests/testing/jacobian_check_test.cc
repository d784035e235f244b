// The Jacobian checks: analytic derivatives against central differences.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/framework/leaf_context.h"
#include "poincare/testing/jacobian_checks.h"
#include "poincare/testing/matchers.h"
#include "toolkit_test_systems.h"

namespace poincare {
namespace {

using poincare::testing::CheckFlowJacobian;
using poincare::testing::CheckInputJacobian;
using poincare::testing::CheckResetJacobian;
using poincare::testing::CheckStateJacobian;
using poincare::testing::FailsWithMessage;
using test::kGravity;

std::unique_ptr<Context> PendulumContext(const System& pendulum) {
  std::unique_ptr<Context> context = pendulum.CreateDefaultContext();
  context->FixInputPortValue(0, Eigen::VectorXd::Constant(1, 0.2));
  context->SetContinuousStateVector(Eigen::Vector2d(0.3, -0.2));
  return context;
}

TEST(JacobianCheckTest, CorrectStateJacobianFromTheMixinPasses) {
  test::Pendulum pendulum;
  EXPECT_TRUE(CheckStateJacobian(pendulum, *PendulumContext(pendulum)));
}

TEST(JacobianCheckTest, WrongStateJacobianFailsNamingTheElementAndBothValues) {
  test::Pendulum pendulum(/*wrong_jacobian=*/true);
  pendulum.set_name("pendulum");
  // d omega' / d theta = -(g / l) cos(0.3) = -9.3719 at l = 1 m; the broken one has +9.3719.
  EXPECT_THAT(CheckStateJacobian(pendulum, *PendulumContext(pendulum)),
              FailsWithMessage("CheckStateJacobian\\(\\): the state Jacobian df/dx of system "
                               "'pendulum' disagrees with central differences at point 0 \\(the "
                               "given context; t = 0 s, x = \\[0.3, -0.2\\]\\): worst element "
                               "\\(1, 0\\), d xdot\\[1\\] \\('pendulum/omega'\\) / d x\\[0\\] "
                               "\\('pendulum/theta'\\), is 9.37"));
}

TEST(JacobianCheckTest, SystemWithoutTheMixinFailsSayingHowToProvideOne) {
  test::Ball ball;
  ball.set_name("ball");
  EXPECT_THAT(CheckStateJacobian(ball, *ball.CreateDefaultContext()),
              FailsWithMessage("system 'ball' does not derive from "
                               "poincare::testing::ProvidesStateJacobian"));
}

TEST(JacobianCheckTest, StateJacobianAsAFunctionIsCheckedAtRandomPointsToo) {
  test::Pendulum pendulum;
  // Right at the given point (theta = 0.3) only: cos(theta) frozen at cos(0.3).
  auto frozen = [](const Context&, Eigen::MatrixXd* j) {
    *j << 0.0, 1.0, -kGravity * std::cos(0.3), 0.0;
  };
  EXPECT_THAT(CheckStateJacobian(pendulum, *PendulumContext(pendulum), frozen),
              FailsWithMessage("at random point 1 \\(t = 0 s, x = "));
}

TEST(JacobianCheckTest, InputJacobianOfTheTorque) {
  test::Pendulum pendulum;
  // d theta'' / d tau = 1 / l^2 = 1 at l = 1 m.
  auto correct = [](const Context&, Eigen::MatrixXd* j) { *j << 0.0, 1.0; };
  auto wrong = [](const Context&, Eigen::MatrixXd* j) { *j << 0.0, 2.0; };
  EXPECT_TRUE(CheckInputJacobian(pendulum, *PendulumContext(pendulum), "torque", correct));
  EXPECT_THAT(CheckInputJacobian(pendulum, *PendulumContext(pendulum), "torque", wrong),
              FailsWithMessage("d xdot\\[1\\] .* / d u\\[0\\] \\('torque\\[0\\]'\\), is 2 "
                               "analytic vs 0.99999.* numeric"));
}

TEST(JacobianCheckTest, ResetJacobianOfABounce) {
  test::Ball ball;
  std::unique_ptr<Context> context = ball.CreateDefaultContext();
  context->SetContinuousStateVector(Eigen::Vector2d(0.0, -3.0));
  // x+ = (y, -e v) with e = 0.9.
  auto correct = [](const Context&, Eigen::MatrixXd* j) { *j << 1.0, 0.0, 0.0, -0.9; };
  auto wrong = [](const Context&, Eigen::MatrixXd* j) { *j << 1.0, 0.0, 0.0, 0.9; };
  EXPECT_TRUE(CheckResetJacobian(ball, *context, "floor", correct));
  EXPECT_THAT(CheckResetJacobian(ball, *context, "floor", wrong),
              FailsWithMessage("the Jacobian of the reset of guard 'floor' .* disagrees"));
}

TEST(JacobianCheckTest, FlowJacobianFromVariationalEquationsOfALinearSystem) {
  // x' = -x for ScaledSum's state: Phi(T) = exp(-T).
  test::ScaledSum system(true);
  std::unique_ptr<Context> context = system.CreateDefaultContext();
  context->FixInputPortValue(0, Eigen::VectorXd::Zero(1));
  auto correct = [](const Context&, double t, Eigen::MatrixXd* j) { (*j)(0, 0) = std::exp(-t); };
  auto wrong = [](const Context&, double t, Eigen::MatrixXd* j) { (*j)(0, 0) = std::exp(t); };
  EXPECT_TRUE(CheckFlowJacobian(system, *context, 0.5, correct));
  EXPECT_THAT(CheckFlowJacobian(system, *context, 0.5, wrong),
              FailsWithMessage("the flow Jacobian dx\\(t0 \\+ 0.5 s\\)/dx\\(t0\\)"));
}

TEST(JacobianCheckTest, JacobianOfTheWrongShapeIsReported) {
  test::Pendulum pendulum;
  auto shape = [](const Context&, Eigen::MatrixXd* j) { *j = Eigen::MatrixXd::Zero(3, 2); };
  EXPECT_THAT(CheckStateJacobian(pendulum, *PendulumContext(pendulum), shape),
              FailsWithMessage("is 3 x 2 at .*, expected 2 x 2"));
}

}  // namespace
}  // namespace poincare
