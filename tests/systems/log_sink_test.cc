// LogSink: what it records and when (steps, events, discrete updates), where its log lives
// (per context), how it is found from a root context, and its errors.
#include "poincare/systems/log_sink.h"

#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/simulator.h"
#include "poincare/systems/constant.h"
#include "poincare/systems/integrator_system.h"
#include "poincare/testing/matchers.h"

namespace poincare {
namespace {

using poincare::testing::IsNear;
using poincare::testing::ThrowsWithMessage;

// x' = -1 from x = 1; the guard 'bottom' (x falling through 0) resets x to 1: a sawtooth
// with events at t = 1, 2, 3, ...
class Sawtooth final : public LeafSystem {
 public:
  Sawtooth() {
    DeclareContinuousState(Eigen::VectorXd::Constant(1, 1.0));
    DeclareVectorOutputPort(
        "y", 1,
        [](const LeafContext& context, Eigen::VectorXd* y) { *y = context.get_continuous_state(); },
        Prerequisites::Of({Source::kContinuousState}));
    DeclareGuard(
        "bottom", CrossingDirection::kFalling,
        [](const LeafContext& context) { return context.get_continuous_state()[0]; },
        [](LeafContext* context) { context->SetContinuousState(Eigen::VectorXd::Constant(1, 1.0)); });
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext&, DerivativeOutput* derivatives) const final {
    (*derivatives)[0] = -1.0;
  }
};

// A ramp x' = 1 from 0, logged by a sink and by the simulator's port log.
struct Ramp {
  std::unique_ptr<Diagram> diagram;
  const IntegratorSystem* integrator = nullptr;
  const LogSink* sink = nullptr;
};

Ramp MakeRamp() {
  DiagramBuilder builder;
  Ramp ramp;
  auto* one = builder.AddNamedSystem("one", std::make_unique<Constant>(1.0));
  ramp.integrator = builder.AddNamedSystem("integrator", std::make_unique<IntegratorSystem>(1));
  ramp.sink = builder.AddNamedSystem("sink", std::make_unique<LogSink>(1));
  builder.Connect(one->output_port(), ramp.integrator->input_port());
  builder.Connect(ramp.integrator->output_port(), ramp.sink->input_port());
  ramp.diagram = builder.Build();
  return ramp;
}

TEST(LogSinkTest, RecordsTheInputAtTheStartAndAtTheEndOfEveryAcceptedStep) {
  Ramp ramp = MakeRamp();
  Simulator simulator(*ramp.diagram);
  const int port_log = simulator.AddLoggedPort(ramp.integrator->output_port());
  ASSERT_TRUE(simulator.AdvanceTo(2.0).succeeded());
  const SignalLog& reference = simulator.get_signal_log(port_log);
  const SignalLog& log = ramp.sink->GetLog(simulator.get_context());
  // Per-step updates run once when the simulator initializes, then after every step: the
  // sink and the simulator's own port log sample the same instants.
  ASSERT_EQ(log.num_samples(), reference.num_samples());
  ASSERT_EQ(log.num_samples(), simulator.get_statistics().steps + 1);
  for (int i = 0; i < log.num_samples(); ++i) {
    EXPECT_EQ(log.times()[i], reference.times()[i]);
    EXPECT_EQ(log.sample(i)[0], reference.sample(i)[0]);
  }
  EXPECT_EQ(log.times().back(), 2.0);
  EXPECT_NEAR(log.sample(log.num_samples() - 1)[0], 2.0, 1e-12);  // x = t, integrated exactly
}

TEST(LogSinkTest, RecordsTheStateAfterEachEvent) {
  DiagramBuilder builder;
  auto* saw = builder.AddNamedSystem("saw", std::make_unique<Sawtooth>());
  auto* sink = builder.AddNamedSystem("sink", std::make_unique<LogSink>(1));
  builder.Connect(saw->get_output_port(0), sink->input_port());
  auto diagram = builder.Build();
  Simulator simulator(*diagram);
  ASSERT_TRUE(simulator.AdvanceTo(2.5).succeeded());
  const EventLog& events = simulator.get_event_log();
  ASSERT_EQ(events.size(), 2);  // t = 1, 2
  const SignalLog& log = sink->GetLog(simulator.get_context());
  for (int e = 0; e < events.size(); ++e) {
    int found = -1;
    for (int i = 0; i < log.num_samples(); ++i)
      if (log.times()[i] == events[e].time_sec) found = i;
    ASSERT_GE(found, 0) << "no sample at event " << e;
    EXPECT_EQ(log.sample(found)[0], events[e].state_after[0]);
    EXPECT_EQ(log.sample(found)[0], 1.0);
    EXPECT_NEAR(events[e].time_sec, e + 1.0, 1e-9);
  }
}

TEST(LogSinkTest, SamplesAreInNonDecreasingTimeOrder) {
  Ramp ramp = MakeRamp();
  Simulator simulator(*ramp.diagram);
  ASSERT_TRUE(simulator.AdvanceTo(1.0).succeeded());
  ASSERT_TRUE(simulator.AdvanceTo(3.0).succeeded());
  const SignalLog& log = ramp.sink->GetLog(simulator.get_context());
  for (int i = 1; i < log.num_samples(); ++i) EXPECT_LE(log.times()[i - 1], log.times()[i]);
}

TEST(LogSinkTest, GetLogAcceptsTheSinksOwnContext) {
  const LogSink sink(2);
  auto context = sink.CreateDefaultContext();
  EXPECT_EQ(sink.GetLog(*context).num_samples(), 0);
}

TEST(LogSinkTest, ColumnsDefaultToIndexedNames) {
  const LogSink sink(2);
  auto context = sink.CreateDefaultContext();
  const std::vector<std::string> expected{"u[0]", "u[1]"};
  EXPECT_EQ(sink.GetLog(*context).column_names(), expected);
}

TEST(LogSinkTest, ColumnsTakeTheGivenNames) {
  const LogSink sink(2, {"q", "v"});
  auto context = sink.CreateDefaultContext();
  const std::vector<std::string> expected{"q", "v"};
  EXPECT_EQ(sink.GetLog(*context).column_names(), expected);
}

TEST(LogSinkTest, EachContextHasItsOwnLogAndClonesCopyIt) {
  Ramp ramp = MakeRamp();
  Simulator simulator(*ramp.diagram);
  ASSERT_TRUE(simulator.AdvanceTo(1.0).succeeded());
  const int recorded = ramp.sink->GetLog(simulator.get_context()).num_samples();
  ASSERT_GT(recorded, 0);
  EXPECT_EQ(ramp.sink->GetLog(*ramp.diagram->CreateDefaultContext()).num_samples(), 0);
  EXPECT_EQ(ramp.sink->GetLog(*simulator.get_context().Clone()).num_samples(), recorded);
}

TEST(LogSinkTest, ClearLogEmptiesIt) {
  Ramp ramp = MakeRamp();
  Simulator simulator(*ramp.diagram);
  ASSERT_TRUE(simulator.AdvanceTo(1.0).succeeded());
  ramp.sink->ClearLog(&simulator.get_mutable_context());
  EXPECT_EQ(ramp.sink->GetLog(simulator.get_context()).num_samples(), 0);
}

TEST(LogSinkTest, HasNoOutputsAndNoFeedthrough) {
  const LogSink sink(1);
  EXPECT_EQ(sink.num_output_ports(), 0);
  EXPECT_FALSE(sink.HasAnyDirectFeedthrough());
}

TEST(LogSinkTest, GetLogRejectsAContextOfAnotherSystemAndNamesBoth) {
  LogSink sink(1);
  sink.set_name("sink");
  Constant other(1.0);
  other.set_name("other");
  auto context = other.CreateDefaultContext();
  EXPECT_THAT([&] { sink.GetLog(*context); },
              ThrowsWithMessage("LogSink::GetLog\\(\\): the context belongs to system 'other', "
                                "which neither is nor contains system 'sink'"));
}

TEST(LogSinkTest, GetLogRejectsADiagramThatDoesNotContainTheSink) {
  Ramp ramp = MakeRamp();
  Ramp another = MakeRamp();
  auto context = another.diagram->CreateDefaultContext();
  EXPECT_THAT([&] { ramp.sink->GetLog(*context); },
              ThrowsWithMessage("neither is nor contains system 'diagram/sink'"));
}

TEST(LogSinkTest, RejectsWrongNumberOfColumnNames) {
  EXPECT_THAT([] { LogSink(2, {"only_one"}); },
              ThrowsWithMessage("LogSink::LogSink\\(\\): 1 column names for an input of size 2; "
                                "give none or exactly 2"));
}

TEST(LogSinkTest, RejectsSizeBelowOne) {
  EXPECT_THAT([] { LogSink(0); }, ThrowsWithMessage("LogSink::LogSink\\(\\): the size is 0"));
}

}  // namespace
}  // namespace poincare
