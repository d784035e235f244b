// CheckPeriodicOrbit(): a claimed orbit is a fixed point of its return map, with the claimed
// period and multipliers.
#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/testing/matchers.h"
#include "poincare/testing/periodic_orbit_checks.h"
#include "toolkit_test_systems.h"

namespace poincare {
namespace {

using poincare::testing::AreNearInAnyOrder;
using poincare::testing::CheckPeriodicOrbit;
using poincare::testing::FailsWithMessage;
using poincare::testing::IsStableLimitCycle;
using poincare::testing::PeriodicOrbitClaim;
using poincare::testing::ReturnMapEstimate;

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// The Hopf oscillator's nontrivial multiplier exp(-4 pi mu) at mu = 0.1 (see
// HopfOscillator); the other one is 0 (the flow direction, removed by the section).
const double kMultiplier = std::exp(-4.0 * std::numbers::pi * 0.1);

PeriodicOrbitClaim HopfClaim() {
  PeriodicOrbitClaim claim;
  claim.guard = "section";
  claim.expected_period_sec = kTwoPi;
  claim.expected_multipliers = Eigen::VectorXcd::Constant(1, kMultiplier);
  return claim;
}

TEST(PeriodicOrbitCheckTest, HopfLimitCycleHasTheClosedFormPeriodAndMultiplier) {
  test::HopfOscillator oscillator;
  std::unique_ptr<Context> context = oscillator.CreateDefaultContext();  // (1, 0): on the cycle
  ReturnMapEstimate estimate;
  EXPECT_TRUE(CheckPeriodicOrbit(oscillator, *context, HopfClaim(), {}, &estimate));
  // Central differences of runs at 1e-12 tolerances: multipliers good to about 1e-6.
  EXPECT_THAT(estimate.multipliers, AreNearInAnyOrder(Eigen::Vector2d(kMultiplier, 0.0), 1e-6));
  EXPECT_THAT(estimate, IsStableLimitCycle());
}

TEST(PeriodicOrbitCheckTest, PointOffTheOrbitFailsWithTheResidualAndTheWorstElement) {
  test::HopfOscillator oscillator;
  oscillator.set_name("hopf");
  std::unique_ptr<Context> context = oscillator.CreateDefaultContext();
  context->SetContinuousStateVector(Eigen::Vector2d(1.1, 0.0));
  EXPECT_THAT(CheckPeriodicOrbit(oscillator, *context, HopfClaim()),
              FailsWithMessage("CheckPeriodicOrbit\\(\\): the claimed point of system 'hopf' is "
                               "not a fixed point of its return map to crossing 1 of guard "
                               "'hopf/section': max \\|P\\(x\\*\\) - x\\*\\| = .* exceeds 1e-08 "
                               "\\(worst element 0, 'hopf/x': .* after the return vs 1.1 "
                               "claimed; the return took 6.28"));
}

TEST(PeriodicOrbitCheckTest, WrongMultiplierFailsWithTheBestPairing) {
  test::HopfOscillator oscillator;
  PeriodicOrbitClaim claim = HopfClaim();
  claim.expected_multipliers = Eigen::VectorXcd::Constant(1, 0.5);
  EXPECT_THAT(CheckPeriodicOrbit(oscillator, *oscillator.CreateDefaultContext(), claim),
              FailsWithMessage("is a fixed point .* but the multipliers \\[0.2846.*\\] do not "
                               "match the expected \\[0.5\\] within 1e-05: expected \\[0.5\\] is "
                               "best paired with \\[0.2846"));
}

TEST(PeriodicOrbitCheckTest, WrongPeriodFails) {
  test::HopfOscillator oscillator;
  PeriodicOrbitClaim claim = HopfClaim();
  claim.expected_period_sec = 6.0;
  EXPECT_THAT(CheckPeriodicOrbit(oscillator, *oscillator.CreateDefaultContext(), claim),
              FailsWithMessage("the return took 6.28318.* s, not the claimed 6 s"));
}

TEST(PeriodicOrbitCheckTest, UnstableCycleIsNotAStableLimitCycle) {
  // With mu = -0.1 the unit circle repels: multiplier exp(0.4 pi) = 3.51.
  test::HopfOscillator oscillator;
  std::unique_ptr<Context> context = oscillator.CreateDefaultContext();
  static_cast<LeafContext&>(*context).SetNumericParameter(0, Eigen::VectorXd::Constant(1, -0.1));
  PeriodicOrbitClaim claim = HopfClaim();
  claim.expected_multipliers = Eigen::VectorXcd::Constant(1, 1.0 / kMultiplier);
  testing::PeriodicOrbitCheckOptions options;
  options.multiplier_tolerance = 1e-4;  // 3.51 at the same relative accuracy as 0.28
  ReturnMapEstimate estimate;
  EXPECT_TRUE(CheckPeriodicOrbit(oscillator, *context, claim, options, &estimate));
  EXPECT_THAT(estimate, ::testing::Not(IsStableLimitCycle()));
}

TEST(PeriodicOrbitCheckTest, SectionGivenAsAFunctionOfTheContext) {
  // The same orbit, cut at x = 0 falling (theta = pi / 2, the point (0, 1)).
  test::HopfOscillator oscillator;
  std::unique_ptr<Context> context = oscillator.CreateDefaultContext();
  context->SetContinuousStateVector(Eigen::Vector2d(0.0, 1.0));
  PeriodicOrbitClaim claim = HopfClaim();
  claim.guard = "x_zero";
  claim.section_function = [](const Context& c) { return c.CopyContinuousStateVector()[0]; };
  claim.section_direction = CrossingDirection::kFalling;
  EXPECT_TRUE(CheckPeriodicOrbit(oscillator, *context, claim));
}

}  // namespace
}  // namespace poincare
