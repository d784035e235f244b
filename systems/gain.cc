#include "poincare/systems/gain.h"

#include <cmath>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/systems/context_lookup.h"
#include "poincare/systems/matrix_vector_product.h"

namespace poincare {

Gain::Gain(double k, int size) : is_scalar_(true), rows_(size), cols_(size) {
  POINCARE_THROW_UNLESS(size >= 1, "Gain::Gain(): the size is ", size,
                        "; expected at least 1.");
  POINCARE_THROW_UNLESS(std::isfinite(k), "Gain::Gain(): the gain k is ", k,
                        "; expected a finite number.");
  DeclareNumericParameter("k", Eigen::VectorXd::Constant(1, k));
  DeclareVectorInputPort("u", size);
  DeclareVectorOutputPort(
      "y", size,
      [](const LeafSystem& system, const LeafContext& context, const double* const* inputs,
         double* y) {
        const double k = context.get_numeric_parameter(0)[0];
        const int size = system.get_output_port(0).size();
        for (int i = 0; i < size; ++i) y[i] = k * inputs[0][i];
      },
      Prerequisites::Of({Source::kParameters}).AndInput(0));
}

Gain::Gain(const Eigen::MatrixXd& K)
    : is_scalar_(false), rows_(static_cast<int>(K.rows())), cols_(static_cast<int>(K.cols())) {
  POINCARE_THROW_UNLESS(K.size() >= 1, "Gain::Gain(): the gain matrix K is ", K.rows(), " x ",
                        K.cols(), "; expected at least 1 x 1.");
  for (Eigen::Index c = 0; c < K.cols(); ++c)
    for (Eigen::Index r = 0; r < K.rows(); ++r)
      POINCARE_THROW_UNLESS(std::isfinite(K(r, c)), "Gain::Gain(): K(", r, ", ", c, ") is ",
                            K(r, c), "; expected a finite number.");
  DeclareNumericParameter("K", Eigen::Map<const Eigen::VectorXd>(K.data(), K.size()));
  DeclareVectorInputPort("u", cols_);
  DeclareVectorOutputPort(
      "y", rows_,
      [](const LeafSystem& system, const LeafContext& context, const double* const* inputs,
         double* y) {
        const auto& self = static_cast<const Gain&>(system);
        // Summed as Eigen's y = K u was.
        internal::MultiplyAsEigen(context.get_numeric_parameter(0).data(), self.rows_,
                                  self.cols_, inputs[0], false, y);
      },
      Prerequisites::Of({Source::kParameters}).AndInput(0));
}

Eigen::MatrixXd Gain::GetGainMatrix(const Context& context) const {
  const LeafContext& leaf = internal::FindLeafContext(*this, context, "Gain::GetGainMatrix()");
  const Eigen::VectorXd& k = leaf.get_numeric_parameter(0);
  if (is_scalar_) return k[0] * Eigen::MatrixXd::Identity(rows_, cols_);
  return Eigen::Map<const Eigen::MatrixXd>(k.data(), rows_, cols_);
}

}  // namespace poincare
