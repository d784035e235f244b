// FindLimitCycle on two passive walkers written with the public API (walker_models.h): reduced
// sections with an embedding give the cycles and multipliers of an independent computation;
// without the embedding, the check that the whole state returns refuses the non-cycle; a guard
// that fires at once under perturbation is reported as a map that is not smooth.
#include <array>
#include <cmath>
#include <complex>
#include <memory>
#include <stdexcept>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/analysis/return_map.h"
#include "poincare/analysis/return_map_jacobian.h"
#include "poincare/testing/matchers.h"
#include "walker_models.h"

namespace poincare {
namespace {

using poincare::testing::AreNearInAnyOrder;
using poincare::testing::IsNear;
using test::CompassGait;
using test::SimplestWalker;
using ::testing::HasSubstr;

constexpr double kSlope = 0.009;  // Garcia et al.'s slope for the simplest walker
// The two gaits of that slope as Garcia et al. (1998) list them, (th, thd) after heelstrike.
const Eigen::Vector2d kLongGait(0.20031090049483, -0.19983247291764);
const Eigen::Vector2d kShortGait(0.19393736960624, -0.20386692731962);

// ---------------------------------------------------------------------------------------------
// An independent return map of the simplest walker on (th, thd) just after heelstrike: plain
// C++, classical RK4 at a fixed step, heelstrike found by Newton's method on the length of the
// last step, and the reset. Templated on the scalar so that it can be differentiated by complex
// steps (exact to rounding for this discrete map) as well as by central differences.
template <typename T>
using State = std::array<T, 4>;

template <typename T>
State<T> GarciaField(const State<T>& x) {
  using std::cos;
  using std::sin;
  const T s = sin(x[0] - kSlope);
  return {x[2], x[3], s, s + sin(x[1]) * (x[2] * x[2] - cos(x[0] - kSlope))};
}

template <typename T>
State<T> Rk4Step(const State<T>& x, T h) {
  auto axpy = [](const State<T>& y, T a, const State<T>& k) {
    return State<T>{y[0] + a * k[0], y[1] + a * k[1], y[2] + a * k[2], y[3] + a * k[3]};
  };
  const State<T> k1 = GarciaField(x), k2 = GarciaField(axpy(x, 0.5 * h, k1)),
                 k3 = GarciaField(axpy(x, 0.5 * h, k2)), k4 = GarciaField(axpy(x, h, k3));
  State<T> out;
  for (int i = 0; i < 4; ++i) out[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  return out;
}

template <typename T>
std::array<T, 2> ReferenceStep(const std::array<T, 2>& xi, double h = 5e-4) {
  using std::cos;
  using std::real;
  State<T> x{xi[0], 2.0 * xi[0], xi[1], (1.0 - cos(2.0 * xi[0])) * xi[1]};
  auto g = [](const State<T>& y) { return 2.0 * y[0] - y[1]; };  // > 0: swing foot above
  for (int k = 0; k < 200000; ++k) {
    const State<T> y = Rk4Step(x, T(h));
    if (real(y[0]) < -SimplestWalker::kMinStanceAngle && real(g(y)) <= 0.0) {
      T tau = h * g(x) / (g(x) - g(y));
      for (int it = 0; it < 60; ++it) {
        const State<T> z = Rk4Step(x, tau);
        const State<T> f = GarciaField(z);
        const T correction = g(z) / (2.0 * f[0] - f[1]);
        tau -= correction;
        if (std::abs(correction) < 1e-17) break;
      }
      const State<T> z = Rk4Step(x, tau);
      const T c2 = cos(2.0 * z[0]);
      return {-z[0], c2 * z[2]};
    }
    x = y;
  }
  throw std::runtime_error("ReferenceStep: no heelstrike");
}

Eigen::Vector2d ReferenceMap(const Eigen::Vector2d& xi) {
  const std::array<double, 2> out = ReferenceStep<double>({xi[0], xi[1]});
  return Eigen::Vector2d(out[0], out[1]);
}

Eigen::Matrix2d ReferenceJacobianByComplexSteps(const Eigen::Vector2d& xi) {
  using C = std::complex<double>;
  const double h = 1e-30;
  Eigen::Matrix2d J;
  for (int j = 0; j < 2; ++j) {
    std::array<C, 2> z{C(xi[0]), C(xi[1])};
    z[j] += C(0.0, h);
    const std::array<C, 2> out = ReferenceStep<C>(z);
    J(0, j) = out[0].imag() / h;
    J(1, j) = out[1].imag() / h;
  }
  return J;
}

Eigen::Matrix2d ReferenceJacobianByCentralDifferences(const Eigen::Vector2d& xi) {
  const double h = 1e-6;
  Eigen::Matrix2d J;
  for (int j = 0; j < 2; ++j) {
    Eigen::Vector2d plus = xi, minus = xi;
    plus[j] += h;
    minus[j] -= h;
    J.col(j) = (ReferenceMap(plus) - ReferenceMap(minus)) / (2 * h);
  }
  return J;
}

struct ReferenceCycle {
  Eigen::Vector2d fixed_point;
  Eigen::Matrix2d jacobian;
  Eigen::VectorXcd multipliers;
};

// Newton's method on P(xi) - xi with the complex-step Jacobian.
ReferenceCycle FindReferenceCycle(Eigen::Vector2d xi) {
  for (int k = 0; k < 30; ++k) {
    const Eigen::Vector2d r = ReferenceMap(xi) - xi;
    if (r.norm() < 1e-14) break;
    xi -= (ReferenceJacobianByComplexSteps(xi) - Eigen::Matrix2d::Identity()).lu().solve(r);
  }
  ReferenceCycle out{xi, ReferenceJacobianByComplexSteps(xi), {}};
  out.multipliers = out.jacobian.eigenvalues();
  return out;
}

TEST(WalkerReferenceTest, TheIndependentMapIsDifferentiatedAlikeTwoWays) {
  const ReferenceCycle cycle = FindReferenceCycle(Eigen::Vector2d(0.2, -0.2));
  // The published gait, to the reference's own error (RK4 at h = 5e-4).
  EXPECT_THAT(cycle.fixed_point, IsNear(kLongGait, 1e-9));
  EXPECT_THAT(FindReferenceCycle(kShortGait).fixed_point, IsNear(kShortGait, 1e-9));
  // Central differences with h = 1e-6: truncation ~4e-8 (the map is strongly curved: at
  // h = 1e-5 it is 4e-6), rounding ~1e-9.
  EXPECT_THAT(ReferenceJacobianByCentralDifferences(cycle.fixed_point),
              IsNear(cycle.jacobian, 1e-7));
}

LimitCycleFinderOptions SimplestWalkerOptions(bool embedding, const Eigen::Vector2d& start) {
  LimitCycleFinderOptions options;
  options.section = SimplestWalker::MakeSection(embedding);
  options.initial_guess = start;
  return options;
}

TEST(SimplestWalkerCycleTest, LongGaitWithAnEmbeddingMatchesTheIndependentMap) {
  const ReferenceCycle reference = FindReferenceCycle(kLongGait);
  SimplestWalker walker(kSlope);
  auto context = walker.CreateDefaultContext();
  for (JacobianMethod method : {JacobianMethod::kCentralDifferences, JacobianMethod::kVariational}) {
    LimitCycleFinderOptions options = SimplestWalkerOptions(true, Eigen::Vector2d(0.2, -0.2));
    options.jacobian.method = method;
    const LimitCycleSummary s = FindLimitCycle(walker, *context, options);
    ASSERT_TRUE(s.converged) << s.FullReport();
    EXPECT_TRUE(s.state_check.returned) << s.state_check.message;
    // The reference's own error (RK4, h = 5e-4) is ~1e-12; the finder's fixed point is within
    // |r| / |1 - mu| of the cycle.
    EXPECT_THAT(s.fixed_point, IsNear(reference.fixed_point, 1e-9)) << to_string(method);
    EXPECT_THAT(s.return_map_jacobian, IsNear(reference.jacobian, 1e-6)) << to_string(method);
    ASSERT_EQ(s.multipliers.size(), 2);
    EXPECT_THAT(s.multipliers, AreNearInAnyOrder(reference.multipliers, 1e-6)) << to_string(method);
    // A stable complex pair of modulus 0.589.
    EXPECT_NEAR(std::abs(s.multipliers[0]), 0.589, 1e-3);
    EXPECT_GT(std::abs(s.multipliers[0].imag()), 0.1);
    EXPECT_TRUE(s.is_stable());
  }
}

TEST(SimplestWalkerCycleTest, ShortGaitIsUnstableWithAMultiplierOfFour) {
  const ReferenceCycle reference = FindReferenceCycle(kShortGait);
  SimplestWalker walker(kSlope);
  auto context = walker.CreateDefaultContext();
  const LimitCycleSummary s =
      FindLimitCycle(walker, *context, SimplestWalkerOptions(true, kShortGait));
  ASSERT_TRUE(s.converged) << s.FullReport();
  EXPECT_THAT(s.fixed_point, IsNear(reference.fixed_point, 1e-9));
  EXPECT_THAT(s.multipliers, AreNearInAnyOrder(reference.multipliers, 1e-6));
  EXPECT_NEAR(s.multipliers[0].real(), 4.00386, 1e-4);
  EXPECT_FALSE(s.is_stable());
}

TEST(SimplestWalkerCycleTest, CentralDifferencesStepBackFromTheGrazingBesideTheShortGait) {
  // On the short gait the swing foot comes out of the ground 0.65 ms before th reaches
  // -kMinStanceAngle. A start about 7e-6 lower in th leaves it below ground there, so the
  // heelstrike guard max(2 th - ph, th + 0.05) dips below zero for a moment and the same
  // guard fires a whole second early (a return of 2.14 s instead of 3.10 s): the map jumps.
  // The automatic step (1.9e-5 in th) straddles the jump, and 8 guard samples a step see the
  // dip, with either integrator; the columns must then be computed with shorter steps.
  const ReferenceCycle reference = FindReferenceCycle(kShortGait);
  SimplestWalker walker(kSlope);
  auto context = walker.CreateDefaultContext();
  const ReturnMapResult on_section =
      ReturnMap(walker, SimplestWalker::MakeSection(true)).CalcFromContext(*context);
  ASSERT_TRUE(on_section.succeeded()) << on_section.message;
  for (IntegrationScheme scheme :
       {IntegrationScheme::kDormandPrince, IntegrationScheme::kDormandPrince853}) {
    ReturnMapOptions options;
    options.simulator = MakeLimitCycleSimulatorOptions();
    options.simulator.scheme = scheme;
    options.simulator.guard_samples_per_step = 8;
    options.min_return_time_sec = 0.5;
    const ReturnMap map(walker, SimplestWalker::MakeSection(true), options);
    const ReturnMapJacobian j = CalcReturnMapJacobian(map, *on_section.context, reference.fixed_point);
    ASSERT_TRUE(j.succeeded) << j.message;
    EXPECT_TRUE(j.event_change.empty()) << j.event_change;
    // Halved once or more from eta |th| = 1.9e-5 and 2.0e-5.
    EXPECT_LT(j.steps[0], 1e-5);
    EXPECT_LT(j.steps[1], 1.1e-5);
    // Central differences at h ~ 1e-5 err by ~4e-6 on this strongly curved map (the
    // reference test above); across the jump the entries were 3715, 3533, -2575, -2449.
    EXPECT_THAT(j.jacobian, IsNear(reference.jacobian, 1e-5));
  }
}

TEST(SimplestWalkerCycleTest, WithoutTheEmbeddingTheStaleSwingLegIsNamedAndNoCycleIsCertified) {
  // The section (th, thd) alone: ph and phd come from the template (the first heelstrike from
  // the default state), stale for every other th.
  SimplestWalker walker(kSlope);
  auto context = walker.CreateDefaultContext();
  const LimitCycleSummary s =
      FindLimitCycle(walker, *context, SimplestWalkerOptions(false, Eigen::Vector2d(0.2, -0.2)));
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(s.termination_type, LimitCycleTermination::kStateDoesNotReturn) << s.FullReport();
  EXPECT_LE(s.residual_norm, 1e-10);  // the coordinates alone do return
  EXPECT_THAT(s.message, HasSubstr("but the whole state does not"));
  EXPECT_THAT(s.message, HasSubstr("'ph'"));
  EXPECT_THAT(s.message, HasSubstr("'phd'"));
  EXPECT_THAT(s.message, HasSubstr("PoincareSection::SetEmbedding()"));
  ASSERT_EQ(s.state_check.mismatches.size(), 2u);
  EXPECT_EQ(s.multipliers.size(), 0);
  EXPECT_THAT(s.BriefReport(), HasSubstr("STATE_DOES_NOT_RETURN"));
}

TEST(SimplestWalkerCycleTest, AnEmbeddingThatChangesACoordinateIsRefused) {
  SimplestWalker walker(kSlope);
  auto context = walker.CreateDefaultContext();
  LimitCycleFinderOptions options = SimplestWalkerOptions(false, Eigen::Vector2d(0.2, -0.2));
  options.section.SetEmbedding([](const Eigen::Ref<const Eigen::VectorXd>&, Context* c) {
    Eigen::VectorXd x = c->CopyContinuousStateVector();
    x[0] += 0.1;  // th is a coordinate
    c->SetContinuousStateVector(x);
  });
  // A mistake in the embedding, not an outcome of the search: it throws (architecture.md,
  // "Errors").
  EXPECT_THAT([&] { FindLimitCycle(walker, *context, options); },
              poincare::testing::ThrowsWithMessage(
                  "the embedding of guard 'heelstrike' changed the coordinate 'th' from 0.2 to "
                  "0.30000000000000004"));
}

// ---------------------------------------------------------------------------------------------
// The compass gait.

LimitCycleFinderOptions CompassGaitOptions(const PoincareSection& section, int warmup = 0) {
  LimitCycleFinderOptions options;
  options.section = section;
  options.warmup_crossings = warmup;
  return options;
}

PoincareSection CompassGaitFullSection() {
  PoincareSection full = PoincareSection::AtGuard("heelstrike");
  full.AddContinuousCoordinate("st").AddContinuousCoordinate("sw").AddContinuousCoordinate("std")
      .AddContinuousCoordinate("swd");
  return full;
}

TEST(CompassGaitCycleTest, ReducedSectionWithAnEmbeddingHasTheFullSectionsMultipliers) {
  CompassGait walker;
  auto context = walker.CreateDefaultContext();
  const double slope = walker.params().slope;
  const LimitCycleSummary reduced = FindLimitCycle(
      walker, *context, CompassGaitOptions(CompassGait::MakeSection(slope, true)));
  ASSERT_TRUE(reduced.converged) << reduced.FullReport();
  ASSERT_EQ(reduced.multipliers.size(), 3);
  // A stable complex pair of modulus 0.580.
  EXPECT_NEAR(std::abs(reduced.multipliers[0]), 0.580, 1e-3);
  EXPECT_GT(std::abs(reduced.multipliers[0].imag()), 0.1);
  EXPECT_TRUE(reduced.is_stable());

  // The whole state (st, sw, std, swd) as coordinates needs no embedding; its map has the
  // reduced map's multipliers and a zero one (sw = 2 slope - st after every impact).
  const LimitCycleSummary whole =
      FindLimitCycle(walker, *context, CompassGaitOptions(CompassGaitFullSection()));
  ASSERT_TRUE(whole.converged) << whole.FullReport();
  EXPECT_NEAR(whole.fixed_point[0], reduced.fixed_point[0], 1e-9);
  EXPECT_NEAR(whole.fixed_point[1], 2 * slope - reduced.fixed_point[0], 1e-9);
  EXPECT_NEAR(whole.period_sec, reduced.period_sec, 1e-9);
  Eigen::VectorXcd expected(4);
  expected << reduced.multipliers, 0.0;
  EXPECT_THAT(whole.multipliers, AreNearInAnyOrder(expected, 1e-6));

  // The variational equations through the embedding agree with central differences.
  LimitCycleFinderOptions variational = CompassGaitOptions(CompassGait::MakeSection(slope, true));
  variational.jacobian.method = JacobianMethod::kVariational;
  const LimitCycleSummary var = FindLimitCycle(walker, *context, variational);
  ASSERT_TRUE(var.converged) << var.FullReport();
  EXPECT_THAT(var.return_map_jacobian, IsNear(reduced.return_map_jacobian, 1e-6));
}

TEST(CompassGaitCycleTest, WithoutTheEmbeddingTheDriftingSwingAngleIsNamed) {
  CompassGait walker;
  auto context = walker.CreateDefaultContext();
  for (int warmup : {0, 10}) {
    const LimitCycleSummary s = FindLimitCycle(
        walker, *context, CompassGaitOptions(CompassGait::MakeSection(walker.params().slope, false), warmup));
    EXPECT_FALSE(s.converged) << "warm-up " << warmup;
    EXPECT_EQ(s.termination_type, LimitCycleTermination::kStateDoesNotReturn) << s.FullReport();
    EXPECT_THAT(s.message, HasSubstr("'sw'"));
    ASSERT_GE(s.state_check.mismatches.size(), 1u);
    EXPECT_EQ(s.state_check.mismatches[0].name, "sw");
  }
}

TEST(CompassGaitCycleTest, AGuardThatFiresAtOnceUnderPerturbationIsAMapThatIsNotSmooth) {
  // Without "swing leg in front" the guard is zero just after every impact, and a perturbed
  // start on its positive side strikes again at once. On the cycle itself the nominal run is
  // the cycle (the guard is <= 0 after the reset); its perturbed runs are not.
  CompassGait good;
  auto good_context = good.CreateDefaultContext();
  std::unique_ptr<Context> on_cycle;
  const LimitCycleSummary cycle =
      FindLimitCycle(good, *good_context, CompassGaitOptions(CompassGaitFullSection()), &on_cycle);
  ASSERT_TRUE(cycle.converged) << cycle.FullReport();

  CompassGait walker(/*swing_in_front=*/false);
  auto context = walker.CreateDefaultContext();
  context->SetContinuousStateVector(on_cycle->CopyContinuousStateVector());
  for (JacobianMethod method : {JacobianMethod::kCentralDifferences, JacobianMethod::kVariational}) {
    LimitCycleFinderOptions options = CompassGaitOptions(CompassGaitFullSection());
    options.template_on_section = true;
    options.jacobian.method = method;
    const LimitCycleSummary s = FindLimitCycle(walker, *context, options);
    EXPECT_FALSE(s.converged) << to_string(method);
    EXPECT_EQ(s.termination_type, LimitCycleTermination::kNotSmooth) << s.FullReport();
    EXPECT_LE(s.residual_norm, 1e-10);
    EXPECT_THAT(s.message, HasSubstr("not smooth"));
    EXPECT_THAT(s.message, HasSubstr("the perturbed event sequence differs"));
    EXPECT_THAT(s.message, HasSubstr("heelstrike"));
    EXPECT_THAT(s.event_change, HasSubstr("a step of coordinate"));
    EXPECT_EQ(s.multipliers.size(), 0);
  }
  // From Drake's start the iterations themselves cross that branch: no cycle, and the message
  // says why.
  const LimitCycleSummary from_start =
      FindLimitCycle(walker, *walker.CreateDefaultContext(), CompassGaitOptions(CompassGaitFullSection()));
  EXPECT_FALSE(from_start.converged);
  EXPECT_THAT(from_start.message, HasSubstr("the return map is not smooth at some trial points"));
  EXPECT_THAT(from_start.message, HasSubstr("changes the events"));
}

}  // namespace
}  // namespace poincare
