// The cost of one derivative evaluation of a diagram against the same arithmetic written
// by hand: a chain of 10 first-order blocks x_i' = -x_i + k_i x_{i-1} (x_0' = -x_0 + u),
// each an integrator with its own gain feedback, built from leaf systems.
#include <benchmark/benchmark.h>

#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"

namespace poincare {
namespace {

constexpr int kChain = 10;

// x' = -x + k u, y = x (no feedthrough).
class Lag final : public LeafSystem {
 public:
  explicit Lag(double k) : k_(k) {
    DeclareVectorInputPort("u", 1);
    DeclareContinuousState(Eigen::VectorXd::Ones(1));
    DeclareVectorOutputPort(
        "y", 1, [](const LeafContext& c, Eigen::VectorXd* y) { *y = c.get_continuous_state(); },
        Prerequisites::Of({Source::kContinuousState}));
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    (*xdot)[0] = -c.get_continuous_state()[0] + k_ * get_input_port(0).Eval(c)[0];
  }
  double k_;
};

// The same lag with its output and derivatives as kernels (as the library's primitives are
// written), which the diagram's evaluation plan calls directly.
class KernelLag final : public LeafSystem {
 public:
  explicit KernelLag(double k) : k_(k) {
    DeclareVectorInputPort("u", 1);
    DeclareContinuousState(Eigen::VectorXd::Ones(1));
    DeclareVectorOutputPort(
        "y", 1,
        [](const LeafSystem&, const LeafContext& c, const double* const*, double* y) {
          y[0] = c.get_continuous_state()[0];
        },
        Prerequisites::Of({Source::kContinuousState}));
    DeclareDerivativeKernel(
        [](const LeafSystem& s, const LeafContext& c, const double* const* u, double* xdot) {
          xdot[0] = -c.get_continuous_state()[0] + static_cast<const KernelLag&>(s).k_ * u[0][0];
        });
  }

 private:
  double k_;
};

// The kernel lag with y = x declared as a state output (as IntegratorSystem's and a
// selecting LinearSystem's are): the plan gives each derivative kernel its neighbour's
// state in place, so only the 10 derivative kernels run.
class StateOutputLag final : public LeafSystem {
 public:
  explicit StateOutputLag(double k) : k_(k) {
    DeclareVectorInputPort("u", 1);
    DeclareContinuousState(Eigen::VectorXd::Ones(1));
    DeclareStateOutputPort("y");
    DeclareDerivativeKernel(
        [](const LeafSystem& s, const LeafContext& c, const double* const* u, double* xdot) {
          xdot[0] =
              -c.get_continuous_state()[0] + static_cast<const StateOutputLag&>(s).k_ * u[0][0];
        });
  }

 private:
  double k_;
};

// y = constant.
class Source final : public LeafSystem {
 public:
  Source() {
    DeclareVectorOutputPort(
        "y", 1, [](const LeafContext&, Eigen::VectorXd* y) { (*y)[0] = 1.0; },
        Prerequisites::None());
  }
};

template <typename LagType = Lag>
std::unique_ptr<Diagram> MakeChain() {
  DiagramBuilder builder;
  const OutputPort* previous = &builder.AddNamedSystem("source", std::make_unique<Source>())->get_output_port(0);
  for (int i = 0; i < kChain; ++i) {
    auto* lag = builder.AddNamedSystem("lag" + std::to_string(i), std::make_unique<LagType>(0.5 + 0.1 * i));
    builder.Connect(*previous, lag->get_input_port(0));
    previous = &lag->get_output_port(0);
  }
  return builder.Build();
}

void HandWritten(const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
  (*xdot)[0] = -x[0] + 0.5 * 1.0;
  for (int i = 1; i < kChain; ++i) (*xdot)[i] = -x[i] + (0.5 + 0.1 * i) * x[i - 1];
}

// With or without the diagram's evaluation plan (Context::set_evaluation_plan_enabled()).
template <typename LagType, bool kPlan>
void DiagramDerivatives(benchmark::State& state) {
  auto diagram = MakeChain<LagType>();
  auto context = diagram->CreateDefaultContext();
  context->set_evaluation_plan_enabled(kPlan);
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(kChain, 0.0, 1.0), xdot(kChain);
  for (auto _ : state) {
    x[0] += 1e-9;  // a new state each time, as the integrator's stages give
    context->SetContinuousStateVector(x);
    diagram->CalcTimeDerivatives(*context, &xdot);
    benchmark::DoNotOptimize(xdot.data());
  }
}
void BM_DiagramDerivatives(benchmark::State& state) { DiagramDerivatives<Lag, true>(state); }
BENCHMARK(BM_DiagramDerivatives);
void BM_DiagramDerivativesNoPlan(benchmark::State& state) {
  DiagramDerivatives<Lag, false>(state);
}
BENCHMARK(BM_DiagramDerivativesNoPlan);
void BM_DiagramDerivativesKernels(benchmark::State& state) {
  DiagramDerivatives<KernelLag, true>(state);
}
BENCHMARK(BM_DiagramDerivativesKernels);
void BM_DiagramDerivativesKernelsNoPlan(benchmark::State& state) {
  DiagramDerivatives<KernelLag, false>(state);
}
BENCHMARK(BM_DiagramDerivativesKernelsNoPlan);
void BM_DiagramDerivativesStateOutputs(benchmark::State& state) {
  DiagramDerivatives<StateOutputLag, true>(state);
}
BENCHMARK(BM_DiagramDerivativesStateOutputs);

void BM_HandWrittenDerivatives(benchmark::State& state) {
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(kChain, 0.0, 1.0), xdot(kChain);
  for (auto _ : state) {
    x[0] += 1e-9;
    benchmark::DoNotOptimize(x.data());
    HandWritten(x, &xdot);
    benchmark::DoNotOptimize(xdot.data());
  }
}
BENCHMARK(BM_HandWrittenDerivatives);

}  // namespace
}  // namespace poincare
