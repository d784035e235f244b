#pragma once
// A user's own hybrid system: a ball over a floor that kicks it at each impact,
// v+ = -e v- + kick. The rebound speed obeys v' = e v + kick, whose fixed point
// v* = kick / (1 - e) is a limit cycle with multiplier e and period 2 v* / g.
// State (x [m], v [m/s]); guard "floor" (x falling through 0).
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"

namespace consumer {

class KickedBall final : public poincare::LeafSystem {
 public:
  static constexpr double kGravity = 9.81;  // [m/s^2]
  KickedBall(double restitution, double kick) {
    DeclareContinuousState(Eigen::Vector2d(1.0, 0.0), {"x", "v"});
    DeclareVectorOutputPort(
        "state", 2,
        [](const poincare::LeafContext& c, Eigen::VectorXd* y) { *y = c.get_continuous_state(); },
        poincare::Prerequisites::Of({poincare::Source::kContinuousState}));
    DeclareGuard(
        "floor", poincare::CrossingDirection::kFalling,
        [](const poincare::LeafContext& c) { return c.get_continuous_state()[0]; },
        [restitution, kick](poincare::LeafContext* c) {
          auto& x = c->GetMutableContinuousState();
          x[1] = -restitution * x[1] + kick;
        });
  }

 private:
  void DoCalcTimeDerivatives(const poincare::LeafContext& c,
                             poincare::DerivativeOutput* xdot) const final {
    (*xdot)[0] = c.get_continuous_state()[1];
    (*xdot)[1] = -kGravity;
  }
};

}  // namespace consumer
