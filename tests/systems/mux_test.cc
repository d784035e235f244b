// Mux: concatenation of its inputs, feedthrough and errors.
#include "poincare/systems/mux.h"

#include <gtest/gtest.h>

#include "poincare/framework/context.h"
#include "poincare/testing/matchers.h"

namespace poincare {
namespace {

using poincare::testing::IsNear;
using poincare::testing::ThrowsWithMessage;

TEST(MuxTest, StacksInputsInPortOrder) {
  const Mux mux({2, 1, 3});
  ASSERT_EQ(mux.output_port().size(), 6);
  auto context = mux.CreateDefaultContext();
  context->FixInputPortValue(0, Eigen::Vector2d(1.0, 2.0));
  context->FixInputPortValue(1, Eigen::VectorXd::Constant(1, 3.0));
  context->FixInputPortValue(2, Eigen::Vector3d(4.0, 5.0, 6.0));
  Eigen::VectorXd expected(6);
  expected << 1.0, 2.0, 3.0, 4.0, 5.0, 6.0;
  EXPECT_THAT(mux.output_port().Eval(*context), IsNear(expected, 0.0));
}

TEST(MuxTest, StacksOneToFiveScalarInputsInPortOrder) {
  // One to four scalars have copies unrolled for their count, five the general loop.
  for (int n = 1; n <= 5; ++n) {
    const Mux mux(std::vector<int>(n, 1));
    auto context = mux.CreateDefaultContext();
    Eigen::VectorXd expected(n);
    for (int i = 0; i < n; ++i) {
      expected[i] = 1.5 * i - 2.0;
      context->FixInputPortValue(i, Eigen::VectorXd::Constant(1, expected[i]));
    }
    EXPECT_THAT(mux.output_port().Eval(*context), IsNear(expected, 0.0)) << n << " inputs";
  }
}

TEST(MuxTest, InputsHaveTheGivenSizes) {
  const Mux mux({2, 1});
  EXPECT_EQ(mux.input_port(0).size(), 2);
  EXPECT_EQ(mux.input_port(1).size(), 1);
  EXPECT_EQ(mux.input_port(1).get_name(), "u1");
}

TEST(MuxTest, OutputDependsDirectlyOnEveryInput) {
  const Mux mux({1, 1});
  EXPECT_TRUE(mux.HasDirectFeedthrough(0, 0));
  EXPECT_TRUE(mux.HasDirectFeedthrough(1, 0));
}

TEST(MuxTest, RejectsNoInputs) {
  EXPECT_THAT([] { Mux({}); }, ThrowsWithMessage("Mux::Mux\\(\\): input_sizes is empty"));
}

TEST(MuxTest, RejectsSizeBelowOneAndNamesTheInput) {
  EXPECT_THAT([] { Mux({2, 0}); },
              ThrowsWithMessage("Mux::Mux\\(\\): input_sizes\\[1\\] is 0; expected at least 1"));
}

}  // namespace
}  // namespace poincare
