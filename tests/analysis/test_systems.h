#pragma once
// Small systems with known limit cycles and fixed points, written here so that the analysis
// layer is tested on its own (before and apart from the seeds' diagrams). Units: SI.

#include <cmath>
#include <string>

#include "poincare/analysis/poincare_section.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"

namespace poincare::test {

// The section where continuous-state element `index` of the root crosses 0 in `direction`
// (named `name`), with the one coordinate `coordinate`.
inline PoincareSection StateZeroSection(const std::string& name, int index,
                                        CrossingDirection direction,
                                        const std::string& coordinate) {
  return PoincareSection::AtFunction(name, direction,
                                     [index](const Context& c) {
                                       return c.CopyContinuousStateVector()[index];
                                     })
      .AddContinuousCoordinate(coordinate);
}

// Van der Pol: x' = y, y' = mu (1 - x^2) y - x, state (x, y), parameter "mu".
class VanDerPol final : public LeafSystem {
 public:
  explicit VanDerPol(double mu = 1.0, double x0 = 2.0, double y0 = 0.0) {
    DeclareContinuousState(Eigen::Vector2d(x0, y0), {"x", "y"});
    DeclareNumericParameter("mu", Eigen::VectorXd::Constant(1, mu));
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    const double x = c.get_continuous_state()[0], y = c.get_continuous_state()[1];
    const double mu = c.get_numeric_parameter(0)[0];
    (*xdot)[0] = y;
    (*xdot)[1] = mu * (1.0 - x * x) * y - x;
  }
};

// A damped oscillator x'' = -x - 2 zeta x' kicked each time x falls through 0: guard "kick"
// (x falling), reset v <- v - c / (1 + v^2). Between kicks the flow is linear, so a falling
// zero crossing recurs after exactly T_d = 2 pi / sqrt(1 - zeta^2) with v scaled by
// rho = exp(-zeta T_d); the post-kick velocity map is P(v) = phi(rho v),
// phi(w) = w - c / (1 + w^2). State (x, v); parameters "zeta", "c".
class KickedOscillator final : public LeafSystem {
 public:
  KickedOscillator(double zeta, double c, double x0 = 1.0, double v0 = 0.0) {
    DeclareContinuousState(Eigen::Vector2d(x0, v0), {"x", "v"});
    DeclareNumericParameter("zeta", Eigen::VectorXd::Constant(1, zeta));
    DeclareNumericParameter("c", Eigen::VectorXd::Constant(1, c));
    DeclareGuard(
        "kick", CrossingDirection::kFalling,
        [](const LeafContext& ctx) { return ctx.get_continuous_state()[0]; },
        [](LeafContext* ctx) {
          const double c = ctx->get_numeric_parameter(1)[0];
          auto& x = ctx->GetMutableContinuousState();
          x[1] = x[1] - c / (1.0 + x[1] * x[1]);
        });
  }
  static double Period(double zeta) { return 2.0 * M_PI / std::sqrt(1.0 - zeta * zeta); }
  static double Contraction(double zeta) { return std::exp(-zeta * Period(zeta)); }

 private:
  void DoCalcTimeDerivatives(const LeafContext& ctx, DerivativeOutput* xdot) const final {
    const double zeta = ctx.get_numeric_parameter(0)[0];
    (*xdot)[0] = ctx.get_continuous_state()[1];
    (*xdot)[1] = -ctx.get_continuous_state()[0] - 2.0 * zeta * ctx.get_continuous_state()[1];
  }
};

// The logistic map x <- r x (1 - x) as a discrete-time system with period 1 s; parameter "r".
class LogisticMap final : public LeafSystem {
 public:
  explicit LogisticMap(double r, double x0 = 0.3) {
    DeclareDiscreteState(Eigen::VectorXd::Constant(1, x0));
    DeclareNumericParameter("r", Eigen::VectorXd::Constant(1, r));
    DeclarePeriodicDiscreteUpdate(1.0, 0.0, [](const LeafContext& c, std::vector<Eigen::VectorXd>* next) {
      const double x = c.get_discrete_state()[0], r = c.get_numeric_parameter(0)[0];
      (*next)[0][0] = r * x * (1.0 - x);
    });
  }
};

// The Henon map (x, y) <- (1 - a x^2 + y, b x), period 1 s; parameters "a", "b".
class HenonMap final : public LeafSystem {
 public:
  HenonMap(double a, double b, double x0 = 0.5, double y0 = 0.1) {
    DeclareDiscreteState(Eigen::Vector2d(x0, y0));
    DeclareNumericParameter("a", Eigen::VectorXd::Constant(1, a));
    DeclareNumericParameter("b", Eigen::VectorXd::Constant(1, b));
    DeclarePeriodicDiscreteUpdate(1.0, 0.0, [](const LeafContext& c, std::vector<Eigen::VectorXd>* next) {
      const double x = c.get_discrete_state()[0], y = c.get_discrete_state()[1];
      const double a = c.get_numeric_parameter(0)[0], b = c.get_numeric_parameter(1)[0];
      (*next)[0] = Eigen::Vector2d(1.0 - a * x * x + y, b * x);
    });
  }
};

}  // namespace poincare::test
