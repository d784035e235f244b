#include "poincare/systems/linear_system.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/systems/matrix_vector_product.h"

namespace poincare {

namespace {
std::string Shape(const Eigen::MatrixXd& M) { return internal::StrCat(M.rows(), " x ", M.cols()); }

void CheckFinite(const char* name, const Eigen::MatrixXd& M) {
  for (Eigen::Index c = 0; c < M.cols(); ++c)
    for (Eigen::Index r = 0; r < M.rows(); ++r)
      POINCARE_THROW_UNLESS(std::isfinite(M(r, c)), "LinearSystem::LinearSystem(): ", name, "(",
                            r, ", ", c, ") is ", M(r, c), "; expected a finite number.");
}

// Checks the shapes before any member is used, so that the message names the matrices.
const Eigen::MatrixXd& Validated(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                 const Eigen::MatrixXd& C, const Eigen::MatrixXd& D) {
  const auto shapes = [&] {
    return internal::StrCat(" (A is ", Shape(A), ", B is ", Shape(B), ", C is ", Shape(C),
                            ", D is ", Shape(D), ")");
  };
  POINCARE_THROW_UNLESS(A.rows() == A.cols(), "LinearSystem::LinearSystem(): A must be square "
                        "(n x n) but it is ", Shape(A), ".");
  const Eigen::Index n = A.rows();
  POINCARE_THROW_UNLESS(B.rows() == n, "LinearSystem::LinearSystem(): B must have n = ", n,
                        " rows (as A) but it is ", Shape(B), shapes(), ".");
  POINCARE_THROW_UNLESS(C.cols() == n, "LinearSystem::LinearSystem(): C must have n = ", n,
                        " columns (as A) but it is ", Shape(C), shapes(), ".");
  POINCARE_THROW_UNLESS(D.rows() == C.rows() && D.cols() == B.cols(),
                        "LinearSystem::LinearSystem(): D must be p x m = ", C.rows(), " x ",
                        B.cols(), " (rows of C by columns of B) but it is ", Shape(D), shapes(),
                        ".");
  POINCARE_THROW_UNLESS(n + B.cols() + C.rows() > 0, "LinearSystem::LinearSystem(): the system "
                        "has no state, no input and no output", shapes(), ".");
  CheckFinite("A", A);
  CheckFinite("B", B);
  CheckFinite("C", C);
  CheckFinite("D", D);
  return A;
}
// s if C = [0 I 0] with the identity in columns s .. s + p - 1 (y is those states), else -1.
int SelectedStates(const Eigen::MatrixXd& C) {
  const int p = static_cast<int>(C.rows()), n = static_cast<int>(C.cols());
  if (p == 0 || p > n) return -1;
  int start = 0;
  while (start < n && C(0, start) == 0.0) ++start;
  if (start + p > n) return -1;
  for (int i = 0; i < p; ++i)
    for (int j = 0; j < n; ++j)
      if (C(i, j) != (j == start + i ? 1.0 : 0.0)) return -1;
  return start;
}
}  // namespace

LinearSystem::LinearSystem(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                           const Eigen::MatrixXd& C, const Eigen::MatrixXd& D)
    : A_(Validated(A, B, C, D)), B_(B), C_(C), D_(D) {
  const int n = num_states(), m = num_inputs(), p = num_outputs();
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back(internal::StrCat("x", i));
  DeclareContinuousState(Eigen::VectorXd::Zero(n), std::move(names));
  const Kernels kernels = SelectKernels(n, m, p);
  if (n <= 4 && m <= 2 && p <= 2) {  // the shapes SelectKernels() may choose fixed kernels for
    double* out = fixed_;
    for (const Eigen::MatrixXd* M : {&A_, &B_, &C_, &D_})
      out = std::copy(M->data(), M->data() + M->size(), out);
  }
  DeclareDerivativeKernel(kernels.derivatives);
  if (m > 0) DeclareVectorInputPort("u", m);
  if (p > 0) {
    // Declared honestly: with D = 0 the output does not read u.
    feedthrough_ = m > 0 && (D_.array() != 0.0).any();
    Prerequisites prerequisites = Prerequisites::Of({Source::kContinuousState});
    if (feedthrough_) prerequisites.AndInput(0);
    const int start = feedthrough_ ? -1 : SelectedStates(C_);
    if (start >= 0) {
      DeclareStateOutputPort("y", start, p);
    } else {
      DeclareVectorOutputPort("y", p, kernels.output, std::move(prerequisites));
    }
  }
}

// The products are summed as Eigen's y = C x; y += D u (and x' = A x; x' += B u) were.
void LinearSystem::CalcOutput(const LeafSystem& system, const LeafContext& context,
                              const double* const* inputs, double* y) {
  const auto& self = static_cast<const LinearSystem&>(system);
  const Eigen::MatrixXd& C = self.C_;
  internal::MultiplyAsEigen(C.data(), C.rows(), C.cols(), context.get_continuous_state().data(),
                            false, y);
  if (self.feedthrough_) {
    const Eigen::MatrixXd& D = self.D_;
    internal::MultiplyAsEigen(D.data(), D.rows(), D.cols(), inputs[0], true, y);
  }
}

void LinearSystem::CalcDerivatives(const LeafSystem& system, const LeafContext& context,
                                   const double* const* inputs, double* xdot) {
  const auto& self = static_cast<const LinearSystem&>(system);
  const Eigen::MatrixXd& A = self.A_;
  internal::MultiplyAsEigen(A.data(), A.rows(), A.cols(), context.get_continuous_state().data(),
                            false, xdot);
  if (self.num_inputs() > 0) {
    const Eigen::MatrixXd& B = self.B_;
    internal::MultiplyAsEigen(B.data(), B.rows(), B.cols(), inputs[0], true, xdot);
  }
}

template <int N, int M, int P>
void LinearSystem::CalcOutputFixed(const LeafSystem& system, const LeafContext& context,
                                   const double* const* inputs, double* y) {
  const auto& self = static_cast<const LinearSystem&>(system);
  const double* C = self.fixed_ + N * N + N * M;
  internal::MultiplyFixedAsEigen<P, N>(C, context.get_continuous_state().data(), false, y);
  if constexpr (M > 0) {
    if (self.feedthrough_) internal::MultiplyFixedAsEigen<P, M>(C + P * N, inputs[0], true, y);
  }
}

template <int N, int M>
void LinearSystem::CalcDerivativesFixed(const LeafSystem& system, const LeafContext& context,
                                        const double* const* inputs, double* xdot) {
  const double* A = static_cast<const LinearSystem&>(system).fixed_;
  internal::MultiplyFixedAsEigen<N, N>(A, context.get_continuous_state().data(), false, xdot);
  if constexpr (M > 0) internal::MultiplyFixedAsEigen<N, M>(A + N * N, inputs[0], true, xdot);
}

template <int N, int M, int P>
LinearSystem::Kernels LinearSystem::FixedKernels() {
  // No output (p = 0), or a one-row C with more than two columns, which Eigen sums itself
  // (SumsAsEigen()).
  if constexpr (P == 0 || (P == 1 && N > 2)) {
    return {&LinearSystem::CalcOutput, &LinearSystem::CalcDerivativesFixed<N, M>};
  } else {
    return {&LinearSystem::CalcOutputFixed<N, M, P>, &LinearSystem::CalcDerivativesFixed<N, M>};
  }
}

template <int N, int M>
LinearSystem::Kernels LinearSystem::SelectKernelsForP(int p) {
  switch (p) {
    case 0: return FixedKernels<N, M, 0>();
    case 1: return FixedKernels<N, M, 1>();
    case 2: return FixedKernels<N, M, 2>();
    default: return {&LinearSystem::CalcOutput, &LinearSystem::CalcDerivatives};
  }
}

template <int N>
LinearSystem::Kernels LinearSystem::SelectKernelsForM(int m, int p) {
  switch (m) {
    case 0: return SelectKernelsForP<N, 0>(p);
    case 1: return SelectKernelsForP<N, 1>(p);
    case 2: return SelectKernelsForP<N, 2>(p);
    default: return {&LinearSystem::CalcOutput, &LinearSystem::CalcDerivatives};
  }
}

LinearSystem::Kernels LinearSystem::SelectKernels(int n, int m, int p) {
  switch (n) {
    case 1: return SelectKernelsForM<1>(m, p);
    case 2: return SelectKernelsForM<2>(m, p);
    case 3: return SelectKernelsForM<3>(m, p);
    case 4: return SelectKernelsForM<4>(m, p);
    default: return {&LinearSystem::CalcOutput, &LinearSystem::CalcDerivatives};
  }
}

void LinearSystem::set_default_state(const Eigen::VectorXd& x0) {
  POINCARE_THROW_UNLESS(x0.size() == num_states(), "LinearSystem::set_default_state(): system '",
                        GetPathName(), "' has n = ", num_states(),
                        " states but the value has size ", x0.size(), ".");
  set_default_continuous_state(x0);
}

}  // namespace poincare
