// GuardResetWrapper: forwarded ports, state and parameters; added guards and resets.
#include "poincare/systems/guard_reset_wrapper.h"

#include <cmath>

#include <gtest/gtest.h>

#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/simulator.h"
#include "poincare/testing/matchers.h"

namespace poincare {
namespace {

using poincare::testing::IsNear;
using poincare::testing::ThrowsWithMessage;

// A body in free fall, x'' = -g, with parameter "g" and output "state". Knows nothing of
// floors.
class FreeFall final : public LeafSystem {
 public:
  FreeFall() {
    DeclareContinuousState(Eigen::Vector2d(1.0, 0.0), {"x", "v"});
    DeclareNumericParameter("g", Eigen::VectorXd::Constant(1, 9.81));
    DeclareVectorOutputPort(
        "state", 2, [](const LeafContext& c, Eigen::VectorXd* y) { *y = c.get_continuous_state(); },
        Prerequisites::Of({Source::kContinuousState}), {"x", "v"});
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    (*xdot)[0] = c.get_continuous_state()[1];
    (*xdot)[1] = -c.get_numeric_parameter(0)[0];
  }
};

// x' = u, y = x + d u: one input, one output with direct feedthrough, one without.
class LeakyIntegrator final : public LeafSystem {
 public:
  LeakyIntegrator() {
    DeclareVectorInputPort("u", 1);
    DeclareContinuousState(1);
    DeclareNumericParameter("d", Eigen::VectorXd::Constant(1, 2.0));
    DeclareVectorOutputPort(
        "y", 1,
        [this](const LeafContext& c, Eigen::VectorXd* y) {
          *y = c.get_continuous_state() + c.get_numeric_parameter(0)[0] * get_input_port(0).Eval(c);
        },
        Prerequisites::Of({Source::kContinuousState, Source::kParameters}).AndInput(0));
    DeclareVectorOutputPort(
        "x", 1, [](const LeafContext& c, Eigen::VectorXd* y) { *y = c.get_continuous_state(); },
        Prerequisites::Of({Source::kContinuousState}));
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    *xdot = get_input_port(0).Eval(c);
  }
};

std::unique_ptr<GuardResetWrapper> MakeBouncingBall(double restitution) {
  return std::make_unique<GuardResetWrapper>(
      std::make_unique<FreeFall>(),
      std::vector<GuardResetWrapper::GuardSpec>{
          {.name = "floor",
           .direction = CrossingDirection::kFalling,
           .function = [](const LeafContext& c) { return c.get_continuous_state()[0]; },
           .reset = [restitution](LeafContext* c) {
             c->GetMutableContinuousState()[1] *= -restitution;
           }}});
}

SimulatorOptions TightOptions() {
  SimulatorOptions options;
  options.integrator.relative_tolerance = 1e-12;
  options.integrator.absolute_tolerance = 1e-12;
  options.event_time_tolerance_sec = 1e-12;
  return options;
}

TEST(GuardResetWrapperTest, WrappedFreeFallBouncesAtClosedFormTimes) {
  auto ball = MakeBouncingBall(1.0);
  Simulator simulator(*ball, TightOptions());
  simulator.AdvanceTo(5.0);
  const auto impacts = simulator.get_event_log().Filter("floor");
  // From rest at 1 m: impacts at t1 (2k + 1), t1 = sqrt(2 / g).
  const double t1 = std::sqrt(2.0 / 9.81);
  ASSERT_GE(impacts.size(), 5u);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(impacts[k].time_sec, t1 * (2 * k + 1), 1e-10);
}

TEST(GuardResetWrapperTest, DefaultDirectionGuardWithABounceFiresOncePerImpact) {
  // GuardSpec's direction defaults to kBoth; the bounce reverses the motion at the surface.
  auto ball = std::make_unique<GuardResetWrapper>(
      std::make_unique<FreeFall>(),
      std::vector<GuardResetWrapper::GuardSpec>{
          {.name = "floor",
           .function = [](const LeafContext& c) { return c.get_continuous_state()[0]; },
           .reset = [](LeafContext* c) { c->GetMutableContinuousState()[1] *= -0.9; }}});
  Simulator simulator(*ball, TightOptions());
  ASSERT_TRUE(simulator.AdvanceTo(2.0).succeeded());
  // From rest at 1 m, e = 0.9: impacts at t1, t1 (1 + 2e), t1 (1 + 2e + 2e^2), t1 = sqrt(2/g).
  const double t1 = std::sqrt(2.0 / 9.81);
  const auto impacts = simulator.get_event_log().Filter("floor");
  ASSERT_EQ(impacts.size(), 3u);
  EXPECT_NEAR(impacts[0].time_sec, t1, 1e-10);
  EXPECT_NEAR(impacts[1].time_sec, t1 * 2.8, 1e-10);
  EXPECT_NEAR(impacts[2].time_sec, t1 * 4.42, 1e-10);
}

TEST(GuardResetWrapperTest, ResetChangesTheWrappedState) {
  auto ball = MakeBouncingBall(0.5);
  Simulator simulator(*ball, TightOptions());
  simulator.StopAtGuard("floor");
  simulator.AdvanceTo(5.0);
  const auto& e = simulator.get_event_log()[0];
  EXPECT_NEAR(e.state_after[1], -0.5 * e.state_before[1], 1e-15);
  // The forwarded output sees the reset state.
  EXPECT_THAT(ball->GetOutputPort("state").Eval(simulator.get_context()),
              IsNear(e.state_after, 1e-15));
}

TEST(GuardResetWrapperTest, ForwardsStateParametersAndPorts) {
  auto ball = MakeBouncingBall(1.0);
  EXPECT_EQ(ball->num_continuous_states(), 2);
  EXPECT_EQ(ball->continuous_state_names()[1], "v");
  EXPECT_EQ(ball->get_numeric_parameter_name(0), "g");
  EXPECT_TRUE(ball->HasOutputPort("state"));
  // A parameter changed in the wrapper's context reaches the wrapped dynamics.
  auto context = ball->CreateDefaultContext();
  static_cast<LeafContext&>(*context).SetNumericParameter(0, Eigen::VectorXd::Constant(1, 2.0));
  Eigen::VectorXd xdot;
  ball->CalcTimeDerivatives(*context, &xdot);
  EXPECT_THAT(xdot, IsNear(Eigen::Vector2d(0.0, -2.0), 0.0));
}

TEST(GuardResetWrapperTest, KeepsTheWrappedDirectFeedthrough) {
  GuardResetWrapper wrapper(std::make_unique<LeakyIntegrator>(), {});
  EXPECT_TRUE(wrapper.HasDirectFeedthrough(0, 0));   // y = x + d u
  EXPECT_FALSE(wrapper.HasDirectFeedthrough(0, 1));  // x
  auto context = wrapper.CreateDefaultContext();
  context->FixInputPortValue(0, Eigen::VectorXd::Constant(1, 3.0));
  static_cast<LeafContext&>(*context).SetContinuousState(Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_EQ(wrapper.get_output_port(0).Eval(*context)[0], 7.0);  // 1 + 2 * 3
  Eigen::VectorXd xdot;
  wrapper.CalcTimeDerivatives(*context, &xdot);
  EXPECT_EQ(xdot[0], 3.0);
}

TEST(GuardResetWrapperTest, ClonedContextsAreIndependent) {
  auto ball = MakeBouncingBall(1.0);
  auto a = ball->CreateDefaultContext();
  auto b = a->Clone();
  static_cast<LeafContext&>(*b).SetContinuousState(Eigen::Vector2d(3.0, 1.0));
  EXPECT_EQ(ball->GetOutputPort("state").Eval(*a)[0], 1.0);
  EXPECT_EQ(ball->GetOutputPort("state").Eval(*b)[0], 3.0);
  EXPECT_EQ(ball->GetOutputPort("state").Eval(*a)[0], 1.0);
}

TEST(GuardResetWrapperTest, TheWrappedContextIsScratchNotState) {
  // The wrapped system's context is a per-context workspace, not state: the wrapper has no
  // abstract state, so it is itself purely continuous and can be wrapped again.
  auto ball = MakeBouncingBall(1.0);
  EXPECT_EQ(ball->num_abstract_states(), 0);
  GuardResetWrapper outer(
      std::make_unique<GuardResetWrapper>(std::make_unique<FreeFall>(),
                                          std::vector<GuardResetWrapper::GuardSpec>{}),
      {});
  auto context = outer.CreateDefaultContext();
  Eigen::VectorXd xdot(2);
  outer.CalcTimeDerivatives(*context, &xdot);
  EXPECT_THAT(xdot, IsNear(Eigen::Vector2d(0.0, -9.81), 0.0));  // (x', v') = (v, -g) at rest
}

TEST(GuardResetWrapperTest, WorksInsideADiagram) {
  DiagramBuilder builder;
  auto* ball = builder.AddNamedSystem("ball", MakeBouncingBall(1.0));
  builder.ExportOutput(ball->GetOutputPort("state"), "state");
  auto diagram = builder.Build("room");
  Simulator simulator(*diagram, TightOptions());
  simulator.StopAtGuard("ball/floor");
  EXPECT_EQ(simulator.AdvanceTo(5.0).reason(), SimulatorStatus::Reason::kReachedGuard);
}

// A continuous system that also keeps an abstract state (a log, a flag).
class WithAbstractState final : public LeafSystem {
 public:
  WithAbstractState() {
    DeclareContinuousState(1);
    DeclareAbstractState(0);
  }
};

TEST(GuardResetWrapperTest, RejectsSystemsThatAreNotPurelyContinuous) {
  EXPECT_THAT([] { GuardResetWrapper wrapper(std::make_unique<WithAbstractState>(), {}); },
              ThrowsWithMessage("has 0 discrete-state groups, 1 abstract states, 0 guards"));
  EXPECT_THAT([] { GuardResetWrapper twice(MakeBouncingBall(1.0), {}); },
              ThrowsWithMessage("has 0 discrete-state groups, 0 abstract states, 1 guards"));
  EXPECT_THAT([] { GuardResetWrapper none(nullptr, {}); },
              ThrowsWithMessage("the wrapped system is null"));
}

}  // namespace
}  // namespace poincare
