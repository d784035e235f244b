// The seeds' cycles found by FindLimitCycle on the composed diagrams (Klavins & Koditschek):
// the coupled hoppers (section 3.3) and the two-ball juggler (section 2.2), checked against
// the closed forms of models/hopper_analytic.h and models/juggler_analytic.h.
#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "poincare/studies/coupled_hoppers_section.h"
#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/diagrams/coupled_hoppers.h"
#include "poincare/diagrams/two_ball_juggler.h"
#include "poincare/models/hopper_analytic.h"
#include "poincare/models/juggler_analytic.h"
#include "poincare/testing/matchers.h"

namespace poincare {
namespace {

using poincare::testing::AreNearInAnyOrder;
using poincare::testing::IsNear;


// The cycle of the composed diagram at Figure 2's parameters, with a reference run.
class CoupledHoppersCycleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    context_ = hoppers_.get_diagram().CreateDefaultContext();
    options_.section = MakeCoupledHoppersSection();
    options_.warmup_crossings = 2;
  }
  // The exact 5-D section map's multipliers at its fixed point (T, 1/2, T, k_b, k_b)
  // (models/hopper_analytic.h; docs/seeds/klavins_koditschek.md, section 9: 0.510210 +-
  // 0.336770i, 0.316899, 3.5226e-4 and 0), without the zero.
  static Eigen::VectorXcd ExactMultipliers(double k_b, double k_s) {
    const models::HopperParams params{.omega = 6.0, .beta = 0.1};
    const double T = models::CalcFixedPointPeriod(params, k_b);
    models::Vector5d fixed;
    fixed << T, 0.5, T, k_b, k_b;
    Eigen::VectorXcd all = models::CalcExactCoupledReturnMapJacobian(
                               params, models::HopperCoupling{.k_b = k_b, .k_s = k_s}, fixed)
                               .eigenvalues();
    std::sort(all.data(), all.data() + all.size(),
              [](auto a, auto b) { return std::abs(a) > std::abs(b); });
    return all.head(4);
  }

  diagrams::CoupledHoppers hoppers_;  // omega = 6, beta = 0.1, k_b = -2, k_s = 0.1 (Figure 2)
  std::unique_ptr<Context> context_;
  LimitCycleFinderOptions options_;
};

TEST_F(CoupledHoppersCycleTest, AntiPhaseCyclePeriodPhaseAndTheExactMapsMultipliers) {
  const LimitCycleSummary summary = FindLimitCycle(hoppers_.get_diagram(), *context_, options_);
  ASSERT_TRUE(summary.converged) << summary.FullReport();
  EXPECT_LE(summary.residual_norm, 1e-10);
  const models::HopperParams params{.omega = 6.0, .beta = 0.1};
  // T = s_{k_b}(k_b) = a - b k_b + c = 3.2968888553 s (hopper_analytic.h).
  const double T = models::CalcFixedPointPeriod(params, -2.0);
  EXPECT_NEAR(summary.period_sec, T, 1e-9);
  EXPECT_NEAR(summary.fixed_point[0], -2.0, 1e-9);  // the bottom is the set-point k_b
  // phi_2 = (t - t_c,2) / s_2 at hopper 1's bottom: 1/2, anti-phase.
  EXPECT_NEAR(-summary.fixed_point[10] / T, 0.5, 1e-9);
  EXPECT_THAT(summary.multipliers.head(4), AreNearInAnyOrder(ExactMultipliers(-2.0, 0.1), 1e-6));
  EXPECT_LT(summary.multipliers.tail(7).cwiseAbs().maxCoeff(), 1e-6);  // redundant coordinates
  EXPECT_TRUE(summary.is_stable());
}

TEST_F(CoupledHoppersCycleTest, ConvergesFromStartsTwentyPercentOff) {
  const LimitCycleSummary reference = FindLimitCycle(hoppers_.get_diagram(), *context_, options_);
  ASSERT_TRUE(reference.converged) << reference.FullReport();
  for (double factor : {0.8, 1.2}) {
    options_.initial_guess = factor * reference.fixed_point;
    const LimitCycleSummary summary = FindLimitCycle(hoppers_.get_diagram(), *context_, options_);
    ASSERT_TRUE(summary.converged) << factor << "\n" << summary.FullReport();
    EXPECT_LE(summary.residual_norm, 1e-10);
    EXPECT_NEAR(summary.period_sec, reference.period_sec, 1e-9);
    EXPECT_THAT(summary.multipliers.head(4), AreNearInAnyOrder(ExactMultipliers(-2.0, 0.1), 1e-6));
  }
}

TEST_F(CoupledHoppersCycleTest, VariationalAndCentralDifferenceJacobiansAgree) {
  const LimitCycleSummary fd = FindLimitCycle(hoppers_.get_diagram(), *context_, options_);
  options_.jacobian.method = JacobianMethod::kVariational;
  const LimitCycleSummary var = FindLimitCycle(hoppers_.get_diagram(), *context_, options_);
  ASSERT_TRUE(fd.converged) << fd.FullReport();
  ASSERT_TRUE(var.converged) << var.FullReport();
  EXPECT_THAT(var.return_map_jacobian, IsNear(fd.return_map_jacobian, 1e-6));
  EXPECT_THAT(var.multipliers.head(4), AreNearInAnyOrder(ExactMultipliers(-2.0, 0.1), 1e-6));
}

// The juggler's section of map (10): ball 1's impact, after it. Coordinates: ball 1's new
// velocity (its phase velocity, the y of (10)), ball 2's state and the time of its last hit
// (with its height and velocity, its phase and phase velocity, the x and z of (10)).
PoincareSection JugglerImpactSection() {
  PoincareSection s = PoincareSection::AtGuard("ball1/impact");
  s.AddContinuousCoordinate("ball1/bdot")
      .AddContinuousCoordinate("ball2/b")
      .AddContinuousCoordinate("ball2/bdot")
      .AddDiscreteCoordinate("phase2", 0, 0, DiscreteCoordinateKind::kTimeRelative);
  return s;
}

// Ball 1's apex (its velocity falling through 0), where nothing else happens: in phase, both
// balls are hit together, so at an impact section ball 2's state would jump between its
// pre- and post-impact values; at the apex the map is smooth.
PoincareSection JugglerApexSection() {
  PoincareSection s = PoincareSection::AtFunction(
      "ball1 apex", CrossingDirection::kFalling,
      [](const Context& c) { return c.CopyContinuousStateVector()[1]; });
  s.AddContinuousCoordinate("ball1/b")
      .AddContinuousCoordinate("ball2/b")
      .AddContinuousCoordinate("ball2/bdot")
      .AddDiscreteCoordinate("phase1", 0, 0, DiscreteCoordinateKind::kTimeRelative)
      .AddDiscreteCoordinate("phase2", 0, 0, DiscreteCoordinateKind::kTimeRelative);
  return s;
}

diagrams::TwoBallJuggler::Params JugglerParams(double kappa_2) {
  diagrams::TwoBallJuggler::Params p;
  p.kappa_1 = 1.0;  // one hit per ball per second [1/s]
  p.kappa_2 = kappa_2;
  return p;
}

TEST(JugglerCycleTest, OutOfPhaseCycleHasTheMultipliersOfMap10) {
  const diagrams::TwoBallJuggler juggler(JugglerParams(0.01));  // q = 2 pi^2 kappa_2 / kappa_1
  auto context = juggler.get_diagram().CreateDefaultContext();
  // Start 0.2 off anti-phase (40% of the half period): ball 2 at the phase 0.3 instead of 1/2
  // when ball 1 is hit.
  const double g = 9.81, v0 = g / 2.0;  // rebound velocity for phase velocity 1 /s (eq. 9)
  juggler.SetInitialStates(context.get(), {.height = 1e-9, .velocity = v0},
                           {.height = v0 * 0.3 - 0.5 * g * 0.09, .velocity = v0 - g * 0.3});
  LimitCycleFinderOptions options;
  options.section = JugglerImpactSection();
  const LimitCycleSummary summary = FindLimitCycle(juggler.get_diagram(), *context, options);
  ASSERT_TRUE(summary.converged) << summary.FullReport();
  EXPECT_LE(summary.residual_norm, 1e-10);
  // Period 1 / kappa_1 = 1 s; ball 2 at phase 1/2 (its last hit half a period ago).
  EXPECT_NEAR(summary.period_sec, 1.0, 1e-9);
  EXPECT_NEAR(-summary.fixed_point[3], 0.5, 1e-9);
  const models::JugglingFieldParams field{.kappa1 = 1.0, .kappa2 = 0.01};
  const Eigen::Vector2cd expected = models::CalcOutOfPhaseMultipliers(field);
  EXPECT_THAT(summary.multipliers.head(2), AreNearInAnyOrder(expected, 1e-6));
  EXPECT_LT(summary.multipliers.tail(2).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_TRUE(summary.is_stable());
}

// In phase, the balls are hit together, and the order of the two hits switches across the
// cycle: the return map is only piecewise smooth there. Its one-sided Jacobians differ (map
// (10) at x -> 0+ and at x -> 1-, models/juggler_analytic.h) but both have the eigenvalues 0
// and 1 + 4q = 1.7896; a central difference across the switch averages the two sides, so the
// summary's multipliers are no multipliers of either side (1.655 here), though still > 1.
// The instability itself is checked on the nonlinear map: a deviation of 1e-8 s in the hit
// heights grows by a factor that tends to 1 + 4q per period.
TEST(JugglerCycleTest, InPhaseCycleIsFoundUnstableAndItsMapIsNotSmooth) {
  const diagrams::TwoBallJuggler juggler(JugglerParams(0.01));
  auto context = juggler.get_diagram().CreateDefaultContext();  // nearly in phase
  LimitCycleFinderOptions options;
  options.section = JugglerApexSection();
  std::unique_ptr<Context> cycle;
  const LimitCycleSummary summary =
      FindLimitCycle(juggler.get_diagram(), *context, options, &cycle);
  // The balls are hit together: a perturbation changes the order of the hits, so the map has
  // two one-sided Jacobians and no multipliers (docs/limit_cycles.md, the juggler).
  ASSERT_EQ(summary.termination_type, LimitCycleTermination::kNotSmooth) << summary.FullReport();
  EXPECT_THAT(summary.message, ::testing::HasSubstr("the perturbed event sequence differs"));
  EXPECT_EQ(summary.multipliers.size(), 0);
  ASSERT_NE(cycle, nullptr);
  EXPECT_NEAR(summary.period_sec, 1.0, 1e-9);
  EXPECT_NEAR(summary.fixed_point[1], summary.fixed_point[0], 1e-9);  // equal heights
  EXPECT_NEAR(summary.fixed_point[4], summary.fixed_point[3], 1e-9);  // hit together

  const ReturnMap map(juggler.get_diagram(), JugglerApexSection(),
                      ReturnMapOptions{.simulator = options.simulator,
                                       .min_return_time_sec = 0.5});
  Eigen::VectorXd x = summary.fixed_point;
  x[1] += 1e-7;  // ball 2 higher by 1e-7 m at ball 1's apex
  std::vector<double> deviations;
  for (int k = 0; k < 12; ++k) {
    deviations.push_back((x - summary.fixed_point).norm());
    const ReturnMapResult r = map.Calc(*cycle, x);
    ASSERT_TRUE(r.succeeded()) << r.message;
    x = r.point;
  }
  const models::JugglingFieldParams field{.kappa1 = 1.0, .kappa2 = 0.01};
  const double one_sided = models::CalcInPhaseMultipliers(field).maxCoeff();  // 1 + 4q
  EXPECT_GT(deviations.back(), 100 * deviations.front());
  EXPECT_NEAR(deviations[11] / deviations[10], one_sided, 0.01);
}

TEST(JugglerCycleTest, OutOfPhaseVariationalAndCentralDifferencesAgree) {
  const diagrams::TwoBallJuggler juggler(JugglerParams(0.02));
  auto context = juggler.get_diagram().CreateDefaultContext();
  const double g = 9.81, v0 = g / 2.0;
  juggler.SetInitialStates(context.get(), {.height = 1e-9, .velocity = v0},
                           {.height = v0 * 0.45 - 0.5 * g * 0.45 * 0.45, .velocity = v0 - g * 0.45});
  LimitCycleFinderOptions options;
  options.section = JugglerImpactSection();
  const LimitCycleSummary fd = FindLimitCycle(juggler.get_diagram(), *context, options);
  options.jacobian.method = JacobianMethod::kVariational;
  const LimitCycleSummary var = FindLimitCycle(juggler.get_diagram(), *context, options);
  ASSERT_TRUE(fd.converged) << fd.FullReport();
  ASSERT_TRUE(var.converged) << var.FullReport();
  EXPECT_THAT(var.return_map_jacobian, IsNear(fd.return_map_jacobian, 1e-6));
  const models::JugglingFieldParams field{.kappa1 = 1.0, .kappa2 = 0.02};
  EXPECT_THAT(var.multipliers.head(2),
              AreNearInAnyOrder(models::CalcOutOfPhaseMultipliers(field), 1e-6));
}

}  // namespace
}  // namespace poincare
