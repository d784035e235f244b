#pragma once
// Small leaf systems used by the framework's own tests. They are written here, not taken
// from systems/, so that the framework is tested on its own.

#include <string>
#include <utility>

#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/framework/simulator.h"

namespace poincare::test {

// y = k u (direct feedthrough), with a counter of output computations in the context.
class TestGain final : public LeafSystem {
 public:
  explicit TestGain(int size, double k = 1.0) : k_(k) {
    DeclareVectorInputPort("u", size);
    DeclareVectorOutputPort(
        "y", size,
        [this](const LeafContext& context, Eigen::VectorXd* y) {
          *y = k_ * get_input_port(0).Eval(context);
        },
        Prerequisites::Of({}).AndInput(0));
  }

 private:
  double k_;
};

// x' = u, y = x (no direct feedthrough).
class TestIntegrator final : public LeafSystem {
 public:
  explicit TestIntegrator(int size) {
    DeclareVectorInputPort("u", size);
    DeclareContinuousState(size);
    DeclareVectorOutputPort(
        "y", size,
        [](const LeafContext& context, Eigen::VectorXd* y) { *y = context.get_continuous_state(); },
        Prerequisites::Of({Source::kContinuousState}));
  }
  void set_initial_state(const Eigen::VectorXd& x0) { set_default_continuous_state(x0); }

 private:
  void DoCalcTimeDerivatives(const LeafContext& context, DerivativeOutput* xdot) const final {
    *xdot = get_input_port(0).Eval(context);
  }
};

// A source of a constant vector.
class TestConstant final : public LeafSystem {
 public:
  explicit TestConstant(Eigen::VectorXd value) : value_(std::move(value)) {
    DeclareVectorOutputPort(
        "y", static_cast<int>(value_.size()),
        [this](const LeafContext&, Eigen::VectorXd* y) { *y = value_; }, Prerequisites::None());
  }

 private:
  Eigen::VectorXd value_;
};

// An abstract-valued source and sink, for type checks.
class TestStringSource final : public LeafSystem {
 public:
  TestStringSource() {
    DeclareAbstractOutputPort<std::string>(
        "text", std::string(), [](const LeafContext&, std::string* s) { *s = "hello"; },
        Prerequisites::None());
  }
};

class TestIntSink final : public LeafSystem {
 public:
  TestIntSink() { DeclareAbstractInputPort<int>("count", 0); }
};

// A ball over a floor at height 0: x'' = -9.81 m/s^2; guard "floor" on x in `direction`
// with the reset v <- -e v. State (x, v) [m, m/s].
class Ball final : public LeafSystem {
 public:
  Ball(double restitution, double height,
       CrossingDirection direction = CrossingDirection::kFalling,
       double initial_velocity = 0.0) {
    DeclareContinuousState(Eigen::Vector2d(height, initial_velocity), {"x", "v"});
    DeclareGuard(
        "floor", direction, [](const LeafContext& c) { return c.get_continuous_state()[0]; },
        [restitution](LeafContext* c) {
          auto& x = c->GetMutableContinuousState();
          x[1] = -restitution * x[1];
        });
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    (*xdot)[0] = c.get_continuous_state()[1];
    (*xdot)[1] = -9.81;
  }
};

// Integration tolerances of 1e-12 (the seeds' setting), default event tolerance 1e-12 s.
inline SimulatorOptions TightOptions() {
  SimulatorOptions options;
  options.integrator.relative_tolerance = 1e-12;
  options.integrator.absolute_tolerance = 1e-12;
  return options;
}

}  // namespace poincare::test
