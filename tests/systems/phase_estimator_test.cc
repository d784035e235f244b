// PhaseEstimator: phi = t^- / s (eq. 3) with a model period and a measured one.
#include "poincare/systems/phase_estimator.h"

#include <cmath>

#include <gtest/gtest.h>

#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/simulator.h"
#include "poincare/testing/matchers.h"

namespace poincare {
namespace {

using poincare::testing::IsNear;
using poincare::testing::ThrowsWithMessage;

// A clock x' = 1 whose "section" output x - floor(x / P) P - P / 2 ... is simpler as a
// sawtooth-free signal: sigma = sin(2 pi t / P), rising through 0 at t = k P.
class SineSection final : public LeafSystem {
 public:
  explicit SineSection(double period) : period_(period) {
    DeclareContinuousState(Eigen::VectorXd::Zero(1), {"t"});
    DeclareVectorOutputPort(
        "sigma", 1,
        [this](const LeafContext& c, Eigen::VectorXd* y) {
          (*y)[0] = std::sin(2.0 * M_PI * c.get_continuous_state()[0] / period_);
        },
        Prerequisites::Of({Source::kContinuousState}));
    DeclareVectorOutputPort(
        "period", 1, [this](const LeafContext&, Eigen::VectorXd* y) { (*y)[0] = period_; },
        Prerequisites::None());
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext&, DerivativeOutput* xdot) const final {
    (*xdot)[0] = 1.0;
  }
  double period_;
};

SimulatorOptions TightOptions() {
  SimulatorOptions options;
  options.integrator.relative_tolerance = 1e-12;
  options.integrator.absolute_tolerance = 1e-12;
  options.event_time_tolerance_sec = 1e-12;
  // The clock is linear, so the error control would take steps spanning several
  // crossings; a step spanning a crossing and a re-crossing can hide both (simulator.h).
  options.integrator.max_step_sec = 0.05;
  return options;
}

struct EstimatorDiagram {
  std::unique_ptr<Diagram> diagram;
  const PhaseEstimator* estimator;
};

EstimatorDiagram Make(PhaseEstimator::Params params, double period) {
  DiagramBuilder builder;
  auto* plant = builder.AddNamedSystem("plant", std::make_unique<SineSection>(period));
  auto* estimator = builder.AddNamedSystem("phase", std::make_unique<PhaseEstimator>(params));
  builder.Connect(plant->get_output_port(0), estimator->section_input_port());
  if (params.period_source == PhaseEstimator::PeriodSource::kModel)
    builder.Connect(plant->get_output_port(1), estimator->model_period_input_port());
  return {builder.Build(), estimator};
}

Eigen::Vector2d Phase(const EstimatorDiagram& s, const Context& root) {
  return s.estimator->phase_output_port().Eval(s.diagram->GetSubsystemContext(*s.estimator, root));
}

TEST(PhaseEstimatorTest, ModelPeriodGivesPhaseTimeSinceCrossingOverPeriod) {
  const double P = 0.8;  // [s]
  const EstimatorDiagram s = Make({.period_source = PhaseEstimator::PeriodSource::kModel}, P);
  Simulator simulator(*s.diagram, TightOptions());
  simulator.AdvanceTo(2.0);  // crossings at 0.8 and 1.6 s (not at 0: sigma starts at 0)
  // phi = (2.0 - 1.6) / 0.8 = 0.5, phi' = 1 / 0.8.
  EXPECT_THAT(Phase(s, simulator.get_context()), IsNear(Eigen::Vector2d(0.5, 1.25), 1e-11));
  EXPECT_EQ(s.estimator->GetCrossingState(simulator.get_context())[2], 2.0);
}

TEST(PhaseEstimatorTest, MeasuredPeriodIsTheLastCycleDuration) {
  const double P = 0.8;
  const EstimatorDiagram s = Make({.period_source = PhaseEstimator::PeriodSource::kMeasured,
                        .initial_period_sec = 0.5},
                       P);
  Simulator simulator(*s.diagram, TightOptions());
  simulator.AdvanceTo(0.3);
  // Before any crossing: s = initial_period_sec = 0.5, phi = 0.3 / 0.5.
  EXPECT_THAT(Phase(s, simulator.get_context()), IsNear(Eigen::Vector2d(0.6, 2.0), 1e-11));
  simulator.AdvanceTo(1.8);
  // Crossings at 0.8 and 1.6: measured 0.8 s; phi = 0.2 / 0.8.
  EXPECT_THAT(Phase(s, simulator.get_context()), IsNear(Eigen::Vector2d(0.25, 1.25), 1e-11));
}

TEST(PhaseEstimatorTest, MeasuredPhaseWaitsBelowOneWhenTheCycleIsLonger) {
  // Initial period 0.5 s but the first crossing comes at 0.8 s: at 0.7 s phi is held below 1.
  const EstimatorDiagram s = Make({.period_source = PhaseEstimator::PeriodSource::kMeasured,
                        .initial_period_sec = 0.5},
                       0.8);
  Simulator simulator(*s.diagram, TightOptions());
  simulator.AdvanceTo(0.7);
  const double phi = Phase(s, simulator.get_context())[0];
  EXPECT_LT(phi, 1.0);
  EXPECT_GT(phi, 1.0 - 1e-15);
}

TEST(PhaseEstimatorTest, OutputDependsOnModelPeriodNotOnSection) {
  PhaseEstimator estimator;
  EXPECT_TRUE(estimator.HasDirectFeedthrough(1, 0));
  EXPECT_FALSE(estimator.HasDirectFeedthrough(0, 0));
}

TEST(PhaseEstimatorTest, MeasuredEstimatorHasNoModelPeriodInput) {
  PhaseEstimator estimator({.period_source = PhaseEstimator::PeriodSource::kMeasured});
  estimator.set_name("phase1");
  EXPECT_EQ(estimator.num_input_ports(), 1);
  EXPECT_THAT([&] { estimator.model_period_input_port(); },
              ThrowsWithMessage("system 'phase1' measures its period"));
}

TEST(PhaseEstimatorTest, NonPositivePeriodIsRejected) {
  EXPECT_THAT([] { PhaseEstimator::CalcPhase(0.1, 0.0); },
              ThrowsWithMessage("the period 0 s must be finite and > 0"));
  EXPECT_THAT([] { PhaseEstimator({.initial_period_sec = -1.0}); },
              ThrowsWithMessage("initial_period_sec must be finite and > 0; it is -1"));
}

}  // namespace
}  // namespace poincare
