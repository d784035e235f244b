// The guard-reset checks against the semantics of guard.h.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/framework/diagram_builder.h"
#include "poincare/testing/guard_reset_checks.h"
#include "poincare/testing/matchers.h"
#include "toolkit_test_systems.h"

namespace poincare {
namespace {

using ::testing::HasSubstr;
using poincare::testing::CheckAllGuardResets;
using poincare::testing::CheckGuardReset;
using poincare::testing::CheckGuardResetAtCrossing;
using poincare::testing::FailsWithMessage;
using poincare::testing::ThrowsWithMessage;
using test::Ball;
using test::BallReset;

TEST(GuardResetCheckTest, BounceFoundBySimulationPasses) {
  Ball ball;
  EXPECT_TRUE(CheckGuardReset(ball, *ball.CreateDefaultContext(), "floor"));
}

TEST(GuardResetCheckTest, ResetOnThePreCrossingSideWithinTheBandFails) {
  Ball ball(BallReset::kAboveFloorInBand);
  ball.set_name("ball");
  EXPECT_THAT(CheckGuardReset(ball, *ball.CreateDefaultContext(), "floor"),
              FailsWithMessage("CheckGuardReset\\(\\): the reset of guard 'floor' of system "
                               "'ball' lands on the pre-crossing side of the guard within the "
                               "re-arm band: g = 1e-12 after the reset, .* before it, at t = "
                               ".* s \\(falling guard: the pre-crossing side is g > 0; "
                               "SimulatorOptions::guard_rearm_band = 1e-10\\)"));
}

TEST(GuardResetCheckTest, ResetOnThePreSideSaysWhatTheSimulatorWouldDoAndTheFix) {
  Ball ball(BallReset::kAboveFloorInBand);
  EXPECT_THAT(CheckGuardReset(ball, *ball.CreateDefaultContext(), "floor"),
              FailsWithMessage("disarms the guard until \\|g\\| > 1e-10.*Fix: make the reset "
                               "land on the surface or the far side \\(g <= 0\\)"));
}

TEST(GuardResetCheckTest, ResetThatFlowsStraightBackAcrossFailsAsARetrigger) {
  Ball ball(BallReset::kBackAcross);
  ball.set_name("ball");
  EXPECT_THAT(CheckGuardReset(ball, *ball.CreateDefaultContext(), "floor"),
              FailsWithMessage("guard 'floor' of system 'ball' fires again .* s after its "
                               "reset, within the re-trigger window of 1e-06 s"));
}

TEST(GuardResetCheckTest, CrossingGivenByTheUserIsChecked) {
  Ball ball;
  std::unique_ptr<Context> crossing = ball.CreateDefaultContext();
  crossing->SetContinuousStateVector(Eigen::Vector2d(0.0, -4.0));
  EXPECT_TRUE(CheckGuardResetAtCrossing(ball, *crossing, "floor"));
  Ball broken(BallReset::kAboveFloorInBand);
  std::unique_ptr<Context> broken_crossing = broken.CreateDefaultContext();
  broken_crossing->SetContinuousStateVector(Eigen::Vector2d(0.0, -4.0));
  EXPECT_THAT(CheckGuardResetAtCrossing(broken, *broken_crossing, "floor"),
              FailsWithMessage("lands on the pre-crossing side"));
}

TEST(GuardResetCheckTest, UserCrossingOffTheSurfaceIsRejectedWithTheValueOfG) {
  Ball ball;
  EXPECT_THAT(CheckGuardResetAtCrossing(ball, *ball.CreateDefaultContext(), "floor"),
              FailsWithMessage("the given context is not at a crossing of guard 'floor' .*: g = "
                               "1 but a crossing needs \\|g\\| <= crossing_tolerance = 1e-08"));
}

TEST(GuardResetCheckTest, GuardThatNeverCrossesIsAFailureThatSaysSo) {
  Ball ball;
  std::unique_ptr<Context> context = ball.CreateDefaultContext();
  context->SetContinuousStateVector(Eigen::Vector2d(1.0, 100.0));  // apex after ~10 s
  testing::GuardResetCheckOptions options;
  options.max_time_sec = 1.0;
  EXPECT_THAT(CheckGuardReset(ball, *context, "floor", options),
              FailsWithMessage("guard 'floor' of system '.*' did not cross within 1 s of t = 0 "
                               "s, so its reset was not checked"));
}

TEST(GuardResetCheckTest, UnknownGuardIsAMisuseThatThrowsWithTheGuardNames) {
  Ball ball;
  ball.set_name("ball");
  EXPECT_THAT([&] { CheckGuardReset(ball, *ball.CreateDefaultContext(), "ground"); },
              ThrowsWithMessage("CheckGuardReset\\(\\): system 'ball' has no guard named "
                                "'ground'; its guards are 'ball/floor'"));
}

TEST(GuardResetCheckTest, AllGuardResetsOfADiagramNameTheBrokenOne) {
  DiagramBuilder builder;
  builder.AddNamedSystem("good", std::make_unique<Ball>());
  builder.AddNamedSystem("bad", std::make_unique<Ball>(BallReset::kAboveFloorInBand));
  const std::unique_ptr<Diagram> diagram = builder.Build("balls");
  const ::testing::AssertionResult result =
      CheckAllGuardResets(*diagram, *diagram->CreateDefaultContext());
  EXPECT_THAT(result, FailsWithMessage("the reset of guard 'floor' of system 'balls/bad' lands "
                                       "on the pre-crossing side"));
  EXPECT_THAT(result.message(), ::testing::Not(HasSubstr("balls/good")));
}

}  // namespace
}  // namespace poincare
