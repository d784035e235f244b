#include "poincare/testing/internal/central_differences.h"

#include <algorithm>
#include <cmath>

#include "poincare/framework/error.h"

namespace poincare::testing::internal {

Eigen::MatrixXd CentralDifferences(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                   const Eigen::VectorXd& z, double relative_step, int rows) {
  Eigen::MatrixXd numeric(rows, z.size());
  for (Eigen::Index j = 0; j < z.size(); ++j) {
    const double h = relative_step * std::max(1.0, std::abs(z[j]));
    Eigen::VectorXd zp = z, zm = z;
    zp[j] += h;
    zm[j] -= h;
    const Eigen::VectorXd fp = f(zp), fm = f(zm);
    POINCARE_THROW_UNLESS(fp.size() == rows && fm.size() == rows, "the function returned a ",
                          "vector of size ", fp.size(), " where ", rows, " was expected.");
    numeric.col(j) = (fp - fm) / (zp[j] - zm[j]);
  }
  return numeric;
}

}  // namespace poincare::testing::internal
