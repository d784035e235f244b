// IsStableLimitCycle on the analysis library's LimitCycleSummary, and CheckPeriodicOrbit
// against FindLimitCycle: two independent computations of one cycle must agree.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/testing/matchers.h"
#include "poincare/testing/periodic_orbit_checks.h"
#include "toolkit_test_systems.h"

namespace poincare {
namespace {

using poincare::testing::CheckPeriodicOrbit;
using poincare::testing::IsStableLimitCycle;

LimitCycleSummary FindHopfCycle(const System& oscillator, const Context& start,
                                std::unique_ptr<Context>* cycle) {
  LimitCycleFinderOptions options;
  options.section = PoincareSection::AtGuard("section").AddContinuousCoordinate("x");
  return FindLimitCycle(oscillator, start, options, cycle);
}

TEST(LimitCycleSummaryTest, FinderSummaryOfAnAttractingCycleIsAStableLimitCycle) {
  test::HopfOscillator oscillator;
  std::unique_ptr<Context> start = oscillator.CreateDefaultContext();
  start->SetContinuousStateVector(Eigen::Vector2d(1.2, 0.0));
  std::unique_ptr<Context> cycle;
  const LimitCycleSummary summary = FindHopfCycle(oscillator, *start, &cycle);
  ASSERT_TRUE(summary.converged) << summary.BriefReport();
  EXPECT_THAT(summary, IsStableLimitCycle());
}

TEST(LimitCycleSummaryTest, CheckPeriodicOrbitConfirmsTheFindersCycleAndMultipliers) {
  test::HopfOscillator oscillator;
  std::unique_ptr<Context> start = oscillator.CreateDefaultContext();
  start->SetContinuousStateVector(Eigen::Vector2d(1.2, 0.0));
  std::unique_ptr<Context> cycle;
  const LimitCycleSummary summary = FindHopfCycle(oscillator, *start, &cycle);
  ASSERT_TRUE(summary.converged && cycle != nullptr) << summary.BriefReport();
  testing::PeriodicOrbitClaim claim;
  claim.guard = "section";
  claim.expected_period_sec = summary.period_sec;
  claim.expected_multipliers = summary.multipliers;  // one, on the 1-D section coordinate x
  testing::PeriodicOrbitCheckOptions options;
  // The finder stops at |P(xi) - xi|_2 <= 1e-10 (its residual_tolerance).
  options.fixed_point_tolerance = 1e-9;
  EXPECT_TRUE(CheckPeriodicOrbit(oscillator, *cycle, claim, options));
}

}  // namespace
}  // namespace poincare
