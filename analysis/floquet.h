#pragma once
/// @file
/// Floquet multipliers: the eigenvalues of a return-map Jacobian or a monodromy matrix in the
/// order every report uses, and the identification of the trivial multiplier of a smooth
/// periodic orbit.
///
/// The monodromy matrix M = dx(T)/dx(0) of a smooth orbit of period T maps the vector field
/// at the start to itself (M f(x0) = f(x0)): a perturbation along the flow is a shift in
/// time and neither grows nor decays. So one eigenvalue of M is 1, with eigenvector f(x0);
/// the others are the multipliers that decide stability. A computed M has that eigenvalue
/// only to its error, and a nontrivial multiplier can be near 1 too, so the trivial one is
/// told apart by its eigenvector: the one most nearly parallel to f(x0), with |mu - 1| only
/// to break near-ties (SplitTrivialMultiplier()).
///
/// Cost: one real eigen-decomposition (O(n^3)) per call.

#include <complex>

#include <Eigen/Core>

namespace poincare {

/// The eigenvalues of the square matrix `matrix`, largest magnitude first; magnitudes equal to
/// 1e-14 relative are ordered by imaginary part, larger first (so a complex pair is listed
/// + then -); the order is otherwise stable. Empty for an empty matrix. If `vectors` is not
/// null it receives the eigenvectors as columns in the same order (unnormalized beyond what
/// Eigen::EigenSolver returns).
/// @throws std::logic_error if `matrix` is not square or not finite.
Eigen::VectorXcd SortedEigenvalues(const Eigen::MatrixXd& matrix,
                                   Eigen::MatrixXcd* vectors = nullptr);

/// max |mu| over `multipliers`; 0 for none.
double SpectralRadius(const Eigen::VectorXcd& multipliers);

/// The largest distance from an element of `values` to the nearest element of `reference`:
/// with the multipliers of a Jacobian and of a coarser estimate of it, a bound on the error of
/// the multipliers. 0 when `values` is empty.
/// @throws std::logic_error if `values` is not empty and `reference` is.
double MaxDistanceToNearest(const Eigen::VectorXcd& values, const Eigen::VectorXcd& reference);

/// The Floquet multipliers of a smooth periodic orbit with the trivial one apart.
struct FloquetMultipliers {
  /// Every eigenvalue of the monodromy matrix, as SortedEigenvalues() orders them.
  Eigen::VectorXcd all;
  /// all[trivial_index]: the multiplier along the flow (1 up to the matrix's error).
  int trivial_index = -1;
  std::complex<double> trivial{NAN, NAN};
  /// |cos| of the angle between its eigenvector and the vector field (1: parallel). Near 1
  /// for a good monodromy matrix; a small value says no eigenvector lies along the flow (the
  /// matrix is not a monodromy matrix of this orbit, or the vector field is wrong).
  double alignment = -1.0;
  /// `all` without the trivial multiplier, in the same order.
  Eigen::VectorXcd nontrivial;
};

/// Splits the eigenvalues of `monodromy` (n x n, of a smooth periodic orbit) into the trivial
/// multiplier and the others, given the vector field `vector_field` (n) at the orbit's start:
/// the trivial one maximizes alignment - 1e-3 |mu - 1| over the eigenvalues mu, where
/// alignment is |cos| between mu's eigenvector and the vector field. (The 1e-3 weight only
/// decides between eigenvectors that are parallel to the flow to within about 1e-3, as in a
/// degenerate pair.)
/// @throws std::logic_error if `monodromy` is empty, not square or not finite, or if
///         `vector_field` does not have n elements, is not finite or is zero.
FloquetMultipliers SplitTrivialMultiplier(const Eigen::MatrixXd& monodromy,
                                          const Eigen::VectorXd& vector_field);

}  // namespace poincare
