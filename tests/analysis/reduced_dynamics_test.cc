// ReducedDynamics (analysis/reduced_dynamics.h): alpha, beta, gamma of the second seed's
// (2.5) on an acrobot against a closed-form derivation written out below; the integral of
// motion (2.8)-(2.9) along reduced solutions; inverse dynamics; the ground reaction; the
// reduced system's events against the pendulum's closed-form half period; and the
// MultibodyModel adapter against the same closed forms.

#include "poincare/analysis/reduced_dynamics.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/systems/multibody_manipulator.h"
#include "common/acrobot.h"
#include "poincare/testing/matchers.h"

namespace poincare {
namespace {

using poincare::testing::IsNear;
using poincare::testing::ThrowsWithMessage;

using test::Acrobot;  // tests/common/acrobot.h

// A cubic Bezier q2 = phi(q1) on [-pi/2 - 1, -pi/2 + 1] (chosen for the test: |phi'| <= 0.6,
// so alpha stays positive).
VirtualConstraint MakeCubicConstraint() {
  const double a = -std::numbers::pi / 2 - 1.0, b = -std::numbers::pi / 2 + 1.0;
  return VirtualConstraint::MakeWithThetaCoordinate(
      2, 0, {ConstraintCurve::Bezier(a, b, {0.3, 0.1, 0.5, 0.2})});
}

// q2 = 0: the acrobot becomes one rigid compound pendulum.
VirtualConstraint MakeRigidConstraint() {
  return VirtualConstraint::MakeWithThetaCoordinate(2, 0, {ConstraintCurve::Polynomial(0.0, {0.0})});
}

// alpha, beta, gamma derived by hand for the acrobot with theta = q1, q2 = phi(theta),
// B_perp = (1, 0): alpha = m11 + m12 phi', beta = m12 phi'' - h (2 phi' + phi'^2) with
// h = m2 l1 lc2 sin(phi), gamma = (m1 lc1 + m2 l1) g cos(theta) + m2 lc2 g cos(theta + phi).
ReducedCoefficients ClosedFormCoefficients(const Acrobot& a, const VirtualConstraint& c,
                                           double theta) {
  double phi, dphi, ddphi;
  c.curves()[0].CalcValueAndDerivatives(theta, &phi, &dphi, &ddphi);
  const double cos2 = std::cos(phi);
  const double m11 = a.I1 + a.I2 + a.m1 * a.lc1 * a.lc1 +
                     a.m2 * (a.l1 * a.l1 + a.lc2 * a.lc2 + 2 * a.l1 * a.lc2 * cos2);
  const double m12 = a.I2 + a.m2 * (a.lc2 * a.lc2 + a.l1 * a.lc2 * cos2);
  const double h = a.m2 * a.l1 * a.lc2 * std::sin(phi);
  ReducedCoefficients r;
  r.alpha = m11 + m12 * dphi;
  r.beta = m12 * ddphi - h * (2 * dphi + dphi * dphi);
  r.gamma = (a.m1 * a.lc1 + a.m2 * a.l1) * a.g * std::cos(theta) +
            a.m2 * a.lc2 * a.g * std::cos(theta + phi);
  return r;
}

TEST(ReducedDynamicsTest, CoefficientsOfAcrobotMatchClosedForm) {
  const Acrobot acrobot;
  const VirtualConstraint c = MakeCubicConstraint();
  const ReducedDynamics reduced(acrobot.MakeDynamics(), c);
  EXPECT_THAT(Eigen::MatrixXd(reduced.annihilator()), IsNear(Eigen::RowVector2d(1.0, 0.0), 0.0));
  for (double theta = -2.6; theta <= -0.5; theta += 0.3) {
    const ReducedCoefficients got = reduced.CalcCoefficients(theta);
    const ReducedCoefficients want = ClosedFormCoefficients(acrobot, c, theta);
    // Same formulas evaluated in a different order: rounding only.
    EXPECT_NEAR(got.alpha, want.alpha, 1e-13) << theta;
    EXPECT_NEAR(got.beta, want.beta, 1e-13) << theta;
    EXPECT_NEAR(got.gamma, want.gamma, 1e-13) << theta;
  }
}

TEST(ReducedDynamicsTest, MultibodyAdapterGivesTheClosedFormCoefficients) {
  const Acrobot acrobot;
  const MultibodyModel model(acrobot.MakeDescription());
  const VirtualConstraint c = MakeCubicConstraint();
  const ReducedDynamics reduced(MakeMultibodyManipulatorDynamics(model, {"elbow"}), c);
  for (double theta = -2.6; theta <= -0.5; theta += 0.3) {
    const ReducedCoefficients got = reduced.CalcCoefficients(theta);
    const ReducedCoefficients want = ClosedFormCoefficients(acrobot, c, theta);
    // Simbody's recursive algorithms against the closed form: rounding, about 1e-15 of
    // the O(10) magnitudes.
    EXPECT_NEAR(got.alpha, want.alpha, 1e-12) << theta;
    EXPECT_NEAR(got.beta, want.beta, 1e-12) << theta;
    EXPECT_NEAR(got.gamma, want.gamma, 1e-12) << theta;
  }
}

TEST(ReducedDynamicsTest, AnnihilatorIsFoundFromBOrCheckedWhenGiven) {
  const Acrobot acrobot;
  ManipulatorDynamics pendubot = acrobot.MakeDynamics();
  pendubot.actuation_matrix = Eigen::Vector2d(1.0, 0.0);  // shoulder actuated
  const ReducedDynamics reduced(pendubot, MakeCubicConstraint());
  EXPECT_THAT(Eigen::MatrixXd(reduced.annihilator()), IsNear(Eigen::RowVector2d(0.0, 1.0), 0.0));
  EXPECT_THAT([&] { ReducedDynamics(pendubot, MakeCubicConstraint(), Eigen::RowVector2d(1, 0)); },
              ThrowsWithMessage("does not annihilate B"));
  ManipulatorDynamics unactuated = acrobot.MakeDynamics();
  unactuated.actuation_matrix = Eigen::MatrixXd::Zero(2, 0);
  EXPECT_THAT([&] { ReducedDynamics(unactuated, MakeCubicConstraint()); },
              ThrowsWithMessage("every direction is unactuated"));
}

TEST(ReducedDynamicsTest, RigidPendulumHasConstantAlphaZeroBetaAndEnergyAsIntegral) {
  // With q2 = 0 the acrobot is a compound pendulum: alpha = J_O (inertia about the pivot),
  // beta = 0, gamma = m g d cos(theta), d the distance of the mass centre from the pivot.
  const Acrobot a;
  const ReducedDynamics reduced(a.MakeDynamics(), MakeRigidConstraint());
  const double J = a.I1 + a.I2 + a.m1 * a.lc1 * a.lc1 + a.m2 * std::pow(a.l1 + a.lc2, 2);
  const double mgd = (a.m1 * a.lc1 + a.m2 * (a.l1 + a.lc2)) * a.g;
  const ReducedCoefficients c = reduced.CalcCoefficients(-1.0);
  EXPECT_NEAR(c.alpha, J, 1e-14);
  EXPECT_NEAR(c.beta, 0.0, 1e-14);
  EXPECT_NEAR(c.gamma, mgd * std::cos(-1.0), 1e-13);
  // psi = 1, and I is the energy balance: I = th'^2 - th0'^2 + (2 mgd / J)(sin th - sin th0).
  EXPECT_NEAR(reduced.CalcPsi(-1.0, 0.5), 1.0, 1e-15);
  const double I = reduced.CalcIntegralOfMotion(0.5, 0.7, -1.0, 2.0);
  const double expected = 0.49 - 4.0 + 2.0 * mgd / J * (std::sin(0.5) - std::sin(-1.0));
  EXPECT_NEAR(I, expected, 1e-12);  // quadrature of a smooth integrand at 1e-13 tolerance
}

TEST(ReducedDynamicsTest, PsiAgreesWithSimpsonQuadratureAndIsMultiplicative) {
  const Acrobot acrobot;
  const VirtualConstraint c = MakeCubicConstraint();
  const ReducedDynamics reduced(acrobot.MakeDynamics(), c);
  const double a = -2.2, b = -0.9;
  // Composite Simpson's rule on the closed-form beta/alpha with 2000 panels: its error is
  // O(h^4 max|f''''|) ~ 1e-13 here.
  const int n = 2000;
  double sum = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double t = a + (b - a) * k / n;
    const ReducedCoefficients r = ClosedFormCoefficients(acrobot, c, t);
    sum += (k == 0 || k == n ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0)) * r.beta / r.alpha;
  }
  const double integral = sum * (b - a) / (3.0 * n);
  EXPECT_NEAR(reduced.CalcPsi(a, b), std::exp(-2.0 * integral), 1e-11);
  EXPECT_NEAR(reduced.CalcPsi(a, b) * reduced.CalcPsi(b, a), 1.0, 1e-12);
  EXPECT_NEAR(reduced.CalcPsi(a, -1.5) * reduced.CalcPsi(-1.5, b), reduced.CalcPsi(a, b), 1e-12);
}

TEST(ReducedDynamicsTest, IntegralOfMotionStaysZeroAlongReducedSolutions) {
  const Acrobot acrobot;
  const ReducedDynamics reduced(acrobot.MakeDynamics(), MakeCubicConstraint());
  const double theta0 = -std::numbers::pi / 2 - 0.6;
  for (const double theta_dot0 : {0.0, 0.8}) {
    const ReducedTrajectory t = SimulateReducedDynamics(reduced, theta0, theta_dot0);
    ASSERT_EQ(t.ending, ReducedTrajectory::Ending::kRest) << t.message;
    ASSERT_GT(t.theta.size(), 100u);
    // From the start to the rest theta is monotone; drop the start sample itself.
    std::vector<double> thetas(t.theta.begin() + 1, t.theta.end());
    std::vector<double> theta_dots(t.theta_dot.begin() + 1, t.theta_dot.end());
    const Eigen::VectorXd I =
        reduced.CalcIntegralOfMotionAlong(thetas, theta_dots, theta0, theta_dot0);
    // The brief's bound: both the simulation (1e-12) and the quadrature (1e-13) are tight.
    EXPECT_LT(I.cwiseAbs().maxCoeff(), 1e-9) << "theta_dot0 = " << theta_dot0;
    // Off the solution I is not zero: I(theta, theta' + d) = 2 theta' d + d^2.
    const std::size_t k = thetas.size() / 2;
    EXPECT_NEAR(reduced.CalcIntegralOfMotion(thetas[k], theta_dots[k] + 0.1, theta0, theta_dot0),
                0.2 * theta_dots[k] + 0.01, 1e-9);
  }
}

TEST(ReducedDynamicsTest, IntegralAlongRejectsThetasThatTurnBack) {
  const Acrobot acrobot;
  const ReducedDynamics reduced(acrobot.MakeDynamics(), MakeCubicConstraint());
  EXPECT_THAT([&] { reduced.CalcIntegralOfMotionAlong({-1.9, -1.8, -1.85}, {0, 0, 0}, -2.0, 0.0); },
              ThrowsWithMessage("turns back after -1.8"));
}

TEST(ReducedDynamicsTest, PendulumComesToRestAfterTheClosedFormHalfPeriod) {
  // The rigid pendulum from rest at -pi/2 + A comes to rest at -pi/2 - A after half a period
  // T/2 = 2 sqrt(J / (m g d)) K(sin(A/2)), K the complete elliptic integral of the first kind.
  const Acrobot a;
  const ReducedDynamics reduced(a.MakeDynamics(), MakeRigidConstraint());
  const double J = a.I1 + a.I2 + a.m1 * a.lc1 * a.lc1 + a.m2 * std::pow(a.l1 + a.lc2, 2);
  const double mgd = (a.m1 * a.lc1 + a.m2 * (a.l1 + a.lc2)) * a.g;
  const double A = 0.5;
  const ReducedTrajectory t = SimulateReducedDynamics(reduced, -std::numbers::pi / 2 + A, 0.0);
  ASSERT_EQ(t.ending, ReducedTrajectory::Ending::kRest) << t.message;
  // Event isolation to 1e-12 s, integration to 1e-12.
  EXPECT_NEAR(t.duration_sec, 2.0 * std::sqrt(J / mgd) * std::comp_ellint_1(std::sin(A / 2)),
              1e-9);
  EXPECT_NEAR(t.theta_end, -std::numbers::pi / 2 - A, 1e-9);
  EXPECT_NEAR(t.theta_dot_end, 0.0, 1e-9);
  EXPECT_NEAR(t.time_sec.back(), t.duration_sec, 0.0);
}

TEST(ReducedDynamicsTest, SimulationStopsAtThetaTargetAndAtSwitchingSurface) {
  const Acrobot a;
  const ReducedDynamics reduced(a.MakeDynamics(), MakeRigidConstraint());
  ReducedSimulationOptions options;
  options.stop_at_rest = false;
  options.stop_at_theta = -1.8;
  ReducedTrajectory t = SimulateReducedDynamics(reduced, -1.0, 0.0, options);
  EXPECT_EQ(t.ending, ReducedTrajectory::Ending::kThetaReached) << t.message;
  EXPECT_NEAR(t.theta_end, -1.8, 1e-10);
  // Energy: theta'^2 = (2 mgd / J)(sin(-1) - sin(-1.8)) at theta = -1.8.
  const double J = a.I1 + a.I2 + a.m1 * a.lc1 * a.lc1 + a.m2 * std::pow(a.l1 + a.lc2, 2);
  const double mgd = (a.m1 * a.lc1 + a.m2 * (a.l1 + a.lc2)) * a.g;
  EXPECT_NEAR(t.theta_dot_end, -std::sqrt(2 * mgd / J * (std::sin(-1.0) - std::sin(-1.8))), 1e-9);
  // The tip height z = (l1 + l2) sin(theta) as a switching function: it falls through -1.2 m.
  options.stop_at_theta.reset();
  options.switching_function = [&a](const Eigen::VectorXd& q) {
    return (a.l1 + a.l2) * std::sin(q[0]) + 1.2;
  };
  t = SimulateReducedDynamics(reduced, -0.2, 0.0, options);
  EXPECT_EQ(t.ending, ReducedTrajectory::Ending::kSwitchingSurface) << t.message;
  EXPECT_NEAR(t.theta_end, std::asin(-1.2 / (a.l1 + a.l2)), 1e-10);
  ReducedSimulationOptions none;
  none.stop_at_rest = false;
  EXPECT_THAT([&] { SimulateReducedDynamics(reduced, 0, 0, none); },
              ThrowsWithMessage("no stop condition"));
}

TEST(ReducedDynamicsTest, InverseDynamicsGivesTheElbowTorqueOfTheSecondRow) {
  // On the constraint, q'' = Phi' theta'' + Phi'' theta'^2; the elbow torque is the second
  // row of M q'' + C q' + G (closed form), and the first row is zero by (2.5).
  const Acrobot acrobot;
  const VirtualConstraint c = MakeCubicConstraint();
  const ReducedDynamics reduced(acrobot.MakeDynamics(), c);
  const double theta = -1.3, theta_dot = 1.7;
  const ConstrainedMotion m = reduced.CalcConstrainedMotion(theta, theta_dot);
  const ReducedCoefficients r = ClosedFormCoefficients(acrobot, c, theta);
  EXPECT_NEAR(m.theta_ddot, -(r.beta * theta_dot * theta_dot + r.gamma) / r.alpha, 1e-12);
  double phi, dphi, ddphi;
  c.curves()[0].CalcValueAndDerivatives(theta, &phi, &dphi, &ddphi);
  const Eigen::Vector2d q(theta, phi), v(theta_dot, dphi * theta_dot);
  const Eigen::Vector2d vdot(m.theta_ddot, dphi * m.theta_ddot + ddphi * theta_dot * theta_dot);
  const Eigen::Vector2d tau = acrobot.M(q) * vdot + acrobot.Cv(q, v) + acrobot.G(q);
  EXPECT_NEAR(tau[0], 0.0, 1e-12);
  ASSERT_EQ(m.actuator_input.size(), 1);
  EXPECT_NEAR(m.actuator_input[0], tau[1], 1e-12);
  EXPECT_LT(m.unactuated_residual, 1e-12);
}

TEST(ReducedDynamicsTest, GroundReactionOfPendulumIsMassTimesCentreAcceleration) {
  // f = m (a_cm - g) with a_cm = d [theta'' (-sin, cos) - theta'^2 (cos, sin)] (x, z).
  const Acrobot a;
  const MultibodyModel model(a.MakeDescription());
  const ReducedDynamics reduced(MakeMultibodyManipulatorDynamics(model, {"elbow"}),
                                MakeRigidConstraint());
  const double m = a.m1 + a.m2;
  const double d = (a.m1 * a.lc1 + a.m2 * (a.l1 + a.lc2)) / m;
  const double theta = -0.7, theta_dot = 2.0;
  const double theta_ddot = reduced.CalcThetaDDot(theta, theta_dot);
  const Eigen::Vector2d a_cm =
      d * (theta_ddot * Eigen::Vector2d(-std::sin(theta), std::cos(theta)) -
           theta_dot * theta_dot * Eigen::Vector2d(std::cos(theta), std::sin(theta)));
  const Eigen::Vector2d expected = m * (a_cm + Eigen::Vector2d(0.0, a.g));
  EXPECT_THAT(reduced.CalcGroundReaction(theta, theta_dot), IsNear(expected, 1e-12));

  const ReducedDynamics no_reaction(a.MakeDynamics(), MakeRigidConstraint());
  EXPECT_THAT([&] { no_reaction.CalcGroundReaction(0.0, 0.0); },
              ThrowsWithMessage("has no calc_ground_reaction"));
}

TEST(ReducedDynamicsTest, GroundReactionReportFindsTheMinimumAndTheFrictionVerdict) {
  // The pendulum swinging from rest at -pi/2 + 1: at the bottom f_z is largest, at the ends
  // f = m g (cos-weighted) is smallest; here only the report's bookkeeping is checked
  // against the per-sample values.
  const Acrobot a;
  const MultibodyModel model(a.MakeDescription());
  const ReducedDynamics reduced(MakeMultibodyManipulatorDynamics(model, {"elbow"}),
                                MakeRigidConstraint());
  const ReducedTrajectory t = SimulateReducedDynamics(reduced, -std::numbers::pi / 2 + 1.0, 0.0);
  const GroundReactionReport loose = CalcGroundReactionReport(reduced, t, 10.0);
  ASSERT_EQ(loose.normal_force_N.size(), t.theta.size());
  double min_n = 1e300, max_ratio = 0.0;
  for (std::size_t k = 0; k < t.theta.size(); ++k) {
    min_n = std::min(min_n, loose.normal_force_N[k]);
    max_ratio = std::max(max_ratio, std::abs(loose.friction_ratio[k]));
  }
  EXPECT_EQ(loose.min_normal_force_N, min_n);
  EXPECT_EQ(loose.max_abs_friction_ratio, max_ratio);
  EXPECT_TRUE(loose.normal_force_positive);
  EXPECT_TRUE(loose.feasible) << loose.message;
  // A friction coefficient below the largest ratio fails the cone check only.
  const GroundReactionReport tight = CalcGroundReactionReport(reduced, t, 0.5 * max_ratio);
  EXPECT_TRUE(tight.normal_force_positive);
  EXPECT_FALSE(tight.within_friction_cone);
  EXPECT_FALSE(tight.feasible);
  EXPECT_THAT(tight.message, ::testing::HasSubstr("infeasible"));
}

}  // namespace
}  // namespace poincare
