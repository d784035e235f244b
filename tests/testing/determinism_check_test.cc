// CheckSimulationDeterministic(): two runs from one context agree bit for bit.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/framework/diagram_builder.h"
#include "poincare/testing/determinism_checks.h"
#include "poincare/testing/matchers.h"
#include "toolkit_test_systems.h"

namespace poincare {
namespace {

using poincare::testing::CheckSimulationDeterministic;
using poincare::testing::FailsWithMessage;

TEST(DeterminismCheckTest, HybridDiagramIsDeterministic) {
  DiagramBuilder builder;
  builder.AddNamedSystem("ball", std::make_unique<test::Ball>());
  builder.AddNamedSystem("pendulum", std::make_unique<test::Pendulum>());
  auto* pendulum = static_cast<const test::Pendulum*>(builder.GetSystems()[1]);
  builder.ExportInput(pendulum->get_input_port(0), "torque");
  const std::unique_ptr<Diagram> diagram = builder.Build("mixed");
  std::unique_ptr<Context> context = diagram->CreateDefaultContext();
  context->FixInputPortValue(0, Eigen::VectorXd::Constant(1, 0.1));
  testing::DeterminismCheckOptions options;
  options.duration_sec = 3.0;  // several bounces
  const ::testing::AssertionResult result = CheckSimulationDeterministic(*diagram, *context, options);
  EXPECT_TRUE(result);
  EXPECT_THAT(result.message(), ::testing::ContainsRegex("2 runs of system 'mixed' agree bit for "
                                                         "bit over 3 s \\([1-9][0-9]* events"));
}

TEST(DeterminismCheckTest, SystemReadingAGlobalCounterFailsNamingTheElement) {
  test::CounterReader counter;
  counter.set_name("counter");
  EXPECT_THAT(CheckSimulationDeterministic(counter, *counter.CreateDefaultContext()),
              FailsWithMessage("CheckSimulationDeterministic\\(\\): runs 1 \\(A\\) and 2 \\(B\\) "
                               "of system 'counter' from one context differ over 1 s: the final "
                               "continuous state element 0 \\('counter/x'\\) is .* in run A and "
                               ".* in run B \\(bits differ\\)"));
}

TEST(DeterminismCheckTest, FailureSaysWhereNondeterminismComesFrom) {
  test::CounterReader counter;
  EXPECT_THAT(CheckSimulationDeterministic(counter, *counter.CreateDefaultContext()),
              FailsWithMessage("global or static variables.*every value a system reads must "
                               "come from its context"));
}

}  // namespace
}  // namespace poincare
