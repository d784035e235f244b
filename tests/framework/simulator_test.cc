// The simulator: events (isolation, ordering, re-arming, Zeno), stop conditions,
// discrete updates, non-finite states.
#include "poincare/framework/simulator.h"

#include <cmath>

#include <gtest/gtest.h>

#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/testing/matchers.h"
#include "test_systems.h"

namespace poincare {
namespace {

using poincare::testing::ThrowsWithMessage;
using test::Ball;
using test::TightOptions;
constexpr double kGravity = 9.81;  // [m/s^2]



TEST(SimulatorEventTest, ElasticBallImpactTimesAndApexesMatchClosedForm) {
  const double h0 = 1.0;  // [m]
  Ball ball(1.0, h0);
  Simulator simulator(ball, TightOptions());
  std::vector<double> apex_heights;
  simulator.AddWitness("apex", CrossingDirection::kFalling,
                       [](const Context& c) { return c.CopyContinuousStateVector()[1]; });
  // Closed form: first impact at t1 = sqrt(2 h0 / g), then one every 2 t1.
  const double t1 = std::sqrt(2.0 * h0 / kGravity);
  const auto status = simulator.AdvanceTo(t1 * 100.5);
  ASSERT_TRUE(status.succeeded()) << status.FormatMessage();
  const auto impacts = simulator.get_event_log().Filter("floor");
  const auto apexes = simulator.get_event_log().Filter("apex");
  ASSERT_GE(impacts.size(), 50u);
  ASSERT_GE(apexes.size(), 49u);
  for (int k = 0; k < 50; ++k) EXPECT_NEAR(impacts[k].time_sec, t1 * (2 * k + 1), 1e-10) << k;
  for (int k = 0; k < 49; ++k) {
    EXPECT_NEAR(apexes[k].time_sec, t1 * (2 * k + 2), 1e-10) << k;
    EXPECT_NEAR(apexes[k].state_before[0], h0, 1e-10) << k;
  }
}

TEST(SimulatorEventTest, ResetSeesStateOnFarSideOfGuard) {
  Ball ball(1.0, 1.0);
  Simulator simulator(ball, TightOptions());
  simulator.AdvanceTo(1.0);
  const auto& event = simulator.get_event_log()[0];
  EXPECT_LE(event.state_before[0], 0.0);    // crossed: x <= 0
  EXPECT_GT(event.state_before[0], -1e-10);  // within the tolerance of the surface
  EXPECT_LT(event.state_before[1], 0.0);
  EXPECT_EQ(event.state_after[1], -event.state_before[1]);
}

TEST(SimulatorEventTest, InelasticBallStopsAsZenoBeforeAccumulationWithLogIntact) {
  const double e = 0.5, h0 = 1.0;
  Ball ball(e, h0);
  Simulator simulator(ball, TightOptions());
  simulator.EnableStateLogging();
  const auto status = simulator.AdvanceTo(10.0);
  // Impacts accumulate at t1 (1 + e) / (1 - e): the sum of the geometric series of flights.
  const double t_accumulation = std::sqrt(2.0 * h0 / kGravity) * (1.0 + e) / (1.0 - e);
  ASSERT_EQ(status.reason(), SimulatorStatus::Reason::kZeno) << status.FormatMessage();
  EXPECT_LT(status.time_sec(), t_accumulation);
  EXPECT_GT(status.time_sec(), t_accumulation - 1e-3);
  EXPECT_EQ(status.guard_name(), "floor");
  EXPECT_THAT(status.FormatMessage(), ::testing::HasSubstr("Zeno run stopped at t = "));
  EXPECT_THAT(status.FormatMessage(), ::testing::HasSubstr("event instants (the last at guard "
                                                           "'floor'"));
  const EventLog& log = simulator.get_event_log();
  ASSERT_GE(log.size(), 10);  // zeno_max_events by default
  for (int k = 1; k < log.size(); ++k) EXPECT_GT(log[k].time_sec, log[k - 1].time_sec);
  EXPECT_EQ(simulator.get_state_log().times().back(), status.time_sec());
}

// x' = 1 from 0 with a guard g(x) given as a function, for crossing tests.
class Clock final : public LeafSystem {
 public:
  Clock() { DeclareContinuousState(Eigen::VectorXd::Zero(1), {"x"}); }
  void AddGuard(std::string name, CrossingDirection direction, std::function<double(double)> g,
                std::function<void(LeafContext*)> reset = {}) {
    DeclareGuard(
        std::move(name), direction,
        [g](const LeafContext& c) { return g(c.get_continuous_state()[0]); }, std::move(reset));
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext&, DerivativeOutput* xdot) const final {
    (*xdot)[0] = 1.0;
  }
};

SimulatorOptions BigFixedSteps(double h) {
  SimulatorOptions options;
  options.scheme = IntegrationScheme::kRungeKutta4;
  options.integrator.fixed_step_sec = h;
  return options;
}

TEST(SimulatorEventTest, CrossingAndRecrossingInsideOneStepIsFoundByInteriorSamples) {
  // g < 0 only on (0.25, 0.45), strictly inside the single step [0, 1]; the default two
  // interior samples (at 1/3 and 2/3 of the step) see g(1/3) < 0.
  Clock clock;
  clock.AddGuard("dip", CrossingDirection::kFalling, [](double x) { return (x - 0.35) * (x - 0.35) - 0.01; });
  Simulator simulator(clock, BigFixedSteps(1.0));
  simulator.AdvanceTo(1.0);
  ASSERT_EQ(simulator.get_event_log().size(), 1);
  EXPECT_NEAR(simulator.get_event_log()[0].time_sec, 0.25, 1e-12);
}

TEST(SimulatorEventTest, WithoutInteriorSamplesSuchARecrossingIsMissedAsDocumented) {
  Clock clock;
  clock.AddGuard("dip", CrossingDirection::kFalling, [](double x) { return (x - 0.35) * (x - 0.35) - 0.01; });
  SimulatorOptions options = BigFixedSteps(1.0);
  options.guard_samples_per_step = 0;
  Simulator simulator(clock, options);
  simulator.AdvanceTo(1.0);
  EXPECT_EQ(simulator.get_event_log().size(), 0);
}

TEST(SimulatorEventTest, SimultaneousCrossingsFireInLeafThenDeclarationOrder) {
  DiagramBuilder builder;
  auto* first = builder.AddNamedSystem("first", std::make_unique<Clock>());
  auto* second = builder.AddNamedSystem("second", std::make_unique<Clock>());
  // Declared in the order b, a in the first leaf; both cross at x = 0.5.
  first->AddGuard("b", CrossingDirection::kRising, [](double x) { return x - 0.5; });
  first->AddGuard("a", CrossingDirection::kRising, [](double x) { return x - 0.5; });
  second->AddGuard("c", CrossingDirection::kRising, [](double x) { return x - 0.5; });
  auto diagram = builder.Build();
  Simulator simulator(*diagram, TightOptions());
  simulator.AdvanceTo(1.0);
  const EventLog& log = simulator.get_event_log();
  ASSERT_EQ(log.size(), 3);
  EXPECT_EQ(log[0].system_path + "/" + log[0].guard_name, "diagram/first/b");
  EXPECT_EQ(log[1].system_path + "/" + log[1].guard_name, "diagram/first/a");
  EXPECT_EQ(log[2].system_path + "/" + log[2].guard_name, "diagram/second/c");
  EXPECT_EQ(log[0].time_sec, log[2].time_sec);
  EXPECT_NEAR(log[0].time_sec, 0.5, 1e-12);
}

TEST(SimulatorEventTest, ResetLandingOnItsOwnGuardDoesNotRetrigger) {
  // At x = 1 the reset puts the state back exactly on the surface g = x - 1 = 0.
  Clock clock;
  clock.AddGuard("wall", CrossingDirection::kRising, [](double x) { return x - 1.0; },
                 [](LeafContext* c) { c->GetMutableContinuousState()[0] = 1.0; });
  Simulator simulator(clock, TightOptions());
  simulator.AdvanceTo(3.0);
  EXPECT_EQ(simulator.get_event_log().size(), 1);
}

TEST(SimulatorEventTest, ResetLandingJustBeforeItsGuardDoesNotRetriggerAtOnce) {
  // The reset moves the state 1e-13 back to the pre-crossing side, inside the re-arm band.
  Clock clock;
  clock.AddGuard("wall", CrossingDirection::kRising, [](double x) { return x - 1.0; },
                 [](LeafContext* c) { c->GetMutableContinuousState()[0] = 1.0 - 1e-13; });
  Simulator simulator(clock, TightOptions());
  simulator.AdvanceTo(3.0);
  EXPECT_EQ(simulator.get_event_log().size(), 1);
}

TEST(SimulatorEventTest, GuardIdenticallyZeroAlongTheFlowNeverFires) {
  Clock clock;
  clock.AddGuard("null", CrossingDirection::kBoth, [](double) { return 0.0; });
  Simulator simulator(clock, TightOptions());
  simulator.AdvanceTo(2.0);
  EXPECT_EQ(simulator.get_event_log().size(), 0);
}

TEST(SimulatorEventTest, CrossingTimeIsolatedToTheTolerance) {
  // Rising crossing of x = sqrt(2) with large steps: the time is exact to 1e-12.
  Clock clock;
  clock.AddGuard("root2", CrossingDirection::kRising, [](double x) { return x * x - 2.0; });
  Simulator simulator(clock, BigFixedSteps(0.7));
  simulator.AdvanceTo(3.0);
  ASSERT_EQ(simulator.get_event_log().size(), 1);
  EXPECT_NEAR(simulator.get_event_log()[0].time_sec, std::sqrt(2.0), 1e-12);
}

TEST(SimulatorStopTest, StopsAtTheKthCrossingOfANamedGuard) {
  Ball ball(1.0, 1.0);
  ball.set_name("ball");
  Simulator simulator(ball, TightOptions());
  simulator.StopAtGuard("floor", 3);
  const auto status = simulator.AdvanceTo(100.0);
  EXPECT_EQ(status.reason(), SimulatorStatus::Reason::kReachedGuard);
  EXPECT_NEAR(status.time_sec(), 5.0 * std::sqrt(2.0 / kGravity), 1e-10);
  EXPECT_EQ(simulator.get_context().get_time(), status.time_sec());
  EXPECT_GT(simulator.get_context().CopyContinuousStateVector()[1], 0.0);  // reset applied
}

TEST(SimulatorStopTest, StopWithoutResetLeavesStateAtTheCrossing) {
  Ball ball(1.0, 1.0);
  Simulator simulator(ball, TightOptions());
  simulator.StopAtGuard("floor", 1, /*apply_reset=*/false);
  simulator.AdvanceTo(100.0);
  EXPECT_LT(simulator.get_context().CopyContinuousStateVector()[1], 0.0);
}

TEST(SimulatorStopTest, UnknownGuardNameListsTheGuards) {
  Ball ball(1.0, 1.0);
  ball.set_name("ball");
  Simulator simulator(ball);
  EXPECT_THAT([&] { simulator.StopAtGuard("ceiling"); },
              ThrowsWithMessage("has no guard named 'ceiling'; its guards are 'ball/floor'"));
}

TEST(SimulatorStopTest, PredicateStopsTheRun) {
  Ball ball(1.0, 1.0);
  Simulator simulator(ball, TightOptions());
  simulator.set_stop_predicate([](const Context& c) { return c.CopyContinuousStateVector()[0] < 0.5; });
  const auto status = simulator.AdvanceTo(10.0);
  EXPECT_EQ(status.reason(), SimulatorStatus::Reason::kPredicateSatisfied);
  EXPECT_LT(simulator.get_context().CopyContinuousStateVector()[0], 0.5);
}

// Samples its continuous clock x into a discrete state every 0.1 s.
class Sampler final : public LeafSystem {
 public:
  Sampler() {
    DeclareContinuousState(Eigen::VectorXd::Zero(1));
    DeclareDiscreteState(Eigen::VectorXd::Constant(1, -1.0));
    DeclarePeriodicDiscreteUpdate(0.1, 0.0, [](const LeafContext& c, std::vector<Eigen::VectorXd>* next) {
      (*next)[0] = c.get_continuous_state();
    });
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext&, DerivativeOutput* xdot) const final {
    (*xdot)[0] = 1.0;
  }
};

TEST(SimulatorDiscreteTest, PeriodicUpdatesHappenAtTheirTimesBetweenSteps) {
  Sampler sampler;
  Simulator simulator(sampler, TightOptions());
  simulator.AdvanceTo(0.35);
  const auto& leaf = static_cast<const LeafContext&>(simulator.get_context());
  // The last update was at t = 0.3, when x = 0.3.
  EXPECT_NEAR(leaf.get_discrete_state(0)[0], 0.3, 1e-12);
  EXPECT_EQ(simulator.get_statistics().discrete_updates, 4);  // t = 0, 0.1, 0.2, 0.3
}

// x' = 1 until t = 0.5, then a NaN derivative.
class Breaks final : public LeafSystem {
 public:
  Breaks() { DeclareContinuousState(Eigen::VectorXd::Zero(1), {"z"}); }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    (*xdot)[0] = c.get_time() < 0.5 ? 1.0 : std::nan("");
  }
};

TEST(SimulatorFailureTest, NonFiniteDerivativeStopsWithStatusNamingTheElement) {
  Breaks breaks;
  breaks.set_name("breaks");
  Simulator simulator(breaks);
  simulator.EnableStateLogging();
  const auto status = simulator.AdvanceTo(1.0);
  EXPECT_EQ(status.reason(), SimulatorStatus::Reason::kNonFiniteState);
  EXPECT_THAT(status.FormatMessage(),
              ::testing::ContainsRegex("element 0 \\('z'\\) of the continuous state of system 'breaks'"));
  EXPECT_GT(simulator.get_state_log().num_samples(), 1);
  EXPECT_LE(status.time_sec(), 0.5);
}

TEST(SimulatorFailureTest, NonFiniteInitialStateIsReported) {
  Ball ball(1.0, std::nan(""));
  Simulator simulator(ball);
  EXPECT_EQ(simulator.AdvanceTo(1.0).reason(), SimulatorStatus::Reason::kNonFiniteState);
}

TEST(SimulatorFailureTest, InvalidOptionsNameTheField) {
  Ball ball(1.0, 1.0);
  SimulatorOptions options;
  options.event_time_tolerance_sec = 0.0;
  EXPECT_THAT([&] { Simulator simulator(ball, options); },
              ThrowsWithMessage("event_time_tolerance_sec must be > 0"));
}

// Harmonic oscillator x'' = -x built from two integrators and a gain, nested three deep,
// against the same blocks in one flat diagram.
std::unique_ptr<Diagram> MakeOscillator(int depth) {
  DiagramBuilder builder;
  auto* position = builder.AddNamedSystem("position", std::make_unique<test::TestIntegrator>(1));
  position->set_initial_state(Eigen::VectorXd::Ones(1));
  auto* velocity = builder.AddNamedSystem("velocity", std::make_unique<test::TestIntegrator>(1));
  auto* gain = builder.AddNamedSystem("gain", std::make_unique<test::TestGain>(1, -1.0));
  builder.Connect(velocity->get_output_port(0), position->get_input_port(0));
  builder.Connect(gain->get_output_port(0), velocity->get_input_port(0));
  if (depth == 0) {
    builder.Connect(position->get_output_port(0), gain->get_input_port(0));
    return builder.Build("flat");
  }
  builder.ExportInput(gain->get_input_port(0), "feedback");
  builder.ExportOutput(position->get_output_port(0), "x");
  std::unique_ptr<Diagram> inner = builder.Build("level0");
  for (int level = 1; level < depth; ++level) {
    DiagramBuilder wrap;
    auto* sub = wrap.AddSystem(std::move(inner));
    wrap.ExportInput(sub->get_input_port(0), "feedback");
    wrap.ExportOutput(sub->get_output_port(0), "x");
    inner = wrap.Build("level" + std::to_string(level));
  }
  DiagramBuilder top;
  auto* sub = top.AddSystem(std::move(inner));
  top.Connect(sub->get_output_port(0), sub->get_input_port(0));
  return top.Build("nested");
}

TEST(SimulatorNestingTest, ThreeDeepDiagramMatchesFlatTrajectory) {
  auto flat = MakeOscillator(0);
  auto nested = MakeOscillator(3);
  Simulator a(*flat, TightOptions());
  Simulator b(*nested, TightOptions());
  for (double t = 0.5; t <= 10.0; t += 0.5) {
    a.AdvanceTo(t);
    b.AdvanceTo(t);
    EXPECT_THAT(b.get_context().CopyContinuousStateVector(),
                poincare::testing::IsNear(a.get_context().CopyContinuousStateVector(), 1e-12));
  }
  EXPECT_NEAR(a.get_context().CopyContinuousStateVector()[0], std::cos(10.0), 1e-9);
}

}  // namespace
}  // namespace poincare

namespace poincare {
namespace {

TEST(SimulatorDiscreteTest, ReinitializingAtAnUpdateTimeDoesNotRepeatTheUpdate) {
  Sampler sampler;
  Simulator simulator(sampler, TightOptions());
  simulator.AdvanceTo(0.3);  // updates at 0, 0.1, 0.2, 0.3
  simulator.get_mutable_context();  // forces a re-initialization at t = 0.3
  simulator.AdvanceTo(0.45);  // one more, at 0.4
  EXPECT_EQ(simulator.get_statistics().discrete_updates, 5);
}

TEST(SystemContextTest, GetMyContextFromRootFindsNestedSubsystemContexts) {
  auto nested = MakeOscillator(3);
  auto context = nested->CreateDefaultContext();
  std::vector<const LeafSystem*> leaves;
  nested->GetLeafSystems(&leaves);
  for (int k = 0; k < static_cast<int>(leaves.size()); ++k)
    EXPECT_EQ(&leaves[k]->GetMyContextFromRoot(*context), &context->get_leaf_context(k));
  test::TestGain outsider(1);
  EXPECT_THAT([&] { outsider.GetMyContextFromRoot(*context); },
              ThrowsWithMessage("does not contain system"));
}

}  // namespace
}  // namespace poincare

namespace poincare {
namespace {

TEST(SimulatorLogTest, PeriodicLoggingDoesNotMoveEvents) {
  // With sampling through the dense output, events still happen at their crossings.
  Ball ball(1.0, 1.0);
  SimulatorOptions options = TightOptions();
  options.log_period_sec = 0.01;
  Simulator simulator(ball, options);
  simulator.EnableStateLogging();
  simulator.AdvanceTo(3.0);
  const double t1 = std::sqrt(2.0 / kGravity);
  ASSERT_EQ(simulator.get_event_log().size(), 3);  // at t1, 3 t1 and 5 t1 (7 t1 > 3 s)
  EXPECT_NEAR(simulator.get_event_log()[0].time_sec, t1, 1e-10);
  EXPECT_GT(simulator.get_event_log()[0].state_before[0], -1e-10);
  const auto& times = simulator.get_state_log().times();
  for (size_t i = 1; i < times.size(); ++i) EXPECT_NEAR(times[i] - times[i - 1], 0.01, 1e-12);
}

TEST(SimulatorLogTest, PeriodicLoggingKeepsTheEventStatesAtTheCrossing) {
  // Each impact of the elastic ball from 1 m is at x = 0 with v = -sqrt(2 g) before and
  // +sqrt(2 g) after (energy), whatever the log period.
  for (double period : {0.0, 0.01, 0.3}) {
    Ball ball(1.0, 1.0);
    SimulatorOptions options = TightOptions();
    options.log_period_sec = period;
    Simulator simulator(ball, options);
    simulator.EnableStateLogging();
    simulator.AdvanceTo(3.0);
    ASSERT_EQ(simulator.get_event_log().size(), 3) << period;
    const double v_impact = std::sqrt(2.0 * kGravity);
    for (int k = 0; k < 3; ++k) {
      const EventRecord& e = simulator.get_event_log()[k];
      EXPECT_NEAR(e.state_before[0], 0.0, 1e-9) << period << " " << k;
      EXPECT_NEAR(e.state_before[1], -v_impact, 1e-9) << period << " " << k;
      EXPECT_NEAR(e.state_after[1], v_impact, 1e-9) << period << " " << k;
    }
  }
}

TEST(SimulatorLogTest, StopPredicateOnTheEventLogStopsWithTheCrossingState) {
  // The pattern "stop at the first event": the context after AdvanceTo() is the state just
  // after the reset at the crossing, for any log period.
  for (double period : {0.0, 0.01}) {
    Ball ball(1.0, 1.0);
    SimulatorOptions options = TightOptions();
    options.log_period_sec = period;
    Simulator simulator(ball, options);
    simulator.EnableStateLogging();
    simulator.set_stop_predicate(
        [&simulator](const Context&) { return simulator.get_event_log().size() > 0; });
    simulator.AdvanceTo(3.0);
    const double t1 = std::sqrt(2.0 / kGravity);
    EXPECT_NEAR(simulator.get_context().get_time(), t1, 1e-10) << period;
    const Eigen::VectorXd x = simulator.get_context().CopyContinuousStateVector();
    EXPECT_NEAR(x[0], 0.0, 1e-9) << period;
    EXPECT_NEAR(x[1], std::sqrt(2.0 * kGravity), 1e-9) << period;
    EXPECT_NEAR(simulator.get_state_log().times().back(), t1, 1e-10) << period;
  }
}

// x' = d - x with d a discrete state that a per-step update steps from 0 to 1 at the
// first step end at or after 0.5 s (group 1 records that time t_s). Closed form:
// x = 0 until t_s, then x(t) = 1 - exp(-(t - t_s)).
class SteppedLag final : public LeafSystem {
 public:
  explicit SteppedLag(bool change_continuous_state = false) {
    DeclareContinuousState(1);
    DeclareDiscreteState(Eigen::VectorXd::Zero(1));
    DeclareDiscreteState(Eigen::VectorXd::Constant(1, -1.0));
    DeclarePerStepUpdate([change_continuous_state](LeafContext* context) {
      if (context->get_time() < 0.5 || context->get_discrete_state(0)[0] == 1.0) return;
      context->SetDiscreteState(0, Eigen::VectorXd::Ones(1));
      context->SetDiscreteState(1, Eigen::VectorXd::Constant(1, context->get_time()));
      if (change_continuous_state) context->GetMutableContinuousState()[0] += 1.0;
    });
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& context,
                             DerivativeOutput* derivatives) const final {
    (*derivatives)[0] = context.get_discrete_state(0)[0] - context.get_continuous_state()[0];
  }
};

struct SteppedLagRun {
  double x_final = 0.0, t_switch = 0.0;
};

SteppedLagRun RunSteppedLag(IntegrationScheme scheme) {
  SteppedLag lag;
  SimulatorOptions options = TightOptions();
  options.scheme = scheme;
  options.integrator.fixed_step_sec = 1e-3;
  options.integrator.max_step_sec = 1e-2;  // x = 0 until the switch: no error to limit the step
  Simulator simulator(lag, options);
  const auto status = simulator.AdvanceTo(2.0);
  EXPECT_TRUE(status.succeeded()) << status.FormatMessage();
  const auto& leaf = dynamic_cast<const LeafContext&>(simulator.get_context());
  return {leaf.get_continuous_state()[0], leaf.get_discrete_state(1)[0]};
}

// Before the integrator was told, the first stage after the update reused f from before
// it: RK4 was off by about h/6 * 1 * exp(-1.5) = 3.7e-5 at h = 1e-3, the adaptive schemes
// by their first step's share of it.
TEST(SimulatorPerStepUpdateTest, UpdateThatChangesTheDerivativesRestartsTheFirstStage) {
  for (const IntegrationScheme scheme :
       {IntegrationScheme::kRungeKutta4, IntegrationScheme::kDormandPrince,
        IntegrationScheme::kDormandPrince853, IntegrationScheme::kRadau5}) {
    const SteppedLagRun run = RunSteppedLag(scheme);
    ASSERT_GE(run.t_switch, 0.5);
    ASSERT_LT(run.t_switch, 0.6);
    // RK4 at h = 1e-3: global error ~ h^4 = 1e-12; the adaptive ones at tolerance 1e-12.
    EXPECT_NEAR(run.x_final, 1.0 - std::exp(-(2.0 - run.t_switch)), 1e-9)
        << static_cast<int>(scheme);
  }
}

// DOP853 makes its dense output on demand; without guards nothing asks for it inside the
// step, so it is made before the update changes f (else the 3 extra stages would be of the
// new f, and their evaluations would move the context off the step's end).
TEST(SimulatorPerStepUpdateTest, Dop853LogsOfAStepBeforeAnUpdateAreOfTheFItWasTakenWith) {
  SteppedLag lag;
  SimulatorOptions options = TightOptions();
  options.scheme = IntegrationScheme::kDormandPrince853;
  options.integrator.max_step_sec = 0.05;
  options.log_period_sec = 0.01;
  Simulator simulator(lag, options);
  simulator.EnableStateLogging();
  const auto status = simulator.AdvanceTo(2.0);
  ASSERT_TRUE(status.succeeded()) << status.FormatMessage();
  EXPECT_EQ(simulator.get_context().get_time(), 2.0);
  const auto& leaf = dynamic_cast<const LeafContext&>(simulator.get_context());
  const double t_switch = leaf.get_discrete_state(1)[0];
  const SignalLog& log = simulator.get_state_log();
  ASSERT_GT(log.num_samples(), 150);
  for (int k = 0; k < log.num_samples(); ++k) {
    const double t = log.times()[k];
    const double exact = t <= t_switch ? 0.0 : 1.0 - std::exp(-(t - t_switch));
    EXPECT_NEAR(log.sample(k)[0], exact, 1e-9) << "t = " << t;
  }
}

TEST(SimulatorPerStepUpdateTest, UpdateThatChangesTheContinuousStateSaysSo) {
  SteppedLag lag(/*change_continuous_state=*/true);
  Simulator simulator(lag, TightOptions());
  EXPECT_THAT([&] { simulator.AdvanceTo(1.0); },
              ThrowsWithMessage("changed the continuous state; a per-step update may change "
                                "discrete and abstract state only"));
}

// A per-step update whose leaf has no continuous state and no outputs (a logging sink)
// cannot reach the derivatives: it costs the integrator nothing.
TEST(SimulatorPerStepUpdateTest, UpdateThatCannotReachTheDerivativesKeepsTheLastStage) {
  class Counter final : public LeafSystem {
   public:
    Counter() {
      DeclareDiscreteState(Eigen::VectorXd::Zero(1));
      DeclarePerStepUpdate([](LeafContext* context) {
        context->SetDiscreteState(0, context->get_discrete_state(0).array() + 1.0);
      });
    }
  };
  auto count = [](bool with_counter) {
    DiagramBuilder builder;
    builder.AddNamedSystem("lag", std::make_unique<SteppedLag>());
    if (with_counter) builder.AddNamedSystem("counter", std::make_unique<Counter>());
    auto diagram = builder.Build();
    Simulator simulator(*diagram, TightOptions());
    EXPECT_TRUE(simulator.AdvanceTo(2.0).succeeded());
    return simulator.get_statistics().derivative_evaluations;
  };
  EXPECT_EQ(count(true), count(false));
}

}  // namespace
}  // namespace poincare
