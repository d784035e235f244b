// Guards with an activity condition (GuardOptions::active_when): they fire only where the
// condition holds, becoming active or inactive is never a crossing, and a condition that
// reads only discrete state is checked at events and updates, with the guard not evaluated
// at all while it is false.
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/framework/simulator.h"
#include "test_systems.h"

namespace poincare {
namespace {

using ::testing::HasSubstr;
using test::TightOptions;
constexpr double kPi = std::numbers::pi;

// x'' = -x from (x, v) = (0, 1): x = sin t, crossing zero at t = k pi (falling at odd k,
// rising at even k). One witness guard "zero" (g = x, no reset) with `options`.
class Sine final : public LeafSystem {
 public:
  Sine(CrossingDirection direction, GuardOptions options) {
    DeclareContinuousState(Eigen::Vector2d(0.0, 1.0), {"x", "v"});
    DeclareGuard(
        "zero", direction, [](const LeafContext& c) { return c.get_continuous_state()[0]; }, {},
        std::move(options));
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    (*xdot)[0] = c.get_continuous_state()[1];
    (*xdot)[1] = -c.get_continuous_state()[0];
  }
};

GuardOptions ActiveWhenTime(std::function<bool(double)> condition) {
  GuardOptions options;
  options.active_when = [condition](const LeafContext& c) { return condition(c.get_time()); };
  options.active_when_prerequisites = Prerequisites::Of({Source::kTime});
  return options;
}

std::vector<double> EventTimes(const System& system, double t_end) {
  Simulator simulator(system, TightOptions());
  EXPECT_TRUE(simulator.AdvanceTo(t_end).succeeded());
  std::vector<double> times;
  for (int i = 0; i < simulator.get_event_log().size(); ++i)
    times.push_back(simulator.get_event_log()[i].time_sec);
  return times;
}

TEST(GuardActivityTest, AGuardFiresOnlyWhereItsConditionHolds) {
  // Either direction, active after t = 4: the crossing at pi is not an event; 2 pi and 3 pi
  // are, at their closed-form times (integration at 1e-12: 1e-9 s).
  const Sine sine(CrossingDirection::kBoth, ActiveWhenTime([](double t) { return t > 4.0; }));
  const std::vector<double> times = EventTimes(sine, 10.0);
  ASSERT_EQ(times.size(), 2u);
  EXPECT_NEAR(times[0], 2.0 * kPi, 1e-9);
  EXPECT_NEAR(times[1], 3.0 * kPi, 1e-9);
}

TEST(GuardActivityTest, BecomingActiveOnTheFarSideIsNotACrossing) {
  // Falling, active after t = 4, where x = sin 4 = -0.757 is already on the far side: the
  // jump from the inactive value (+1) is no event; the first is the falling crossing at 3 pi.
  const Sine sine(CrossingDirection::kFalling, ActiveWhenTime([](double t) { return t > 4.0; }));
  const std::vector<double> times = EventTimes(sine, 10.0);
  ASSERT_EQ(times.size(), 1u);
  EXPECT_NEAR(times[0], 3.0 * kPi, 1e-9);
}

TEST(GuardActivityTest, BecomingInactiveIsNotACrossing) {
  // Either direction, active before t = 4.5 (x = -0.978 there): pi fires; the jump to the
  // inactive value (+1) at 4.5 would read as a rising crossing, and 2 pi is inactive.
  const Sine sine(CrossingDirection::kBoth, ActiveWhenTime([](double t) { return t < 4.5; }));
  const std::vector<double> times = EventTimes(sine, 10.0);
  ASSERT_EQ(times.size(), 1u);
  EXPECT_NEAR(times[0], kPi, 1e-9);
}

TEST(GuardActivityTest, AnInactiveGuardReadsAsItsPreCrossingConstant) {
  const Sine falling(CrossingDirection::kFalling, ActiveWhenTime([](double t) { return t > 4.0; }));
  const Sine rising(CrossingDirection::kRising, ActiveWhenTime([](double t) { return t > 4.0; }));
  auto context = falling.CreateDefaultContext();
  auto& leaf = static_cast<LeafContext&>(*context);
  leaf.SetContinuousState(Eigen::Vector2d(-0.25, 0.0));
  EXPECT_EQ(falling.GetGuard("zero").Evaluate(leaf), 1.0);
  EXPECT_FALSE(falling.GetGuard("zero").IsActive(leaf));
  auto rising_context = rising.CreateDefaultContext();
  EXPECT_EQ(rising.GetGuard("zero").Evaluate(static_cast<LeafContext&>(*rising_context)), -1.0);
  leaf.SetTime(5.0);
  EXPECT_EQ(falling.GetGuard("zero").Evaluate(leaf), -0.25);
  EXPECT_FALSE(falling.GetGuard("zero").activity_changes_only_at_events());
}

// The Sine with an "enabled" flag in discrete state, switched on by a per-step update once
// t > 4, and a falling guard active while it is on. The guard function throws if it is
// called while the flag is off: a condition on discrete state alone is read at events and
// updates, and the guard is not evaluated while it is false.
class SwitchedSine final : public LeafSystem {
 public:
  SwitchedSine() {
    DeclareContinuousState(Eigen::Vector2d(0.0, 1.0), {"x", "v"});
    DeclareDiscreteState(Eigen::VectorXd::Zero(1));
    DeclarePerStepUpdate([](LeafContext* c) {
      if (c->get_time() > 4.0) c->GetMutableDiscreteState(0)[0] = 1.0;
    });
    GuardOptions options;
    options.active_when = [](const LeafContext& c) { return c.get_discrete_state(0)[0] == 1.0; };
    options.active_when_prerequisites = Prerequisites::Of({Source::kDiscreteState});
    DeclareGuard(
        "zero", CrossingDirection::kFalling,
        [](const LeafContext& c) {
          if (c.get_discrete_state(0)[0] != 1.0) throw std::logic_error("evaluated while inactive");
          return c.get_continuous_state()[0];
        },
        {}, std::move(options));
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    (*xdot)[0] = c.get_continuous_state()[1];
    (*xdot)[1] = -c.get_continuous_state()[0];
  }
};

TEST(GuardActivityTest, AConditionOnDiscreteStateIsReadAtUpdatesAndSkipsTheGuardUntilThen) {
  const SwitchedSine sine;
  EXPECT_TRUE(sine.GetGuard("zero").activity_changes_only_at_events());
  Simulator simulator(sine, TightOptions());
  ASSERT_TRUE(simulator.AdvanceTo(10.0).succeeded());
  // Enabled at the first step after t = 4 (x < 0: the far side, so no event then); the
  // falling crossing at 3 pi fires.
  const EventLog& log = simulator.get_event_log();
  ASSERT_EQ(log.size(), 1);
  EXPECT_NEAR(log[0].time_sec, 3.0 * kPi, 1e-9);
}

TEST(GuardActivityTest, InactiveGuardsAreNotCountedAsEvaluations) {
  // The same run with the guard always active evaluates it at every sample; with the
  // condition on t > 4 (per sample) about 60% of those samples are skipped.
  const Sine always(CrossingDirection::kFalling, GuardOptions{});
  const Sine late(CrossingDirection::kFalling, ActiveWhenTime([](double t) { return t > 4.0; }));
  Simulator a(always, TightOptions()), b(late, TightOptions());
  ASSERT_TRUE(a.AdvanceTo(10.0).succeeded());
  ASSERT_TRUE(b.AdvanceTo(10.0).succeeded());
  EXPECT_LT(b.get_statistics().guard_evaluations, 0.7 * a.get_statistics().guard_evaluations);
}

TEST(GuardActivityTest, AConditionThatThrowsIsNamedWithTheGuard) {
  GuardOptions options = ActiveWhenTime([](double t) -> bool {
    if (t > 1.0) throw std::runtime_error("no condition here");
    return true;
  });
  const Sine sine(CrossingDirection::kFalling, std::move(options));
  Simulator simulator(sine, TightOptions());
  try {
    simulator.AdvanceTo(2.0);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("guard 'zero' of system"));
    EXPECT_THAT(e.what(), HasSubstr("no condition here"));
  }
}

}  // namespace
}  // namespace poincare
