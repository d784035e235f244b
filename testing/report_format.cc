#include "poincare/testing/internal/report_format.h"

#include <sstream>

#include "poincare/framework/error.h"

namespace poincare::testing::internal {

std::string N(double value) { return FormatNumber(value); }

std::string FormatVector(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i > 0) out += ", ";
    out += FormatNumber(v[i]);
  }
  return out + "]";
}

std::string FormatMatrix(const Eigen::MatrixXd& m) {
  std::string out = "[";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    if (r > 0) out += "; ";
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (c > 0) out += ", ";
      std::ostringstream os;
      os.precision(6);
      os << m(r, c);
      out += os.str();
    }
  }
  return out + "]";
}

}  // namespace poincare::testing::internal
