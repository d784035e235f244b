// internal::MultiplyAsEigen(): the small products of LinearSystem and Gain equal Eigen's
// dynamic-size products to the bit (they replace them, and results must not change).
#include <gtest/gtest.h>

#include <Eigen/Core>

#include "poincare/systems/matrix_vector_product.h"

namespace poincare {
namespace {

TEST(MatrixVectorProductTest, EqualsEigensProductToTheBitForEveryShape) {
  // Random (inexact) values, so a different order of the sums shows in the last bits.
  std::srand(7);
  for (int rows : {1, 2, 3, 4, 5, 8, 17}) {
    for (int cols : {1, 2, 3, 4, 7, 130}) {
      const Eigen::MatrixXd M = Eigen::MatrixXd::Random(rows, cols);
      const Eigen::VectorXd v = Eigen::VectorXd::Random(cols);
      const Eigen::VectorXd start = Eigen::VectorXd::Random(rows);
      Eigen::VectorXd expected(rows), actual(rows);
      expected.noalias() = M * v;
      internal::MultiplyAsEigen(M.data(), rows, cols, v.data(), false, actual.data());
      EXPECT_EQ(actual, expected) << rows << " x " << cols << ", assigned";
      expected = start;
      expected.noalias() += M * v;
      actual = start;
      internal::MultiplyAsEigen(M.data(), rows, cols, v.data(), true, actual.data());
      EXPECT_EQ(actual, expected) << rows << " x " << cols << ", accumulated";
    }
  }
}

}  // namespace
}  // namespace poincare
