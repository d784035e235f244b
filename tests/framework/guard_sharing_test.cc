// Shared guard values: a guard declared on an input (LeafSystem::DeclareInputGuard()) fed
// by an output that carries another guard's value (LeafSystem::DeclareGuardOutputPort()) is
// evaluated with that guard, once, and every event is what evaluating both gives.
#include <memory>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/framework/diagram.h"
#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/framework/simulator.h"
#include "test_systems.h"

namespace poincare {
namespace {

using ::testing::HasSubstr;
using test::TightOptions;

// x'' = -x from (x, v) = (0, 1): x = sin t. Guard "zero" (g = x, falling, no reset), active
// only after t = 2 (a condition read at every sample). Output "g" carries the guard's value
// (DeclareGuardOutputPort); output "copy" computes the same value by hand, so that a guard
// fed by it is evaluated on its own.
class SineSource final : public LeafSystem {
 public:
  SineSource() {
    DeclareContinuousState(Eigen::Vector2d(0.0, 1.0), {"x", "v"});
    GuardOptions options;
    options.active_when = [](const LeafContext& c) { return c.get_time() > 2.0; };
    options.active_when_prerequisites = Prerequisites::Of({Source::kTime});
    const Guard& zero = DeclareGuard(
        "zero", CrossingDirection::kFalling,
        [](const LeafContext& c) { return c.get_continuous_state()[0]; }, {}, options);
    const Prerequisites reads = Prerequisites::Of({Source::kTime, Source::kContinuousState});
    DeclareGuardOutputPort("g", zero, reads);
    DeclareVectorOutputPort(
        "copy", 1, [g = &zero](const LeafContext& c, Eigen::VectorXd* y) { (*y)[0] = g->Evaluate(c); },
        reads);
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    (*xdot)[0] = c.get_continuous_state()[1];
    (*xdot)[1] = -c.get_continuous_state()[0];
  }
};

// Counts the crossings of its input in either direction (an input guard with a reset).
class Counter final : public LeafSystem {
 public:
  Counter() {
    DeclareDiscreteState(Eigen::VectorXd::Zero(1));
    DeclareVectorInputPort("sigma", 1);
    DeclareInputGuard("section", CrossingDirection::kBoth, 0,
                      [](LeafContext* c) { c->GetMutableDiscreteState(0)[0] += 1.0; });
  }
};

// The source inside a sub-diagram "inner" that exports its output `port`, feeding the counter
// through that boundary.
std::unique_ptr<Diagram> MakeDiagram(const std::string& port) {
  DiagramBuilder inner_builder;
  auto* source = inner_builder.AddNamedSystem("source", std::make_unique<SineSource>());
  inner_builder.ExportOutput(source->GetOutputPort(port), "sigma");
  DiagramBuilder builder;
  auto* inner = builder.AddNamedSystem("inner", inner_builder.Build("inner"));
  auto* counter = builder.AddNamedSystem("counter", std::make_unique<Counter>());
  builder.Connect(inner->get_output_port(0), counter->get_input_port(0));
  return builder.Build("root");
}

TEST(GuardSharingTest, AnInputGuardOnAGuardsOutputIsEvaluatedOnceWithTheSameEvents) {
  const auto shared = MakeDiagram("g");
  const auto separate = MakeDiagram("copy");
  Simulator a(*shared, TightOptions());
  Simulator b(*separate, TightOptions());
  ASSERT_TRUE(a.AdvanceTo(20.0).succeeded());
  ASSERT_TRUE(b.AdvanceTo(20.0).succeeded());
  // The source fires at its falling zeros after t = 2 (pi, 3 pi, 5 pi), the counter with it
  // and at the rising zeros (2 pi, 4 pi, 6 pi): until t = 2 the value is the inactive
  // source's constant +1, and becoming active at sin 2 > 0 is no crossing.
  const EventLog& ea = a.get_event_log();
  const EventLog& eb = b.get_event_log();
  ASSERT_EQ(ea.size(), 9);
  ASSERT_EQ(ea.size(), eb.size());
  for (int i = 0; i < ea.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(ea[i].guard_name, eb[i].guard_name);
    EXPECT_EQ(ea[i].system_path, eb[i].system_path);
    EXPECT_EQ(ea[i].time_sec, eb[i].time_sec);  // to the bit
    EXPECT_EQ(ea[i].state_before, eb[i].state_before);
    EXPECT_EQ(ea[i].state_after, eb[i].state_after);
  }
  EXPECT_EQ(a.get_context().get_leaf_context(1).get_discrete_state(0)[0], 6.0);
  EXPECT_EQ(b.get_context().get_leaf_context(1).get_discrete_state(0)[0], 6.0);
  EXPECT_EQ(a.get_statistics().steps, b.get_statistics().steps);
  // Shared: the counter's guard costs nothing while the source is inactive and nothing more
  // than the source's evaluation after it; separate, it is a call of its own at every sample.
  EXPECT_LT(a.get_statistics().guard_evaluations, b.get_statistics().guard_evaluations);
}

// A value fixed on the counter's input overrides its connection: the counter's guard reads
// the fixed constant (+1, never crossed), not the source's guard, so it never fires, while
// the source still fires at its falling zeros after t = 2 (pi, 3 pi, 5 pi).
TEST(GuardSharingTest, AnInputFixedInTheContextIsNotReplacedByTheSharedGuard) {
  const auto diagram = MakeDiagram("g");
  Simulator simulator(*diagram, TightOptions());
  simulator.get_mutable_context().GetMutableLeafContext(1).FixInputPortValue(
      0, Eigen::VectorXd::Constant(1, 1.0));
  ASSERT_TRUE(simulator.AdvanceTo(20.0).succeeded());
  EXPECT_EQ(simulator.get_event_log().size(), 3);
  EXPECT_EQ(simulator.get_context().get_leaf_context(1).get_discrete_state(0)[0], 0.0);
}

class BadPorts final : public LeafSystem {
 public:
  explicit BadPorts(int which) {
    DeclareVectorInputPort("u", 2);
    if (which == 0) DeclareInputGuard("wide", CrossingDirection::kRising, 0);
    if (which == 1) DeclareInputGuard("missing", CrossingDirection::kRising, 3);
  }
};

TEST(GuardSharingTest, AnInputGuardNeedsAVectorInputOfSizeOne) {
  EXPECT_THAT([] { BadPorts bad(0); },
              testing::ThrowsMessage<std::logic_error>(
                  HasSubstr("guard 'wide' of system '(unnamed)' reads input port 0, which must be a "
                            "vector input of size 1 (the system has 1 input ports).")));
  EXPECT_THAT([] { BadPorts bad(1); },
              testing::ThrowsMessage<std::logic_error>(HasSubstr("reads input port 3")));
}

class Borrower final : public LeafSystem {
 public:
  explicit Borrower(const Guard& other) { DeclareGuardOutputPort("g", other); }
};

TEST(GuardSharingTest, AGuardOutputPortCarriesAGuardOfItsOwnSystemOnly) {
  const Counter counter;
  EXPECT_THAT([&] { Borrower borrower(counter.get_guard(0)); },
              testing::ThrowsMessage<std::logic_error>(
                  HasSubstr("would carry guard 'section' of system '(unnamed)', which belongs to "
                            "another system.")));
}

}  // namespace
}  // namespace poincare
