// Guard events that are never lost and never doubled: either-direction guards with resets
// that reverse the motion, near-simultaneous crossings, simultaneous events and Zeno,
// isolation at large t, withheld resets, passes through a surface, sampling bounds,
// rewound contexts, non-finite guards, and errors raised by user callbacks.
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/framework/simulator.h"
#include "poincare/testing/matchers.h"
#include "test_systems.h"

namespace poincare {
namespace {

using poincare::testing::ThrowsWithMessage;
using test::Ball;
using test::TightOptions;
constexpr double kGravity = 9.81;  // [m/s^2]


// x' = 1 from x(0) = 0 (so x = t), with rising guards g_k(x) and no resets.
class Clock final : public LeafSystem {
 public:
  explicit Clock(std::vector<std::function<double(double)>> guards, GuardOptions options = {}) {
    DeclareContinuousState(Eigen::VectorXd::Zero(1), {"x"});
    for (int k = 0; k < static_cast<int>(guards.size()); ++k)
      DeclareGuard(
          "g" + std::to_string(k), CrossingDirection::kRising,
          [g = guards[k]](const LeafContext& c) { return g(c.get_continuous_state()[0]); }, {},
          options);
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext&, DerivativeOutput* xdot) const final {
    (*xdot)[0] = 1.0;
  }
};


// Impact times of a ball dropped from rest at h0 with restitution e: t1 = sqrt(2 h0 / g),
// then each flight lasts 2 e^k v1 / g with v1 = g t1.
std::vector<double> ClosedFormImpactTimes(double h0, double e, double t_end) {
  const double t1 = std::sqrt(2.0 * h0 / kGravity);
  std::vector<double> times;
  double t = t1, flight = 2.0 * t1;
  while (t < t_end) {
    times.push_back(t);
    flight *= e;
    t += flight;
  }
  return times;
}

TEST(GuardEventTest, EitherDirectionGuardWithReversingResetBouncesAtClosedFormTimes) {
  Ball ball(0.9, 1.0, CrossingDirection::kBoth);
  Simulator simulator(ball, TightOptions());
  const SimulatorStatus status = simulator.AdvanceTo(2.0);
  ASSERT_TRUE(status.succeeded()) << status.FormatMessage();
  const std::vector<double> expected = ClosedFormImpactTimes(1.0, 0.9, 2.0);
  ASSERT_EQ(expected.size(), 3u);  // 0.4515, 1.2643, 1.9957 s
  ASSERT_EQ(simulator.get_event_log().size(), 3);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(simulator.get_event_log()[i].time_sec, expected[i], 1e-9) << "impact " << i;
}

TEST(GuardEventTest, EitherDirectionWitnessAtAReversalFiresOnce) {
  // A witness on the floor beside the floor guard: the bounce reverses the motion at the
  // witness's own surface, and it must not read the way back as a second crossing.
  Ball ball(0.9, 1.0, CrossingDirection::kFalling);
  Simulator simulator(ball, TightOptions());
  simulator.AddWitness("at_floor", CrossingDirection::kBoth,
                       [](const Context& c) { return c.CopyContinuousStateVector()[0]; });
  const SimulatorStatus status = simulator.AdvanceTo(2.0);
  ASSERT_TRUE(status.succeeded()) << status.FormatMessage();
  EXPECT_EQ(simulator.guard_fire_count(simulator.FindGuardSlot("at_floor")), 3);
  EXPECT_EQ(simulator.guard_fire_count(simulator.FindGuardSlot("floor")), 3);
}

TEST(GuardEventTest, ThreeNearSimultaneousGuardsAllFireEachAtItsOwnCrossing) {
  // Roots 0.5, 0.5 + 8.78e-13 and 0.5 + 5.97e-13 s, within one event time tolerance
  // (1e-12 s) of each other but not of each other's bracket ends.
  const double r1 = 0.5, r2 = 0.50000000000087752, r3 = 0.50000000000059674;
  Clock clock({[r1](double x) { return x - r1; }, [r2](double x) { return x - r2; },
               [r3](double x) { return std::cbrt(x - r3); }});
  Simulator simulator(clock, TightOptions());
  ASSERT_TRUE(simulator.AdvanceTo(1.0).succeeded());
  const EventLog& log = simulator.get_event_log();
  ASSERT_EQ(log.size(), 3);
  const double tol = simulator.get_options().event_time_tolerance_sec;
  std::vector<double> roots = {r1, r2, r3};
  for (int i = 0; i < 3; ++i) {
    const int k = log[i].guard_name.back() - '0';
    // A group fires at its latest member's bracket end: within 2 tolerances of each root.
    EXPECT_NEAR(log[i].time_sec, roots[k], 2.0 * tol) << log[i].guard_name;
    EXPECT_GE(log[i].time_sec, roots[k]) << "an event is on the far side of its crossing";
    if (i > 0) {
      EXPECT_GE(log[i].time_sec, log[i - 1].time_sec);
    }
  }
}

// Random triples of rising guards with roots within a few tolerances of each other, of one
// shape; returns how many of the 3 * count crossings were not reported exactly once.
int LostInRandomTriples(const std::string& shape, double tolerance, int count,
                        unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> offset(0.0, 3.0 * tolerance);
  auto make = [&shape](double r) -> std::function<double(double)> {
    if (shape == "step") return [r](double x) { return x >= r ? 1.0 : -1.0; };
    if (shape == "cbrt") return [r](double x) { return std::cbrt(x - r); };
    if (shape == "expm1") return [r](double x) { return std::expm1(x - r); };
    return [r](double x) { return std::atan(1e8 * (x - r)); };  // steep: slope 1e8 at r
  };
  SimulatorOptions options = TightOptions();
  options.event_time_tolerance_sec = tolerance;
  int lost = 0;
  for (int trial = 0; trial < count; ++trial) {
    const double base = 0.25 + 0.5 * static_cast<double>(trial) / count;
    Clock clock({make(base + offset(random)), make(base + offset(random)),
                 make(base + offset(random))});
    Simulator simulator(clock, options);
    const SimulatorStatus status = simulator.AdvanceTo(1.0);
    if (!status.succeeded()) {
      lost += 3;
      continue;
    }
    for (int k = 0; k < 3; ++k)
      if (simulator.guard_fire_count(k) != 1) ++lost;
  }
  return lost;
}

TEST(GuardEventTest, NoCrossingOfRandomNearSimultaneousStepGuardsIsLost) {
  EXPECT_EQ(LostInRandomTriples("step", 1e-12, 1000, 1), 0);
}

TEST(GuardEventTest, NoCrossingOfRandomNearSimultaneousCubeRootGuardsIsLost) {
  EXPECT_EQ(LostInRandomTriples("cbrt", 1e-12, 1000, 2), 0);
}

TEST(GuardEventTest, NoCrossingOfRandomNearSimultaneousExpm1GuardsIsLost) {
  EXPECT_EQ(LostInRandomTriples("expm1", 1e-12, 1000, 3), 0);
}

TEST(GuardEventTest, NoCrossingOfRandomNearSimultaneousSteepAtanGuardsIsLostAtCoarseTolerance) {
  EXPECT_EQ(LostInRandomTriples("atan", 1e-6, 1000, 4), 0);
}

// n balls dropped from one height, each its own leaf: every impact is at the same instant.
void ExpectSimultaneousBallsAreNotZeno(int n) {
  DiagramBuilder builder;
  for (int i = 0; i < n; ++i)
    builder.AddNamedSystem("ball" + std::to_string(i),
                           std::make_unique<Ball>(0.9, 1.0, CrossingDirection::kFalling));
  auto diagram = builder.Build();
  Simulator simulator(*diagram, TightOptions());
  // Two impacts each: at 0.4515 s and 1.2643 s.
  const SimulatorStatus status = simulator.AdvanceTo(1.5);
  ASSERT_TRUE(status.succeeded()) << status.FormatMessage();
  ASSERT_EQ(simulator.get_event_log().size(), 2 * n);
  const std::vector<double> expected = ClosedFormImpactTimes(1.0, 0.9, 1.5);
  for (int i = 0; i < 2 * n; ++i)
    EXPECT_NEAR(simulator.get_event_log()[i].time_sec, expected[i / n], 1e-9);
}

TEST(GuardEventTest, TenSimultaneousImpactsCountAsOneInstantNotZeno) {
  ExpectSimultaneousBallsAreNotZeno(10);
}

TEST(GuardEventTest, HundredSimultaneousImpactsCountAsOneInstantNotZeno) {
  ExpectSimultaneousBallsAreNotZeno(100);
}

TEST(GuardEventTest, ZenoByEventCountNamesTheRule) {
  Ball ball(0.5, 1.0, CrossingDirection::kFalling);
  Simulator simulator(ball, TightOptions());
  const SimulatorStatus status = simulator.AdvanceTo(10.0);
  ASSERT_EQ(status.reason(), SimulatorStatus::Reason::kZeno);
  EXPECT_NE(status.FormatMessage().find("zeno_max_events"), std::string::npos)
      << status.FormatMessage();
  EXPECT_NE(status.FormatMessage().find("event instants"), std::string::npos);
}

TEST(GuardEventTest, ZenoByUnresolvableRefiringNamesTheRule) {
  // A rising guard on x - 0.5 whose reset moves x back by 1e-9 at x' = 100: it fires again
  // 1e-11 s later, within the 100 tolerances (1e-10 s) that separate resolvable firings.
  class Repeater final : public LeafSystem {
   public:
    Repeater() {
      DeclareContinuousState(Eigen::VectorXd::Zero(1), {"x"});
      DeclareGuard(
          "mark", CrossingDirection::kRising,
          [](const LeafContext& c) { return c.get_continuous_state()[0] - 0.5; },
          [](LeafContext* c) { c->GetMutableContinuousState()[0] = 0.5 - 1e-9; });
    }

   private:
    void DoCalcTimeDerivatives(const LeafContext&, DerivativeOutput* xdot) const final {
      (*xdot)[0] = 100.0;  // 1e-9 m back takes 1e-11 s to cover again
    }
  };
  Repeater repeater;
  SimulatorOptions options = TightOptions();
  options.guard_rearm_band = 1e-12;
  Simulator simulator(repeater, options);
  const SimulatorStatus status = simulator.AdvanceTo(1.0);
  ASSERT_EQ(status.reason(), SimulatorStatus::Reason::kZeno) << status.FormatMessage();
  EXPECT_NE(status.FormatMessage().find("fired twice"), std::string::npos)
      << status.FormatMessage();
  EXPECT_NE(status.FormatMessage().find("100 event time tolerances"), std::string::npos);
}

TEST(GuardEventTest, IsolationAtLargeTimesStopsAtTheResolutionOfTime) {
  // At t = 1e5 s doubles are 1.5e-11 s apart, coarser than the 1e-12 s tolerance: each
  // bracket closes at a few spacings instead of running to the iteration cap (300).
  Ball ball(1.0, 1.0, CrossingDirection::kFalling);
  Simulator simulator(ball, TightOptions());
  simulator.get_mutable_context().SetTime(1e5);
  ASSERT_TRUE(simulator.AdvanceTo(1e5 + 10.0).succeeded());
  const auto stats = simulator.get_statistics();
  ASSERT_GE(stats.events, 10);  // a 1 m drop: one impact every 0.903 s
  EXPECT_EQ(stats.events_at_time_resolution, stats.events);
  const double spacing = std::nextafter(1e5, 2e5) - 1e5;
  for (const EventRecord& e : simulator.get_event_log().records())
    EXPECT_LE(e.isolation_width_sec, 8.0 * spacing);
  // Guard evaluations: ~40 per step for the samples, and a bounded number per event.
  EXPECT_LT(static_cast<double>(stats.guard_evaluations),
            3.0 * stats.steps + 60.0 * stats.events);
}

TEST(GuardEventTest, ResumingAfterAStopWithTheResetWithheldAppliesIt) {
  Ball ball(1.0, 1.0, CrossingDirection::kFalling);
  Simulator simulator(ball, TightOptions());
  simulator.StopAtGuard("floor", 1, /*apply_reset=*/false);
  ASSERT_EQ(simulator.AdvanceTo(2.0).reason(), SimulatorStatus::Reason::kReachedGuard);
  EXPECT_LT(simulator.get_context().CopyContinuousStateVector()[1], 0.0);  // still falling
  simulator.ClearStopConditions();
  ASSERT_EQ(simulator.AdvanceTo(2.0).reason(), SimulatorStatus::Reason::kReachedEndTime);
  // Elastic: impacts at t1 = 0.4515 s and 3 t1 = 1.3546 s, the ball never below the floor.
  const std::vector<double> expected = ClosedFormImpactTimes(1.0, 1.0, 2.0);
  ASSERT_EQ(simulator.get_event_log().size(), 2);
  EXPECT_NEAR(simulator.get_event_log()[1].time_sec, expected[1], 1e-9);
  EXPECT_GT(simulator.get_event_log()[0].state_after[1], 0.0);  // the record has the reset
  EXPECT_GT(simulator.get_context().CopyContinuousStateVector()[0], 0.0);
}

TEST(GuardEventTest, StartOnTheSurfaceMovingInwardPassesThroughWithAWarning) {
  Ball ball(0.9, 0.0, CrossingDirection::kFalling, -1.0);
  Simulator simulator(ball, TightOptions());
  ASSERT_TRUE(simulator.AdvanceTo(0.1).succeeded());
  EXPECT_EQ(simulator.get_event_log().size(), 0);
  ASSERT_EQ(simulator.get_warnings().size(), 1u);
  EXPECT_NE(simulator.get_warnings()[0].guard.find("floor"), std::string::npos);
  EXPECT_NE(simulator.get_warnings()[0].message.find("started exactly on its surface"),
            std::string::npos)
      << simulator.get_warnings()[0].message;
}

TEST(GuardEventTest, ResetIntoTheBandMovingInwardPassesThroughWithAWarning) {
  // The reset puts the ball 1e-12 m above the floor but leaves it falling.
  class Sticky final : public LeafSystem {
   public:
    Sticky() {
      DeclareContinuousState(Eigen::Vector2d(1.0, 0.0), {"x", "v"});
      DeclareGuard(
          "floor", CrossingDirection::kFalling,
          [](const LeafContext& c) { return c.get_continuous_state()[0]; },
          [](LeafContext* c) { c->GetMutableContinuousState()[0] = 1e-12; });
    }

   private:
    void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
      (*xdot)[0] = c.get_continuous_state()[1];
      (*xdot)[1] = -kGravity;
    }
  };
  Sticky ball;
  Simulator simulator(ball, TightOptions());
  ASSERT_TRUE(simulator.AdvanceTo(1.0).succeeded());
  EXPECT_EQ(simulator.get_event_log().size(), 1);
  ASSERT_EQ(simulator.get_warnings().size(), 1u);
  EXPECT_NE(simulator.get_warnings()[0].message.find("guard_rearm_band"), std::string::npos)
      << simulator.get_warnings()[0].message;
}

TEST(GuardEventTest, ABoundedSamplingIntervalFindsEveryRootOfAFastGuard) {
  // sin(50 x) on x = t in [0, 1]: roots k pi / 50, 15 of them in (0, 1]; a sample every
  // 0.01 s (< pi / 50 = 0.063 s between roots) sees each change of sign. The guard is
  // rising: the roots with k even, 2 m pi / 50 for m = 1..7.
  auto g = [](double x) { return std::sin(50.0 * x); };
  int expected = 0;
  for (int k = 1; k * M_PI / 50.0 <= 1.0; ++k)
    if (k % 2 == 0) ++expected;
  ASSERT_EQ(expected, 7);
  Clock bounded({g}, GuardOptions{.max_sampling_interval_sec = 0.01});
  SimulatorOptions options = TightOptions();
  options.integrator.relative_tolerance = 1e-6;  // long steps: x' = 1 is integrated exactly
  Simulator simulator(bounded, options);
  ASSERT_TRUE(simulator.AdvanceTo(1.0).succeeded());
  EXPECT_EQ(simulator.get_event_log().size(), expected);
}

TEST(GuardEventTest, ABoundedSamplingIntervalFindsTwoRootsCloserThanAStep) {
  // -(x - 0.5)(x - 0.5001) > 0 only for 1e-4 s: rising at 0.5 s, falling at 0.5001 s; a
  // step over both sees the same sign at its ends unless a sample falls between.
  auto g = [](double x) { return -(x - 0.5) * (x - 0.5001); };
  Clock bounded({g}, GuardOptions{.max_sampling_interval_sec = 4e-5});
  Simulator simulator(bounded, TightOptions());
  ASSERT_TRUE(simulator.AdvanceTo(1.0).succeeded());
  ASSERT_EQ(simulator.get_event_log().size(), 1);
  EXPECT_NEAR(simulator.get_event_log()[0].time_sec, 0.5, 1e-11);
}

TEST(GuardEventTest, ANonPositiveSamplingIntervalIsRefused) {
  EXPECT_THAT([] { Clock clock({[](double x) { return x; }},
                               GuardOptions{.max_sampling_interval_sec = 0.0}); },
              ThrowsWithMessage("max_sampling_interval_sec must be > 0"));
}

TEST(GuardEventTest, ARewoundContextRunsAgainWithoutFalseZeno) {
  Ball ball(0.9, 1.0, CrossingDirection::kFalling);
  Simulator simulator(ball, TightOptions());
  ASSERT_TRUE(simulator.AdvanceTo(2.0).succeeded());
  const int first_run = simulator.get_event_log().size();
  Context& context = simulator.get_mutable_context();
  context.SetTime(0.0);
  context.SetContinuousStateVector(Eigen::Vector2d(1.0, 0.0));
  const SimulatorStatus status = simulator.AdvanceTo(2.0);
  ASSERT_TRUE(status.succeeded()) << status.FormatMessage();
  EXPECT_EQ(simulator.get_event_log().size(), 2 * first_run);
}

TEST(GuardEventTest, ANonFiniteGuardValueIsAFailureNamingTheGuardAndTime) {
  class NanFloor final : public LeafSystem {
   public:
    NanFloor() {
      DeclareContinuousState(Eigen::Vector2d(1.0, 0.0), {"x", "v"});
      DeclareGuard("floor", CrossingDirection::kFalling, [](const LeafContext& c) {
        const double x = c.get_continuous_state()[0];
        return x < 0.5 ? std::nan("") : x;
      });
    }

   private:
    void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
      (*xdot)[0] = c.get_continuous_state()[1];
      (*xdot)[1] = -kGravity;
    }
  };
  NanFloor ball;
  Simulator simulator(ball, TightOptions());
  const SimulatorStatus status = simulator.AdvanceTo(2.0);
  ASSERT_EQ(status.reason(), SimulatorStatus::Reason::kNonFiniteState) << status.FormatMessage();
  EXPECT_EQ(status.guard_name(), "floor");
  EXPECT_NE(status.FormatMessage().find("guard 'floor'"), std::string::npos);
  EXPECT_NE(status.FormatMessage().find("nan"), std::string::npos) << status.FormatMessage();
  EXPECT_NE(status.FormatMessage().find("the previous sample, where every guard was finite"),
            std::string::npos)
      << status.FormatMessage();
  // x = 0.5 at t = sqrt(1 / g) = 0.3193 s; the step that first samples there is after it.
  EXPECT_GT(status.time_sec(), std::sqrt(1.0 / kGravity));
  EXPECT_LT(status.time_sec(), 0.5);
}

// A ball whose reset throws `E` with a message, or whose derivative throws.
template <typename E>
class Throwing final : public LeafSystem {
 public:
  explicit Throwing(bool in_reset) : in_reset_(in_reset) {
    DeclareContinuousState(Eigen::Vector2d(1.0, 0.0), {"x", "v"});
    DeclareGuard(
        "floor", CrossingDirection::kFalling,
        [](const LeafContext& c) { return c.get_continuous_state()[0]; },
        [](LeafContext*) { throw E("restitution table missing"); });
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    if (!in_reset_ && c.get_time() > 0.25) throw E("drag model out of range");
    (*xdot)[0] = c.get_continuous_state()[1];
    (*xdot)[1] = -kGravity;
  }
  bool in_reset_;
};

TEST(GuardEventTest, AnExceptionFromAResetNamesTheGuardAndTimeAndKeepsItsType) {
  Throwing<std::invalid_argument> ball(/*in_reset=*/true);
  Simulator simulator(ball, TightOptions());
  try {
    simulator.AdvanceTo(1.0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("the reset of guard 'floor'"), std::string::npos) << what;
    EXPECT_NE(what.find("at t = 0.4515"), std::string::npos) << what;
    EXPECT_NE(what.find("restitution table missing"), std::string::npos) << what;
  }
}

TEST(GuardEventTest, AnExceptionFromADerivativeNamesTheSystemAndTimeAndKeepsItsType) {
  DiagramBuilder builder;
  builder.AddNamedSystem("ball", std::make_unique<Throwing<std::runtime_error>>(false));
  auto diagram = builder.Build();
  Simulator simulator(*diagram, TightOptions());
  try {
    simulator.AdvanceTo(1.0);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("the time derivatives of system"), std::string::npos) << what;
    EXPECT_NE(what.find("ball"), std::string::npos) << what;
    EXPECT_NE(what.find("Simulator::AdvanceTo(): at t = "), std::string::npos) << what;
    EXPECT_NE(what.find("drag model out of range"), std::string::npos) << what;
  }
}

TEST(GuardEventTest, AnExceptionFromAGuardFunctionNamesTheGuardAndTime) {
  class Broken final : public LeafSystem {
   public:
    Broken() {
      DeclareContinuousState(Eigen::Vector2d(1.0, 0.0), {"x", "v"});
      DeclareGuard("floor", CrossingDirection::kFalling, [](const LeafContext& c) -> double {
        if (c.get_time() > 0.1) throw std::out_of_range("terrain map ends");
        return c.get_continuous_state()[0];
      });
    }

   private:
    void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
      (*xdot)[0] = c.get_continuous_state()[1];
      (*xdot)[1] = -kGravity;
    }
  };
  Broken ball;
  Simulator simulator(ball, TightOptions());
  try {
    simulator.AdvanceTo(1.0);
    FAIL() << "no exception";
  } catch (const std::out_of_range& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("s, guard 'floor' of system"), std::string::npos) << what;
    EXPECT_NE(what.find("Simulator::AdvanceTo(): at t = 0."), std::string::npos) << what;
    EXPECT_NE(what.find("terrain map ends"), std::string::npos) << what;
  }
}

TEST(GuardEventTest, AFiniteTimeBlowUpIsReportedAsADivergence) {
  // x' = x^2 from x(0) = 1: x = 1 / (1 - t) blows up at t = 1 s.
  class BlowUp final : public LeafSystem {
   public:
    BlowUp() { DeclareContinuousState(Eigen::VectorXd::Ones(1), {"x"}); }

   private:
    void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
      (*xdot)[0] = c.get_continuous_state()[0] * c.get_continuous_state()[0];
    }
  };
  BlowUp system;
  Simulator simulator(system, TightOptions());
  const SimulatorStatus status = simulator.AdvanceTo(2.0);
  ASSERT_FALSE(status.succeeded());
  EXPECT_THAT(status.FormatMessage(), ::testing::HasSubstr("the solution diverged"));
  EXPECT_NEAR(status.time_sec(), 1.0, 1e-6);
}

// x' = -x, but the derivative is written with the wrong size.
class Resizing final : public LeafSystem {
 public:
  explicit Resizing(int written) : written_(written) {
    DeclareContinuousState(Eigen::Vector2d(1.0, 2.0));
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext&, DerivativeOutput* xdot) const final {
    *xdot = Eigen::VectorXd::Ones(written_);
  }
  int written_;
};

TEST(GuardEventTest, ADerivativeResizedToZeroIsAnErrorNamingTheSystem) {
  Resizing leaf(0);
  Simulator simulator(leaf, TightOptions());
  EXPECT_THAT([&] { simulator.AdvanceTo(1.0); },
              ThrowsWithMessage("assigned a vector of size 0 to its time derivatives; it has 2 "
                                "continuous states"));
}

TEST(GuardEventTest, AWronglySizedDerivativeInsideADiagramIsAnErrorNamingTheSystem) {
  for (int written : {1, 5}) {
    DiagramBuilder builder;
    builder.AddNamedSystem("lag", std::make_unique<Resizing>(written));
    auto diagram = builder.Build();
    Simulator simulator(*diagram, TightOptions());
    EXPECT_THAT([&] { simulator.AdvanceTo(1.0); },
                ThrowsWithMessage("lag' assigned a vector of size " + std::to_string(written) +
                                  " to its time derivatives; it has 2 continuous states"));
  }
}

}  // namespace
}  // namespace poincare
