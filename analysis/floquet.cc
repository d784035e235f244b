#include "poincare/analysis/floquet.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>

#include "poincare/framework/error.h"

namespace poincare {

namespace {

void CheckSquareAndFinite(const Eigen::MatrixXd& matrix, const char* function, const char* what) {
  POINCARE_THROW_UNLESS(matrix.rows() == matrix.cols(), function, ": the ", what,
                        " must be square; it is ", matrix.rows(), " x ", matrix.cols(), ".");
  POINCARE_THROW_UNLESS(matrix.allFinite(), function, ": the ", what, " (", matrix.rows(), " x ",
                        matrix.cols(), ") has entries that are not finite.");
}

}  // namespace

Eigen::VectorXcd SortedEigenvalues(const Eigen::MatrixXd& matrix, Eigen::MatrixXcd* vectors) {
  CheckSquareAndFinite(matrix, "SortedEigenvalues()", "matrix");
  if (matrix.size() == 0) return Eigen::VectorXcd();
  Eigen::EigenSolver<Eigen::MatrixXd> solver(matrix, vectors != nullptr);
  Eigen::VectorXcd values = solver.eigenvalues();
  std::vector<int> order(values.size());
  for (int i = 0; i < values.size(); ++i) order[i] = i;
  // Magnitudes that agree to rounding are ordered by imaginary part, so that a complex pair
  // comes out in the same order whatever order the solver found it in.
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const double da = std::abs(values[a]), db = std::abs(values[b]);
    if (std::abs(da - db) > 1e-14 * std::max(da, db)) return da > db;
    return values[a].imag() > values[b].imag();
  });
  Eigen::VectorXcd sorted(values.size());
  Eigen::MatrixXcd sorted_vectors;
  if (vectors != nullptr) sorted_vectors.resize(matrix.rows(), matrix.cols());
  for (int i = 0; i < values.size(); ++i) {
    sorted[i] = values[order[i]];
    if (vectors != nullptr) sorted_vectors.col(i) = solver.eigenvectors().col(order[i]);
  }
  if (vectors != nullptr) *vectors = sorted_vectors;
  return sorted;
}

double SpectralRadius(const Eigen::VectorXcd& multipliers) {
  return multipliers.size() > 0 ? multipliers.cwiseAbs().maxCoeff() : 0.0;
}

double MaxDistanceToNearest(const Eigen::VectorXcd& values, const Eigen::VectorXcd& reference) {
  POINCARE_THROW_UNLESS(values.size() == 0 || reference.size() > 0,
                        "MaxDistanceToNearest(): `reference` is empty, so the ", values.size(),
                        " values have no nearest element.");
  double distance = 0.0;
  for (int k = 0; k < values.size(); ++k)
    distance = std::max(distance, (reference.array() - values[k]).abs().minCoeff());
  return distance;
}

FloquetMultipliers SplitTrivialMultiplier(const Eigen::MatrixXd& monodromy,
                                          const Eigen::VectorXd& vector_field) {
  const char* fn = "SplitTrivialMultiplier()";
  CheckSquareAndFinite(monodromy, fn, "monodromy matrix");
  POINCARE_THROW_UNLESS(monodromy.size() > 0, fn, ": the monodromy matrix is empty.");
  POINCARE_THROW_UNLESS(vector_field.size() == monodromy.rows(), fn, ": the vector field has ",
                        vector_field.size(), " elements but the monodromy matrix is ",
                        monodromy.rows(), " x ", monodromy.cols(), ".");
  POINCARE_THROW_UNLESS(vector_field.allFinite(), fn, ": the vector field is not finite.");
  POINCARE_THROW_UNLESS(vector_field.norm() > 0.0, fn, ": the vector field is zero: at an "
                        "equilibrium no direction is along the flow.");
  FloquetMultipliers out;
  Eigen::MatrixXcd vectors;
  out.all = SortedEigenvalues(monodromy, &vectors);
  double best = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < out.all.size(); ++k) {
    const double alignment = std::abs(vectors.col(k).dot(vector_field.cast<std::complex<double>>())) /
                             std::max(1e-300, vectors.col(k).norm() * vector_field.norm());
    const double score = alignment - 1e-3 * std::abs(out.all[k] - 1.0);
    if (score > best) {
      best = score;
      out.trivial_index = k;
      out.alignment = alignment;
    }
  }
  out.trivial = out.all[out.trivial_index];
  out.nontrivial.resize(out.all.size() - 1);
  for (int k = 0, j = 0; k < out.all.size(); ++k)
    if (k != out.trivial_index) out.nontrivial[j++] = out.all[k];
  return out;
}

}  // namespace poincare
