#pragma once
/// @file
/// LinearSystem: a continuous-time linear time-invariant state-space model
/// x' = A x + B u, y = C x + D u. Units: SI; the matrices carry the units that make the
/// equations consistent.

#include <Eigen/Core>

#include "poincare/framework/leaf_system.h"

namespace poincare {

/// x' = A x + B u, y = C x + D u, with n states, m inputs and p outputs.
///
/// @system
/// name: LinearSystem
/// input_ports:
/// - u
/// output_ports:
/// - y
/// @endsystem
///
/// - Ports: `u` (size m) exists only if m >= 1; `y` (size p) only if p >= 1. `y` depends
///   directly on `u` exactly when D has a nonzero element; with D = 0 the output reads only
///   the state, so the system can close a feedback loop without an algebraic loop. With
///   D = 0 and C a selection of consecutive states (C = [0 I 0], such as an oscillator's
///   position out of (position, velocity)), `y` is a state output
///   (LeafSystem::DeclareStateOutputPort()): exactly those states, read in place by the
///   kernels of a diagram's evaluation plan.
/// - State: continuous x (n elements, named "x0" ... "x<n-1>"), default 0, settable with
///   set_default_state(). n may be 0 (then y = D u, a static gain).
/// - Parameters: none. A, B, C and D are fixed at construction, because D decides the
///   declared feedthrough; to sweep a gain, use Gain or Pid.
/// - Units: [x'] = [A][x] = [B][u]; [y] = [C][x] = [D][u].
class LinearSystem final : public LeafSystem {
 public:
  /// @param A n x n, B n x m, C p x n, D p x m; all finite. n, m or p may be 0 (pass an
  ///        empty matrix with the right other dimension, e.g. Eigen::MatrixXd(0, m)).
  /// @throws std::exception if the shapes disagree (the message names the matrices and
  ///         their shapes), if a matrix has a non-finite element, or if both m and p are 0
  ///         and n is 0 (a system with nothing).
  LinearSystem(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
               const Eigen::MatrixXd& D);

  /// @throws std::exception if m = 0 (there is no input).
  const InputPort& input_port() const { return get_input_port(0); }
  /// @throws std::exception if p = 0 (there is no output).
  const OutputPort& output_port() const { return get_output_port(0); }

  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& B() const { return B_; }
  const Eigen::MatrixXd& C() const { return C_; }
  const Eigen::MatrixXd& D() const { return D_; }
  int num_states() const { return static_cast<int>(A_.rows()); }
  int num_inputs() const { return static_cast<int>(B_.cols()); }
  int num_outputs() const { return static_cast<int>(C_.rows()); }

  /// Sets the state that contexts made from now on start with (dim n).
  /// @throws std::exception on a size mismatch.
  void set_default_state(const Eigen::VectorXd& x0);

 private:
  // y = C x + D u and x' = A x + B u, as VectorKernels (leaf_system.h).
  static void CalcOutput(const LeafSystem& system, const LeafContext& context,
                         const double* const* inputs, double* y);
  static void CalcDerivatives(const LeafSystem& system, const LeafContext& context,
                              const double* const* inputs, double* xdot);
  // The same for n, m and p known at compile time (the products unrolled, the same sums).
  template <int N, int M, int P>
  static void CalcOutputFixed(const LeafSystem& system, const LeafContext& context,
                              const double* const* inputs, double* y);
  template <int N, int M>
  static void CalcDerivativesFixed(const LeafSystem& system, const LeafContext& context,
                                   const double* const* inputs, double* xdot);
  struct Kernels {
    VectorKernel output, derivatives;
  };
  // The fixed-size kernels for small n, m, p whose products sum as Eigen's, else the others.
  static Kernels SelectKernels(int n, int m, int p);
  template <int N, int M, int P>
  static Kernels FixedKernels();
  template <int N, int M>
  static Kernels SelectKernelsForP(int p);
  template <int N>
  static Kernels SelectKernelsForM(int m, int p);

  const Eigen::MatrixXd A_, B_, C_, D_;
  bool feedthrough_ = false;  // D has a nonzero element (and there is an input)
  // For the fixed-size kernels: A, B, C and D (column-major, each n x n, n x m, p x n,
  // p x m) in the system itself, next to each other, so that a kernel reads one or two
  // cache lines instead of four allocations.
  static constexpr int kFixedElements = 4 * 4 + 4 * 2 + 2 * 4 + 2 * 2;
  double fixed_[kFixedElements] = {};
};

}  // namespace poincare
