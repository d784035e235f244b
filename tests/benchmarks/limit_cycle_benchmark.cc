// Wall time and simulations to find limit cycles, and sweeps on one and two threads.
//   build/tests/benchmarks/limit_cycle_benchmark
// Counters: simulations and iterations per FindLimitCycle(); points per sweep.
#include <cmath>
#include <numbers>

#include <benchmark/benchmark.h>

#include "poincare/studies/coupled_hoppers_section.h"
#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/analysis/parameter_sweep.h"
#include "poincare/diagrams/coupled_hoppers.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"

namespace poincare {
namespace {

void FindHoppers(benchmark::State& state, JacobianMethod method) {
  const diagrams::CoupledHoppers hoppers;  // Figure 2: omega = 6, beta = 0.1, k_b = -2, k_s = 0.1
  const auto context = hoppers.get_diagram().CreateDefaultContext();
  LimitCycleFinderOptions options;
  options.section = MakeCoupledHoppersSection();
  options.warmup_crossings = 2;
  options.jacobian.method = method;
  LimitCycleSummary summary;
  for (auto _ : state) {
    summary = FindLimitCycle(hoppers.get_diagram(), *context, options);
    benchmark::DoNotOptimize(summary.period_sec);
  }
  if (!summary.converged) state.SkipWithError(summary.message.c_str());
  state.counters["simulations"] = summary.num_simulations;
  state.counters["iterations"] = summary.num_iterations;
  state.counters["spectral_radius"] = summary.spectral_radius;
}

void BM_FindCoupledHoppersCycle_CentralDifferences(benchmark::State& state) {
  FindHoppers(state, JacobianMethod::kCentralDifferences);
}
BENCHMARK(BM_FindCoupledHoppersCycle_CentralDifferences)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FindCoupledHoppersCycle_Variational(benchmark::State& state) {
  FindHoppers(state, JacobianMethod::kVariational);
}
BENCHMARK(BM_FindCoupledHoppersCycle_Variational)->Unit(benchmark::kMillisecond)->UseRealTime();

// Van der Pol, mu = 1, from x = 2.4 (20% off the amplitude 2.0086).
class VanDerPol final : public LeafSystem {
 public:
  VanDerPol() {
    DeclareContinuousState(Eigen::Vector2d(2.4, 0.0), {"x", "y"});
    DeclareNumericParameter("mu", Eigen::VectorXd::Constant(1, 1.0));
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    const double x = c.get_continuous_state()[0], y = c.get_continuous_state()[1];
    (*xdot)[0] = y;
    (*xdot)[1] = c.get_numeric_parameter(0)[0] * (1.0 - x * x) * y - x;
  }
};

void BM_FindVanDerPolCycle(benchmark::State& state) {
  const VanDerPol vdp;
  const auto context = vdp.CreateDefaultContext();
  LimitCycleFinderOptions options;
  options.section = PoincareSection::AtFunction(
      "y=0", CrossingDirection::kFalling,
      [](const Context& c) { return c.CopyContinuousStateVector()[1]; });
  options.section.AddContinuousCoordinate("x");
  LimitCycleSummary summary;
  for (auto _ : state) {
    summary = FindLimitCycle(vdp, *context, options);
    benchmark::DoNotOptimize(summary.period_sec);
  }
  state.counters["simulations"] = summary.num_simulations;
  state.counters["iterations"] = summary.num_iterations;
}
BENCHMARK(BM_FindVanDerPolCycle)->Unit(benchmark::kMillisecond)->UseRealTime();

// Section 3.4's sweep on the composed diagram: the coupled hoppers' cycle at 8 values of k_s,
// with 1 and with 2 threads (first argument), with continuation (second argument 1: each
// point from the previous cycle) or without (0: every point from the template, independent
// work, the case that shows the threads' scaling).
void BM_SweepCoupledHoppersKs(benchmark::State& state) {
  const diagrams::CoupledHoppers hoppers;
  const auto context = hoppers.get_diagram().CreateDefaultContext();
  ParameterSweepOptions options;
  SweepAxis axis;
  axis.name = "k_s";
  axis.values = SweepAxis::Linspace(0.05, 1.6, 8);
  axis.apply = [](double k_s, Context* c) {
    c->GetMutableLeafContext(4).SetNumericParameter(
        3, Eigen::VectorXd::Constant(1, k_s / (2 * std::numbers::pi)));  // coupler/kappa_2
  };
  options.axes.push_back(axis);
  options.finder.section = MakeCoupledHoppersSection();
  options.finder.warmup_crossings = 2;
  options.num_threads = static_cast<int>(state.range(0));
  options.continuation = state.range(1) != 0;
  int converged = 0;
  for (auto _ : state) {
    const ParameterSweepResult r = SweepParameters(hoppers.get_diagram(), *context, options);
    converged = 0;
    for (const SweepPoint& p : r.points) converged += p.summary.converged ? 1 : 0;
  }
  state.counters["points"] = 8;
  state.counters["converged"] = converged;
}
BENCHMARK(BM_SweepCoupledHoppersKs)
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace poincare
