// Floquet multipliers: the eigenvalue order of every report, and the trivial multiplier told
// apart by its eigenvector, on monodromy matrices known in closed form and on a planar limit
// cycle whose nontrivial multiplier Liouville's formula gives.
#include "poincare/analysis/floquet.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/LU>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "test_systems.h"

namespace poincare {
namespace {

using ::testing::HasSubstr;

// The Hopf normal form with a shear: in polar coordinates r' = r (1 - r^2),
// theta' = 1 + b (r^2 - 1). Its limit cycle is r = 1 with period 2 pi (theta' = 1 there).
// On the cycle a radial perturbation decays as exp(-2 t) (d(r')/dr = 1 - 3 r^2 = -2) and
// drags the phase along (d(theta')/dr = 2 b), so at (x, y) = (1, 0), where x is along r and y
// along theta, the monodromy matrix over one period is
//   M = [[rho, 0], [b (1 - rho), 1]],  rho = exp(-4 pi),
// with eigenvector (0, 1) = f(1, 0) for the trivial multiplier 1 and (1, -b) for rho: not
// orthogonal to the flow, so the trivial one is not simply the eigenvector of a normal matrix.
// Liouville's formula gives rho independently: the divergence is 2 - 4 r^2 = -2 on the cycle,
// and det M = exp(integral of -2 over 2 pi) = rho.
constexpr double kShear = 2.0;
const double kRho = std::exp(-4.0 * M_PI);

Eigen::Matrix2d ShearedHopfMonodromy() {
  Eigen::Matrix2d m;
  m << kRho, 0.0, kShear * (1.0 - kRho), 1.0;
  return m;
}

// The sheared Hopf oscillator in Cartesian coordinates, state (x, y).
class ShearedHopf final : public LeafSystem {
 public:
  ShearedHopf() { DeclareContinuousState(Eigen::Vector2d(1.3, 0.0), {"x", "y"}); }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    const double x = c.get_continuous_state()[0], y = c.get_continuous_state()[1];
    const double r2 = x * x + y * y;
    const double radial = 1.0 - r2, angular = 1.0 + kShear * (r2 - 1.0);
    (*xdot)[0] = radial * x - angular * y;
    (*xdot)[1] = radial * y + angular * x;
  }
};

TEST(SortedEigenvaluesTest, LargestMagnitudeFirstAndAComplexPairPlusFirst) {
  // Block diagonal: a rotation by 90 degrees scaled by 0.5 (eigenvalues +-0.5i), then 2, -0.1.
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = -0.1;
  m(1, 2) = -0.5;
  m(2, 1) = 0.5;
  m(3, 3) = 2.0;
  Eigen::MatrixXcd vectors;
  const Eigen::VectorXcd values = SortedEigenvalues(m, &vectors);
  ASSERT_EQ(values.size(), 4);
  // Exact in binary for these entries; 1e-15 allows the QR iteration's rounding.
  EXPECT_NEAR(std::abs(values[0] - 2.0), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(values[1] - std::complex<double>(0.0, 0.5)), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(values[2] - std::complex<double>(0.0, -0.5)), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(values[3] + 0.1), 0.0, 1e-15);
  // The eigenvectors are in the same order: M v_k = mu_k v_k.
  for (int k = 0; k < 4; ++k)
    EXPECT_LE((m.cast<std::complex<double>>() * vectors.col(k) - values[k] * vectors.col(k)).norm(),
              1e-14 * vectors.col(k).norm())
        << "eigenvector " << k;
  EXPECT_EQ(SortedEigenvalues(Eigen::MatrixXd()).size(), 0);
}

TEST(SortedEigenvaluesTest, NonSquareOrNonFiniteMatricesAreNamed) {
  try {
    SortedEigenvalues(Eigen::MatrixXd::Zero(2, 3));
    FAIL() << "expected an exception";
  } catch (const std::logic_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("SortedEigenvalues(): the matrix must be square; it is 2 x 3."));
  }
  Eigen::Matrix2d m = Eigen::Matrix2d::Identity();
  m(1, 0) = NAN;
  try {
    SortedEigenvalues(m);
    FAIL() << "expected an exception";
  } catch (const std::logic_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("SortedEigenvalues(): the matrix (2 x 2) has entries that "
                                    "are not finite."));
  }
}

TEST(FloquetTest, SpectralRadiusAndDistanceToTheNearestMultiplier) {
  Eigen::VectorXcd mu(3), coarse(3);
  mu << std::complex<double>(0.0, -0.8), 0.5, -0.25;
  coarse << 0.5, std::complex<double>(0.0, -0.75), -0.5;
  EXPECT_EQ(SpectralRadius(mu), 0.8);
  EXPECT_EQ(SpectralRadius(Eigen::VectorXcd()), 0.0);
  // Nearest partners: -0.8i to -0.75i (0.05), 0.5 to 0.5 (0), -0.25 to -0.5 (0.25, exact in
  // binary).
  EXPECT_EQ(MaxDistanceToNearest(mu, coarse), 0.25);
  EXPECT_EQ(MaxDistanceToNearest(Eigen::VectorXcd(), coarse), 0.0);
  try {
    MaxDistanceToNearest(mu, Eigen::VectorXcd());
    FAIL() << "expected an exception";
  } catch (const std::logic_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("`reference` is empty, so the 3 values have no nearest"));
  }
}

TEST(SplitTrivialMultiplierTest, ShearedHopfMonodromyInClosedForm) {
  const FloquetMultipliers floquet =
      SplitTrivialMultiplier(ShearedHopfMonodromy(), Eigen::Vector2d(0.0, 1.0));
  ASSERT_EQ(floquet.all.size(), 2);
  // A triangular matrix: its eigenvalues are its diagonal, 1 and rho, found to rounding.
  EXPECT_EQ(floquet.trivial_index, 0);
  EXPECT_NEAR(std::abs(floquet.trivial - 1.0), 0.0, 1e-15);
  EXPECT_NEAR(floquet.alignment, 1.0, 1e-15);
  ASSERT_EQ(floquet.nontrivial.size(), 1);
  EXPECT_NEAR(std::abs(floquet.nontrivial[0] - kRho), 0.0, 1e-15);
}

TEST(SplitTrivialMultiplierTest, TheEigenvectorDecidesNotTheDistanceToOne) {
  // A computed monodromy matrix whose trivial multiplier came out 0.9999 while a nontrivial
  // one is 1 exactly (a neutral direction): M = V diag(0.9999, 1) V^-1 with V's first column
  // the vector field (3, 4) and its second (1, 0), 0.6 of the way to parallel (|cos| = 0.6).
  Eigen::Matrix2d V;
  V << 3.0, 1.0, 4.0, 0.0;
  const Eigen::Matrix2d M = V * Eigen::Vector2d(0.9999, 1.0).asDiagonal() * V.inverse();
  const FloquetMultipliers floquet = SplitTrivialMultiplier(M, Eigen::Vector2d(3.0, 4.0));
  // Scores: 1 - 1e-3 * 1e-4 for 0.9999 and 0.6 - 0 for 1. Tolerances: rounding of the 2 x 2
  // products and of the eigen-decomposition, a few times 1e-16 relative, amplified by the
  // condition of V (about 10).
  EXPECT_NEAR(std::abs(floquet.trivial - 0.9999), 0.0, 1e-13);
  EXPECT_NEAR(floquet.alignment, 1.0, 1e-13);
  ASSERT_EQ(floquet.nontrivial.size(), 1);
  EXPECT_NEAR(std::abs(floquet.nontrivial[0] - 1.0), 0.0, 1e-13);
}

TEST(SplitTrivialMultiplierTest, BadInputsSayWhatIsWrong) {
  const Eigen::Matrix2d M = ShearedHopfMonodromy();
  auto message = [](const Eigen::MatrixXd& m, const Eigen::VectorXd& f) {
    try {
      SplitTrivialMultiplier(m, f);
    } catch (const std::logic_error& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_THAT(message(Eigen::MatrixXd(), Eigen::VectorXd()),
              HasSubstr("SplitTrivialMultiplier(): the monodromy matrix is empty."));
  EXPECT_THAT(message(Eigen::MatrixXd::Zero(2, 3), Eigen::Vector2d(0.0, 1.0)),
              HasSubstr("the monodromy matrix must be square; it is 2 x 3."));
  EXPECT_THAT(message(M, Eigen::Vector3d(0.0, 1.0, 0.0)),
              HasSubstr("the vector field has 3 elements but the monodromy matrix is 2 x 2."));
  EXPECT_THAT(message(M, Eigen::Vector2d(0.0, NAN)), HasSubstr("the vector field is not finite."));
  EXPECT_THAT(message(M, Eigen::Vector2d::Zero()),
              HasSubstr("the vector field is zero: at an equilibrium no direction is along the "
                        "flow."));
}

TEST(SplitTrivialMultiplierTest, FinderOnTheShearedHopfCycleMatchesLiouville) {
  ShearedHopf hopf;
  auto context = hopf.CreateDefaultContext();
  LimitCycleFinderOptions options;
  // y = 0 crossed upwards at x > 0: the point (1, 0) of the cycle.
  options.section = test::StateZeroSection("y=0", 1, CrossingDirection::kRising, "x");
  const LimitCycleSummary summary = FindLimitCycle(hopf, *context, options);
  ASSERT_TRUE(summary.converged) << summary.FullReport();
  ASSERT_TRUE(summary.is_smooth);
  // The finder's tolerances (residual 1e-10, integration 1e-12) bound these errors.
  EXPECT_NEAR(summary.fixed_point[0], 1.0, 1e-9);
  EXPECT_NEAR(summary.period_sec, 2.0 * M_PI, 1e-9);
  // The monodromy matrix by the variational equations at 1e-12 tolerances: its entries are
  // good to about 1e-9, and so are its eigenvalues (the matrix is well conditioned).
  EXPECT_NEAR(summary.monodromy_matrix(0, 1), 0.0, 1e-8);
  EXPECT_NEAR(summary.monodromy_matrix(1, 0), kShear * (1.0 - kRho), 1e-8);
  EXPECT_NEAR(std::abs(summary.trivial_multiplier - 1.0), 0.0, 1e-8);
  EXPECT_NEAR(summary.trivial_multiplier_alignment, 1.0, 1e-8);
  ASSERT_EQ(summary.floquet_multipliers.size(), 1);
  EXPECT_NEAR(std::abs(summary.floquet_multipliers[0] - kRho), 0.0, 1e-9);
  // The return map's one multiplier is the same rho.
  ASSERT_EQ(summary.multipliers.size(), 1);
  EXPECT_NEAR(std::abs(summary.multipliers[0] - kRho), 0.0, 1e-8);
}

}  // namespace
}  // namespace poincare
