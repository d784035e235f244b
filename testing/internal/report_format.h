#pragma once
/// @file
/// Internal to poincare::testing: how the harness and the checks write names, numbers,
/// vectors and matrices in their messages.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace poincare::testing::internal {

/// FormatNumber() (the shortest string that reads back to the same double), under the short
/// name the checks' long message expressions use.
std::string N(double value);
/// "[0.5, -1]" with shortest round-trip numbers.
std::string FormatVector(const Eigen::Ref<const Eigen::VectorXd>& v);
/// "[1, 0.5; 0.5, 2]": rows separated by "; ", each element with 6 significant digits (a
/// matrix in a message is read for its pattern, not copied back).
std::string FormatMatrix(const Eigen::MatrixXd& m);

}  // namespace poincare::testing::internal
