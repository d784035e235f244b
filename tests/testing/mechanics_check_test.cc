// Energy conservation and mass-matrix checks.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/testing/matchers.h"
#include "poincare/testing/mechanics_checks.h"
#include "toolkit_test_systems.h"

namespace poincare {
namespace {

using ::testing::HasSubstr;
using poincare::testing::CheckEnergyConserved;
using poincare::testing::CheckMassMatrixSymmetricPositiveDefinite;
using poincare::testing::FailsWithMessage;

TEST(EnergyCheckTest, UndampedPendulumConservesEnergy) {
  test::Pendulum pendulum;
  std::unique_ptr<Context> context = pendulum.CreateDefaultContext();
  context->SetContinuousStateVector(Eigen::Vector2d(1.0, 0.5));
  // The torque input is left unfixed: the check fixes it to zero (unforced).
  EXPECT_TRUE(CheckEnergyConserved(pendulum, *context, &test::Pendulum::Energy));
}

TEST(EnergyCheckTest, DampedPlantClaimedConservativeFailsWithTheWorstDrift) {
  test::Pendulum pendulum;
  pendulum.set_name("pendulum");
  std::unique_ptr<Context> context = pendulum.CreateDefaultContext();
  context->SetContinuousStateVector(Eigen::Vector2d(1.0, 0.5));
  static_cast<LeafContext&>(*context).SetNumericParameter(1, Eigen::VectorXd::Constant(1, 0.01));
  testing::EnergyCheckOptions options;
  options.duration_sec = 2.0;
  EXPECT_THAT(CheckEnergyConserved(pendulum, *context, &test::Pendulum::Energy, options),
              FailsWithMessage("CheckEnergyConserved\\(\\): system 'pendulum' does not conserve "
                               "energy: E went from .* at t = 0 s to .* at t = .* s, a relative "
                               "drift of .* \\(scale .*\\), more than the allowed 1e-08, over 2 "
                               "s with unconnected inputs at zero"));
}

TEST(EnergyCheckTest, ElasticBouncesConserveEnergyThroughEvents) {
  // A ball with e = 0.9 loses energy at each impact; at the first 0.4 s (before the first
  // impact at t = sqrt(2 / g) = 0.4515 s) it conserves it.
  test::Ball ball;
  auto energy = [](const Context& c) {
    const Eigen::VectorXd x = c.CopyContinuousStateVector();
    return 0.5 * x[1] * x[1] + test::kGravity * x[0];
  };
  testing::EnergyCheckOptions options;
  options.duration_sec = 0.4;
  EXPECT_TRUE(CheckEnergyConserved(ball, *ball.CreateDefaultContext(), energy, options));
  options.duration_sec = 1.0;
  EXPECT_THAT(CheckEnergyConserved(ball, *ball.CreateDefaultContext(), energy, options),
              FailsWithMessage("relative drift of 0.19"));  // 1 - e^2 = 0.19
}

TEST(MassMatrixCheckTest, DoublePendulumMassMatrixIsSymmetricPositiveDefinite) {
  EXPECT_TRUE(CheckMassMatrixSymmetricPositiveDefinite(2, &test::DoublePendulumMassMatrix));
}

TEST(MassMatrixCheckTest, AsymmetricMassMatrixFailsNamingTheElements) {
  EXPECT_THAT(CheckMassMatrixSymmetricPositiveDefinite(2, &test::AsymmetricMassMatrix),
              FailsWithMessage("M\\(q\\) is not symmetric at sample 0, q = \\[.*\\]: \\|M\\(0, "
                               "1\\) - M\\(1, 0\\)\\| = .* exceeds 1e-12 \\* max\\|M\\|"));
}

TEST(MassMatrixCheckTest, IndefiniteMassMatrixFailsWithItsSmallestEigenvalue) {
  EXPECT_THAT(CheckMassMatrixSymmetricPositiveDefinite(2, &test::IndefiniteMassMatrix),
              FailsWithMessage("M\\(q\\) is not positive definite at sample [0-9]+, q = \\[.*\\]: "
                               "its smallest eigenvalue is -"));
}

TEST(MassMatrixCheckTest, WrongSizeIsReported) {
  auto three = [](const Eigen::VectorXd&, Eigen::MatrixXd* m) { *m = Eigen::Matrix3d::Identity(); };
  EXPECT_THAT(CheckMassMatrixSymmetricPositiveDefinite(2, three),
              FailsWithMessage("M\\(q\\) is 3 x 3 at sample 0, .* expected 2 x 2"));
}

}  // namespace
}  // namespace poincare
