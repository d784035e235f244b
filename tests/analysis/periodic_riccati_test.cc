// PeriodicRiccati (analysis/periodic_riccati.h) along the transverse linearizations of the
// cart-pole and acrobot orbits of transverse_test_models.h: convergence to a periodic,
// symmetric, positive definite P; Newton and plain sweeps agreeing; P solving (2.51)
// between its samples; the closed-loop monodromy of the backward sweep against a forward
// integration with the gains (2.52); the dynamic-programming identity of the cost-to-go;
// and failures reported in the summary.

#include "poincare/analysis/periodic_riccati.h"

#include <cmath>
#include <iostream>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/testing/matchers.h"
#include "poincare/tests/analysis/transverse_test_models.h"

namespace poincare {
namespace {

using poincare::testing::IsNear;
using ::testing::HasSubstr;

// Q = diag(1, 10, 1) on (I, y, y'), R = 1: weights chosen for the test.
PeriodicRiccatiOptions MakeOptions(PeriodicRiccatiMethod method = PeriodicRiccatiMethod::kNewton) {
  PeriodicRiccatiOptions options;
  options.state_weight = Eigen::Vector3d(1.0, 10.0, 1.0).asDiagonal();
  options.input_weight = Eigen::MatrixXd::Identity(1, 1);
  options.method = method;
  return options;
}

TEST(PeriodicRiccatiTest, CartPoleSolutionIsPeriodicSymmetricAndPositiveDefinite) {
  const TransverseLinearization lin = test::MakeCartPoleLinearization();
  const PeriodicRiccati riccati(lin, MakeOptions());
  const PeriodicRiccatiSummary& s = riccati.summary();
  std::cout << s.FullReport();
  ASSERT_TRUE(s.converged) << s.message;
  EXPECT_EQ(s.termination_type, PeriodicRiccatiTermination::kConvergence);
  EXPECT_LE(s.periodicity_error, 1e-11);  // the options' tolerance
  // P(T) against P(0) through the interpolant: the same samples at both ends, 1e-8 asked.
  const Eigen::MatrixXd p0 = riccati.CalcCostToGo(0, 0.0);
  const Eigen::MatrixXd pT = riccati.CalcCostToGo(0, lin.period_sec());
  EXPECT_LT((pT - p0).norm() / p0.norm(), 1e-8);
  EXPECT_LT(s.symmetry_error, 1e-12);  // (2.51) keeps P symmetric up to rounding
  EXPECT_TRUE(s.is_positive_definite);
  EXPECT_GT(s.min_eigenvalue, 0.0);
  EXPECT_TRUE(s.is_stable());
  EXPECT_LT(s.spectral_radius, 1.0);
  EXPECT_EQ(s.multipliers.size(), 3);
}

TEST(PeriodicRiccatiTest, NewtonAndBackwardSweepsFindTheSameSolution) {
  const TransverseLinearization lin = test::MakeCartPoleLinearization();
  const PeriodicRiccati newton(lin, MakeOptions(PeriodicRiccatiMethod::kNewton));
  const PeriodicRiccati sweeps(lin, MakeOptions(PeriodicRiccatiMethod::kBackwardSweeps));
  ASSERT_TRUE(newton.summary().converged) << newton.summary().message;
  ASSERT_TRUE(sweeps.summary().converged) << sweeps.summary().message;
  std::cout << "Newton: " << newton.summary().BriefReport() << "\nsweeps: "
            << sweeps.summary().BriefReport() << "\n";
  // Both stop at |P(0) - P(T)| <= 1e-11 |P|; the fixed point is unique (the stabilizing one).
  const Eigen::MatrixXd a = newton.summary().cost_to_go_at_start;
  const Eigen::MatrixXd b = sweeps.summary().cost_to_go_at_start;
  EXPECT_LT((a - b).norm() / a.norm(), 1e-9);
  EXPECT_LT(newton.summary().num_iterations, sweeps.summary().num_iterations);
  EXPECT_GT(newton.summary().num_newton_steps, 0);
}

TEST(PeriodicRiccatiTest, InterpolatedCostToGoSolvesTheRiccatiEquation) {
  // -P' = A^T P + P A + Q - P B R^-1 B^T P (2.51) between the samples: P' by central
  // differences (step 1e-4 s: error ~1e-8 P''') of the cubic Hermite interpolant.
  const TransverseLinearization lin = test::MakeAcrobotLinearization();
  const PeriodicRiccati riccati(lin, MakeOptions());
  ASSERT_TRUE(riccati.summary().converged) << riccati.summary().message;
  const Eigen::Matrix3d Q = Eigen::Vector3d(1.0, 10.0, 1.0).asDiagonal();
  const double h = 1e-4;
  for (int k = 1; k < 9; ++k) {
    const double t = lin.period_sec() * (k + 0.123) / 10.0;
    const TransverseCoefficients c = lin.CalcCoefficientsInPhase(0, t);
    const Eigen::MatrixXd P = riccati.CalcCostToGo(0, t);
    const Eigen::MatrixXd P_dot =
        (riccati.CalcCostToGo(0, t + h) - riccati.CalcCostToGo(0, t - h)) / (2 * h);
    const Eigen::MatrixXd rhs = -(c.A.transpose() * P + P * c.A + Q) +
                                P * c.B * c.B.transpose() * P;
    EXPECT_THAT(P_dot, IsNear(rhs, 1e-5 * rhs.norm())) << "t = " << t;
  }
}

TEST(PeriodicRiccatiTest, SweepMonodromyAgreesWithForwardIntegrationOfTheGains) {
  // The summary's Phi(T, 0) comes from integrating -X (A + B K) backward with P; here the
  // closed loop is integrated forward with K(t) = -R^-1 B^T P(t) of the interpolant.
  for (const bool acrobot : {false, true}) {
    const TransverseLinearization lin =
        acrobot ? test::MakeAcrobotLinearization() : test::MakeCartPoleLinearization();
    const PeriodicRiccati riccati(lin, MakeOptions());
    ASSERT_TRUE(riccati.summary().converged);
    const Eigen::MatrixXd forward = lin.CalcMonodromy(riccati.MakeGainFunction());
    EXPECT_THAT(forward, IsNear(riccati.summary().monodromy_matrix, 1e-8));
    std::cout << (acrobot ? "acrobot" : "cart-pole") << ": " << riccati.summary().BriefReport()
              << "\n";
  }
}

TEST(PeriodicRiccatiTest, CostToGoSatisfiesTheDynamicProgrammingIdentity) {
  // For the periodic P and v = K x: x0^T P(0) x0 = int_0^T (x^T Q x + v^T R v) dt
  // + x(T)^T P(T) x(T), exactly (d/dt x^T P x = -(x^T Q x + v^T R v) along the closed loop).
  const TransverseLinearization lin = test::MakeAcrobotLinearization();
  const PeriodicRiccati riccati(lin, MakeOptions());
  ASSERT_TRUE(riccati.summary().converged);
  const Eigen::Matrix3d Q = Eigen::Vector3d(1.0, 10.0, 1.0).asDiagonal();
  const TransverseGainFunction gain = riccati.MakeGainFunction();
  const Eigen::Vector3d x0(0.3, -0.1, 0.2);
  Eigen::VectorXd z(4);
  z << x0, 0.0;
  auto f = [&](double t, const TransverseCoefficients& c, const Eigen::VectorXd& w,
               Eigen::VectorXd* w_dot) {
    const Eigen::MatrixXd K = gain(0, t);
    const Eigen::VectorXd x = w.head(3);
    const Eigen::VectorXd v = K * x;
    w_dot->resize(4);
    w_dot->head(3) = c.A * x + c.B * v;
    (*w_dot)[3] = x.dot(Q * x) + v.squaredNorm();
  };
  std::string message;
  ASSERT_TRUE(lin.IntegrateAlongArc(0, 0.0, lin.period_sec(), z, f, {}, {},
                                    {.relative_tolerance = 1e-12, .absolute_tolerance = 1e-12}, &z,
                                    &message))
      << message;
  const Eigen::Vector3d xT = z.head(3);
  const double lhs = x0.dot(riccati.CalcCostToGo(0, 0.0) * x0);
  const double rhs = z[3] + xT.dot(riccati.CalcCostToGo(0, lin.period_sec()) * xT);
  EXPECT_NEAR(lhs, rhs, 1e-8 * lhs);
}

TEST(PeriodicRiccatiTest, HybridSolutionJumpsAsEtaTransposePEta) {
  // The flipping cart-pole (two arcs, two jumps): at each jump P- = eta^T P+ eta (no control
  // acts during a jump), the solution is periodic and positive definite, and the closed loop
  // with its jumps is stable (the open loop under PD has the multiplier 1 of the family of
  // motions, see transverse_feedback_controller_test.cc).
  const TransverseLinearization lin = test::MakeFlippingCartPoleLinearization();
  const PeriodicRiccati riccati(lin, MakeOptions());
  const PeriodicRiccatiSummary& s = riccati.summary();
  std::cout << "flipping cart-pole: " << s.BriefReport() << "\n";
  ASSERT_TRUE(s.converged) << s.message;
  EXPECT_TRUE(s.is_positive_definite);
  EXPECT_LT(s.symmetry_error, 1e-12);
  EXPECT_TRUE(s.is_stable());
  for (int j = 0; j < 2; ++j) {
    const int next = (j + 1) % 2;
    const Eigen::MatrixXd& eta = lin.jump_matrix(j);
    const Eigen::MatrixXd p_minus = riccati.CalcCostToGo(j, lin.phase_duration_sec(j));
    const Eigen::MatrixXd p_plus = riccati.CalcCostToGo(next, 0.0);
    EXPECT_THAT(p_minus, IsNear(eta.transpose() * p_plus * eta, 1e-9 * p_minus.norm()));
  }
  EXPECT_THAT(lin.CalcMonodromy(riccati.MakeGainFunction()), IsNear(s.monodromy_matrix, 1e-8));
}

TEST(PeriodicRiccatiTest, InvalidWeightsThrowAndSayWhichAndWhatWasExpected) {
  const TransverseLinearization lin = test::MakeCartPoleLinearization();
  PeriodicRiccatiOptions options = MakeOptions();
  options.state_weight = Eigen::Matrix2d::Identity();
  EXPECT_THAT([&] { const PeriodicRiccati riccati(lin, options); },
              poincare::testing::ThrowsWithMessage(
                  "PeriodicRiccati: invalid options: .*state_weight is 2 x 2; expected a finite "
                  "symmetric 3 x 3 matrix"));
}

TEST(PeriodicRiccatiTest, NoConvergenceWithinTheIterationLimitIsReported) {
  const TransverseLinearization lin = test::MakeCartPoleLinearization();
  PeriodicRiccatiOptions options = MakeOptions(PeriodicRiccatiMethod::kBackwardSweeps);
  options.max_iterations = 1;
  const PeriodicRiccati riccati(lin, options);
  EXPECT_EQ(riccati.summary().termination_type, PeriodicRiccatiTermination::kNoConvergence);
  EXPECT_EQ(riccati.summary().num_iterations, 1);
  EXPECT_GT(riccati.summary().periodicity_error, 1e-11);
  EXPECT_THAT(riccati.summary().BriefReport(), HasSubstr("NO_CONVERGENCE, 1 sweeps (0 Newton)"));
}

}  // namespace
}  // namespace poincare
