// HybridSystem: modes, mode-gated transitions, resets, queries.
#include "poincare/systems/hybrid_system.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include "poincare/framework/simulator.h"
#include "poincare/testing/matchers.h"

namespace poincare {
namespace {

using poincare::testing::ThrowsWithMessage;

// Two modes "a" and "b", both with x' = 1. "a_to_b" fires when x rises through 1 and
// resets x to 0; "b_to_a" fires when x rises through 0.5 and changes only the mode. In
// mode a the state passes x = 0.5 too, where "b_to_a" must not fire.
class TwoModeClock final : public HybridSystem {
 public:
  TwoModeClock() {
    DeclareContinuousState(Eigen::VectorXd::Zero(1), {"x"});
    auto unit_rate = [](const LeafContext&, DerivativeOutput* xdot) { (*xdot)[0] = 1.0; };
    DeclareMode("a", unit_rate);
    DeclareMode("b", unit_rate);
    auto x = [](const LeafContext& c) { return c.get_continuous_state()[0]; };
    DeclareTransition(
        "a_to_b", "a", "b", CrossingDirection::kRising,
        [x](const LeafContext& c) { return x(c) - 1.0; },
        [](LeafContext* c) { c->GetMutableContinuousState()[0] = 0.0; });
    DeclareTransition("b_to_a", "b", "a", CrossingDirection::kRising,
                      [x](const LeafContext& c) { return x(c) - 0.5; });
  }
  void set_mode_default(const char* name) { set_default_mode(name); }
};

SimulatorOptions TightOptions() {
  SimulatorOptions options;
  options.integrator.relative_tolerance = 1e-12;
  options.integrator.absolute_tolerance = 1e-12;
  options.integrator.max_step_sec = 0.1;  // x is linear: keep steps short of two crossings
  return options;
}

TEST(HybridSystemTest, TransitionsFireOnlyInTheirSourceMode) {
  TwoModeClock clock;
  Simulator simulator(clock, TightOptions());
  simulator.AdvanceTo(2.7);
  const EventLog& log = simulator.get_event_log();
  // a: x 0 -> 1 at t = 1 (reset to 0); b: 0 -> 0.5 at 1.5; a: 0.5 -> 1 at 2; b: at 2.5.
  ASSERT_EQ(log.size(), 4);
  const double times[] = {1.0, 1.5, 2.0, 2.5};
  const char* names[] = {"a_to_b", "b_to_a", "a_to_b", "b_to_a"};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(log[k].guard_name, names[k]);
    EXPECT_NEAR(log[k].time_sec, times[k], 1e-11);
  }
  EXPECT_EQ(clock.GetModeName(simulator.get_context()), "a");
}

// TwoModeClock's transitions with guard functions that throw when called outside their
// source mode: the simulator does not evaluate a transition's guard in other modes.
class StrictTwoModeClock final : public HybridSystem {
 public:
  StrictTwoModeClock() {
    DeclareContinuousState(Eigen::VectorXd::Zero(1), {"x"});
    auto unit_rate = [](const LeafContext&, DerivativeOutput* xdot) { (*xdot)[0] = 1.0; };
    DeclareMode("a", unit_rate);
    DeclareMode("b", unit_rate);
    auto x_minus = [](double mode, double level) {
      return [mode, level](const LeafContext& c) {
        if (c.get_discrete_state(0)[0] != mode) throw std::logic_error("evaluated in another mode");
        return c.get_continuous_state()[0] - level;
      };
    };
    DeclareTransition("a_to_b", "a", "b", CrossingDirection::kRising, x_minus(0, 1.0),
                      [](LeafContext* c) { c->GetMutableContinuousState()[0] = 0.0; });
    DeclareTransition("b_to_a", "b", "a", CrossingDirection::kRising, x_minus(1, 0.5));
  }
};

TEST(HybridSystemTest, ATransitionsGuardIsNotEvaluatedOutsideItsSourceMode) {
  StrictTwoModeClock clock;
  Simulator simulator(clock, TightOptions());
  ASSERT_TRUE(simulator.AdvanceTo(2.7).succeeded());
  // The same events as TransitionsFireOnlyInTheirSourceMode: t = 1, 1.5, 2, 2.5.
  ASSERT_EQ(simulator.get_event_log().size(), 4);
  EXPECT_NEAR(simulator.get_event_log()[3].time_sec, 2.5, 1e-11);
  EXPECT_TRUE(clock.GetTransition("b_to_a").guard->activity_changes_only_at_events());
  // Guard::Evaluate() outside the source mode is the pre-crossing constant (rising: -1).
  auto context = clock.CreateDefaultContext();
  EXPECT_EQ(clock.GetTransition("b_to_a").guard->Evaluate(static_cast<LeafContext&>(*context)),
            -1.0);
}

TEST(HybridSystemTest, PeriodicLoggingKeepsResetsAtTheCrossing) {
  // As TransitionsFireOnlyInTheirSourceMode, with a log period that is no divisor of the
  // event times and steps up to 0.4 s: every reset acts on the crossing's state, so at
  // t = 2.7 (mode a since 2.5, x = 0.5 there) x = 0.7 exactly as without the log.
  TwoModeClock clock;
  SimulatorOptions options = TightOptions();
  options.integrator.max_step_sec = 0.4;
  options.log_period_sec = 0.03;
  Simulator simulator(clock, options);
  simulator.EnableStateLogging();
  ASSERT_TRUE(simulator.AdvanceTo(2.7).succeeded());
  const EventLog& log = simulator.get_event_log();
  ASSERT_EQ(log.size(), 4);
  EXPECT_NEAR(log[0].state_before[0], 1.0, 1e-11);
  EXPECT_EQ(log[0].state_after[0], 0.0);
  EXPECT_NEAR(log[1].state_before[0], 0.5, 1e-11);
  EXPECT_NEAR(simulator.get_context().CopyContinuousStateVector()[0], 0.7, 1e-11);
  EXPECT_EQ(clock.GetModeName(simulator.get_context()), "a");
}

TEST(HybridSystemTest, ResetRunsBeforeTheModeChanges) {
  TwoModeClock clock;
  auto context = clock.CreateDefaultContext();
  auto& leaf = static_cast<LeafContext&>(*context);
  leaf.SetContinuousState(Eigen::VectorXd::Constant(1, 1.0));
  clock.GetTransition("a_to_b").guard->ApplyReset(&leaf);
  EXPECT_EQ(clock.GetModeName(leaf), "b");
  EXPECT_EQ(leaf.get_continuous_state()[0], 0.0);
  EXPECT_EQ(clock.mode_output_port().Eval(leaf)[0], 1.0);
}

TEST(HybridSystemTest, QueriesGiveTheTransitionsLeavingAMode) {
  TwoModeClock clock;
  ASSERT_EQ(clock.num_modes(), 2);
  const auto from_a = clock.GetTransitionsFrom(clock.GetModeIndex("a"));
  ASSERT_EQ(from_a.size(), 1u);
  EXPECT_EQ(from_a[0]->name, "a_to_b");
  EXPECT_EQ(from_a[0]->to_mode, clock.GetModeIndex("b"));
  EXPECT_TRUE(from_a[0]->has_reset);
  EXPECT_FALSE(clock.GetTransition("b_to_a").has_reset);
  EXPECT_EQ(&clock.GetTransition("a_to_b").guard->get_system(), &clock);
  auto context = clock.CreateDefaultContext();
  clock.SetMode(context.get(), "b");
  EXPECT_EQ(clock.GetActiveTransitions(*context).at(0)->name, "b_to_a");
}

TEST(HybridSystemTest, DefaultModeCanBeChanged) {
  TwoModeClock clock;
  clock.set_mode_default("b");
  EXPECT_EQ(clock.GetModeName(*clock.CreateDefaultContext()), "b");
}

TEST(HybridSystemTest, UnknownNamesListTheValidOnes) {
  TwoModeClock clock;
  clock.set_name("clock");
  EXPECT_THAT([&] { clock.GetModeIndex("c"); },
              ThrowsWithMessage("system 'clock' has no mode 'c'; its modes are 'a', 'b'"));
  EXPECT_THAT([&] { clock.GetTransition("b_to_c"); },
              ThrowsWithMessage("no transition 'b_to_c'; its transitions are 'a_to_b', 'b_to_a'"));
}

TEST(HybridSystemTest, InvalidModeValueInTheContextIsReported) {
  TwoModeClock clock;
  clock.set_name("clock");
  auto context = clock.CreateDefaultContext();
  static_cast<LeafContext&>(*context).SetDiscreteState(0, Eigen::VectorXd::Constant(1, 7.0));
  EXPECT_THAT([&] { clock.GetMode(*context); },
              ThrowsWithMessage("system 'clock' holds mode value 7 in discrete-state group 0"));
}

// Two modes with flows given as functions that read the system they belong to: x' = rate
// in "slow", 2 rate in "fast"; "speed_up" fires when x rises through 1.
class FunctionFlowClock final : public HybridSystem {
 public:
  FunctionFlowClock() {
    DeclareContinuousState(Eigen::VectorXd::Zero(1), {"x"});
    DeclareMode("slow", &Slow);
    DeclareMode("fast", &Fast);
    DeclareTransition("speed_up", "slow", "fast", CrossingDirection::kRising,
                      [](const LeafContext& c) { return c.get_continuous_state()[0] - 1.0; });
  }

 private:
  static void Slow(const HybridSystem& system, const LeafContext&, DerivativeOutput* xdot) {
    (*xdot)[0] = static_cast<const FunctionFlowClock&>(system).rate_;
  }
  static void Fast(const HybridSystem& system, const LeafContext&, DerivativeOutput* xdot) {
    (*xdot)[0] = 2.0 * static_cast<const FunctionFlowClock&>(system).rate_;
  }
  double rate_ = 0.5;
};

TEST(HybridSystemTest, AFlowGivenAsAFunctionIsCalledWithItsSystem) {
  // x = 0.5 t up to the transition at t = 2 (x = 1), then x = 1 + (t - 2): x(3) = 2, up to
  // the integrator's rounding (constant derivatives are integrated exactly but for it).
  FunctionFlowClock clock;
  Simulator simulator(clock, TightOptions());
  ASSERT_TRUE(simulator.AdvanceTo(3.0).succeeded());
  ASSERT_EQ(simulator.get_event_log().size(), 1);
  EXPECT_NEAR(simulator.get_event_log()[0].time_sec, 2.0, 1e-11);
  EXPECT_NEAR(simulator.get_context().CopyContinuousStateVector()[0], 2.0, 1e-11);
  EXPECT_EQ(clock.GetModeName(simulator.get_context()), "fast");
}

TEST(HybridSystemTest, ANullFlowFunctionIsRejected) {
  class NullFlow final : public HybridSystem {
   public:
    NullFlow() {
      DeclareContinuousState(Eigen::VectorXd::Zero(1));
      DeclareMode("a", static_cast<ModeFlowFunction>(nullptr));
    }
  };
  EXPECT_THAT([] { NullFlow system; },
              ThrowsWithMessage("HybridSystem::DeclareMode\\(\\): mode 'a' of system '.*': the "
                                "flow function is null"));
}

}  // namespace
}  // namespace poincare
