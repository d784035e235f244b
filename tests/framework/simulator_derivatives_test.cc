// The Simulator's derivative path: the integrator's right-hand side as a plain function,
// the root diagram's plan called directly (and looked up again when user code drops it), and
// the root's state set by an element-wise copy.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/integrator.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/framework/simulator.h"
#include "poincare/testing/matchers.h"

namespace poincare {
namespace {

using poincare::testing::ThrowsWithMessage;

// The Van der Pol oscillator with mu = 2: nonlinear, so that any change in the arithmetic
// or the step sequence shows in the last bits.
void VanDerPol(double, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
  xdot->resize(2);
  (*xdot)[0] = x[1];
  (*xdot)[1] = 2.0 * (1.0 - x[0] * x[0]) * x[1] - x[0];
}

void VanDerPolOfData(void* calls, double t, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
  ++*static_cast<int*>(calls);
  VanDerPol(t, x, xdot);
}

TEST(IntegratorFunctionPointerTest, EveryStepAndEvaluationIsTheSameAsWithAStdFunction) {
  IntegratorOptions options;
  options.fixed_step_sec = 1e-2;
  for (IntegrationScheme scheme :
       {IntegrationScheme::kRungeKutta4, IntegrationScheme::kDormandPrince,
        IntegrationScheme::kDormandPrince853, IntegrationScheme::kRadau5}) {
    int calls = 0;
    auto by_pointer = Integrator::Make(scheme, OdeFunctionPointer{&VanDerPolOfData, &calls},
                                       options);
    auto by_function = Integrator::Make(scheme, OdeFunction(&VanDerPol), options);
    const Eigen::Vector2d x0(2.0, 0.0);
    by_pointer->Reset(0.0, x0);
    by_function->Reset(0.0, x0);
    for (int step = 0; step < 200 && by_pointer->time() < 10.0; ++step) {
      ASSERT_EQ(by_pointer->Step(10.0), StepOutcome::kAccepted) << by_pointer->name();
      ASSERT_EQ(by_function->Step(10.0), StepOutcome::kAccepted);
      ASSERT_EQ(by_pointer->time(), by_function->time()) << by_pointer->name() << " " << step;
      ASSERT_EQ(by_pointer->state(), by_function->state()) << by_pointer->name() << " " << step;
    }
    Eigen::VectorXd a, b;
    const double t = 0.5 * (by_pointer->previous_time() + by_pointer->time());
    by_pointer->Interpolate(t, &a);
    by_function->Interpolate(t, &b);
    EXPECT_EQ(a, b) << by_pointer->name();
    EXPECT_EQ(by_pointer->num_derivative_evaluations(), by_function->num_derivative_evaluations());
    EXPECT_EQ(calls, by_pointer->num_derivative_evaluations()) << by_pointer->name();
  }
}

TEST(IntegratorFunctionPointerTest, ANullFunctionIsRejected) {
  EXPECT_THAT([] { Integrator::Make(IntegrationScheme::kDormandPrince, OdeFunctionPointer{}, {}); },
              ThrowsWithMessage("Integrator::Make\\(\\): the right-hand side "
                                "\\(OdeFunctionPointer::function\\) is null"));
}

// x' = u, with a guard at x = 1 (rising) whose reset fixes u to `fixed` in the context:
// fixing an input that was connected re-resolves the context's inputs, which drops the
// root's derivative plan in the middle of the run.
class FixingRate final : public LeafSystem {
 public:
  explicit FixingRate(double fixed) {
    DeclareVectorInputPort("u", 1);
    DeclareContinuousState(Eigen::VectorXd::Zero(1), {"x"});
    DeclareGuard(
        "top", CrossingDirection::kRising,
        [](const LeafContext& c) { return c.get_continuous_state()[0] - 1.0; },
        [fixed](LeafContext* c) { c->FixInputPortValue(0, Eigen::VectorXd::Constant(1, fixed)); });
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    (*xdot)[0] = get_input_port(0).Eval(c)[0];
  }
};

// y = 1, no state.
class One final : public LeafSystem {
 public:
  One() {
    DeclareVectorOutputPort(
        "y", 1, [](const LeafContext&, Eigen::VectorXd* y) { (*y)[0] = 1.0; },
        Prerequisites::Of({}));
  }
};

std::unique_ptr<Diagram> MakeFixingDiagram() {
  DiagramBuilder builder;
  auto* one = builder.AddNamedSystem("one", std::make_unique<One>());
  auto* rate = builder.AddNamedSystem("rate", std::make_unique<FixingRate>(-1.0));
  builder.Connect(one->get_output_port(0), rate->get_input_port(0));
  return builder.Build("fixing");
}

TEST(SimulatorDerivativesTest, AResetThatFixesAnInputIsReadByTheDerivativesAfterIt) {
  // x rises at rate 1 to the guard at t = 1, where the reset fixes u = -1: x falls back at
  // rate 1, so x(2) = 0 up to the integrator's rounding (the derivatives are constant on
  // each side, which Dormand-Prince 5(4) integrates exactly but for rounding). The root's
  // plan was dropped by the reset; the run looks it up again (under AddressSanitizer a
  // stale plan is a use after free), and gives the same bits as without the plan.
  const auto diagram = MakeFixingDiagram();
  Eigen::VectorXd end[2];
  for (bool plan : {true, false}) {
    auto context = diagram->CreateDefaultContext();
    context->set_evaluation_plan_enabled(plan);
    Simulator simulator(*diagram, std::move(context));
    ASSERT_TRUE(simulator.AdvanceTo(2.0).succeeded());
    ASSERT_EQ(simulator.get_event_log().size(), 1);
    EXPECT_NEAR(simulator.get_event_log()[0].time_sec, 1.0, 1e-11);
    end[plan] = simulator.get_context().CopyContinuousStateVector();
    EXPECT_NEAR(end[plan][0], 0.0, 1e-12);
  }
  EXPECT_EQ(end[0], end[1]);
}

TEST(SimulatorDerivativesTest, AnExceptionInTheDerivativesSaysWhenAndWhere) {
  // The message the plan's step gives, prefixed with the time, as through
  // System::CalcTimeDerivatives().
  class Throwing final : public LeafSystem {
   public:
    Throwing() { DeclareContinuousState(Eigen::VectorXd::Zero(1)); }

   private:
    void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput*) const final {
      if (c.get_time() > 0.5) throw std::runtime_error("no derivative here");
    }
  };
  DiagramBuilder builder;
  builder.AddNamedSystem("thrower", std::make_unique<Throwing>());
  const auto diagram = builder.Build("root");
  Simulator simulator(*diagram);
  EXPECT_THAT([&] { simulator.AdvanceTo(1.0); },
              ThrowsWithMessage("Simulator::AdvanceTo\\(\\): at t = [0-9.e-]+ s: the time "
                                "derivatives of system 'root/thrower': no derivative here"));
}

TEST(SimulatorDerivativesTest, SettingTheRootStateFromAViewOfItselfKeepsIt) {
  const auto diagram = MakeFixingDiagram();
  auto context = diagram->CreateDefaultContext();
  context->SetContinuousStateVector(Eigen::VectorXd::Constant(1, 0.25));
  context->SetContinuousStateVector(context->get_continuous_state_vector());
  EXPECT_EQ(context->CopyContinuousStateVector()[0], 0.25);
  EXPECT_THAT([&] { context->SetContinuousStateVector(Eigen::Vector2d(1.0, 2.0)); },
              ThrowsWithMessage("system 'fixing' has 1 continuous states but the value has size 2"));
}

}  // namespace
}  // namespace poincare
