#pragma once
// Small systems for the tests of poincare::testing: each comes in a correct form and, where a
// check must fail, a deliberately broken one. Units: SI.

#include <cmath>
#include <numbers>

#include <Eigen/Core>

#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/testing/provides_state_jacobian.h"

namespace poincare::test {

constexpr double kGravity = 9.81;  // [m/s^2]

// A pendulum of unit point mass on a massless rod: theta'' = -(g/l) sin(theta) - b theta' +
// tau / l^2. State (theta, omega) [rad, rad/s]; input "torque" tau [N m]; parameters
// "length" l [m] (default 1) and "damping" b [1/s] (default 0). Outputs "angle" (theta; no
// direct feedthrough) and "acceleration" (theta''; feedthrough from the torque). Provides
// df/dx; with wrong_jacobian the sign of d omega'/d theta is flipped (a broken Jacobian).
class Pendulum final : public LeafSystem, public testing::ProvidesStateJacobian {
 public:
  explicit Pendulum(bool wrong_jacobian = false) : wrong_jacobian_(wrong_jacobian) {
    DeclareVectorInputPort("torque", 1);
    DeclareContinuousState(Eigen::Vector2d(0.3, 0.0), {"theta", "omega"});
    DeclareNumericParameter("length", Eigen::VectorXd::Constant(1, 1.0));
    DeclareNumericParameter("damping", Eigen::VectorXd::Constant(1, 0.0));
    DeclareVectorOutputPort(
        "angle", 1,
        [](const LeafContext& c, Eigen::VectorXd* y) { *y = c.get_continuous_state().head(1); },
        Prerequisites::Of({Source::kContinuousState}));
    DeclareVectorOutputPort("acceleration", 1, [this](const LeafContext& c, Eigen::VectorXd* y) {
      Eigen::VectorXd xdot(2);
      DerivativeOutput output(&xdot, *this);
      DoCalcTimeDerivatives(c, &output);
      *y = xdot.tail(1);
    });
  }

  void CalcStateJacobian(const Context& context, Eigen::MatrixXd* dfdx) const final {
    const auto& c = static_cast<const LeafContext&>(context);
    const double theta = c.get_continuous_state()[0];
    const double l = c.get_numeric_parameter(0)[0], b = c.get_numeric_parameter(1)[0];
    const double sign = wrong_jacobian_ ? -1.0 : 1.0;
    *dfdx << 0.0, 1.0, -sign * (kGravity / l) * std::cos(theta), -b;
  }

  // E = (1/2) l^2 omega^2 + g l (1 - cos theta) [J per kg].
  static double Energy(const Context& context) {
    const auto& c = static_cast<const LeafContext&>(context);
    const auto& x = c.get_continuous_state();
    const double l = c.get_numeric_parameter(0)[0];
    return 0.5 * l * l * x[1] * x[1] + kGravity * l * (1.0 - std::cos(x[0]));
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    const auto& x = c.get_continuous_state();
    const double l = c.get_numeric_parameter(0)[0], b = c.get_numeric_parameter(1)[0];
    const double tau = get_input_port(0).Eval(c)[0];
    (*xdot)[0] = x[1];
    (*xdot)[1] = -(kGravity / l) * std::sin(x[0]) - b * x[1] + tau / (l * l);
  }

  bool wrong_jacobian_;
};

// y = 2 u + x with x' = -x. With honest = true the output lists the input in its
// prerequisites; with honest = false it claims to read only the state (a wrong feedthrough
// declaration).
class ScaledSum final : public LeafSystem {
 public:
  explicit ScaledSum(bool honest) {
    DeclareVectorInputPort("u", 1);
    DeclareContinuousState(Eigen::VectorXd::Constant(1, 1.0), {"x"});
    DeclareVectorOutputPort(
        "y", 1,
        [this](const LeafContext& c, Eigen::VectorXd* y) {
          *y = 2.0 * get_input_port(0).Eval(c) + c.get_continuous_state();
        },
        honest ? Prerequisites::Of({Source::kContinuousState}).AndInput(0)
               : Prerequisites::Of({Source::kContinuousState}));
    // Reads only the state but declares everything: over-declared feedthrough.
    DeclareVectorOutputPort("state", 1, [](const LeafContext& c, Eigen::VectorXd* y) {
      *y = c.get_continuous_state();
    });
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    *xdot = -c.get_continuous_state();
  }
};

// How a Ball's reset treats the height.
enum class BallReset {
  kCorrect,          // v <- -e v; y unchanged (on the surface or just below it)
  kAboveFloorInBand, // also y <- 1e-12: the pre-crossing side, inside the re-arm band
  kBackAcross,       // y <- 1e-9 and v unchanged: the state flows straight back across
};

// A ball over a floor at height 0: y'' = -g. State (y, v) [m, m/s], starting at rest at
// height 1 m. Guard "floor" (falling, g = y) resets v <- -e v (e = 0.9) as BallReset says.
class Ball final : public LeafSystem {
 public:
  explicit Ball(BallReset reset = BallReset::kCorrect) {
    DeclareContinuousState(Eigen::Vector2d(1.0, 0.0), {"y", "v"});
    DeclareVectorOutputPort(
        "height", 1,
        [](const LeafContext& c, Eigen::VectorXd* y) { *y = c.get_continuous_state().head(1); },
        Prerequisites::Of({Source::kContinuousState}));
    DeclareGuard(
        "floor", CrossingDirection::kFalling,
        [](const LeafContext& c) { return c.get_continuous_state()[0]; },
        [reset](LeafContext* c) {
          auto& x = c->GetMutableContinuousState();
          if (reset == BallReset::kBackAcross) {
            x[0] = 1e-9;
            return;
          }
          x[1] = -0.9 * x[1];
          if (reset == BallReset::kAboveFloorInBand) x[0] = 1e-12;
        });
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    (*xdot)[0] = c.get_continuous_state()[1];
    (*xdot)[1] = -kGravity;
  }
};

// Counts derivative evaluations across all instances and runs (a nondeterministic system:
// its derivative reads a global counter, not its context).
inline long long global_evaluation_counter = 0;

// x' = -x + 1e-6 * (number of derivative evaluations so far, in any run). State (x).
class CounterReader final : public LeafSystem {
 public:
  CounterReader() { DeclareContinuousState(Eigen::VectorXd::Constant(1, 1.0), {"x"}); }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    ++global_evaluation_counter;
    (*xdot)[0] = -c.get_continuous_state()[0] + 1e-6 * static_cast<double>(global_evaluation_counter);
  }
};

// The Hopf normal form in Cartesian coordinates: in polar form r' = mu r (1 - r^2),
// theta' = 1, so the unit circle is a limit cycle of period 2 pi s whose nontrivial
// multiplier is exp(-4 pi mu) (linearize r' at r = 1: -2 mu). State (x, y); parameter "mu"
// [1/s] (default 0.1). Witness guard "section": y rising through 0 (theta = 0).
class HopfOscillator final : public LeafSystem {
 public:
  HopfOscillator() {
    DeclareContinuousState(Eigen::Vector2d(1.0, 0.0), {"x", "y"});
    DeclareNumericParameter("mu", Eigen::VectorXd::Constant(1, 0.1));
    DeclareGuard("section", CrossingDirection::kRising,
                 [](const LeafContext& c) { return c.get_continuous_state()[1]; });
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    const auto& s = c.get_continuous_state();
    const double mu = c.get_numeric_parameter(0)[0];
    const double a = mu * (1.0 - s.squaredNorm());
    (*xdot)[0] = a * s[0] - s[1];
    (*xdot)[1] = a * s[1] + s[0];
  }
};

// The mass matrix of a planar double pendulum with point masses m1 = m2 = 1 kg at the ends
// of links l1 = l2 = 1 m, q = (shoulder angle, elbow angle relative to the first link):
//   M = [m1 l1^2 + m2 (l1^2 + l2^2 + 2 l1 l2 cos q2),  m2 (l2^2 + l1 l2 cos q2);
//        m2 (l2^2 + l1 l2 cos q2),                     m2 l2^2]
// (Spong, Hutchinson and Vidyasagar, Robot Modeling and Control, 2006, eq. 7.87 with point
// masses).
inline void DoublePendulumMassMatrix(const Eigen::VectorXd& q, Eigen::MatrixXd* m) {
  const double c2 = std::cos(q[1]);
  m->resize(2, 2);
  *m << 1.0 + (2.0 + 2.0 * c2), 1.0 + c2, 1.0 + c2, 1.0;
}

// A broken one: the coupling term is added to one side only.
inline void AsymmetricMassMatrix(const Eigen::VectorXd& q, Eigen::MatrixXd* m) {
  DoublePendulumMassMatrix(q, m);
  (*m)(0, 1) += 0.25 * std::cos(q[1]);
}

// A broken one: the coupling term is doubled, which makes M indefinite near q2 = 0
// (det = 2 - 2 cos q2 - 4 cos^2 q2 < 0 there).
inline void IndefiniteMassMatrix(const Eigen::VectorXd& q, Eigen::MatrixXd* m) {
  const double c2 = std::cos(q[1]);
  m->resize(2, 2);
  *m << 3.0 + 2.0 * c2, 1.0 + 2.0 * c2, 1.0 + 2.0 * c2, 1.0;
}

}  // namespace poincare::test
