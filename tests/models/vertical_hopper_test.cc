// VerticalHopper: modes and guards, the bottom-to-bottom map (13), the period, the
// reconstruction of the previous bottom, and the rejected inputs.
#include "poincare/models/vertical_hopper.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/simulator.h"
#include "poincare/models/hopper_analytic.h"
#include "poincare/testing/matchers.h"

namespace poincare::models {
namespace {

using poincare::testing::ThrowsWithMessage;
constexpr double kPi = std::numbers::pi;

SimulatorOptions TightOptions() {
  SimulatorOptions options;
  options.integrator.relative_tolerance = 1e-12;
  options.integrator.absolute_tolerance = 1e-12;
  options.event_time_tolerance_sec = 1e-12;
  return options;
}

// The corrected period (14) from the closed forms (models/hopper_analytic.h; derived in
// docs/seeds/klavins_koditschek.md).
double ExpectedPeriod(const VerticalHopper::Params& p, double k, double x_b) {
  return CalcPeriod({.omega = p.omega, .beta = p.beta, .gravity = p.gravity}, k, x_b);
}

// Simulates one cycle from the bottom (x_b, 0) with the set-point k fixed on the input;
// returns (next bottom, time to it).
std::pair<double, double> SimulateOneCycle(double k, double x_b) {
  VerticalHopper hopper;
  hopper.set_default_state({.height = x_b, .velocity = 0.0, .set_point = k});
  auto context = hopper.CreateDefaultContext();
  context->FixInputPortValue(hopper.set_point_input_port().get_index(),
                             Eigen::VectorXd::Constant(1, k));
  Simulator simulator(hopper, std::move(context), TightOptions());
  simulator.StopAtGuard("bottom");
  const SimulatorStatus status = simulator.AdvanceTo(100.0);
  EXPECT_EQ(status.reason(), SimulatorStatus::Reason::kReachedGuard) << status.FormatMessage();
  const auto bottoms = simulator.get_event_log().Filter("bottom");
  EXPECT_EQ(bottoms.size(), 1u);
  return {bottoms.at(0).state_before[0], bottoms.at(0).time_sec};
}

TEST(VerticalHopperTest, BottomToBottomMapMatchesEquation13) {
  // Eq. (13): f(x_b) = (1 - k_b) x_b / (1 - x_b), for 7 bottoms and 2 set-points.
  double worst = 0.0;
  for (double k : {-1.5, -2.0})
    for (double x_b : {-4.0, -3.0, -2.0, -1.5, -1.0, -0.5, -0.2}) {
      const double expected = CalcBottomReturnMap(k, x_b);  // (1 - k) x_b / (1 - x_b)
      const double next = SimulateOneCycle(k, x_b).first;
      EXPECT_NEAR(next, expected, 1e-9) << "k = " << k << ", x_b = " << x_b;
      worst = std::max(worst, std::abs(next - expected));
    }
  RecordProperty("worst_map_error_m", FormatNumber(worst));
}

TEST(VerticalHopperTest, PeriodMatchesCorrectedClosedForm) {
  const VerticalHopper::Params params;
  double worst = 0.0;
  for (double k : {-1.5, -2.0})
    for (double x_b : {-4.0, -3.0, -2.0, -1.5, -1.0, -0.5, -0.2}) {
      const double expected = ExpectedPeriod(params, k, x_b);
      const double period = SimulateOneCycle(k, x_b).second;
      EXPECT_NEAR(period, expected, 1e-9) << "k = " << k << ", x_b = " << x_b;
      worst = std::max(worst, std::abs(period - expected));
    }
  RecordProperty("worst_period_error_s", FormatNumber(worst));
}

TEST(VerticalHopperTest, ModesFollowFlightCompressionDecompression) {
  VerticalHopper hopper;
  hopper.set_name("hopper");
  hopper.set_default_state({.height = 1.0, .velocity = 0.0, .set_point = -1.5});
  auto context = hopper.CreateDefaultContext();
  context->FixInputPortValue(0, Eigen::VectorXd::Constant(1, -1.5));
  EXPECT_EQ(hopper.GetModeName(*context), "flight");
  Simulator simulator(hopper, std::move(context), TightOptions());
  for (const char* expected : {"compression", "decompression", "flight", "compression"}) {
    simulator.StopAtGuard(std::string(expected) == "compression"     ? "touchdown"
                          : std::string(expected) == "decompression" ? "bottom"
                                                                     : "liftoff");
    ASSERT_TRUE(simulator.AdvanceTo(100.0).succeeded());
    EXPECT_EQ(hopper.GetModeName(simulator.get_context()), expected);
  }
  const auto& log = simulator.get_event_log();
  ASSERT_EQ(log.size(), 4);
  EXPECT_EQ(log[0].guard_name, "touchdown");
  EXPECT_EQ(log[1].guard_name, "bottom");
  EXPECT_EQ(log[2].guard_name, "liftoff");
  // Touchdown from rest at x = 1 m: t = sqrt(2 / g).
  EXPECT_NEAR(log[0].time_sec, std::sqrt(2.0 / 9.81), 1e-10);
}

TEST(VerticalHopperTest, ActiveTransitionsLeaveTheCurrentMode) {
  VerticalHopper hopper;
  auto context = hopper.CreateDefaultContext();
  const auto active = hopper.GetActiveTransitions(*context);
  ASSERT_EQ(active.size(), 1u);
  EXPECT_EQ(active[0]->name, "touchdown");
  EXPECT_EQ(hopper.get_mode_name(active[0]->to_mode), "compression");
  EXPECT_EQ(hopper.GetTransition("bottom").from_mode, VerticalHopper::kCompression);
  EXPECT_TRUE(hopper.GetTransition("bottom").has_reset);
  EXPECT_FALSE(hopper.GetTransition("liftoff").has_reset);
}

TEST(VerticalHopperTest, BottomResetRecordsTheCycleAndThrustFactor) {
  VerticalHopper hopper;
  const double k = -2.0, x_b = -1.0;
  hopper.set_default_state({.height = 0.0, .velocity = -3.0, .set_point = k});
  auto context = hopper.CreateDefaultContext();
  context->FixInputPortValue(0, Eigen::VectorXd::Constant(1, k));
  Simulator simulator(hopper, std::move(context), TightOptions());
  simulator.StopAtGuard("bottom");
  simulator.AdvanceTo(100.0);
  const VerticalHopper::CycleRecord cycle = hopper.GetCycle(simulator.get_context());
  EXPECT_EQ(cycle.mode, VerticalHopper::kDecompression);
  EXPECT_EQ(cycle.bottom_time_sec, simulator.get_context().get_time());
  EXPECT_EQ(cycle.set_point, k);
  // tau = (1 - k_b) e^(beta pi) / (1 - x_b) (section 3.1).
  EXPECT_NEAR(cycle.thrust_factor,
              (1.0 - k) * std::exp(0.1 * kPi) / (1.0 - cycle.bottom_height), 1e-15);
  (void)x_b;
}

TEST(VerticalHopperTest, ReconstructedBottomOfAFlightStateMatchesSimulation) {
  // Simulate from the bottom (-1.2, 0) at t = 0 into the flight, then reconstruct the
  // bottom from the flight state: it must be (-1.2, t_b = 0).
  const double k = -1.5, x_b = -1.2;
  VerticalHopper hopper;
  hopper.set_default_state({.height = x_b, .velocity = 0.0, .set_point = k});
  auto context = hopper.CreateDefaultContext();
  context->FixInputPortValue(0, Eigen::VectorXd::Constant(1, k));
  Simulator simulator(hopper, std::move(context), TightOptions());
  for (double t : {0.5, 1.0}) {  // both in the first flight (lift-off at 0.11 s)
    simulator.AdvanceTo(t);
    const Eigen::VectorXd x = simulator.get_context().CopyContinuousStateVector();
    ASSERT_EQ(hopper.GetModeName(simulator.get_context()), "flight");
    const auto r = VerticalHopper::ReconstructCycle(
        {}, {.height = x[0], .velocity = x[1], .set_point = k}, t);
    EXPECT_NEAR(r.bottom_height, x_b, 1e-9);
    EXPECT_NEAR(r.bottom_time_sec, 0.0, 1e-9);
  }
}

TEST(VerticalHopperTest, ReconstructedBottomOfACompressionStateMatchesSimulation) {
  const double k = -1.5, x_b = -1.2;
  VerticalHopper hopper;
  hopper.set_default_state({.height = x_b, .velocity = 0.0, .set_point = k});
  auto context = hopper.CreateDefaultContext();
  context->FixInputPortValue(0, Eigen::VectorXd::Constant(1, k));
  Simulator simulator(hopper, std::move(context), TightOptions());
  simulator.StopAtGuard("touchdown");
  simulator.AdvanceTo(100.0);
  const double t = simulator.get_context().get_time() + 0.1;  // compression lasts 0.245 s
  simulator.AdvanceTo(t);
  const Eigen::VectorXd x = simulator.get_context().CopyContinuousStateVector();
  ASSERT_EQ(hopper.GetModeName(simulator.get_context()), "compression");
  const auto r =
      VerticalHopper::ReconstructCycle({}, {.height = x[0], .velocity = x[1], .set_point = k}, t);
  EXPECT_EQ(r.mode, VerticalHopper::kCompression);
  EXPECT_NEAR(r.bottom_height, x_b, 1e-9);
  EXPECT_NEAR(r.bottom_time_sec, 0.0, 1e-9);
}

TEST(VerticalHopperTest, SetPointAtOrAboveOneIsRejectedAtTheBottom) {
  VerticalHopper hopper;
  hopper.set_name("hopper1");
  hopper.set_default_state({.height = 1.0, .velocity = 0.0, .set_point = -1.5});
  auto context = hopper.CreateDefaultContext();
  context->FixInputPortValue(0, Eigen::VectorXd::Constant(1, 1.0));
  Simulator simulator(hopper, std::move(context), TightOptions());
  EXPECT_THAT([&] { simulator.AdvanceTo(10.0); },
              ThrowsWithMessage("guard 'bottom' of system 'hopper1' at t = .* s: the set-point "
                                "k_b = 1 read from input port 'set_point' must be finite and < 1"));
}

TEST(VerticalHopperTest, BottomAtZeroHeightIsRejected) {
  VerticalHopper hopper;
  hopper.set_name("hopper1");
  auto context = hopper.CreateDefaultContext();
  context->FixInputPortValue(0, Eigen::VectorXd::Constant(1, -1.5));
  auto& leaf = static_cast<LeafContext&>(*context);
  hopper.SetMode(&leaf, "compression");
  leaf.SetContinuousState(Eigen::Vector2d(0.0, 0.0));
  EXPECT_THAT([&] { hopper.GetTransition("bottom").guard->ApplyReset(&leaf); },
              ThrowsWithMessage("system 'hopper1' at t = 0 s: the bottom is at x_b = 0 m, but a "
                                "bottom must have x_b < 0 \\(from x_b = 0 decompression never"));
  EXPECT_EQ(hopper.GetModeName(leaf), "compression");  // the failed reset changed nothing
}

TEST(VerticalHopperTest, InvalidInitialStatesAreRejectedWithTheValue) {
  VerticalHopper hopper;
  EXPECT_THAT([&] { hopper.set_default_state({.height = -0.5, .velocity = 1.0, .set_point = -1.5}); },
              ThrowsWithMessage("\\(-0.5, 1\\) is a decompression state"));
  EXPECT_THAT([&] { hopper.set_default_state({.height = 0.0, .velocity = 0.0, .set_point = -1.5}); },
              ThrowsWithMessage("\\(0, 0\\) is the rest state"));
  EXPECT_THAT([&] { hopper.set_default_state({.height = 1.0, .velocity = 0.0, .set_point = 1.0}); },
              ThrowsWithMessage("the set-point 1 m must be finite and < 1"));
  EXPECT_THAT([&] { hopper.set_default_state({.height = 100.0, .velocity = 0.0, .set_point = -1.5}); },
              ThrowsWithMessage("no bottom leads to"));
}

TEST(VerticalHopperTest, ParametersAreNamedForSweeps) {
  VerticalHopper hopper({.omega = 5.0, .beta = 0.2, .gravity = 9.0});
  auto context = hopper.CreateDefaultContext();
  const auto& leaf = static_cast<const LeafContext&>(*context);
  EXPECT_EQ(leaf.get_numeric_parameter(hopper.GetNumericParameterIndex("omega"))[0], 5.0);
  EXPECT_EQ(leaf.get_numeric_parameter(hopper.GetNumericParameterIndex("beta"))[0], 0.2);
  EXPECT_EQ(leaf.get_numeric_parameter(hopper.GetNumericParameterIndex("gravity"))[0], 9.0);
  EXPECT_THAT([] { VerticalHopper({.omega = -1.0}); }, ThrowsWithMessage("omega must be finite and > 0"));
}

}  // namespace
}  // namespace poincare::models
