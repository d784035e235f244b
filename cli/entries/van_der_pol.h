#pragma once
/// @file
/// VanDerPolOscillator: x'' - mu (1 - x^2) x' + x = 0 as a leaf system, the command-line
/// tool's smooth example (its limit cycle for mu = 1 has the period 6.663286859323130 s).
///
/// @system
/// name: VanDerPolOscillator
/// output_ports:
/// - state
/// @endsystem
///
/// - State: continuous (x, y) with y = x'. - Parameters: `mu` [-]. - No guards.
/// Units: dimensionless (time in s).

#include <Eigen/Core>

#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"

namespace poincare::cli {

class VanDerPolOscillator final : public LeafSystem {
 public:
  VanDerPolOscillator(double mu, double x0, double y0) {
    DeclareContinuousState(Eigen::Vector2d(x0, y0), {"x", "y"});
    DeclareNumericParameter("mu", Eigen::VectorXd::Constant(1, mu));
    DeclareVectorOutputPort(
        "state", 2, [](const LeafContext& c, Eigen::VectorXd* y) { *y = c.get_continuous_state(); },
        Prerequisites::Of({Source::kContinuousState}), {"x", "y"});
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    const double x = c.get_continuous_state()[0], y = c.get_continuous_state()[1];
    const double mu = c.get_numeric_parameter(0)[0];
    (*xdot)[0] = y;
    (*xdot)[1] = mu * (1.0 - x * x) * y - x;
  }
};

}  // namespace poincare::cli
