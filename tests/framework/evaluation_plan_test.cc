// The flattened evaluation plan of a diagram's time derivatives: kernels called directly
// in topological order, the same bits as on-demand evaluation, with or without caching.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/diagram_context.h"
#include "poincare/framework/evaluation_plan.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/framework/simulator.h"
#include "poincare/systems/adder.h"
#include "poincare/systems/gain.h"
#include "poincare/systems/integrator_system.h"
#include "poincare/systems/linear_system.h"
#include "poincare/systems/mux.h"
#include "poincare/testing/consistency_checks.h"

namespace poincare {
namespace {

// x' = -x + k u with y = x, written as kernels; or, with `virtual_derivative`, the same
// derivative through DoCalcTimeDerivatives() and the input's Eval().
class Lag final : public LeafSystem {
 public:
  Lag(double k, bool virtual_derivative) : k_(k), virtual_(virtual_derivative) {
    DeclareVectorInputPort("u", 1);
    DeclareContinuousState(Eigen::VectorXd::Constant(1, 0.5 + k));
    DeclareVectorOutputPort(
        "y", 1,
        [](const LeafSystem&, const LeafContext& c, const double* const*, double* y) {
          y[0] = std::sin(c.get_continuous_state()[0]);  // inexact, so a wrong order shows
        },
        Prerequisites::Of({Source::kContinuousState}));
    if (!virtual_) DeclareDerivativeKernel(&Lag::Kernel);
  }

 private:
  static void Kernel(const LeafSystem& system, const LeafContext& c, const double* const* u,
                     double* xdot) {
    xdot[0] = -c.get_continuous_state()[0] + static_cast<const Lag&>(system).k_ * u[0][0];
  }
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    if (!virtual_) return LeafSystem::DoCalcTimeDerivatives(c, xdot);
    (*xdot)[0] = -c.get_continuous_state()[0] + k_ * get_input_port(0).Eval(c)[0];
  }
  double k_;
  bool virtual_;
};

// A chain source -> gain -> lag0 -> adder(lag0, lag0) -> lag1 -> ... of n lags, the even
// ones with kernels, the odd ones virtual (when `mixed`).
std::unique_ptr<Diagram> MakeChain(int n, bool mixed) {
  DiagramBuilder builder;
  auto* source = builder.AddNamedSystem("source", std::make_unique<IntegratorSystem>(1));
  auto* gain = builder.AddNamedSystem("gain", std::make_unique<Gain>(0.75, 1));
  builder.Connect(source->get_output_port(0), gain->get_input_port(0));
  const OutputPort* previous = &gain->get_output_port(0);
  for (int i = 0; i < n; ++i) {
    auto* lag = builder.AddNamedSystem("lag" + std::to_string(i),
                                       std::make_unique<Lag>(0.3 + 0.1 * i, mixed && i % 2 == 1));
    builder.Connect(*previous, lag->get_input_port(0));
    auto* adder = builder.AddNamedSystem("sum" + std::to_string(i), std::make_unique<Adder>(2, 1));
    builder.Connect(lag->get_output_port(0), adder->get_input_port(0));
    builder.Connect(lag->get_output_port(0), adder->get_input_port(1));
    previous = &adder->get_output_port(0);
  }
  builder.Connect(*previous, source->get_input_port(0));  // closes the loop through the states
  return builder.Build("chain");
}

// x' = -x + u with y = tanh(x) through a calc function (no kernel) that assigns a new
// vector to its value, which moves the value's elements to another allocation each time.
class MovingOutput final : public LeafSystem {
 public:
  MovingOutput() {
    DeclareVectorInputPort("u", 1);
    DeclareContinuousState(Eigen::VectorXd::Constant(1, 0.2));
    DeclareVectorOutputPort(
        "y", 1,
        [](const LeafContext& c, Eigen::VectorXd* y) {
          Eigen::VectorXd fresh(1);
          fresh[0] = std::tanh(c.get_continuous_state()[0]);
          *y = std::move(fresh);  // Eigen's move assignment swaps the allocations
        },
        Prerequisites::Of({Source::kContinuousState}));
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    (*xdot)[0] = -c.get_continuous_state()[0] + get_input_port(0).Eval(c)[0];
  }
};

// x' = 1 through a derivative kernel, and an override of DoCalcTimeDerivatives() that would
// give 2: the kernel is the derivatives on every path, and the override is not called.
class KernelAndOverride final : public LeafSystem {
 public:
  KernelAndOverride() {
    DeclareContinuousState(Eigen::VectorXd::Zero(1));
    DeclareDerivativeKernel(
        [](const LeafSystem&, const LeafContext&, const double* const*, double* xdot) {
          xdot[0] = 1.0;
        });
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext&, DerivativeOutput* xdot) const final {
    (*xdot)[0] = 2.0;
  }
};

// A ring of n oscillators (LinearSystem and Mux), as tests/benchmarks/peers' ring.
std::unique_ptr<Diagram> MakeRing(int n) {
  DiagramBuilder builder;
  Eigen::Matrix2d A, B;
  A << 0.0, 1.0, -2.0, -0.05;
  B << 0.0, 0.0, 0.5, 0.5;
  Eigen::MatrixXd C(1, 2), D = Eigen::MatrixXd::Zero(1, 2);
  C << 1.0, 0.0;
  std::vector<LinearSystem*> oscillators;
  std::vector<Mux*> muxes;
  for (int i = 0; i < n; ++i) {
    auto oscillator = std::make_unique<LinearSystem>(A, B, C, D);
    oscillator->set_default_state(Eigen::Vector2d(1.0 + 0.3 * std::sin(i), 0.1 * i));
    oscillators.push_back(
        builder.AddNamedSystem("oscillator" + std::to_string(i), std::move(oscillator)));
    muxes.push_back(builder.AddNamedSystem("neighbours" + std::to_string(i),
                                           std::make_unique<Mux>(std::vector<int>{1, 1})));
  }
  for (int i = 0; i < n; ++i) {
    builder.Connect(oscillators[(i + n - 1) % n]->get_output_port(0), muxes[i]->get_input_port(0));
    builder.Connect(oscillators[(i + 1) % n]->get_output_port(0), muxes[i]->get_input_port(1));
    builder.Connect(muxes[i]->get_output_port(0), oscillators[i]->get_input_port(0));
  }
  return builder.Build("ring");
}

Eigen::VectorXd Derivatives(const System& system, Context* context, bool plan, bool caching) {
  context->set_evaluation_plan_enabled(plan);
  context->set_caching_enabled(caching);
  Eigen::VectorXd xdot;
  system.CalcTimeDerivatives(*context, &xdot);
  return xdot;
}

TEST(EvaluationPlanTest, DerivativesAreTheSameBitsWithAndWithoutThePlanAndCaching) {
  for (bool mixed : {false, true}) {
    const auto diagram = MakeChain(5, mixed);
    const auto context = diagram->CreateDefaultContext();
    const Eigen::VectorXd with_plan = Derivatives(*diagram, context.get(), true, true);
    EXPECT_EQ(Derivatives(*diagram, context.get(), false, true), with_plan);
    EXPECT_EQ(Derivatives(*diagram, context.get(), true, false), with_plan);
    EXPECT_EQ(Derivatives(*diagram, context.get(), false, false), with_plan);
  }
}

TEST(EvaluationPlanTest, ThePlanComputesTheKernelOutputsTheKernelDerivativesRead) {
  // All kernels: the gain, and each lag's output and adder (2 per lag); the source's output,
  // which feeds the gain, is a state output (read in place, no step). 1 + 2 * 5 = 11
  // output steps, 6 derivative kernels.
  const auto diagram = MakeChain(5, false);
  const auto context = diagram->CreateDefaultContext();
  const internal::DerivativePlan* plan = context->GetDerivativePlan();
  ASSERT_NE(plan, nullptr);
  EXPECT_EQ(plan->num_output_steps(), 11);
  EXPECT_EQ(plan->num_kernel_derivative_steps(), 6);
  // With the odd lags virtual, what only they read is computed on demand: their inputs'
  // adders (sum0, sum2) and what feeds only those (lag0's and lag2's outputs). 11 - 4 = 7.
  const auto mixed = MakeChain(5, true);
  const auto mixed_context = mixed->CreateDefaultContext();
  EXPECT_EQ(mixed_context->GetDerivativePlan()->num_output_steps(), 7);
  EXPECT_EQ(mixed_context->GetDerivativePlan()->num_kernel_derivative_steps(), 4);
}

TEST(EvaluationPlanTest, AnOutputWithoutAKernelIsEvaluatedWhereItMovedItsValue) {
  // A kernel lag reads MovingOutput's y, whose calc function moves its elements at every
  // computation: the plan evaluates it in a step of its own before the lag and reads its
  // elements where they are now (a pointer kept from an earlier run would read freed
  // memory). The derivatives equal those without the plan at every state.
  DiagramBuilder builder;
  auto* moving = builder.AddNamedSystem("moving", std::make_unique<MovingOutput>());
  auto* lag = builder.AddNamedSystem("lag", std::make_unique<Lag>(0.4, false));
  builder.Connect(moving->get_output_port(0), lag->get_input_port(0));
  builder.Connect(lag->get_output_port(0), moving->get_input_port(0));
  const auto diagram = builder.Build("loop");
  auto context = diagram->CreateDefaultContext();
  ASSERT_NE(context->GetDerivativePlan(), nullptr);
  EXPECT_EQ(context->GetDerivativePlan()->num_on_demand_steps(), 1);
  EXPECT_EQ(context->GetDerivativePlan()->num_kernel_derivative_steps(), 1);
  for (int k = 0; k < 5; ++k) {
    context->SetContinuousStateVector(Eigen::Vector2d(0.2 + 0.3 * k, 0.9 - 0.1 * k));
    const Eigen::VectorXd with_plan = Derivatives(*diagram, context.get(), true, true);
    EXPECT_EQ(with_plan[1], -(0.9 - 0.1 * k) + 0.4 * std::tanh(0.2 + 0.3 * k)) << k;
    EXPECT_EQ(Derivatives(*diagram, context.get(), false, true), with_plan) << k;
    context->set_evaluation_plan_enabled(true);
  }
}

TEST(EvaluationPlanTest, ADeclaredKernelIsTheDerivativesWithAndWithoutThePlan) {
  KernelAndOverride alone;
  const auto alone_context = alone.CreateDefaultContext();
  Eigen::VectorXd xdot;
  alone.CalcTimeDerivatives(*alone_context, &xdot);
  EXPECT_EQ(xdot[0], 1.0);
  DiagramBuilder builder;
  builder.AddNamedSystem("leaf", std::make_unique<KernelAndOverride>());
  const auto diagram = builder.Build("one");
  const auto context = diagram->CreateDefaultContext();
  EXPECT_EQ(Derivatives(*diagram, context.get(), true, true)[0], 1.0);
  EXPECT_EQ(Derivatives(*diagram, context.get(), false, true)[0], 1.0);
  EXPECT_EQ(Derivatives(*diagram, context.get(), false, false)[0], 1.0);
}

TEST(EvaluationPlanTest, OutputsThePlanComputedAreValidAfterwards) {
  const auto diagram = MakeChain(2, false);
  auto context = diagram->CreateDefaultContext();
  const auto& lag = diagram->GetSubsystemByName("lag1");
  const auto& leaf = static_cast<const LeafContext&>(diagram->GetSubsystemContext(lag, *context));
  Eigen::VectorXd xdot;
  diagram->CalcTimeDerivatives(*context, &xdot);
  EXPECT_EQ(leaf.cache_entry_computation_count(0), 1);
  lag.get_output_port(0).Eval(leaf);  // valid: not recomputed
  diagram->CalcTimeDerivatives(*context, &xdot);
  EXPECT_EQ(leaf.cache_entry_computation_count(0), 1);
  context->SetTime(1.0);  // the output does not depend on the time
  diagram->CalcTimeDerivatives(*context, &xdot);
  EXPECT_EQ(leaf.cache_entry_computation_count(0), 1);
  context->SetContinuousStateVector(context->CopyContinuousStateVector() * 0.5);
  diagram->CalcTimeDerivatives(*context, &xdot);
  EXPECT_EQ(leaf.cache_entry_computation_count(0), 2);
}

TEST(EvaluationPlanTest, AnInputFixedAfterThePlanWasMadeIsRead) {
  // Fixing lag1's input overrides its connection; the plan is remade and lag1's derivative
  // reads the fixed value: x' = -x + k u with x = 0.5 + k, k = 0.3 + 0.1, u = 2 (the same
  // expressions as MakeChain's and the kernel's, so the same bits).
  const auto diagram = MakeChain(2, false);
  auto context = diagram->CreateDefaultContext();
  Eigen::VectorXd before;
  diagram->CalcTimeDerivatives(*context, &before);
  const auto& lag = diagram->GetSubsystemByName("lag1");
  diagram->GetMutableSubsystemContext(lag, context.get())
      .FixInputPortValue(0, Eigen::VectorXd::Constant(1, 2.0));
  Eigen::VectorXd after;
  diagram->CalcTimeDerivatives(*context, &after);
  const double k = 0.3 + 0.1 * 1;
  EXPECT_EQ(after[2], -(0.5 + k) + k * 2.0);
  EXPECT_EQ(after.head(2), before.head(2));
  EXPECT_EQ(Derivatives(*diagram, context.get(), false, true), after);
}

TEST(EvaluationPlanTest, ASubdiagramContextEvaluatesWithoutThePlan) {
  DiagramBuilder builder;
  builder.AddNamedSystem("inner", MakeRing(3));
  const auto outer = builder.Build("outer");
  const auto context = outer->CreateDefaultContext();
  const System& inner = outer->GetSubsystemByName("inner");
  const Context& inner_context = outer->GetSubsystemContext(inner, *context);
  EXPECT_EQ(inner_context.GetDerivativePlan(), nullptr);
  Eigen::VectorXd whole, part;
  outer->CalcTimeDerivatives(*context, &whole);
  inner.CalcTimeDerivatives(inner_context, &part);
  EXPECT_EQ(part, whole);
}

TEST(EvaluationPlanTest, AStateOutputIsReadInPlaceWithoutAStep) {
  // Each oscillator's y = x_0 (C = [1 0], D = 0) is a state output: the plan computes only
  // the 10 muxes, and the derivatives are the same bits as on demand, at every state.
  const auto ring = MakeRing(10);
  const auto context = ring->CreateDefaultContext();
  const internal::DerivativePlan* plan = context->GetDerivativePlan();
  ASSERT_NE(plan, nullptr);
  EXPECT_EQ(plan->num_output_steps(), 10);
  EXPECT_EQ(plan->num_on_demand_steps(), 0);
  EXPECT_EQ(plan->num_kernel_derivative_steps(), 10);
  for (int k = 0; k < 3; ++k) {
    context->SetContinuousStateVector(Eigen::VectorXd::LinSpaced(20, -1.0 + k, 2.0 * k));
    const Eigen::VectorXd with_plan = Derivatives(*ring, context.get(), true, true);
    EXPECT_EQ(Derivatives(*ring, context.get(), false, true), with_plan) << k;
    EXPECT_EQ(Derivatives(*ring, context.get(), false, false), with_plan) << k;
  }
}

TEST(EvaluationPlanTest, ALeafLevelStateChangeReachesWhatReadsAStateOutputInPlace) {
  // i1 (a state output, read in place by the gain's kernel) -> gain 3 -> i2. After one
  // evaluation, i1's state set through its leaf context: the gain's output and i2's
  // derivative are 3 * 5, as without the plan.
  for (const bool plan : {true, false}) {
    DiagramBuilder builder;
    auto* one = builder.AddNamedSystem("one", std::make_unique<Gain>(0.0, 1));
    auto* i1 = builder.AddNamedSystem("i1", std::make_unique<IntegratorSystem>(
                                                 Eigen::VectorXd::Ones(1)));
    auto* gain = builder.AddNamedSystem("gain", std::make_unique<Gain>(3.0, 1));
    auto* i2 = builder.AddNamedSystem("i2", std::make_unique<IntegratorSystem>(1));
    builder.Connect(i2->get_output_port(0), one->get_input_port(0));
    builder.Connect(one->get_output_port(0), i1->get_input_port(0));
    builder.Connect(i1->get_output_port(0), gain->get_input_port(0));
    builder.Connect(gain->get_output_port(0), i2->get_input_port(0));
    builder.ExportOutput(gain->get_output_port(0), "y");
    const auto diagram = builder.Build();
    const auto context = diagram->CreateDefaultContext();
    context->set_evaluation_plan_enabled(plan);
    Eigen::VectorXd xdot;
    diagram->CalcTimeDerivatives(*context, &xdot);
    ASSERT_EQ(xdot[1], 3.0) << plan;
    auto& diagram_context = static_cast<DiagramContext&>(*context);
    auto& leaf = static_cast<LeafContext&>(diagram_context.GetMutableSubcontext(1));
    leaf.SetContinuousState(Eigen::VectorXd::Constant(1, 5.0));
    EXPECT_EQ(diagram->get_output_port(0).Eval(*context)[0], 15.0) << plan;
    diagram->CalcTimeDerivatives(*context, &xdot);
    EXPECT_EQ(xdot[1], 15.0) << plan;
    leaf.GetMutableContinuousState()[0] = 7.0;
    diagram->CalcTimeDerivatives(*context, &xdot);
    EXPECT_EQ(xdot[1], 21.0) << plan;
  }
}

TEST(EvaluationPlanTest, RingsAndChainsSimulateToTheSameBitsWithoutThePlanOrCaching) {
  testing::CachingCheckOptions options;
  options.duration_sec = 5.0;
  for (int n : {1, 10, 100}) {
    const auto ring = MakeRing(n);
    const auto context = ring->CreateDefaultContext();
    EXPECT_TRUE(testing::CheckSameResultsWithoutCaching(*ring, *context, options)) << n;
  }
  for (bool mixed : {false, true}) {
    const auto chain = MakeChain(10, mixed);
    const auto context = chain->CreateDefaultContext();
    EXPECT_TRUE(testing::CheckSameResultsWithoutCaching(*chain, *context, options)) << mixed;
  }
}

}  // namespace
}  // namespace poincare
