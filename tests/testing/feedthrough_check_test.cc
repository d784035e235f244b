// CheckDirectFeedthrough(): declared direct feedthrough against behaviour.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/framework/diagram_builder.h"
#include "poincare/testing/feedthrough_checks.h"
#include "poincare/testing/matchers.h"
#include "toolkit_test_systems.h"

namespace poincare {
namespace {

using ::testing::HasSubstr;
using poincare::testing::CheckDirectFeedthrough;
using poincare::testing::FailsWithMessage;

TEST(FeedthroughCheckTest, PassesWhenDeclarationsMatchBehaviour) {
  test::ScaledSum honest(/*honest=*/true);
  EXPECT_TRUE(CheckDirectFeedthrough(honest));
}

TEST(FeedthroughCheckTest, PassesForAPlantWhoseOutputReadsOnlyState) {
  test::Pendulum pendulum;
  EXPECT_TRUE(CheckDirectFeedthrough(pendulum));
}

TEST(FeedthroughCheckTest, UndeclaredDependenceFailsNamingOutputInputAndValues) {
  test::ScaledSum leaky(/*honest=*/false);
  leaky.set_name("leaky");
  EXPECT_THAT(CheckDirectFeedthrough(leaky),
              FailsWithMessage("CheckDirectFeedthrough\\(\\): system 'leaky' declares that "
                               "output port 'y' has no direct feedthrough from input port 'u', "
                               "but y changed when only u changed: at sample 0 of 5 \\(t = 0 "
                               "s\\), u went from \\[.*\\] to \\[.*\\] and y from"));
}

TEST(FeedthroughCheckTest, FailureSaysHowToFixTheDeclaration) {
  test::ScaledSum leaky(/*honest=*/false);
  EXPECT_THAT(CheckDirectFeedthrough(leaky),
              FailsWithMessage("goes stale.*Fix: add the input to the output's prerequisites"));
}

TEST(FeedthroughCheckTest, OverDeclaredFeedthroughIsInformationNotFailure) {
  test::ScaledSum honest(/*honest=*/true);
  const ::testing::AssertionResult result = CheckDirectFeedthrough(honest);
  ASSERT_TRUE(result);
  EXPECT_THAT(result.message(),
              HasSubstr("Information: output port 'state' declares direct feedthrough from "
                        "input port 'u' but did not change in 5 samples"));
}

TEST(FeedthroughCheckTest, UndeclaredDependenceInsideADiagramIsFoundAtItsPorts) {
  DiagramBuilder builder;
  auto* leaky = builder.AddNamedSystem("leaky", std::make_unique<test::ScaledSum>(false));
  builder.ExportInput(leaky->get_input_port(0), "command");
  builder.ExportOutput(leaky->get_output_port(0), "out");
  const std::unique_ptr<Diagram> diagram = builder.Build("wrapped");
  EXPECT_THAT(CheckDirectFeedthrough(*diagram),
              FailsWithMessage("system 'wrapped' declares that output port 'out' has no "
                               "direct feedthrough from input port 'command'"));
}

}  // namespace
}  // namespace poincare
