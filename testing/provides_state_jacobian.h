#pragma once
/// @file
/// The interfaces through which a system hands its analytic derivatives to the checks in
/// jacobian_checks.h: plain callables, and a mixin for leaf systems.
///
/// These are the same shapes an analysis that uses variational equations needs (the state
/// Jacobian df/dx along a trajectory, the sensitivity of the flow, the Jacobian of a reset),
/// so a system that implements them for analysis is checked with no extra code.
///
///   class Pendulum final : public LeafSystem, public testing::ProvidesStateJacobian {
///    public:
///     void CalcStateJacobian(const Context& context, Eigen::MatrixXd* dfdx) const final {
///       const double theta = context.CopyContinuousStateVector()[0];
///       *dfdx << 0.0, 1.0, -(g_ / l_) * std::cos(theta), 0.0;   // x = (theta, omega)
///     }
///     ...
///   };
///   EXPECT_TRUE(CheckStateJacobian(pendulum, *context));
///
/// Units: SI; each Jacobian has the units of its numerator over its denominator.

#include <functional>

#include <Eigen/Core>

#include "poincare/framework/context.h"

namespace poincare::testing {

/// Computes the Jacobian df/dx of the time derivatives f(t, x, u) with respect to the
/// continuous state, at `context`.
/// @param[out] jacobian resized by the caller to n x n (n = num_continuous_states()); row i
///             is the derivative of xdot[i], column j is with respect to x[j].
using StateJacobianFunction =
    std::function<void(const Context& context, Eigen::MatrixXd* jacobian)>;

/// Computes the Jacobian df/du of the time derivatives with respect to one vector input
/// port, at `context`.
/// @param[out] jacobian resized by the caller to n x m (m = the port's size).
using InputJacobianFunction =
    std::function<void(const Context& context, Eigen::MatrixXd* jacobian)>;

/// Computes the Jacobian dR/dx of a guard's reset map x+ = R(x-) with respect to the whole
/// continuous state, at the pre-reset `context`.
/// @param[out] jacobian resized by the caller to n x n.
using ResetJacobianFunction =
    std::function<void(const Context& context, Eigen::MatrixXd* jacobian)>;

/// Computes the sensitivity Phi = dx(t0 + duration)/dx(t0) of the flow from `context` (at
/// t0) over `duration_sec` [s], for example by integrating the variational equations
/// Phi' = (df/dx) Phi, Phi(t0) = I, along the trajectory.
/// @param[out] jacobian resized by the caller to n x n.
using FlowJacobianFunction =
    std::function<void(const Context& context, double duration_sec, Eigen::MatrixXd* jacobian)>;

/// A mixin for a LeafSystem (or a user's own composite) that provides its analytic state
/// Jacobian. CheckStateJacobian(system, context) finds it with dynamic_cast.
class ProvidesStateJacobian {
 public:
  virtual ~ProvidesStateJacobian() = default;
  /// Computes df/dx at `context`, a context of the system.
  /// @param[out] jacobian already sized n x n (n = num_continuous_states()).
  virtual void CalcStateJacobian(const Context& context, Eigen::MatrixXd* jacobian) const = 0;

 protected:
  ProvidesStateJacobian() = default;
  ProvidesStateJacobian(const ProvidesStateJacobian&) = default;
  ProvidesStateJacobian& operator=(const ProvidesStateJacobian&) = default;
};

}  // namespace poincare::testing
