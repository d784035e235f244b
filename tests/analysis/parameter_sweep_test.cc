// SweepParameters and BasinSampler: grids, continuation, threads, tables; section 3.4's study
// of Klavins & Koditschek (stability against k_s at k_b = -2) and the juggler's stability
// range kappa_2 / kappa_1 < 1 / (2 pi^2), on the maps and on the diagrams.
#include "poincare/analysis/parameter_sweep.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "poincare/analysis/basin_sampler.h"
#include "poincare/analysis/json.h"
#include "poincare/studies/coupled_hoppers_section.h"
#include "poincare/diagrams/coupled_hoppers.h"
#include "poincare/diagrams/two_ball_juggler.h"
#include "poincare/models/hopper_return_map_system.h"
#include "poincare/models/juggler_analytic.h"
#include "poincare/models/juggler_return_map_system.h"
#include "poincare/testing/matchers.h"
#include "test_systems.h"

namespace poincare {
namespace {

using models::HopperReturnMapSystem;
using models::JugglerReturnMapSystem;
using test::VanDerPol;

PoincareSection VanDerPolSection() {
  return PoincareSection::AtFunction("y=0", CrossingDirection::kFalling,
                                     [](const Context& c) { return c.CopyContinuousStateVector()[1]; })
      .AddContinuousCoordinate("x");
}

ParameterSweepOptions VanDerPolSweep(std::vector<double> mus, int threads) {
  ParameterSweepOptions options;
  options.axes.push_back({.name = "mu", .values = std::move(mus)});
  options.finder.section = VanDerPolSection();
  options.num_threads = threads;
  return options;
}

TEST(ParameterSweepTest, AStoppedSweepKeepsTheComputedPointsOnly) {
  VanDerPol vdp(1.0);
  auto context = vdp.CreateDefaultContext();
  ParameterSweepOptions options = VanDerPolSweep(SweepAxis::Linspace(0.5, 2.0, 10), 1);
  // The stop arrives while the fourth point is being set up (as a signal would, between
  // points): that point finishes, no other starts.
  std::atomic<bool> stop{false};
  options.stop = &stop;
  options.axes[0].apply = [&stop, n = 0](double mu, Context* c) mutable {
    if (++n == 4) stop = true;
    Eigen::VectorXd p(1);
    p[0] = mu;
    c->GetMutableLeafContext(0).SetNumericParameter(0, p);
  };
  const ParameterSweepResult result = SweepParameters(vdp, *context, options);
  EXPECT_TRUE(result.stopped);
  EXPECT_EQ(result.num_computed(), 4);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(result.points[k].computed, k < 4) << k;
  const std::string csv = result.ToCsv();
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 4);  // the header and 4 rows
  EXPECT_THAT(DumpJson(nlohmann::ordered_json(result)), ::testing::HasSubstr("\"stopped\":true"));
  // Stopped before it starts: nothing computed.
  const ParameterSweepResult none = SweepParameters(vdp, *context, options);
  EXPECT_EQ(none.num_computed(), 0);
  EXPECT_TRUE(none.stopped);
}

TEST(ParameterSweepTest, VanDerPolPeriodAlongMuWithContinuation) {
  VanDerPol vdp(1.0);
  auto context = vdp.CreateDefaultContext();
  const ParameterSweepResult result =
      SweepParameters(vdp, *context, VanDerPolSweep(SweepAxis::Linspace(0.5, 2.0, 4), 1));
  ASSERT_EQ(result.points.size(), 4u);
  for (const SweepPoint& p : result.points) EXPECT_TRUE(p.summary.converged) << p.message;
  // mu = 1: T = 6.663286859323130189 s (Amore, arXiv:2111.12198); the period grows with mu.
  EXPECT_NEAR(result.points[1].summary.period_sec, 6.663286859323130189, 1e-9);
  for (int k = 1; k < 4; ++k)
    EXPECT_GT(result.points[k].summary.period_sec, result.points[k - 1].summary.period_sec);
  // Continuation: from the second point on, each start is the previous cycle.
  EXPECT_NEAR(result.points[2].summary.initial_guess[0], result.points[1].summary.fixed_point[0],
              1e-12);
  const std::string csv = result.ToCsv();
  EXPECT_THAT(csv, ::testing::StartsWith("mu,converged,termination,period_sec,residual_norm,"
                                         "spectral_radius,stable,iterations,simulations,mu1_re,"
                                         "mu1_im,mu1_abs,x,message\n"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  const std::string json = DumpJson(nlohmann::ordered_json(result));
  EXPECT_THAT(json, ::testing::HasSubstr("\"axes\":[\"mu\"]"));
  EXPECT_THAT(json, ::testing::HasSubstr("\"multipliers\":[{\"re\":"));
}

TEST(ParameterSweepTest, OneAndTwoThreadsAgree) {
  VanDerPol vdp(1.0);
  auto context = vdp.CreateDefaultContext();
  const std::vector<double> mus = SweepAxis::Linspace(0.8, 1.4, 6);
  const ParameterSweepResult one = SweepParameters(vdp, *context, VanDerPolSweep(mus, 1));
  const ParameterSweepResult two = SweepParameters(vdp, *context, VanDerPolSweep(mus, 2));
  ASSERT_EQ(one.points.size(), two.points.size());
  EXPECT_EQ(two.num_threads, 2);
  for (size_t k = 0; k < one.points.size(); ++k) {
    ASSERT_TRUE(one.points[k].summary.converged && two.points[k].summary.converged);
    EXPECT_NEAR(one.points[k].summary.period_sec, two.points[k].summary.period_sec, 1e-9);
    EXPECT_NEAR(one.points[k].summary.spectral_radius, two.points[k].summary.spectral_radius, 1e-7);
  }
}

TEST(ParameterSweepTest, SimulationModeTabulatesTheFinalStates) {
  VanDerPol vdp(1.0);
  vdp.set_name("van_der_pol");
  auto context = vdp.CreateDefaultContext();
  ParameterSweepOptions options;
  options.mode = SweepMode::kSimulation;
  options.duration_sec = 1.0;
  options.axes.push_back({.name = "mu", .values = {0.0, 1.0}});
  const ParameterSweepResult result = SweepParameters(vdp, *context, options);
  // mu = 0: the harmonic oscillator from (2, 0), x(1) = 2 cos 1.
  EXPECT_NEAR(result.points[0].final_state[0], 2.0 * std::cos(1.0), 1e-8);
  EXPECT_THAT(result.ToCsv(), ::testing::StartsWith("mu,succeeded,end_time_sec,x,y,message\n"));
}

TEST(ParameterSweepTest, AnAxisThatNamesNoParameterThrowsAndListsTheParameters) {
  VanDerPol vdp(1.0);
  vdp.set_name("van_der_pol");
  auto context = vdp.CreateDefaultContext();
  ParameterSweepOptions options;
  options.mode = SweepMode::kSimulation;
  options.axes.push_back({.name = "omega", .values = {0.0, 1.0}});
  EXPECT_THAT([&] { SweepParameters(vdp, *context, options); },
              poincare::testing::ThrowsWithMessage(
                  "SweepParameters\\(\\): .*has no numeric parameter named 'omega'; its "
                  "numeric parameters are 'van_der_pol/mu'"));
}

TEST(ParameterSweepTest, InvalidOptionsThrowWithTheField) {
  VanDerPol vdp(1.0);
  auto context = vdp.CreateDefaultContext();
  ParameterSweepOptions options;
  options.mode = SweepMode::kSimulation;
  options.axes.push_back({.name = "mu", .values = {1.0}});
  options.num_threads = -2;
  EXPECT_THAT([&] { SweepParameters(vdp, *context, options); },
              poincare::testing::ThrowsWithMessage(
                  "SweepParameters\\(\\): .*num_threads must be >= 0"));
}

// Section 3.4: spectral radius against k_s at k_b = -2. Map (17) loses stability at
// k_s = 1.4737413, the exact map (and so the simulated hoppers) at k_s = 1.7192219
// (docs/seeds/klavins_koditschek.md, section 9); at k_s = 0 the multipliers are 1, mu, mu.
TEST(SectionThreeFourTest, StabilityAgainstKsOnMap17AndTheExactMap) {
  for (auto map : {HopperReturnMapSystem::Map::kPaper, HopperReturnMapSystem::Map::kExact}) {
    HopperReturnMapSystem::Params params;
    params.map = map;
    HopperReturnMapSystem system(params);
    auto context = system.CreateDefaultContext();
    ParameterSweepOptions options;
    options.axes.push_back({.name = "k_s", .values = {0.0, 0.1, 1.40, 1.55, 1.65, 1.80}});
    options.finder.section = PoincareSection::AtDiscreteUpdate();
    options.finder.template_on_section = true;
    options.num_threads = 2;
    const ParameterSweepResult r = SweepParameters(system, *context, options);
    for (const SweepPoint& p : r.points) ASSERT_TRUE(p.summary.converged) << p.message;
    EXPECT_NEAR(r.points[0].summary.spectral_radius, 1.0, 1e-6);  // k_s = 0: neutral
    const bool paper = map == HopperReturnMapSystem::Map::kPaper;
    const std::vector<bool> stable = paper ? std::vector<bool>{false, true, true, false, false, false}
                                           : std::vector<bool>{false, true, true, true, true, false};
    for (size_t k = 0; k < r.points.size(); ++k)
      EXPECT_EQ(r.points[k].summary.spectral_radius < 1.0, stable[k])
          << (paper ? "(17)" : "exact") << " k_s = " << r.points[k].values[0]
          << ": spectral radius " << r.points[k].summary.spectral_radius;
  }
}

TEST(SectionThreeFourTest, TheDiagramLosesStabilityWhereTheExactMapDoesNotMap17) {
  // Between 1.4737 (17) and 1.7192 (exact): the simulated hoppers are still stable at 1.6,
  // and unstable at 1.8. The fixed point (T, 1/2, T) does not depend on k_s, so both points
  // start from the cycle at Figure 2's k_s = 0.1.
  diagrams::CoupledHoppers hoppers;
  auto start = hoppers.get_diagram().CreateDefaultContext();
  ParameterSweepOptions options;
  options.axes.push_back({.name = "k_s", .values = {1.6, 1.8}, .apply = [](double k_s, Context* c) {
    // The coupler's law kappa_1 - 2 pi kappa_2 sin(2 pi phi) is (16) with kappa_2 = k_s / 2 pi.
    LeafContext& coupler = c->GetMutableLeafContext(4);
    coupler.SetNumericParameter(3, Eigen::VectorXd::Constant(1, k_s / (2 * std::numbers::pi)));
  }});
  options.finder.section = MakeCoupledHoppersSection();
  LimitCycleFinderOptions first = options.finder;
  first.warmup_crossings = 2;
  std::unique_ptr<Context> context;
  const LimitCycleSummary figure2 = FindLimitCycle(hoppers.get_diagram(), *start, first, &context);
  ASSERT_TRUE(figure2.converged) << figure2.message;
  options.finder.template_on_section = true;
  options.finder.initial_guess = figure2.fixed_point;
  options.num_threads = 2;
  const ParameterSweepResult r = SweepParameters(hoppers.get_diagram(), *context, options);
  ASSERT_TRUE(r.points[0].summary.converged) << r.points[0].message;
  ASSERT_TRUE(r.points[1].summary.converged) << r.points[1].message;
  HopperReturnMapSystem::Params exact;
  exact.map = HopperReturnMapSystem::Map::kExact;
  for (const SweepPoint& p : r.points) {
    exact.coupling.k_s = p.values[0];
    const Eigen::VectorXd fixed = HopperReturnMapSystem::CalcFixedPoint(exact);
    const double radius =
        HopperReturnMapSystem::CalcMapJacobian(exact, fixed).eigenvalues().cwiseAbs().maxCoeff();
    EXPECT_NEAR(p.summary.spectral_radius, radius, 1e-6) << "k_s = " << p.values[0];
  }
  EXPECT_TRUE(r.points[0].summary.is_stable());
  EXPECT_FALSE(r.points[1].summary.is_stable());
}

// The juggler is stable out of phase exactly for 0 < kappa_2 / kappa_1 < 1 / (2 pi^2) =
// 0.0506606 (juggler_analytic.h), where the pair of multipliers (modulus q = 2 pi^2 kappa_2 /
// kappa_1) leaves the unit circle.
TEST(SectionThreeFourTest, JugglerStabilityRangeOnMap10AndTheDiagram) {
  const std::vector<double> kappa_2 = {0.045, 0.056};
  JugglerReturnMapSystem map;
  auto map_context = map.CreateDefaultContext();
  ParameterSweepOptions options;
  options.axes.push_back({.name = "kappa_2", .values = kappa_2});
  options.finder.section = PoincareSection::AtDiscreteUpdate();
  options.finder.template_on_section = true;
  options.finder.initial_guess = Eigen::Vector3d(0.45, 1.0, 1.02);
  const ParameterSweepResult on_map = SweepParameters(map, *map_context, options);

  diagrams::TwoBallJuggler juggler;
  auto context = juggler.get_diagram().CreateDefaultContext();
  const double g = 9.81, v0 = g / 2.0;
  juggler.SetInitialStates(context.get(), {.height = 1e-9, .velocity = v0},
                           {.height = v0 * 0.45 - 0.5 * g * 0.45 * 0.45, .velocity = v0 - g * 0.45});
  options.axes[0].name = "coupler/kappa_2";
  options.finder.initial_guess.resize(0);
  options.finder.template_on_section = false;
  options.finder.section = PoincareSection::AtGuard("ball1/impact");
  options.finder.section.AddContinuousCoordinate("ball1/bdot").AddContinuousCoordinate("ball2/b")
      .AddContinuousCoordinate("ball2/bdot")
      .AddDiscreteCoordinate("phase2", 0, 0, DiscreteCoordinateKind::kTimeRelative);
  const ParameterSweepResult on_diagram = SweepParameters(juggler.get_diagram(), *context, options);
  for (size_t k = 0; k < kappa_2.size(); ++k) {
    ASSERT_TRUE(on_map.points[k].summary.converged) << on_map.points[k].message;
    ASSERT_TRUE(on_diagram.points[k].summary.converged) << on_diagram.points[k].message;
    const double q = models::CalcJugglingCouplingNumber({.kappa1 = 1.0, .kappa2 = kappa_2[k]});
    EXPECT_NEAR(on_map.points[k].summary.spectral_radius, q, 1e-6);
    EXPECT_NEAR(on_diagram.points[k].summary.spectral_radius, q, 1e-6);
    EXPECT_EQ(on_diagram.points[k].summary.is_stable(),
              kappa_2[k] < models::kMaxStableJugglingGainRatio);
  }
}

TEST(BasinSamplerTest, VanDerPolStartsAllReachTheCycle) {
  VanDerPol vdp(1.0);
  auto context = vdp.CreateDefaultContext();
  LimitCycleFinderOptions finder;
  finder.section = VanDerPolSection();
  std::unique_ptr<Context> cycle_context;
  const LimitCycleSummary cycle = FindLimitCycle(vdp, *context, finder, &cycle_context);
  ASSERT_TRUE(cycle.converged);
  BasinSamplerOptions options;
  options.section = VanDerPolSection();
  options.grid.push_back({.coordinate = 0, .values = {0.0, 0.5, 1.0, 3.0, 4.0}});
  options.cycles.push_back(cycle.fixed_point);
  options.tolerance = 1e-4;
  options.map_options.simulator = MakeLimitCycleSimulatorOptions();
  options.map_options.max_return_time_sec = 30.0;
  options.map_options.min_return_time_sec = 1.0;
  options.num_threads = 2;
  const BasinSampler sampler(vdp, options);
  // A start that never returns: the sampler says so.
  BasinSamplerOptions stuck = options;
  stuck.map_options.max_return_time_sec = 2.0;
  stuck.grid[0].values = {3.0};
  const BasinResult no_return = BasinSampler(vdp, stuck).Sample(*cycle_context);
  EXPECT_EQ(no_return.samples[0].cycle, BasinSample::kNoReturn);
  EXPECT_THAT(no_return.samples[0].message, ::testing::HasSubstr("no return"));
  const BasinResult result = sampler.Sample(*cycle_context);
  ASSERT_EQ(result.samples.size(), 5u);
  // Even the start next to the (unstable) equilibrium at the origin spirals out to the cycle,
  // only later.
  for (int k = 0; k < 5; ++k) EXPECT_EQ(result.samples[k].cycle, 0) << result.samples[k].message;
  EXPECT_EQ(result.counts[0], 5);
  EXPECT_GT(result.samples[0].crossings, result.samples[2].crossings);
  EXPECT_THAT(result.ToCsv(), ::testing::StartsWith("start:x,cycle,crossings,time_sec,end:x,message\n"));
  // Stopped before it starts (as by a signal): no sample computed, none in the table.
  std::atomic<bool> stop{true};
  BasinSamplerOptions stopped_options = options;
  stopped_options.stop = &stop;
  const BasinResult stopped = BasinSampler(vdp, stopped_options).Sample(*cycle_context);
  EXPECT_TRUE(stopped.stopped);
  EXPECT_EQ(stopped.counts[0], 0);
  EXPECT_EQ(stopped.ToCsv(), "start:x,cycle,crossings,time_sec,end:x,message\n");
  EXPECT_THAT(DumpJson(nlohmann::ordered_json(stopped)), ::testing::HasSubstr("\"stopped\":true"));
}

TEST(BasinSamplerTest, RandomJugglerStartsEndOutOfPhase) {
  JugglerReturnMapSystem map;
  auto context = map.CreateDefaultContext();
  BasinSamplerOptions options;
  options.section = PoincareSection::AtDiscreteUpdate();
  options.num_random_samples = 12;
  options.random_coordinates = {0};
  options.random_lower = Eigen::VectorXd::Constant(1, 0.2);
  options.random_upper = Eigen::VectorXd::Constant(1, 0.8);
  options.cycles.push_back(JugglerReturnMapSystem::CalcOutOfPhasePoint(map.get_params()));
  options.tolerance = 1e-8;
  options.max_crossings = 300;
  const BasinResult result = BasinSampler(map, options).Sample(*context);
  EXPECT_EQ(result.counts[0], 12);
  // Same seed, same starts, whatever the threads.
  options.num_threads = 1;
  const BasinResult again = BasinSampler(map, options).Sample(*context);
  for (int k = 0; k < 12; ++k) EXPECT_EQ(again.samples[k].start, result.samples[k].start);
}

}  // namespace
}  // namespace poincare
