// The check that the whole state returns after one period (CheckStateReturnOfCycle(), run by
// FindLimitCycle()): time stamps, bookkeeping that does not act on the flow, elements that do.
#include <cmath>

#include <gtest/gtest.h>

#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/testing/matchers.h"

namespace poincare {
namespace {

using ::testing::HasSubstr;

// test_systems.h's kicked oscillator (x'' = -x - 2 zeta x', kick v <- v - c / (1 + v^2) when x
// falls through 0) with bookkeeping: discrete group 0 = (kicks so far, time of the last kick),
// abstract 0 = an odometer (double, adds |v| at every kick), abstract 1 = a flag that toggles at
// every kick (like a walker's "left leg is the stance leg"). With counter_gain != 0 the kick is
// c (1 + counter_gain (-1)^kicks): the counter then acts on the flow.
class BookkeepingOscillator final : public LeafSystem {
 public:
  explicit BookkeepingOscillator(double counter_gain = 0.0) {
    DeclareContinuousState(Eigen::Vector2d(1.0, 0.0), {"x", "v"});
    DeclareDiscreteState(Eigen::Vector2d(0.0, 0.0));
    DeclareAbstractState<double>(0.0);
    DeclareAbstractState<bool>(true);
    DeclareGuard(
        "kick", CrossingDirection::kFalling,
        [](const LeafContext& c) { return c.get_continuous_state()[0]; },
        [counter_gain](LeafContext* c) {
          Eigen::VectorXd& d = c->GetMutableDiscreteState(0);
          const double strength = 1.0 + counter_gain * (std::fmod(d[0], 2.0) == 0 ? 1.0 : -1.0);
          auto& x = c->GetMutableContinuousState();
          x[1] -= strength / (1.0 + x[1] * x[1]);
          d[0] += 1.0;
          d[1] = c->get_time();
          c->GetMutableAbstractState<double>(0) += std::abs(x[1]);
          c->GetMutableAbstractState<bool>(1) = !c->get_abstract_state<bool>(1);
        });
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    const auto& x = c.get_continuous_state();
    *xdot << x[1], -x[0] - 0.2 * x[1];
  }
};

LimitCycleFinderOptions KickOptions() {
  LimitCycleFinderOptions options;
  options.section = PoincareSection::AtGuard("kick").AddContinuousCoordinate("v");
  return options;
}

TEST(StateReturnTest, TimeStampsReturnAndBookkeepingThatDoesNotActOnTheFlowIsAccepted) {
  BookkeepingOscillator osc;
  auto context = osc.CreateDefaultContext();
  const LimitCycleSummary s = FindLimitCycle(osc, *context, KickOptions());
  ASSERT_TRUE(s.converged) << s.FullReport();
  EXPECT_TRUE(s.state_check.returned);
  // x, v, the time of the last kick (moved by the period: a time stamp) return; the counter,
  // the odometer and the flag do not, change nothing, and are listed as not compared.
  EXPECT_EQ(s.state_check.num_compared, 3);
  ASSERT_EQ(s.state_check.not_compared.size(), 3u) << s.state_check.message;
  EXPECT_THAT(s.state_check.message, HasSubstr("d0[0] (1 -> 2; does not act on the flow"));
  EXPECT_THAT(s.state_check.message, HasSubstr("a1 (false -> true; does not act on the flow"));
  EXPECT_THAT(s.state_check.message, HasSubstr("a0 ("));
  EXPECT_EQ(s.multipliers.size(), 1);
}

TEST(StateReturnTest, ACounterThatActsOnTheFlowIsNamedAndNoCycleIsCertified) {
  BookkeepingOscillator osc(/*counter_gain=*/0.2);
  auto context = osc.CreateDefaultContext();
  const LimitCycleSummary s = FindLimitCycle(osc, *context, KickOptions());
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(s.termination_type, LimitCycleTermination::kStateDoesNotReturn) << s.FullReport();
  EXPECT_THAT(s.message, HasSubstr("'d0[0]' 1 -> 2 (by 1)"));
  EXPECT_THAT(s.message, HasSubstr("they act on the flow"));
  EXPECT_THAT(s.message, HasSubstr("PoincareSection::IgnoreInStateCheck()"));
}

TEST(StateReturnTest, IgnoredElementsAreLeftOutAndUnknownNamesThrow) {
  BookkeepingOscillator osc(/*counter_gain=*/0.2);
  auto context = osc.CreateDefaultContext();
  LimitCycleFinderOptions options = KickOptions();
  options.section.IgnoreInStateCheck("d0[0]").IgnoreInStateCheck("a0").IgnoreInStateCheck("a1");
  const LimitCycleSummary s = FindLimitCycle(osc, *context, options);
  EXPECT_TRUE(s.converged) << s.FullReport();
  EXPECT_THAT(s.state_check.message, HasSubstr("d0[0] (ignored)"));

  options.section.IgnoreInStateCheck("odometer");
  EXPECT_THAT([&] { FindLimitCycle(osc, *context, options); },
              poincare::testing::ThrowsWithMessage(
                  "'odometer' \\(given to IgnoreInStateCheck\\(\\) of guard 'kick'\\) is no "
                  "state element.*'x', 'v', 'd0', 'a0', 'a1'"));
}

}  // namespace
}  // namespace poincare
