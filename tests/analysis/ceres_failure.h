#pragma once
// A start from which Ceres fails, for the tests of the finder's logging: the finder's summary
// says so, and Ceres 2.1 logs it to glog.

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "test_systems.h"

namespace poincare::test {

// A damped oscillator x' = v, v' = -x - 0.2 v whose vector field is not finite above x = 1.
// From its top at x = 1 it decays, so the return map is defined there (P(1) = rho < 1), but
// the central difference's run from 1 + h fails at once: the Jacobian fails at the start,
// which Ceres 2.1 logs to glog's ERROR log ("Terminating: Residual and Jacobian evaluation
// failed.") whatever its logging_type.
class CliffOscillator final : public LeafSystem {
 public:
  CliffOscillator() { DeclareContinuousState(Eigen::Vector2d(1.0, 0.0), {"x", "v"}); }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    const double x = c.get_continuous_state()[0], v = c.get_continuous_state()[1];
    (*xdot)[0] = x > 1.0 ? NAN : v;
    (*xdot)[1] = -x - 0.2 * v;
  }
};

inline LimitCycleFinderOptions CliffOptions() {
  LimitCycleFinderOptions options;
  // v = 0 crossed downwards: the top of each oscillation.
  options.section = test::StateZeroSection("v=0", 1, CrossingDirection::kFalling, "x");
  options.template_on_section = true;
  options.max_return_time_sec = 20.0;
  return options;
}

// The finder on the cliff: Ceres fails at the start, and the summary says so.
inline void ExpectCeresFailsOnTheCliff() {
  CliffOscillator cliff;
  auto context = cliff.CreateDefaultContext();
  const LimitCycleSummary summary = FindLimitCycle(cliff, *context, CliffOptions());
  EXPECT_EQ(summary.termination_type, LimitCycleTermination::kNoConvergence);
  EXPECT_THAT(summary.message, ::testing::HasSubstr("Ceres failed: Residual and Jacobian evaluation failed."));
}

}  // namespace poincare::test
