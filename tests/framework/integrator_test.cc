// Tests of the integrators on problems with closed-form solutions.
#include "poincare/framework/integrator.h"

#include <cmath>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/framework/runge_kutta_tableaux.h"
#include "poincare/framework/simulator.h"
#include "test_systems.h"

namespace poincare {
namespace {

// x'' = -x as a first-order system; x(t) = cos t, v(t) = -sin t from (1, 0).
void HarmonicOscillator(double, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
  xdot->resize(2);
  (*xdot)[0] = x[1];
  (*xdot)[1] = -x[0];
}

void Decay(double, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) { *xdot = -x; }

double GlobalErrorRk4(double h, double t_end) {
  IntegratorOptions options;
  options.fixed_step_sec = h;
  auto integrator = Integrator::Make(IntegrationScheme::kRungeKutta4, HarmonicOscillator, options);
  integrator->Reset(0.0, Eigen::Vector2d(1.0, 0.0));
  while (integrator->time() < t_end) integrator->Step(t_end);
  return (integrator->state() - Eigen::Vector2d(std::cos(t_end), -std::sin(t_end))).norm();
}

TEST(RungeKutta4Test, GlobalErrorFallsSixteenfoldWhenStepHalves) {
  // Fourth order: error ~ C h^4, so halving h divides it by 2^4 = 16 (issue: 16 +- 1.5).
  const double e1 = GlobalErrorRk4(0.1, 10.0);
  const double e2 = GlobalErrorRk4(0.05, 10.0);
  const double e3 = GlobalErrorRk4(0.025, 10.0);
  EXPECT_NEAR(e1 / e2, 16.0, 1.5);
  EXPECT_NEAR(e2 / e3, 16.0, 1.5);
}

TEST(RungeKutta4Test, LastStepLandsExactlyOnTheLimit) {
  IntegratorOptions options;
  options.fixed_step_sec = 0.3;
  auto integrator = Integrator::Make(IntegrationScheme::kRungeKutta4, Decay, options);
  integrator->Reset(0.0, Eigen::VectorXd::Ones(1));
  while (integrator->time() < 1.0) integrator->Step(1.0);
  EXPECT_EQ(integrator->time(), 1.0);
  EXPECT_EQ(integrator->num_steps(), 4);  // 0.3, 0.6, 0.9, 1.0
}

TEST(RungeKutta4Test, DenseOutputIsThirdOrderAccurate) {
  IntegratorOptions options;
  options.fixed_step_sec = 0.01;
  auto integrator = Integrator::Make(IntegrationScheme::kRungeKutta4, Decay, options);
  integrator->Reset(0.0, Eigen::VectorXd::Ones(1));
  integrator->Step(1.0);
  Eigen::VectorXd x;
  integrator->Interpolate(0.005, &x);
  // Cubic Hermite interpolation error ~ h^4/384 * max|x''''| ~ 2.6e-11 for h = 0.01.
  EXPECT_NEAR(x[0], std::exp(-0.005), 1e-10);
}

class DormandPrinceToleranceTest : public ::testing::TestWithParam<double> {};

TEST_P(DormandPrinceToleranceTest, MeetsRequestedToleranceOnDecay) {
  const double tol = GetParam();
  IntegratorOptions options;
  options.relative_tolerance = tol;
  options.absolute_tolerance = tol;
  auto integrator = Integrator::Make(IntegrationScheme::kDormandPrince, Decay, options);
  integrator->Reset(0.0, Eigen::VectorXd::Ones(1));
  double worst = 0.0;
  while (integrator->time() < 5.0) {
    ASSERT_EQ(integrator->Step(5.0), StepOutcome::kAccepted);
    worst = std::max(worst, std::abs(integrator->state()[0] - std::exp(-integrator->time())));
  }
  // The criterion: observed global error within 10 times the tolerance.
  EXPECT_LT(worst, 10.0 * tol);
}

// Relative and absolute tolerance `tol`, the other options at their defaults.
IntegratorOptions WithTolerances(double tol) {
  IntegratorOptions options;
  options.relative_tolerance = tol;
  options.absolute_tolerance = tol;
  return options;
}

// The largest error at the step ends over one period of the oscillator.
double WorstErrorOverOnePeriod(IntegrationScheme scheme, double tol) {
  const IntegratorOptions options = WithTolerances(tol);
  auto integrator = Integrator::Make(scheme, HarmonicOscillator, options);
  integrator->Reset(0.0, Eigen::Vector2d(1.0, 0.0));
  double worst = 0.0;
  const double t_end = 2.0 * M_PI;  // one period
  while (integrator->time() < t_end) {
    EXPECT_EQ(integrator->Step(t_end), StepOutcome::kAccepted);
    const double t = integrator->time();
    worst = std::max(worst,
                     (integrator->state() - Eigen::Vector2d(std::cos(t), -std::sin(t))).norm());
  }
  return worst;
}

TEST_P(DormandPrinceToleranceTest, MeetsRequestedToleranceOnHarmonicOscillator) {
  const double tol = GetParam();
  EXPECT_LT(WorstErrorOverOnePeriod(IntegrationScheme::kDormandPrince, tol), 10.0 * tol);
}

INSTANTIATE_TEST_SUITE_P(Tolerances, DormandPrinceToleranceTest,
                         ::testing::Values(1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12));

TEST(DormandPrinceTest, DenseOutputMatchesSolutionInsideSteps) {
  IntegratorOptions options;
  options.relative_tolerance = 1e-10;
  options.absolute_tolerance = 1e-10;
  auto integrator =
      Integrator::Make(IntegrationScheme::kDormandPrince, HarmonicOscillator, options);
  integrator->Reset(0.0, Eigen::Vector2d(1.0, 0.0));
  double worst = 0.0;
  Eigen::VectorXd x;
  while (integrator->time() < 3.0) {
    integrator->Step(3.0);
    for (double s : {0.25, 0.5, 0.75}) {
      const double t = integrator->previous_time() +
                       s * (integrator->time() - integrator->previous_time());
      integrator->Interpolate(t, &x);
      worst = std::max(worst, (x - Eigen::Vector2d(std::cos(t), -std::sin(t))).norm());
    }
  }
  // The fourth-order interpolant's error is of the order of the step's local error.
  EXPECT_LT(worst, 1e-9);
}

TEST(DormandPrinceTest, ReportsNonFiniteDerivative) {
  auto f = [](double, const Eigen::VectorXd&, Eigen::VectorXd* xdot) {
    *xdot = Eigen::VectorXd::Constant(1, std::nan(""));
  };
  auto integrator = Integrator::Make(IntegrationScheme::kDormandPrince, f, {});
  integrator->Reset(0.0, Eigen::VectorXd::Ones(1));
  EXPECT_EQ(integrator->Step(1.0), StepOutcome::kNonFiniteDerivative);
}

TEST(DormandPrinceTest, RejectsInvalidTolerances) {
  IntegratorOptions options;
  options.relative_tolerance = 0.0;
  options.absolute_tolerance = 0.0;
  EXPECT_THROW(Integrator::Make(IntegrationScheme::kDormandPrince, Decay, options),
               std::logic_error);
}


// ---- Dormand-Prince 8(5,3) ----

using Dop853 = internal::Dop853Tableau;

double Power(double x, int k) { return k == 0 ? 1.0 : std::pow(x, k); }

TEST(DormandPrince853TableauTest, RowSumsEqualTheNodes) {
  // Every stage (the dense-output ones too) is consistent: sum_j a_ij = c_i. The
  // coefficients have 30 digits; in double the sums agree to a few ulps.
  for (int i = 1; i < Dop853::kDenseStages; ++i) {
    double sum = 0.0;
    for (int j = 0; j < i; ++j) sum += Dop853::a[i][j];
    EXPECT_NEAR(sum, Dop853::c[i], 1e-14) << "stage " << i;
  }
}

TEST(DormandPrince853TableauTest, WeightsSatisfyTheQuadratureConditionsOfOrderEight) {
  // sum_j b_j c_j^k = 1 / (k + 1) for k = 0..7 (the bushy trees of order <= 8).
  for (int k = 0; k < 8; ++k) {
    double sum = 0.0;
    for (int j = 0; j < Dop853::kStages; ++j) sum += Dop853::b[j] * Power(Dop853::c[j], k);
    EXPECT_NEAR(sum, 1.0 / (k + 1), 1e-14) << "k = " << k;
  }
}

TEST(DormandPrince853TableauTest, WeightsSatisfyTheTallTreeConditionsOfOrderEight) {
  // sum_i b_i sum_j a_ij c_j^k = 1 / ((k + 1)(k + 2)) for k = 0..6, and
  // sum_i b_i c_i sum_j a_ij c_j^k = 1 / ((k + 1)(k + 3)) for k = 0..5.
  for (int k = 0; k < 7; ++k) {
    double sum = 0.0, sum_c = 0.0;
    for (int i = 0; i < Dop853::kStages; ++i) {
      double inner = 0.0;
      for (int j = 0; j < i; ++j) inner += Dop853::a[i][j] * Power(Dop853::c[j], k);
      sum += Dop853::b[i] * inner;
      sum_c += Dop853::b[i] * Dop853::c[i] * inner;
    }
    EXPECT_NEAR(sum, 1.0 / ((k + 1) * (k + 2)), 1e-13) << "k = " << k;
    if (k < 6) {
      EXPECT_NEAR(sum_c, 1.0 / ((k + 1) * (k + 3)), 1e-13) << "k = " << k;
    }
  }
}

TEST(DormandPrince853TableauTest, EmbeddedWeightsHaveOrdersFiveAndThree) {
  // b - e5 is of order 5: sum_j e5_j c_j^k = 0 for k = 0..4; b3 is of order 3.
  for (int k = 0; k < 5; ++k) {
    double sum = 0.0;
    for (int j = 0; j < Dop853::kStages; ++j) sum += Dop853::e5[j] * Power(Dop853::c[j], k);
    EXPECT_NEAR(sum, 0.0, 1e-14) << "k = " << k;
  }
  for (int k = 0; k < 3; ++k) {
    double sum = 0.0;
    for (int j = 0; j < Dop853::kStages; ++j) sum += Dop853::b3[j] * Power(Dop853::c[j], k);
    EXPECT_NEAR(sum, 1.0 / (k + 1), 1e-14) << "k = " << k;
  }
}

// Options that make an adaptive method take fixed steps of h: every step is accepted.
IntegratorOptions FixedStepOptions(double h) {
  IntegratorOptions options = WithTolerances(1e3);
  options.initial_step_sec = h;
  options.max_step_sec = h;
  return options;
}

double GlobalErrorOnOscillator(IntegrationScheme scheme, double h, double t_end) {
  auto integrator = Integrator::Make(scheme, HarmonicOscillator, FixedStepOptions(h));
  integrator->Reset(0.0, Eigen::Vector2d(1.0, 0.0));
  while (integrator->time() < t_end) EXPECT_EQ(integrator->Step(t_end), StepOutcome::kAccepted);
  EXPECT_EQ(integrator->num_rejected_steps(), 0);
  return (integrator->state() - Eigen::Vector2d(std::cos(t_end), -std::sin(t_end))).norm();
}

TEST(DormandPrince853Test, GlobalErrorFallsBy2ToTheEighthWhenStepHalves) {
  // Eighth order: halving h divides the error by 2^8 = 256. Measured over 10 s: h = 0.8,
  // 0.4, 0.2 give 1.1e-7, 4.2e-10, 1.6e-12 (log2 ratios 7.97 and 8.02); at 0.1 rounding
  // (2e-14) takes over, so the slope is measured above it.
  const double e1 = GlobalErrorOnOscillator(IntegrationScheme::kDormandPrince853, 0.8, 10.0);
  const double e2 = GlobalErrorOnOscillator(IntegrationScheme::kDormandPrince853, 0.4, 10.0);
  const double e3 = GlobalErrorOnOscillator(IntegrationScheme::kDormandPrince853, 0.2, 10.0);
  EXPECT_NEAR(std::log2(e1 / e2), 8.0, 0.25) << e1 << " " << e2;
  EXPECT_NEAR(std::log2(e2 / e3), 8.0, 0.25) << e2 << " " << e3;
}

double MidStepInterpolationError(double h) {
  auto integrator =
      Integrator::Make(IntegrationScheme::kDormandPrince853, HarmonicOscillator,
                       FixedStepOptions(h));
  integrator->Reset(0.0, Eigen::Vector2d(1.0, 0.0));
  EXPECT_EQ(integrator->Step(1.0), StepOutcome::kAccepted);
  Eigen::VectorXd x;
  integrator->Interpolate(0.5 * h, &x);
  return (x - Eigen::Vector2d(std::cos(0.5 * h), -std::sin(0.5 * h))).norm();
}

TEST(DormandPrince853Test, DenseOutputIsSeventhOrder) {
  // A seventh-order interpolant errs by O(h^8) inside one step: halving h divides the
  // mid-step error by about 256 (log2 within 8 +- 0.5).
  const double e1 = MidStepInterpolationError(0.8);
  const double e2 = MidStepInterpolationError(0.4);
  EXPECT_NEAR(std::log2(e1 / e2), 8.0, 0.5) << e1 << " " << e2;
}

TEST(DormandPrince853Test, DenseOutputMatchesSolutionAcrossEachStep) {
  const IntegratorOptions options = WithTolerances(1e-12);
  auto integrator =
      Integrator::Make(IntegrationScheme::kDormandPrince853, HarmonicOscillator, options);
  integrator->Reset(0.0, Eigen::Vector2d(1.0, 0.0));
  double worst = 0.0, worst_ends = 0.0;
  Eigen::VectorXd x;
  while (integrator->time() < 6.0) {
    ASSERT_EQ(integrator->Step(6.0), StepOutcome::kAccepted);
    const double t0 = integrator->previous_time(), t1 = integrator->time();
    for (double s : {0.1, 0.3, 0.5, 0.7, 0.9}) {
      const double t = t0 + s * (t1 - t0);
      integrator->Interpolate(t, &x);
      worst = std::max(worst, (x - Eigen::Vector2d(std::cos(t), -std::sin(t))).norm());
    }
    // Continuity: the interpolant meets the step's end points.
    integrator->Interpolate(t0, &x);
    worst_ends = std::max(worst_ends, (x - integrator->previous_state()).norm());
    integrator->Interpolate(t1, &x);
    worst_ends = std::max(worst_ends, (x - integrator->state()).norm());
  }
  // The interpolant's error is of the order of the local error (1e-12 tolerances); the
  // ends agree to rounding.
  EXPECT_LT(worst, 1e-11);
  EXPECT_LT(worst_ends, 1e-15);
}

TEST(DormandPrince853Test, DenseOutputStagesAreEvaluatedOnlyWhenInterpolating) {
  IntegratorOptions options;
  options.initial_step_sec = 0.1;
  auto integrator = Integrator::Make(IntegrationScheme::kDormandPrince853, Decay, options);
  integrator->Reset(0.0, Eigen::VectorXd::Ones(1));
  ASSERT_EQ(integrator->Step(1.0), StepOutcome::kAccepted);
  // 12 stages; FSAL's f(t1, x1) is the 12th evaluation's successor (13 in all).
  const long long per_step = integrator->num_derivative_evaluations();
  EXPECT_EQ(per_step, 13 + 12 * integrator->num_rejected_steps());
  Eigen::VectorXd x;
  integrator->Interpolate(integrator->time(), &x);
  integrator->Interpolate(integrator->previous_time(), &x);
  EXPECT_EQ(integrator->num_derivative_evaluations(), per_step + 3);  // once per step
}

class DormandPrince853ToleranceTest : public ::testing::TestWithParam<double> {};

TEST_P(DormandPrince853ToleranceTest, MeetsRequestedToleranceOnHarmonicOscillator) {
  // As for Dormand-Prince 5(4): global error within 10 times the tolerance.
  const double tol = GetParam();
  EXPECT_LT(WorstErrorOverOnePeriod(IntegrationScheme::kDormandPrince853, tol), 10.0 * tol);
}

INSTANTIATE_TEST_SUITE_P(Tolerances, DormandPrince853ToleranceTest,
                         ::testing::Values(1e-6, 1e-8, 1e-10, 1e-12));

long long StepsOverOnePeriod(IntegrationScheme scheme, double tol) {
  const IntegratorOptions options = WithTolerances(tol);
  auto integrator = Integrator::Make(scheme, HarmonicOscillator, options);
  integrator->Reset(0.0, Eigen::Vector2d(1.0, 0.0));
  while (integrator->time() < 2.0 * M_PI) integrator->Step(2.0 * M_PI);
  return integrator->num_derivative_evaluations();
}

TEST(DormandPrince853Test, NeedsFarFewerDerivativesThanDormandPrince5AtTightTolerance) {
  // At 1e-12 a fifth-order method's steps scale as tol^(1/5), an eighth-order one's as
  // tol^(1/8): measured about 1/3 of the evaluations over one period.
  const long long dp5 = StepsOverOnePeriod(IntegrationScheme::kDormandPrince, 1e-12);
  const long long dp8 = StepsOverOnePeriod(IntegrationScheme::kDormandPrince853, 1e-12);
  EXPECT_LT(2 * dp8, dp5) << dp8 << " against " << dp5;
}

TEST(DormandPrince853Test, RejectsInvalidOptions) {
  IntegratorOptions options = WithTolerances(0.0);
  EXPECT_THROW(Integrator::Make(IntegrationScheme::kDormandPrince853, Decay, options),
               std::logic_error);
  options = IntegratorOptions{};
  options.min_step_sec = 1.0;
  options.max_step_sec = 0.5;
  EXPECT_THROW(Integrator::Make(IntegrationScheme::kDormandPrince853, Decay, options),
               std::logic_error);
}

TEST(DormandPrince853Test, ReportsNonFiniteDerivative) {
  auto f = [](double, const Eigen::VectorXd&, Eigen::VectorXd* xdot) {
    *xdot = Eigen::VectorXd::Constant(1, std::nan(""));
  };
  auto integrator = Integrator::Make(IntegrationScheme::kDormandPrince853, f, {});
  integrator->Reset(0.0, Eigen::VectorXd::Ones(1));
  EXPECT_EQ(integrator->Step(1.0), StepOutcome::kNonFiniteDerivative);
}

// x'' = -x as a leaf system, from (1, 0): x = cos t crosses zero falling at pi/2 + 2 pi k.
class Oscillator final : public LeafSystem {
 public:
  Oscillator() { DeclareContinuousState(Eigen::Vector2d(1.0, 0.0), {"x", "v"}); }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    (*xdot)[0] = c.get_continuous_state()[1];
    (*xdot)[1] = -c.get_continuous_state()[0];
  }
};

TEST(DormandPrince853SimulatorTest, IsolatesCrossingsOfANonPolynomialSolution) {
  Oscillator oscillator;
  SimulatorOptions options = test::TightOptions();
  options.scheme = IntegrationScheme::kDormandPrince853;
  Simulator simulator(oscillator, options);
  simulator.AddWitness("x_zero", CrossingDirection::kFalling,
                       [](const Context& c) { return c.CopyContinuousStateVector()[0]; });
  ASSERT_TRUE(simulator.AdvanceTo(20 * M_PI).succeeded());
  const auto crossings = simulator.get_event_log().Filter("x_zero");
  ASSERT_EQ(crossings.size(), 10u);
  // The crossing is isolated on the dense output to 1e-12 s; the solution itself is good
  // to about 1e-11 after 10 periods at tolerances of 1e-12.
  for (int k = 0; k < 10; ++k)
    EXPECT_NEAR(crossings[k].time_sec, M_PI / 2 + 2 * M_PI * k, 2e-11) << k;
}

TEST(DormandPrince853SimulatorTest, BouncingBallImpactTimesMatchClosedForm) {
  const double e = 0.8, h0 = 1.0, g = 9.81;
  test::Ball ball(e, h0);
  SimulatorOptions options = test::TightOptions();
  options.scheme = IntegrationScheme::kDormandPrince853;
  Simulator simulator(ball, options);
  // Impacts accumulate at t1 (1 + e) / (1 - e) = 4.06 s; 10 of them come before 3.6 s.
  const auto status = simulator.AdvanceTo(3.6);
  ASSERT_TRUE(status.succeeded()) << status.FormatMessage();
  const auto impacts = simulator.get_event_log().Filter("floor");
  // First impact at t1 = sqrt(2 h0 / g) with speed g t1; each bounce leaves with e times
  // the speed and flies 2 e^k g t1 / g = 2 e^k t1.
  const double t1 = std::sqrt(2.0 * h0 / g);
  double t = t1;
  ASSERT_EQ(impacts.size(), 10u);
  for (int k = 0; k < 10; ++k) {
    EXPECT_NEAR(impacts[k].time_sec, t, 1e-11) << k;
    t += 2.0 * std::pow(e, k + 1) * t1;
  }
}

// ---- Stiffness detection ----

// x' = -1e4 (x - cos t) - sin t: x = cos t after a transient of 1e-4 s; stiff for t >> 1e-4.
void StiffRelaxation(double t, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
  xdot->resize(1);
  (*xdot)[0] = -1e4 * (x[0] - std::cos(t)) - std::sin(t);
}

TEST(StiffnessDetectionTest, ExplicitMethodsFlagAStiffProblem) {
  for (IntegrationScheme scheme :
       {IntegrationScheme::kDormandPrince, IntegrationScheme::kDormandPrince853}) {
    const IntegratorOptions options = WithTolerances(1e-6);
    auto integrator = Integrator::Make(scheme, StiffRelaxation, options);
    integrator->Reset(0.0, Eigen::VectorXd::Ones(1));
    while (integrator->time() < 1.0) ASSERT_EQ(integrator->Step(1.0), StepOutcome::kAccepted);
    EXPECT_GT(integrator->num_stiffness_detections(), 0) << integrator->name();
    EXPECT_LT(integrator->last_stiffness_detection_time(), 1.0);
  }
}

TEST(StiffnessDetectionTest, ExplicitMethodsDoNotFlagANonStiffProblem) {
  for (IntegrationScheme scheme :
       {IntegrationScheme::kDormandPrince, IntegrationScheme::kDormandPrince853}) {
    for (double tol : {1e-4, 1e-8, 1e-12}) {
      const IntegratorOptions options = WithTolerances(tol);
      auto integrator = Integrator::Make(scheme, HarmonicOscillator, options);
      integrator->Reset(0.0, Eigen::Vector2d(1.0, 0.0));
      while (integrator->time() < 100.0) integrator->Step(100.0);
      EXPECT_EQ(integrator->num_stiffness_detections(), 0) << integrator->name() << " " << tol;
      EXPECT_TRUE(std::isnan(integrator->last_stiffness_detection_time()));
    }
  }
}


// ---- Radau IIA of order 5 ----

TEST(Radau5CoefficientsTest, CollocationMatrixSatisfiesTheSimplifyingConditions) {
  const auto& r = internal::GetRadau5Coefficients();
  // C(3): sum_j a_ij c_j^(k-1) = c_i^k / k for k = 1..3; B(5): sum_j b_j c_j^(k-1) = 1/k,
  // k = 1..5, with b the last row (stiffly accurate).
  for (int i = 0; i < 3; ++i)
    for (int k = 1; k <= 3; ++k) {
      double sum = 0.0;
      for (int j = 0; j < 3; ++j) sum += r.a(i, j) * std::pow(r.c[j], k - 1);
      EXPECT_NEAR(sum, std::pow(r.c[i], k) / k, 1e-15) << i << " " << k;
    }
  for (int k = 1; k <= 5; ++k) {
    double sum = 0.0;
    for (int j = 0; j < 3; ++j) sum += r.a(2, j) * std::pow(r.c[j], k - 1);
    EXPECT_NEAR(sum, 1.0 / k, 1e-15) << k;
  }
  // The published entry a_33 = 1/9 and a_31 = (16 - sqrt 6) / 36.
  EXPECT_NEAR(r.a(2, 2), 1.0 / 9.0, 1e-15);
  EXPECT_NEAR(r.a(2, 0), (16.0 - std::sqrt(6.0)) / 36.0, 1e-15);
}

TEST(Radau5CoefficientsTest, TransformationBlockDiagonalizesTheInverse) {
  const auto& r = internal::GetRadau5Coefficients();
  const Eigen::Matrix3d lambda = r.t_inverse * r.a.inverse() * r.t;
  Eigen::Matrix3d expected;
  expected << r.gamma, 0, 0, 0, r.alpha, r.beta, 0, -r.beta, r.alpha;
  EXPECT_LT((lambda - expected).norm(), 1e-12) << lambda;
  // Hairer and Wanner's values: gamma = 3.6378342527444957, alpha +- i beta =
  // 2.6810828736277521 +- 3.0504301992474105 i (to the digits printed in RADAU5).
  EXPECT_NEAR(r.gamma, 3.6378342527444957, 1e-13);
  EXPECT_NEAR(r.alpha, 2.6810828736277521, 1e-13);
  EXPECT_NEAR(std::abs(r.beta), 3.0504301992474105, 1e-13);
}

TEST(Radau5CoefficientsTest, ErrorEstimateWeightsMatchThePublishedOnes) {
  // Hairer and Wanner, section IV.8: gamma e = (-13 - 7 sqrt 6, -13 + 7 sqrt 6, -1) / 3.
  const auto& r = internal::GetRadau5Coefficients();
  const double s6 = std::sqrt(6.0);
  EXPECT_NEAR(r.gamma * r.e[0], (-13.0 - 7.0 * s6) / 3.0, 1e-12);
  EXPECT_NEAR(r.gamma * r.e[1], (-13.0 + 7.0 * s6) / 3.0, 1e-12);
  EXPECT_NEAR(r.gamma * r.e[2], -1.0 / 3.0, 1e-12);
}

// x' = M x with eigenvalues -1 and -1e6: M = P diag(-1, -1e6) P^-1, P = [1 1; 1 -1].
// From x0 = (2, 0) = P (1, 1): x(t) = (e^-t + e^-1e6t, e^-t - e^-1e6t).
void StiffLinear(double, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
  const double l1 = -1.0, l2 = -1e6;
  xdot->resize(2);
  (*xdot)[0] = 0.5 * (l1 + l2) * x[0] + 0.5 * (l1 - l2) * x[1];
  (*xdot)[1] = 0.5 * (l1 - l2) * x[0] + 0.5 * (l1 + l2) * x[1];
}

Eigen::Vector2d StiffLinearSolution(double t) {
  return Eigen::Vector2d(std::exp(-t) + std::exp(-1e6 * t), std::exp(-t) - std::exp(-1e6 * t));
}

struct RunCost {
  double worst_error = 0.0;
  long long steps = 0, evaluations = 0;
};

RunCost RunStiffLinear(IntegrationScheme scheme, double tol, double t_end) {
  const IntegratorOptions options = WithTolerances(tol);
  auto integrator = Integrator::Make(scheme, StiffLinear, options);
  integrator->Reset(0.0, Eigen::Vector2d(2.0, 0.0));
  RunCost cost;
  while (integrator->time() < t_end) {
    EXPECT_EQ(integrator->Step(t_end), StepOutcome::kAccepted);
    cost.worst_error =
        std::max(cost.worst_error,
                 (integrator->state() - StiffLinearSolution(integrator->time())).norm());
  }
  cost.steps = integrator->num_steps();
  cost.evaluations = integrator->num_derivative_evaluations();
  return cost;
}

TEST(Radau5Test, SolvesAStiffLinearSystemToItsTolerance) {
  for (double tol : {1e-6, 1e-8, 1e-10}) {
    const RunCost radau = RunStiffLinear(IntegrationScheme::kRadau5, tol, 10.0);
    // Global error within 10 tolerances, as for the explicit methods.
    EXPECT_LT(radau.worst_error, 10.0 * tol) << tol;
  }
  // At 1e-12 the transformed tolerance (1e-9) and rounding in the Newton iteration leave
  // more: measured 2.4e-11.
  EXPECT_LT(RunStiffLinear(IntegrationScheme::kRadau5, 1e-12, 10.0).worst_error, 5e-11);
}

TEST(Radau5Test, StepsOverAStiffSystemCostFarLessThanAnExplicitMethods) {
  // Stability holds DOP853's step near 6.1 / 1e6 s whatever the tolerance: over 1 s that is
  // ~1.6e5 steps (~2e6 derivatives); Radau5's steps follow the slow mode only.
  const RunCost radau = RunStiffLinear(IntegrationScheme::kRadau5, 1e-8, 1.0);
  const RunCost explicit8 = RunStiffLinear(IntegrationScheme::kDormandPrince853, 1e-8, 1.0);
  EXPECT_GT(explicit8.steps, 100000);
  EXPECT_LT(radau.steps, 300);
  EXPECT_LT(100 * radau.evaluations, explicit8.evaluations)
      << radau.evaluations << " against " << explicit8.evaluations;
  EXPECT_LT(radau.worst_error, 1e-7);
  EXPECT_LT(explicit8.worst_error, 1e-7);
}

// Van der Pol in Hairer and Wanner's scaled form (Solving ODEs II, section IV.10):
// y1' = y2, y2' = ((1 - y1^2) y2 - y1) / eps with eps = 1e-6, y(0) = (2, -0.66).
void VanDerPolStiff(double, const Eigen::VectorXd& y, Eigen::VectorXd* ydot) {
  ydot->resize(2);
  (*ydot)[0] = y[1];
  (*ydot)[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / 1e-6;
}

TEST(Radau5Test, VanDerPolMatchesATightExplicitReference) {
  // The reference y(2) = (1.7061674375433522, -0.8928100165509371) is DOP853's at
  // rtol = atol = 1e-14 (1.0e6 steps, 1.5e7 derivatives; at 1e-12 it agrees to 2e-13).
  // Radau5 at 1e-10 takes about 2200 steps and 18000 derivatives; measured errors 5.6e-11
  // and 5.8e-11.
  const IntegratorOptions options = WithTolerances(1e-10);
  auto integrator = Integrator::Make(IntegrationScheme::kRadau5, VanDerPolStiff, options);
  integrator->Reset(0.0, Eigen::Vector2d(2.0, -0.66));
  while (integrator->time() < 2.0) ASSERT_EQ(integrator->Step(2.0), StepOutcome::kAccepted);
  EXPECT_NEAR(integrator->state()[0], 1.7061674375433522, 2e-10);
  EXPECT_NEAR(integrator->state()[1], -0.8928100165509371, 2e-10);
  EXPECT_LT(integrator->num_derivative_evaluations(), 30000);
}

TEST(Radau5Test, DenseOutputMatchesTheClosedFormAcrossEachStep) {
  const IntegratorOptions options = WithTolerances(1e-10);
  auto integrator = Integrator::Make(IntegrationScheme::kRadau5, StiffLinear, options);
  integrator->Reset(0.0, Eigen::Vector2d(2.0, 0.0));
  double worst = 0.0;
  Eigen::VectorXd x;
  while (integrator->time() < 5.0) {
    ASSERT_EQ(integrator->Step(5.0), StepOutcome::kAccepted);
    const double t0 = integrator->previous_time(), t1 = integrator->time();
    if (t0 < 1e-3) continue;  // inside the 1e-6 s transient the cubic is not the solution
    for (double s : {0.2, 0.5, 0.8}) {
      const double t = t0 + s * (t1 - t0);
      integrator->Interpolate(t, &x);
      worst = std::max(worst, (x - StiffLinearSolution(t)).norm());
    }
    integrator->Interpolate(t1, &x);
    EXPECT_EQ(x, integrator->state());
  }
  // The collocation polynomial is of order 3 inside the step: its error is of the order
  // of the transformed tolerance (0.1 rtol^(2/3) ~ 2e-8), far above the end-point error.
  EXPECT_LT(worst, 1e-7);
}

TEST(Radau5Test, RejectsInvalidOptions) {
  IntegratorOptions options;
  options.relative_tolerance = -1.0;
  EXPECT_THROW(Integrator::Make(IntegrationScheme::kRadau5, Decay, options), std::logic_error);
}

TEST(Radau5Test, IsNotFlaggedAsStiff) {
  IntegratorOptions options;
  auto integrator = Integrator::Make(IntegrationScheme::kRadau5, StiffRelaxation, options);
  integrator->Reset(0.0, Eigen::VectorXd::Ones(1));
  while (integrator->time() < 1.0) ASSERT_EQ(integrator->Step(1.0), StepOutcome::kAccepted);
  EXPECT_EQ(integrator->num_stiffness_detections(), 0);
}

// A first-order lag with a fast time constant driven slowly, as a leaf system:
// x' = -(x - sin t) / tau with tau = 1e-5 s.
class FastLag final : public LeafSystem {
 public:
  FastLag() { DeclareContinuousState(Eigen::VectorXd::Zero(1), {"x"}); }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    (*xdot)[0] = -(c.get_continuous_state()[0] - std::sin(c.get_time())) / 1e-5;
  }
};

TEST(StiffnessReportTest, SimulatorWarnsThatTheProblemLooksStiffAndNamesRadau5) {
  FastLag lag;
  SimulatorOptions options;
  options.scheme = IntegrationScheme::kDormandPrince853;
  Simulator simulator(lag, options);
  ASSERT_TRUE(simulator.AdvanceTo(0.1).succeeded());
  ASSERT_FALSE(simulator.get_warnings().empty());
  EXPECT_NE(simulator.get_warnings()[0].message.find("the problem looks stiff"),
            std::string::npos)
      << simulator.get_warnings()[0].message;
  EXPECT_NE(simulator.get_warnings()[0].message.find("IntegrationScheme::kRadau5"),
            std::string::npos);
  // With Radau5 the same run has no warning and a few hundred times fewer derivatives.
  const long long explicit_evaluations = simulator.get_statistics().derivative_evaluations;
  options.scheme = IntegrationScheme::kRadau5;
  Simulator implicit(lag, options);
  ASSERT_TRUE(implicit.AdvanceTo(0.1).succeeded());
  EXPECT_TRUE(implicit.get_warnings().empty());
  EXPECT_LT(100 * implicit.get_statistics().derivative_evaluations, explicit_evaluations);
  // x -> sin t - tau cos t + O(tau^2) after the transient.
  EXPECT_NEAR(implicit.get_context().CopyContinuousStateVector()[0],
              std::sin(0.1) - 1e-5 * std::cos(0.1), 1e-8);
}

}  // namespace
}  // namespace poincare
