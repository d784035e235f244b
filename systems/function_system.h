#pragma once
/// @file
/// FunctionSystem: a leaf system defined by user callables, for small blocks that do not
/// deserve a class: either a static map y = f(t, u), or a state-space model
/// x' = f(t, x, u), y = g(t, x). Units: SI; whatever the callables use.

#include <functional>

#include <Eigen/Core>

#include "poincare/framework/leaf_system.h"

namespace poincare {

/// A block whose computations are callables.
///
/// @system
/// name: FunctionSystem
/// input_ports:
/// - u
/// output_ports:
/// - y
/// @endsystem
///
/// Two forms:
///  - Static: y = f(t, u). `y` depends directly on `u` (and on time).
///  - With state: x' = f(t, x, u), y = g(t, x). The output does NOT read u, so there is no
///    direct feedthrough and the block may close a loop. An output that needs u as well
///    can be built by feeding y and u into a static FunctionSystem.
///
/// - Ports: `u` (size m) exists only if m >= 1 (a static FunctionSystem with m = 0 is a
///   time-dependent source, y = f(t, empty)); `y` (size p >= 1).
/// - State: none (static form), or continuous x (n >= 1 elements) with the default given to
///   the constructor.
/// - Parameters: none; the callables are fixed at construction. They must be thread-safe
///   if one diagram is simulated from several threads, and must not capture a Context.
/// - Units: those of the callables.
///
/// Every call checks the size of what the callable returns; a wrong size throws with the
/// system's path and both sizes.
class FunctionSystem final : public LeafSystem {
 public:
  /// y = f(t [s], u).
  using OutputFunction = std::function<Eigen::VectorXd(double t, const Eigen::VectorXd& u)>;
  /// x' = f(t [s], x, u).
  using DerivativeFunction = std::function<Eigen::VectorXd(
      double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u)>;
  /// y = g(t [s], x).
  using StateOutputFunction =
      std::function<Eigen::VectorXd(double t, const Eigen::VectorXd& x)>;

  /// The static form y = f(t, u).
  /// @param input_size m >= 0; @param output_size p >= 1.
  /// @throws std::exception on a negative m, p < 1, or an empty `output`.
  FunctionSystem(int input_size, int output_size, OutputFunction output);

  /// The state form x' = f(t, x, u), y = g(t, x).
  /// @param[in] initial_state the default x (dim n >= 1).
  /// @param input_size m >= 0; @param output_size p >= 1.
  /// @throws std::exception on an empty state, a negative m, p < 1, or an empty callable.
  FunctionSystem(const Eigen::VectorXd& initial_state, int input_size, int output_size,
                 DerivativeFunction derivative, StateOutputFunction output);

  /// @throws std::exception if m = 0.
  const InputPort& input_port() const { return get_input_port(0); }
  const OutputPort& output_port() const { return get_output_port(0); }
  bool has_state() const { return num_continuous_states() > 0; }

 private:
  void DoCalcTimeDerivatives(const LeafContext& context,
                             DerivativeOutput* derivatives) const final;
  const Eigen::VectorXd& EvalInput(const LeafContext& context) const;
  void CheckSize(const char* what, const Eigen::VectorXd& value, Eigen::Index expected) const;

  OutputFunction output_;
  DerivativeFunction derivative_;
  StateOutputFunction state_output_;
  Eigen::VectorXd empty_input_;
};

}  // namespace poincare
