// Guard sampling against the step length: a crossing pair inside one step is seen only if
// a sample falls between the two crossings, so a scheme with longer steps needs more
// samples a step (SimulatorOptions::guard_samples_per_step) or a bound on the spacing in
// time (SimulatorOptions::max_guard_sample_spacing_sec), which does not depend on the step.
#include <cmath>
#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/framework/simulator.h"
#include "test_systems.h"

namespace poincare {
namespace {

using test::TightOptions;

// x'' = -x from (x, v) = (0, 1): x = sin t. Guard "peak" (witness, rising) on
// g = x - (1 - depth): positive for 2 acos(1 - depth) s around each maximum
// t = pi/2 + 2 k pi, so each maximum is a crossing pair that far apart.
class Peaks final : public LeafSystem {
 public:
  explicit Peaks(double depth) {
    DeclareContinuousState(Eigen::Vector2d(0.0, 1.0), {"x", "v"});
    DeclareGuard("peak", CrossingDirection::kRising, [depth](const LeafContext& c) {
      return c.get_continuous_state()[0] - (1.0 - depth);
    });
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    (*xdot)[0] = c.get_continuous_state()[1];
    (*xdot)[1] = -c.get_continuous_state()[0];
  }
};

constexpr int kMaxima = 16;  // in [0, 32 pi]
constexpr double kEnd = 32.0 * std::numbers::pi;

struct Outcome {
  int events;
  long long steps;
};

Outcome Simulate(const System& system, SimulatorOptions options) {
  Simulator simulator(system, options);
  EXPECT_TRUE(simulator.AdvanceTo(kEnd).succeeded());
  return {simulator.get_event_log().size(), simulator.get_statistics().steps};
}

SimulatorOptions Dop853() {
  SimulatorOptions options = TightOptions();
  options.scheme = IntegrationScheme::kDormandPrince853;
  return options;
}

// The pair is 2 acos(1 - 3e-4) = 0.049 s apart: longer than Dormand-Prince 5(4)'s sample
// spacing at 1e-12 (a third of its step), shorter than DOP853's with 2 samples (a third of a
// step about 8 times as long); the numbers of steps say so below.
constexpr double kDepth = 3e-4;

TEST(GuardSamplingTest, ACrossingPairThatDormandPrinceSeesDop853WithTwoSamplesMisses) {
  const Peaks peaks(kDepth);
  const double window = 2.0 * std::acos(1.0 - kDepth);
  const Outcome dp5 = Simulate(peaks, TightOptions());
  EXPECT_LT(kEnd / dp5.steps / 3.0, window);  // its mean sample spacing is inside the pair
  EXPECT_EQ(dp5.events, kMaxima);
  const Outcome dop853 = Simulate(peaks, Dop853());
  EXPECT_GT(kEnd / dop853.steps / 3.0, window);
  EXPECT_LT(dop853.events, kMaxima);
}

TEST(GuardSamplingTest, Dop853WithEightSamplesOrASpacingBoundSeesEveryPair) {
  const Peaks peaks(kDepth);
  SimulatorOptions eight = Dop853();
  eight.guard_samples_per_step = 8;
  const Outcome with_eight = Simulate(peaks, eight);
  EXPECT_EQ(with_eight.events, kMaxima);
  // A bound in time: the samples no farther apart than the pair, whatever the step.
  SimulatorOptions bounded = Dop853();
  bounded.max_guard_sample_spacing_sec = 0.04;
  const Outcome with_bound = Simulate(peaks, bounded);
  EXPECT_EQ(with_bound.events, kMaxima);
  // The same events, so the same restarts and steps: the bound adds samples, not steps.
  EXPECT_EQ(with_bound.steps, with_eight.steps);
}

TEST(GuardSamplingTest, TheSpacingBoundMustBePositive) {
  SimulatorOptions options;
  options.max_guard_sample_spacing_sec = 0.0;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_EQ(why, "SimulatorOptions::max_guard_sample_spacing_sec must be > 0 (infinity for no "
                 "bound); it is 0.");
}

}  // namespace
}  // namespace poincare
