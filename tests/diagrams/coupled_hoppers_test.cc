// CoupledHoppers: convergence to out-of-phase hopping at the set-point (section 3.3 and
// Figure 2 of the seed), no convergence without coupling, and the diagram's structure.
#include "poincare/diagrams/coupled_hoppers.h"

#include <cmath>

#include <gtest/gtest.h>

#include "poincare/framework/error.h"
#include "poincare/framework/simulator.h"
#include "poincare/models/hopper_analytic.h"
#include "poincare/testing/matchers.h"

namespace poincare::diagrams {
namespace {

using poincare::testing::ThrowsWithMessage;
using State = CoupledHoppers::InitialState;

SimulatorOptions TightOptions() {
  SimulatorOptions options;
  options.integrator.relative_tolerance = 1e-12;
  options.integrator.absolute_tolerance = 1e-12;
  options.event_time_tolerance_sec = 1e-12;
  return options;
}

std::vector<CoupledHoppers::Hop> SimulateFrom(const CoupledHoppers::Params& params, int num_hops) {
  CoupledHoppers hoppers(params);
  Simulator simulator(hoppers.get_diagram(), TightOptions());
  return hoppers.SimulateHops(&simulator, num_hops);
}

// Figure 2: omega = 6, beta = 0.1, k_b = -2, k_s = 0.1. The multipliers of the exact section
// map at (T, 1/2, T) have modulus <= 0.62 (models::CalcExactCoupledReturnMapJacobian), and
// the in-phase orbit is repelling (multiplier 1.46), so 200 hops are plenty.
void ExpectConvergedToOutOfPhase(const std::vector<CoupledHoppers::Hop>& hops, double k_b) {
  const CoupledHoppers::Hop& last = hops.back();
  EXPECT_NEAR(last.phase_difference, 0.5, 1e-9);  // the fixed point of map (17): phi_2 = 1/2
  EXPECT_NEAR(last.bottom_height_1, k_b, 1e-9);   // the fixed point of map (13)
  EXPECT_NEAR(last.bottom_height_2, k_b, 1e-9);
  // T = s_{k_b}(k_b), the period of the fixed point (models::CalcFixedPointPeriod).
  const double T = models::CalcFixedPointPeriod({.omega = 6.0, .beta = 0.1}, k_b);
  EXPECT_NEAR(last.period_1, T, 1e-9);
}

struct Start {
  const char* what;
  State hopper1, hopper2;
};

class CoupledHoppersConvergenceTest : public ::testing::TestWithParam<Start> {};

TEST_P(CoupledHoppersConvergenceTest, ConvergesToPhaseDifferenceHalfAtTheSetPoint) {
  CoupledHoppers::Params params;
  params.initial_states = {GetParam().hopper1, GetParam().hopper2};
  const auto hops = SimulateFrom(params, 200);
  ExpectConvergedToOutOfPhase(hops, params.k_b);
  RecordProperty("hops_to_1e-6", CoupledHoppers::CountHopsToPhaseTolerance(hops, 1e-6));
}

INSTANTIATE_TEST_SUITE_P(
    FromDifferentStarts, CoupledHoppersConvergenceTest,
    ::testing::Values(
        Start{"default", {.height = 2.0, .velocity = 0.0, .set_point = -2.0},
              {.height = 0.5, .velocity = -4.0, .set_point = -2.0}},
        // Both at a bottom 1e-4 s apart: hopper 2 is still descending to its bottom.
        Start{"nearly_simultaneous_bottoms", {.height = -2.0, .velocity = 0.0, .set_point = -2.0},
              {.height = -2.0 + 1e-8, .velocity = -2.9e-4, .set_point = -2.0}},
        // The same apex height, hopper 2 1e-3 s behind: nearly in phase.
        Start{"nearly_in_phase", {.height = 5.0, .velocity = 0.0, .set_point = -2.0},
              {.height = 5.0 - 0.5 * 9.81 * 1e-6, .velocity = -9.81e-3, .set_point = -2.0}},
        Start{"low_and_high", {.height = 0.1, .velocity = 0.5, .set_point = -1.0},
              {.height = 12.0, .velocity = -3.0, .set_point = -3.0}},
        Start{"compressions", {.height = -0.3, .velocity = -2.0, .set_point = -2.0},
              {.height = -1.0, .velocity = -0.5, .set_point = -2.5}},
        Start{"already_out_of_phase_above", {.height = -3.0, .velocity = 0.0, .set_point = -2.0},
              {.height = 9.0, .velocity = 0.0, .set_point = -2.0}}),
    [](const ::testing::TestParamInfo<Start>& info) { return std::string(info.param.what); });

TEST(CoupledHoppersTest, MeasuredPeriodEstimatorAlsoConverges) {
  CoupledHoppers::Params params;
  params.period_source = PhaseEstimator::PeriodSource::kMeasured;
  ExpectConvergedToOutOfPhase(SimulateFrom(params, 300), params.k_b);
}

TEST(CoupledHoppersTest, WithoutCouplingThePhaseDifferenceDoesNotConverge) {
  // k_s = 0: each hopper converges to k_b on its own (map 13) but the phase difference is
  // only neutrally stable (a multiplier 1, section 3.4): it settles where the transient
  // leaves it, not at 1/2.
  CoupledHoppers::Params params;
  params.k_s = 0.0;
  params.initial_states = {State{.height = 5.0, .velocity = 0.0, .set_point = -2.0},
                           State{.height = 3.0, .velocity = -3.0, .set_point = -2.0}};
  const auto hops = SimulateFrom(params, 100);
  EXPECT_NEAR(hops.back().bottom_height_1, params.k_b, 1e-9);
  EXPECT_GT(std::abs(hops.back().phase_difference - 0.5), 0.05);
  EXPECT_EQ(CoupledHoppers::CountHopsToPhaseTolerance(hops, 1e-3), -1);
  // It has stopped moving: the last ten hops agree to 1e-9.
  EXPECT_NEAR(hops[89].phase_difference, hops[99].phase_difference, 1e-9);
}

TEST(CoupledHoppersTest, SimulatedSectionMapMatchesTheExactClosedForm) {
  // Three successive section states (T_1, phi_2, T_2, k_1, k_2) against
  // models::CalcExactCoupledReturnMap() applied to the first.
  CoupledHoppers hoppers;
  Simulator simulator(hoppers.get_diagram(), TightOptions());
  const auto& root = simulator.get_context();
  auto section = [&] {
    const auto c1 = hoppers.get_hopper(1).GetCycle(root);
    const auto c2 = hoppers.get_hopper(2).GetCycle(root);
    // Just after hopper 1's reset; the map's state is taken just before it: T_1 is the
    // period of the cycle just ended, k_1 its set-point.
    return std::make_tuple(c1, c2, hoppers.GetPhase(root, 2));
  };
  hoppers.SimulateHops(&simulator, 3);
  const auto [a1, a2, phi_a] = section();
  const double t_a = root.get_time();
  hoppers.SimulateHops(&simulator, 1);
  const auto [b1, b2, phi_b] = section();
  const double T1_a = root.get_time() - t_a;  // the cycle that started at hop a
  // State at hop b (before its reset): (T_1 = duration of the cycle a->b, phi_2, T_2,
  // k_1 = the set-point of the cycle a->b, k_2 = hopper 2's current set-point).
  models::Vector5d x;
  x << T1_a, phi_b, b2.period_sec, a1.set_point, b2.set_point;
  (void)a2;
  (void)phi_a;
  hoppers.SimulateHops(&simulator, 1);
  const auto [c1, c2, phi_c] = section();
  const models::HopperParams hp{.omega = 6.0, .beta = 0.1};
  const models::Vector5d predicted =
      models::CalcExactCoupledReturnMap(hp, {.k_b = -2.0, .k_s = 0.1}, x);
  // The map's state just before hopper 1's next reset: T_1' = s_{k_1'}(x_b') = period of
  // the cycle started at b; phi_2'; T_2' = hopper 2's current period; k_1' and k_2'.
  EXPECT_NEAR(predicted[0], b1.period_sec, 1e-9);
  EXPECT_NEAR(predicted[1], phi_c, 1e-9);
  EXPECT_NEAR(predicted[2], c2.period_sec, 1e-9);
  EXPECT_NEAR(predicted[3], b1.set_point, 1e-12);
  EXPECT_NEAR(predicted[4], c2.set_point, 1e-12);
}

TEST(CoupledHoppersTest, GuardsAreReachableByName) {
  CoupledHoppers hoppers;
  Simulator simulator(hoppers.get_diagram(), TightOptions());
  for (const char* name : {"hopper1/bottom", "hopper2/bottom", "hopper1/touchdown",
                           "hopper2/liftoff", "phase1/section", "phase2/section"})
    EXPECT_GE(simulator.FindGuardSlot(name), 0) << name;
  EXPECT_EQ(hoppers.get_diagram().get_name(), "coupled_hoppers");
  EXPECT_EQ(hoppers.get_diagram().num_continuous_states(), 4);
}

TEST(CoupledHoppersTest, EstimatorCrossingTimeEqualsHopperBottomTime) {
  CoupledHoppers hoppers;
  Simulator simulator(hoppers.get_diagram(), TightOptions());
  hoppers.SimulateHops(&simulator, 5);
  for (int i : {1, 2})
    EXPECT_EQ(hoppers.get_estimator(i).GetCrossingState(simulator.get_context())[0],
              hoppers.get_hopper(i).GetCycle(simulator.get_context()).bottom_time_sec);
}

TEST(CoupledHoppersTest, SetPointsThatCanReachOneAreRejected) {
  CoupledHoppers::Params params;
  params.k_b = -0.05;
  params.k_s = 1.1;
  EXPECT_THAT([&] { CoupledHoppers hoppers(params); },
              ThrowsWithMessage("need k_b < 0 and k_b \\+ \\|k_s\\| < 1 .*k_b = -0.05, k_s = 1.1"));
}

}  // namespace
}  // namespace poincare::diagrams
