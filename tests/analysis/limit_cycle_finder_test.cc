// FindLimitCycle on systems with known cycles: Van der Pol (smooth), a kicked oscillator
// (hybrid, closed form), the logistic and Henon maps (discrete time); failures as summaries.
#include "poincare/analysis/limit_cycle_finder.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "poincare/framework/leaf_context.h"
#include "poincare/testing/matchers.h"
#include "test_systems.h"

namespace poincare {
namespace {

using poincare::testing::AreNearInAnyOrder;
using poincare::testing::IsNear;
using test::HenonMap;
using test::KickedOscillator;
using test::LogisticMap;
using test::VanDerPol;

// The Van der Pol period for mu = 1, T = 6.663286859323130189 s: the high-precision value of
// P. Amore, "Computing the solutions of the van der Pol equation to arbitrary precision"
// (arXiv:2111.12198), which agrees with the classical 6.66328686.
constexpr double kVanDerPolPeriod = 6.663286859323130189;

PoincareSection VanDerPolSection() {
  // y = 0 crossed downwards: the maximum of x, on the right of the phase plane.
  return PoincareSection::AtFunction("y=0", CrossingDirection::kFalling,
                                     [](const Context& c) { return c.CopyContinuousStateVector()[1]; })
      .AddContinuousCoordinate("x");
}

// The Floquet multiplier of the Van der Pol cycle by Liouville's formula, independently of the
// finder: along the cycle through (x0, 0), integrate the state with classical RK4 at a fixed
// step together with the divergence mu (1 - x^2), and return exp(integral over one period).
// (The trivial multiplier is 1, so the determinant of the monodromy matrix is the other one.)
double LiouvilleMultiplier(double mu, double x0, double period, int steps) {
  Eigen::Vector3d s(x0, 0.0, 0.0);  // x, y, integral of the divergence
  auto f = [mu](const Eigen::Vector3d& v) {
    return Eigen::Vector3d(v[1], mu * (1 - v[0] * v[0]) * v[1] - v[0], mu * (1 - v[0] * v[0]));
  };
  const double h = period / steps;
  for (int k = 0; k < steps; ++k) {
    const Eigen::Vector3d k1 = f(s), k2 = f(s + 0.5 * h * k1), k3 = f(s + 0.5 * h * k2),
                          k4 = f(s + h * k3);
    s += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return std::exp(s[2]);
}

// The monodromy matrix of Van der Pol by integrating the variational equation
// Phi' = A(x) Phi with classical RK4 (A written out by hand), independently of the library.
Eigen::Matrix2d VariationalMonodromy(double mu, double x0, double period, int steps) {
  Eigen::Matrix<double, 6, 1> s;
  s << x0, 0.0, 1.0, 0.0, 0.0, 1.0;  // x, y, Phi (column-major)
  auto f = [mu](const Eigen::Matrix<double, 6, 1>& v) {
    Eigen::Matrix<double, 6, 1> d;
    const double x = v[0], y = v[1];
    Eigen::Matrix2d A;
    A << 0.0, 1.0, -2.0 * mu * x * y - 1.0, mu * (1 - x * x);
    const Eigen::Matrix2d phi = Eigen::Map<const Eigen::Matrix2d>(v.data() + 2);
    d[0] = y;
    d[1] = mu * (1 - x * x) * y - x;
    Eigen::Map<Eigen::Matrix2d>(d.data() + 2) = A * phi;
    return d;
  };
  const double h = period / steps;
  for (int k = 0; k < steps; ++k) {
    const auto k1 = f(s);
    const auto k2 = f(s + 0.5 * h * k1);
    const auto k3 = f(s + 0.5 * h * k2);
    const auto k4 = f(s + h * k3);
    s += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return Eigen::Map<const Eigen::Matrix2d>(s.data() + 2);
}

TEST(VanDerPolLimitCycleTest, ConvergesFromTwentyPercentOffToThePublishedPeriod) {
  VanDerPol vdp(1.0);
  auto context = vdp.CreateDefaultContext();
  LimitCycleFinderOptions options;
  options.section = VanDerPolSection();
  const LimitCycleSummary reference = FindLimitCycle(vdp, *context, options);
  ASSERT_TRUE(reference.converged) << reference.FullReport();
  options.initial_guess = 1.2 * reference.fixed_point;  // 20% off the cycle's amplitude
  const LimitCycleSummary summary = FindLimitCycle(vdp, *context, options);
  ASSERT_TRUE(summary.converged) << summary.FullReport();
  EXPECT_LE(summary.residual_norm, 1e-10);
  EXPECT_NEAR(summary.period_sec, kVanDerPolPeriod, 1e-9);
  // The amplitude of the mu = 1 cycle, 2.00861986087484313 (Amore, arXiv:2111.12198).
  EXPECT_NEAR(summary.fixed_point[0], 2.00861986087484313, 1e-9);
}

TEST(VanDerPolLimitCycleTest, MultiplierMatchesLiouvilleAndTheVariationalEquation) {
  VanDerPol vdp(1.0);
  auto context = vdp.CreateDefaultContext();
  LimitCycleFinderOptions options;
  options.section = VanDerPolSection();
  const LimitCycleSummary summary = FindLimitCycle(vdp, *context, options);
  ASSERT_TRUE(summary.converged) << summary.FullReport();
  const double x0 = summary.fixed_point[0];
  const double liouville = LiouvilleMultiplier(1.0, x0, kVanDerPolPeriod, 200000);
  const Eigen::Matrix2d monodromy = VariationalMonodromy(1.0, x0, kVanDerPolPeriod, 200000);
  ASSERT_EQ(summary.multipliers.size(), 1);
  EXPECT_NEAR(summary.multipliers[0].real(), liouville, 1e-6);
  EXPECT_NEAR(summary.multipliers[0].imag(), 0.0, 1e-12);
  ASSERT_TRUE(summary.is_smooth);
  EXPECT_THAT(summary.monodromy_matrix, IsNear(monodromy, 1e-5));
  EXPECT_NEAR(summary.trivial_multiplier.real(), 1.0, 1e-6);
  ASSERT_EQ(summary.floquet_multipliers.size(), 1);
  EXPECT_NEAR(summary.floquet_multipliers[0].real(), liouville, 1e-6);
}

TEST(KickedOscillatorLimitCycleTest, MatchesClosedFormFromTwentyPercentOff) {
  const double zeta = 0.1, c = 1.0;
  KickedOscillator osc(zeta, c);
  auto context = osc.CreateDefaultContext();
  const double rho = KickedOscillator::Contraction(zeta);
  // Closed form: v* solves v = rho v - c / (1 + rho^2 v^2); by Newton on that scalar equation.
  double v = -1.0;
  for (int k = 0; k < 50; ++k) {
    const double w = rho * v;
    const double F = w - c / (1 + w * w) - v;
    const double dF = rho * (1 + 2 * c * w / ((1 + w * w) * (1 + w * w))) - 1;
    v -= F / dF;
  }
  const double w = rho * v;
  const double multiplier = rho * (1 + 2 * c * w / ((1 + w * w) * (1 + w * w)));
  for (JacobianMethod method : {JacobianMethod::kCentralDifferences, JacobianMethod::kVariational}) {
    LimitCycleFinderOptions options;
    options.section = PoincareSection::AtGuard("kick").AddContinuousCoordinate("v");
    options.initial_guess = Eigen::VectorXd::Constant(1, 1.2 * v);
    options.jacobian.method = method;
    const LimitCycleSummary summary = FindLimitCycle(osc, *context, options);
    ASSERT_TRUE(summary.converged) << summary.FullReport();
    EXPECT_LE(summary.residual_norm, 1e-10);
    EXPECT_NEAR(summary.fixed_point[0], v, 1e-9);
    EXPECT_NEAR(summary.period_sec, KickedOscillator::Period(zeta), 1e-9);
    EXPECT_NEAR(summary.multipliers[0].real(), multiplier, 1e-6) << to_string(method);
    EXPECT_FALSE(summary.is_smooth);
    EXPECT_TRUE(summary.is_stable());
  }
}

// Central differences and variational equations on one return map of the kicked oscillator.
void ExpectJacobiansAgree(const ReturnMap& map, const Context& start, int expected_fd_runs) {
  const ReturnMapResult on_section = map.CalcFromContext(start);
  ASSERT_TRUE(on_section.succeeded()) << on_section.message;
  ReturnMapJacobianOptions fd_options, var_options;
  var_options.method = JacobianMethod::kVariational;
  const ReturnMapJacobian fd =
      CalcReturnMapJacobian(map, *on_section.context, on_section.point, fd_options);
  const ReturnMapJacobian var =
      CalcReturnMapJacobian(map, *on_section.context, on_section.point, var_options);
  ASSERT_TRUE(fd.succeeded) << fd.message;
  ASSERT_TRUE(var.succeeded) << var.message;
  EXPECT_THAT(var.jacobian, IsNear(fd.jacobian, 1e-6));
  EXPECT_EQ(var.num_simulations, 1);
  EXPECT_EQ(fd.num_simulations, expected_fd_runs);
}

TEST(KickedOscillatorLimitCycleTest, CentralDifferencesAndVariationalJacobiansAgree) {
  KickedOscillator osc(0.1, 1.0);
  auto context = osc.CreateDefaultContext();
  const ReturnMapOptions options{.simulator = MakeLimitCycleSimulatorOptions(),
                                 .min_return_time_sec = 1.0};
  // At the kick, on v: the end of the map is the guard with its reset (the section
  // projection times the reset's derivative).
  ExpectJacobiansAgree(
      ReturnMap(osc, PoincareSection::AtGuard("kick").AddContinuousCoordinate("v"), options),
      *context, 3);
  // At v = 0 (the maximum of x), on (x, v): the kick is inside the map (its saltation
  // matrix), and the v column moves the start off the section.
  ExpectJacobiansAgree(
      ReturnMap(osc, PoincareSection::AtFunction("v=0", CrossingDirection::kFalling,
                                                  [](const Context& c) {
                                                    return c.CopyContinuousStateVector()[1];
                                                  }),
                options),
      *context, 5);
}

// The kicked oscillator with a step in its kick: v <- v - c / (1 + v^2) + (v > v_step ? 0.5 :
// 0). Its map on the kick is discontinuous where the pre-kick velocity is v_step, with the
// same events on both sides (the kick recurs after T_d whatever v is).
class SteppedKickOscillator final : public LeafSystem {
 public:
  SteppedKickOscillator(double zeta, double c, double v_step) : zeta_(zeta) {
    DeclareContinuousState(Eigen::Vector2d(1.0, 0.0), {"x", "v"});
    DeclareGuard(
        "kick", CrossingDirection::kFalling,
        [](const LeafContext& ctx) { return ctx.get_continuous_state()[0]; },
        [c, v_step](LeafContext* ctx) {
          auto& x = ctx->GetMutableContinuousState();
          x[1] = x[1] - c / (1.0 + x[1] * x[1]) + (x[1] > v_step ? 0.5 : 0.0);
        });
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& ctx, DerivativeOutput* xdot) const final {
    (*xdot)[0] = ctx.get_continuous_state()[1];
    (*xdot)[1] = -ctx.get_continuous_state()[0] - 2.0 * zeta_ * ctx.get_continuous_state()[1];
  }
  double zeta_;
};

TEST(KickedOscillatorLimitCycleTest, AJumpOfTheResetIsNamedAsOneWithTheSameEventTimes) {
  const double zeta = 0.1, v_step = -0.3;
  SteppedKickOscillator osc(zeta, 1.0, v_step);
  auto context = osc.CreateDefaultContext();
  const ReturnMap map(osc, PoincareSection::AtGuard("kick").AddContinuousCoordinate("v"),
                      {.simulator = MakeLimitCycleSimulatorOptions(), .min_return_time_sec = 1.0});
  const ReturnMapResult on_section = map.CalcFromContext(*context);
  ASSERT_TRUE(on_section.succeeded()) << on_section.message;
  // The post-kick v whose next pre-kick v (after the contraction rho) is the step.
  const Eigen::VectorXd point =
      Eigen::VectorXd::Constant(1, v_step / KickedOscillator::Contraction(zeta));
  const ReturnMapJacobian fd =
      CalcReturnMapJacobian(map, *on_section.context, point, ReturnMapJacobianOptions{});
  EXPECT_FALSE(fd.succeeded);
  EXPECT_TRUE(fd.not_smooth);
  EXPECT_THAT(fd.message, ::testing::HasSubstr("jumps the return map with the same events"));
  EXPECT_THAT(fd.message, ::testing::HasSubstr("a reset or flow discontinuous in the state there"));
}

TEST(VanDerPolLimitCycleTest, VariationalAndCentralDifferencesAgreeOnMapAndMonodromy) {
  VanDerPol vdp(1.0);
  auto context = vdp.CreateDefaultContext();
  LimitCycleFinderOptions options;
  options.section = VanDerPolSection();
  const LimitCycleSummary fd = FindLimitCycle(vdp, *context, options);
  options.jacobian.method = JacobianMethod::kVariational;
  const LimitCycleSummary var = FindLimitCycle(vdp, *context, options);
  ASSERT_TRUE(fd.converged) << fd.FullReport();
  ASSERT_TRUE(var.converged) << var.FullReport();
  EXPECT_THAT(var.return_map_jacobian, IsNear(fd.return_map_jacobian, 1e-6));
  EXPECT_THAT(var.monodromy_matrix, IsNear(fd.monodromy_matrix, 1e-6));
  EXPECT_LT(var.num_simulations, fd.num_simulations);
}

TEST(VanDerPolLimitCycleTest, MultipleShootingOverTwoSectionsFindsTheSameCycle) {
  VanDerPol vdp(1.0);
  auto context = vdp.CreateDefaultContext();
  LimitCycleFinderOptions options;
  options.section = VanDerPolSection();
  options.shooting = ShootingMethod::kMultiple;
  // The other half of the orbit: y = 0 crossed upwards, at the minimum of x.
  options.intermediate_sections.push_back(
      PoincareSection::AtFunction("y=0 rising", CrossingDirection::kRising,
                                  [](const Context& c) { return c.CopyContinuousStateVector()[1]; })
          .AddContinuousCoordinate("x"));
  options.initial_guess = Eigen::VectorXd::Constant(1, 2.5);
  const LimitCycleSummary summary = FindLimitCycle(vdp, *context, options);
  ASSERT_TRUE(summary.converged) << summary.FullReport();
  EXPECT_EQ(summary.num_nodes, 2);
  ASSERT_EQ(summary.shooting_points.size(), 2u);
  // The cycle is symmetric under (x, y) -> (-x, -y): the two nodes are +-amplitude and the two
  // legs are half periods.
  EXPECT_NEAR(summary.shooting_points[1][0], -summary.shooting_points[0][0], 1e-9);
  EXPECT_NEAR(summary.period_sec, kVanDerPolPeriod, 1e-9);
  EXPECT_NEAR(summary.leg_times_sec[0], kVanDerPolPeriod / 2, 1e-9);
  const double liouville = LiouvilleMultiplier(1.0, summary.fixed_point[0], kVanDerPolPeriod, 200000);
  EXPECT_NEAR(summary.multipliers[0].real(), liouville, 1e-6);
}

TEST(DiscreteMapLimitCycleTest, LogisticFixedPointAndMultiplier) {
  // r = 2.8: x* = 1 - 1/r, f'(x*) = 2 - r = -0.8.
  LogisticMap map(2.8, 0.55);
  auto context = map.CreateDefaultContext();
  LimitCycleFinderOptions options;
  options.section = PoincareSection::AtDiscreteUpdate();
  options.template_on_section = true;
  const LimitCycleSummary summary = FindLimitCycle(map, *context, options);
  ASSERT_TRUE(summary.converged) << summary.FullReport();
  // |x - x*| <= |P(x) - x| / |1 - f'(x*)| = 1e-10 / 1.8 at convergence.
  EXPECT_NEAR(summary.fixed_point[0], 1.0 - 1.0 / 2.8, 1e-10);
  EXPECT_NEAR(summary.multipliers[0].real(), -0.8, 1e-8);
  EXPECT_NEAR(summary.period_sec, 1.0, 1e-15);
  EXPECT_TRUE(summary.is_stable());
  EXPECT_FALSE(summary.is_smooth);
}

TEST(DiscreteMapLimitCycleTest, PeriodTwoOrbitBySingleAndMultipleShooting) {
  // r = 3.2: the 2-cycle x = ((r + 1) +- sqrt((r + 1)(r - 3))) / (2 r), whose multiplier is
  // (f^2)' = -r^2 + 2 r + 4 = 0.16.
  const double r = 3.2;
  const double lo = ((r + 1) - std::sqrt((r + 1) * (r - 3))) / (2 * r);
  const double hi = ((r + 1) + std::sqrt((r + 1) * (r - 3))) / (2 * r);
  LogisticMap map(r, 0.45);
  auto context = map.CreateDefaultContext();
  for (ShootingMethod shooting : {ShootingMethod::kSingle, ShootingMethod::kMultiple}) {
    LimitCycleFinderOptions options;
    options.section = PoincareSection::AtDiscreteUpdate();
    options.template_on_section = true;
    options.crossings_per_period = 2;
    options.shooting = shooting;
    const LimitCycleSummary summary = FindLimitCycle(map, *context, options);
    ASSERT_TRUE(summary.converged) << summary.FullReport();
    const double x = summary.fixed_point[0];
    EXPECT_NEAR(std::min(std::abs(x - lo), std::abs(x - hi)), 0.0, 1e-10);
    EXPECT_NEAR(summary.multipliers[0].real(), -r * r + 2 * r + 4, 1e-8);
    EXPECT_NEAR(summary.period_sec, 2.0, 1e-15);
  }
}

TEST(DiscreteMapLimitCycleTest, UnstableHenonFixedPointIsFoundAndReportedUnstable) {
  // a = 1.4, b = 0.3: fixed point x = (-(1 - b) + sqrt((1 - b)^2 + 4 a)) / (2 a), y = b x;
  // Jacobian [[-2 a x, 1], [b, 0]], a saddle.
  const double a = 1.4, b = 0.3;
  const double x = (-(1 - b) + std::sqrt((1 - b) * (1 - b) + 4 * a)) / (2 * a);
  Eigen::Matrix2d J;
  J << -2 * a * x, 1.0, b, 0.0;
  const Eigen::VectorXcd expected = J.eigenvalues();
  HenonMap henon(a, b, 0.7, 0.2);
  auto context = henon.CreateDefaultContext();
  LimitCycleFinderOptions options;
  options.section = PoincareSection::AtDiscreteUpdate();
  options.template_on_section = true;
  const LimitCycleSummary summary = FindLimitCycle(henon, *context, options);
  ASSERT_TRUE(summary.converged) << summary.FullReport();
  EXPECT_THAT(summary.fixed_point, IsNear(Eigen::Vector2d(x, b * x), 1e-12));
  EXPECT_THAT(summary.multipliers, AreNearInAnyOrder(expected, 1e-8));
  EXPECT_FALSE(summary.is_stable());
  EXPECT_THAT(summary.BriefReport(), ::testing::HasSubstr("unstable"));

  options.require_stable = true;
  const LimitCycleSummary strict = FindLimitCycle(henon, *context, options);
  EXPECT_FALSE(strict.converged);
  EXPECT_EQ(strict.termination_type, LimitCycleTermination::kUnstable);
  EXPECT_THAT(strict.message, ::testing::HasSubstr("unstable: spectral radius"));
}

TEST(LimitCycleFailureTest, StartAtTheEquilibriumNeverReturnsAndSaysSo) {
  VanDerPol vdp(1.0, 0.0, 0.0);  // the origin is an equilibrium
  auto context = vdp.CreateDefaultContext();
  LimitCycleFinderOptions options;
  options.section = VanDerPolSection();
  options.max_return_time_sec = 50.0;
  const LimitCycleSummary summary = FindLimitCycle(vdp, *context, options);
  EXPECT_FALSE(summary.converged);
  EXPECT_EQ(summary.termination_type, LimitCycleTermination::kFailure);
  EXPECT_THAT(summary.message, ::testing::HasSubstr("no return"));
  EXPECT_THAT(summary.message, ::testing::HasSubstr("section function 'y=0' (falling) was crossed 0 of 1 times"));
  EXPECT_THAT(summary.BriefReport(), ::testing::StartsWith("FindLimitCycle: FAILURE."));
}

TEST(LimitCycleFailureTest, DampedOscillatorWithoutKicksHasNoCycle) {
  // c = 0: P(v) = rho v, whose only fixed point is the equilibrium v = 0.
  KickedOscillator osc(0.1, 0.0);
  auto context = osc.CreateDefaultContext();
  LimitCycleFinderOptions options;
  options.section = PoincareSection::AtGuard("kick").AddContinuousCoordinate("v");
  options.max_return_time_sec = 30.0;
  options.max_iterations = 20;
  const LimitCycleSummary summary = FindLimitCycle(osc, *context, options);
  EXPECT_FALSE(summary.converged);
  EXPECT_NE(summary.termination_type, LimitCycleTermination::kConvergence);
  EXPECT_THAT(summary.message, ::testing::HasSubstr("no limit cycle"));
}

// Caller mistakes throw before any simulation (docs/architecture.md, "Errors"); the outcomes
// of a search are summaries (the tests above).
TEST(LimitCycleFailureTest, AMissingSectionThrowsAndSaysHowToSetOne) {
  VanDerPol vdp(1.0);
  auto context = vdp.CreateDefaultContext();
  EXPECT_THAT([&] { FindLimitCycle(vdp, *context, LimitCycleFinderOptions{}); },
              poincare::testing::ThrowsWithMessage(
                  "FindLimitCycle\\(\\): LimitCycleFinderOptions::section is not set; use "
                  "PoincareSection::AtGuard\\(\\)"));
}

TEST(LimitCycleFailureTest, ASectionNameThatDoesNotResolveThrows) {
  VanDerPol vdp(1.0);
  auto context = vdp.CreateDefaultContext();
  LimitCycleFinderOptions options;
  options.section = PoincareSection::AtGuard("bottom");
  EXPECT_THAT([&] { FindLimitCycle(vdp, *context, options); },
              poincare::testing::ThrowsWithMessage("FindLimitCycle\\(\\): .*has no guard named "
                                                   "'bottom'"));
  options.section = VanDerPolSection().AddContinuousCoordinate("z");
  EXPECT_THAT([&] { FindLimitCycle(vdp, *context, options); },
              poincare::testing::ThrowsWithMessage(
                  "has no continuous-state element named 'z'; its continuous-state elements "
                  "are '\\(unnamed\\)/x', '\\(unnamed\\)/y'"));
}

TEST(LimitCycleFailureTest, AnEmptyCoordinateNameThrowsWhenTheSectionIsMade) {
  EXPECT_THAT([] { VanDerPolSection().AddContinuousCoordinate(""); },
              poincare::testing::ThrowsWithMessage(
                  "AddContinuousCoordinate\\(\\): the name is empty"));
}

TEST(LimitCycleFailureTest, AStateElementGivenTwiceAsACoordinateThrows) {
  // Two equal rows of the Jacobian would add a multiplier 0 that is no multiplier.
  VanDerPol vdp(1.0);
  auto context = vdp.CreateDefaultContext();
  LimitCycleFinderOptions options;
  options.section = VanDerPolSection().AddContinuousCoordinate(0);
  EXPECT_THAT([&] { FindLimitCycle(vdp, *context, options); },
              poincare::testing::ThrowsWithMessage(
                  "the state element of coordinate '.*x' is already coordinate '.*x'; give each "
                  "element once"));
}

TEST(LimitCycleFailureTest, AnInvalidToleranceThrowsWithTheFieldAndItsValue) {
  VanDerPol vdp(1.0);
  auto context = vdp.CreateDefaultContext();
  LimitCycleFinderOptions options;
  options.section = VanDerPolSection();
  options.residual_tolerance = -1.0;
  EXPECT_THAT([&] { FindLimitCycle(vdp, *context, options); },
              poincare::testing::ThrowsWithMessage(
                  "LimitCycleFinderOptions::residual_tolerance must be > 0; it is -1"));
}

TEST(LimitCycleFailureTest, AnInitialGuessOfAnotherSizeThrowsBeforeAnySimulation) {
  VanDerPol vdp(1.0);
  auto context = vdp.CreateDefaultContext();
  LimitCycleFinderOptions options;
  options.section = VanDerPolSection();
  options.initial_guess = Eigen::Vector2d(1.0, 2.0);
  EXPECT_THAT([&] { FindLimitCycle(vdp, *context, options); },
              poincare::testing::ThrowsWithMessage(
                  "initial_guess has 2 elements; the section's coordinates are 1: 'x'"));
}

// Van der Pol whose derivative throws once x passes `limit`: a std::logic_error stands for
// a mistake in a model, a std::runtime_error for a state that left the model's domain.
template <typename Error>
class ThrowingVanDerPol final : public LeafSystem {
 public:
  explicit ThrowingVanDerPol(double limit) : limit_(limit) {
    DeclareContinuousState(Eigen::Vector2d(2.0, 0.0), {"x", "y"});
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    const double x = c.get_continuous_state()[0], y = c.get_continuous_state()[1];
    if (x < limit_) throw Error("the model fails below x = limit");
    (*xdot)[0] = y;
    (*xdot)[1] = (1.0 - x * x) * y - x;
  }
  double limit_;
};

TEST(LimitCycleFailureTest, AModelsLogicErrorDuringARunPropagates) {
  // The cycle's x reaches -2.0086 (the mu = 1 Van der Pol cycle's amplitude): limit -1.
  ThrowingVanDerPol<std::logic_error> model(-1.0);
  auto context = model.CreateDefaultContext();
  LimitCycleFinderOptions options;
  options.section = VanDerPolSection();
  EXPECT_THAT([&] { FindLimitCycle(model, *context, options); },
              poincare::testing::ThrowsWithMessage("ReturnMap: .*the model fails below x = limit"));
}

TEST(LimitCycleFailureTest, AModelsRuntimeErrorDuringARunIsAFailedSimulation) {
  ThrowingVanDerPol<std::runtime_error> model(-1.0);
  auto context = model.CreateDefaultContext();
  LimitCycleFinderOptions options;
  options.section = VanDerPolSection();
  const LimitCycleSummary summary = FindLimitCycle(model, *context, options);
  EXPECT_EQ(summary.termination_type, LimitCycleTermination::kFailure);
  EXPECT_THAT(summary.message, ::testing::HasSubstr("the simulation threw: "));
  EXPECT_THAT(summary.message, ::testing::HasSubstr("the model fails below x = limit"));
}

TEST(LimitCycleSummaryTest, AMultiplierOnTheUnitCircleIsNeitherStableNorUnstable) {
  LimitCycleSummary s;
  s.converged = true;
  s.spectral_radius = 1.0;  // the harmonic oscillator's: every orbit is periodic
  EXPECT_STREQ(s.stability_verdict(), "not asymptotically stable (a multiplier on the unit circle)");
  s.spectral_radius = 0.5;
  EXPECT_STREQ(s.stability_verdict(), "stable");
  s.spectral_radius = 1.5;
  EXPECT_STREQ(s.stability_verdict(), "unstable");
}

TEST(LimitCycleFailureTest, ADefaultSummarySaysTheFinderWasNotCalled) {
  EXPECT_EQ(LimitCycleSummary().message, "FindLimitCycle was not called.");
  EXPECT_EQ(LimitCycleSummary().num_iterations, -1);
}

}  // namespace
}  // namespace poincare
