// Unit tests of the tutorial's clock (kicked_oscillator.h) with poincare::testing; the
// tutorial (docs/tutorial.md, section 6) quotes the marked regions.
#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kicked_oscillator.h"
#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/testing/consistency_checks.h"
#include "poincare/testing/matchers.h"
#include "poincare/testing/system_harness.h"

namespace kicked_oscillator {
namespace {

using poincare::testing::IsNear;
using poincare::testing::IsStableLimitCycle;
using poincare::testing::SystemHarness;
using poincare::testing::ThrowsWithMessage;

// The systems' defaults: omega = 2 pi rad/s, zeta = 0.05, K = 0.5, v_target = 1 m/s.
constexpr double kOmega = 2.0 * std::numbers::pi;  // [rad/s]
constexpr double kDamping = 0.05;
constexpr double kGain = 0.5;
constexpr double kTargetSpeed = 1.0;  // [m/s]

// The finder's section, as in tutorial.cc: just after each kick, with the speed as its one
// coordinate.
poincare::PoincareSection AfterEachKick() {
  return poincare::PoincareSection::AtGuard("crossing").AddContinuousCoordinate("oscillator/v");
}

// [snippet:test_leaves]
TEST(KickedOscillatorTest, CrossingAddsTheKickToTheSpeed) {
  KickedOscillator oscillator;
  SystemHarness harness(oscillator);
  harness.FixInput("kick", Eigen::VectorXd::Constant(1, 0.3))  // [m/s]
      .SetContinuousState("x", 0.0)
      .SetContinuousState("v", 0.5);
  harness.ApplyGuardReset("crossing");
  // v+ = 0.5 + 0.3 m/s; x unchanged.
  EXPECT_THAT(harness.GetContinuousState(), IsNear(Eigen::Vector2d(0.0, 0.8), 1e-15));
}

TEST(EscapementTest, KickIsGainTimesTheSpeedError) {
  Escapement escapement;
  SystemHarness harness(escapement);
  harness.FixInput("state", Eigen::Vector2d(0.0, 0.6)).SetParameter("gain", 2.0);
  // 2 (1 - 0.6) = 0.8 m/s.
  EXPECT_THAT(harness.EvalOutput("kick"), IsNear(Eigen::VectorXd::Constant(1, 0.8), 1e-15));
}

TEST(ClockTest, FeedthroughDeclarationsMatchBehaviour) {
  EXPECT_TRUE(poincare::testing::CheckDirectFeedthrough(KickedOscillator()));
  EXPECT_TRUE(poincare::testing::CheckDirectFeedthrough(Escapement()));
}
// [/snippet:test_leaves]

// [snippet:test_diagram]
TEST(ClockTest, KickResetDoesNotRetrigger) {
  const std::unique_ptr<poincare::Diagram> clock = MakeClock();
  EXPECT_TRUE(
      poincare::testing::CheckGuardReset(*clock, *clock->CreateDefaultContext(), "crossing"));
}

TEST(ClockTest, UnconnectedKickIsABuildError) {
  poincare::DiagramBuilder builder;
  builder.AddNamedSystem("oscillator", std::make_unique<KickedOscillator>());
  EXPECT_THAT([&] { builder.Build("clock"); },
              ThrowsWithMessage("unconnected input: input port 'kick' of system 'oscillator'"));
}

TEST(ClockTest, ClosedFormCycleIsAFixedPointWithItsMultiplier) {
  const std::unique_ptr<poincare::Diagram> clock = MakeClock();
  const ClockCycle cycle = CalcClockCycle(kOmega, kDamping, kGain, kTargetSpeed);
  // The section is x = 0 crossed going down, half a swing after a kick, where the speed is
  // v* sqrt(a) (half a damped period; a = exp(-zeta omega T_d)). On the kick's own guard a
  // perturbed start just below x = 0 would cross it again at once and be kicked twice.
  const double a = std::exp(-kDamping * kOmega * cycle.period_sec);
  std::unique_ptr<poincare::Context> context = clock->CreateDefaultContext();
  context->SetContinuousStateVector(Eigen::Vector2d(0.0, -cycle.speed * std::sqrt(a)));
  poincare::testing::PeriodicOrbitClaim claim;
  claim.guard = "downward";
  claim.section_function = [](const poincare::Context& c) {
    return c.CopyContinuousStateVector()[0];
  };
  claim.section_direction = poincare::CrossingDirection::kFalling;
  claim.expected_period_sec = cycle.period_sec;
  // The map acts on (x, v); x is 0 at every crossing, so its multiplier is a trivial 0.
  claim.expected_multipliers = Eigen::VectorXcd::Constant(1, cycle.multiplier);
  EXPECT_TRUE(poincare::testing::CheckPeriodicOrbit(*clock, *context, claim));
}

TEST(ClockTest, FinderAgreesWithTheClosedForm) {
  const std::unique_ptr<poincare::Diagram> clock = MakeClock();
  poincare::LimitCycleFinderOptions options;
  options.section = AfterEachKick();
  const poincare::LimitCycleSummary summary =
      poincare::FindLimitCycle(*clock, *clock->CreateDefaultContext(), options);
  const ClockCycle cycle = CalcClockCycle(kOmega, kDamping, kGain, kTargetSpeed);
  // v* = 0.787473 m/s, mu = 0.365058 (CalcClockCycle); the finder's residual is <= 1e-10.
  ASSERT_THAT(summary, IsStableLimitCycle());
  EXPECT_NEAR(summary.fixed_point[0], cycle.speed, 1e-9);
  EXPECT_NEAR(summary.period_sec, cycle.period_sec, 1e-9);
  EXPECT_NEAR(summary.multipliers[0].real(), cycle.multiplier, 1e-6);
}

TEST(ClockTest, GainAboveOnePlusOneOverAIsUnstable) {
  const std::unique_ptr<poincare::Diagram> clock = MakeClock();
  SystemHarness harness(*clock);
  harness.SetParameter("gain", 2.5);  // 1 + 1/a = 2.3697: mu = (1 - 2.5) a = -1.0952
  poincare::LimitCycleFinderOptions options;
  options.section = AfterEachKick();
  const poincare::LimitCycleSummary summary =
      poincare::FindLimitCycle(*clock, harness.get_context(), options);
  ASSERT_TRUE(summary.converged) << summary.message;
  EXPECT_THAT(summary, ::testing::Not(IsStableLimitCycle()));
  EXPECT_NEAR(summary.multipliers[0].real(),
              CalcClockCycle(kOmega, kDamping, 2.5, kTargetSpeed).multiplier, 1e-6);
}

TEST(ClockTest, AboveTheLimitTheClockSettlesOnATwoSwingCycle) {
  const std::unique_ptr<poincare::Diagram> clock = MakeClock();
  SystemHarness harness(*clock);
  harness.SetParameter("gain", 2.5);
  poincare::LimitCycleFinderOptions options;
  options.section = AfterEachKick();
  options.crossings_per_period = 2;
  options.warmup_crossings = 20;
  const poincare::LimitCycleSummary summary =
      poincare::FindLimitCycle(*clock, harness.get_context(), options);
  // One swing kicked, the next not (the pawl clamps K (v_target - a v) < 0 to 0): over the
  // two swings v' = (1 - K) a^2 v + K v_target, so v = K v_target / (1 - (1 - K) a^2) and
  // mu = (1 - K) a^2 = -0.7996.
  const ClockCycle one_swing = CalcClockCycle(kOmega, kDamping, 2.5, kTargetSpeed);
  const double a = one_swing.multiplier / (1.0 - 2.5);
  ASSERT_THAT(summary, IsStableLimitCycle());
  EXPECT_NEAR(summary.period_sec, 2.0 * one_swing.period_sec, 1e-9);
  EXPECT_NEAR(summary.fixed_point[0], 2.5 * kTargetSpeed / (1.0 - (1.0 - 2.5) * a * a), 1e-9);
  EXPECT_NEAR(summary.multipliers[0].real(), (1.0 - 2.5) * a * a, 1e-6);
}
// [/snippet:test_diagram]

}  // namespace
}  // namespace kicked_oscillator
