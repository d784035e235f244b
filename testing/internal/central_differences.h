#pragma once
/// @file
/// Internal to poincare::testing: the numerical Jacobian the Jacobian checks compare with
/// and the periodic-orbit check takes of a return map.

#include <functional>

#include <Eigen/Core>

namespace poincare::testing::internal {

/// Central differences of f at z, column by column: column j is (f(z + h e_j) - f(z - h e_j))
/// divided by the actual difference of the two z_j, with h = relative_step * max(1, |z_j|).
/// @throws std::exception if f returns a vector whose size is not `rows`.
Eigen::MatrixXd CentralDifferences(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                   const Eigen::VectorXd& z, double relative_step, int rows);

}  // namespace poincare::testing::internal
