#pragma once
/// @file
/// internal::MultiplyAsEigen(): out = M v, or out += M v, for a column-major matrix M,
/// summed in the order Eigen's dynamic-size matrix-vector product sums (so the result is
/// Eigen's to the bit) but without its dispatch, which dominates at the sizes of most
/// blocks (2 by 2 in an oscillator). The products of LinearSystem and Gain.

#include <Eigen/Core>

namespace poincare::internal {

// MultiplyAsEigen() for a shape known at compile time, which the compiler unrolls: the same
// operations in the same order. Only for the shapes MultiplyAsEigen() sums itself
// (SumsAsEigen()); others are Eigen's own, whose order depends on alignment and blocking.
constexpr bool SumsAsEigen(int rows, int cols) {
  return (rows >= 2 && cols >= 1 && cols < 128) || (rows == 1 && (cols == 1 || cols == 2));
}

template <int kRows, int kCols>
inline void MultiplyFixedAsEigen(const double* m, const double* v, bool accumulate,
                                 double* out) {
  static_assert(SumsAsEigen(kRows, kCols), "a shape Eigen sums in its own order");
  if constexpr (kRows == 1) {
    // Eigen's inner product for a single row: the products' sum, added to the destination.
    double dot = m[0] * v[0];
    if constexpr (kCols == 2) dot += m[1] * v[1];
    out[0] = (accumulate ? out[0] : 0.0) + dot;
  } else {
    // Eigen's column-major kernel (one block of columns below 128): each row's sum starts
    // from zero and runs over the columns in order, then is added to the destination
    // (zero for an assignment).
    for (int i = 0; i < kRows; ++i) {
      double sum = 0.0;
      for (int j = 0; j < kCols; ++j) sum += m[i + j * kRows] * v[j];
      out[i] = (accumulate ? out[i] : 0.0) + sum;
    }
  }
}

inline void MultiplyAsEigen(const double* m, Eigen::Index rows, Eigen::Index cols,
                            const double* v, bool accumulate, double* out) {
  if (rows == 2 && cols == 2) {  // an oscillator's A and B
    MultiplyFixedAsEigen<2, 2>(m, v, accumulate, out);
  } else if (rows == 2 && cols == 1) {
    MultiplyFixedAsEigen<2, 1>(m, v, accumulate, out);
  } else if (rows >= 2 && cols >= 1 && cols < 128) {  // as MultiplyFixedAsEigen()
    for (Eigen::Index i = 0; i < rows; ++i) {
      double sum = 0.0;
      for (Eigen::Index j = 0; j < cols; ++j) sum += m[i + j * rows] * v[j];
      out[i] = (accumulate ? out[i] : 0.0) + sum;
    }
  } else if (rows == 1 && cols == 1) {
    MultiplyFixedAsEigen<1, 1>(m, v, accumulate, out);
  } else if (rows == 1 && cols == 2) {
    MultiplyFixedAsEigen<1, 2>(m, v, accumulate, out);
  } else {  // other shapes: Eigen itself (its order depends on alignment and blocking)
    const Eigen::Map<const Eigen::MatrixXd> matrix(m, rows, cols);
    const Eigen::Map<const Eigen::VectorXd> vector(v, cols);
    Eigen::Map<Eigen::VectorXd> result(out, rows);
    if (accumulate) {
      result.noalias() += matrix * vector;
    } else {
      result.noalias() = matrix * vector;
    }
  }
}

}  // namespace poincare::internal
