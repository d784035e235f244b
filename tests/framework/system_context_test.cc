// System::ValidateContext(): a context of another system is refused with both systems named;
// a context's checks on the indices it is given.
#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/framework/context.h"
#include "poincare/framework/diagram_builder.h"
#include "test_systems.h"

namespace poincare {
namespace {

using ::testing::HasSubstr;

TEST(SystemContextTest, AContextOfAnotherSystemWithTheSameNameSaysTheyAreTwoSystems) {
  test::TestIntegrator a(1), b(1);
  a.set_name("world");
  b.set_name("world");
  const std::unique_ptr<Context> context = b.CreateDefaultContext();
  try {
    a.ValidateContext(*context, "Test()");
    FAIL() << "no exception";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("Test(): the context belongs to system 'world', not to "
                                    "system 'world' (another system of the same path: two "
                                    "different systems are both named 'world'"));
  }
  test::TestIntegrator c(1);
  c.set_name("moon");
  try {
    c.ValidateContext(*context, "Test()");
    FAIL() << "no exception";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("belongs to system 'world', not to system 'moon'. For"));
  }
}

TEST(SystemContextTest, EvalOutputOfTheOtherKindSaysWhichToUse) {
  test::TestStringSource source;
  source.set_name("words");
  const std::unique_ptr<Context> context = source.CreateDefaultContext();
  try {
    context->EvalVectorOutput(0);
    FAIL() << "no exception";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("Context::EvalVectorOutput(): output port"));
    EXPECT_THAT(e.what(), HasSubstr("(index 0) holds abstract values; use EvalAbstractOutput()"));
  }
  test::TestConstant constant(Eigen::VectorXd::Ones(1));
  const std::unique_ptr<Context> vector_context = constant.CreateDefaultContext();
  try {
    vector_context->EvalAbstractOutput(0);
    FAIL() << "no exception";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("(index 0) holds vectors; use EvalVectorOutput()"));
  }
}

TEST(SystemContextTest, EvalOutputOfAnIndexOutOfRangeNamesTheSystemAndItsOutputs) {
  test::TestConstant leaf(Eigen::VectorXd::Ones(2));
  leaf.set_name("source");
  const std::unique_ptr<Context> context = leaf.CreateDefaultContext();
  EXPECT_EQ(context->EvalVectorOutput(0), Eigen::VectorXd::Ones(2));
  for (const int index : {-1, 1}) {
    try {
      context->EvalVectorOutput(index);
      FAIL() << "no exception for index " << index;
    } catch (const std::exception& e) {
      EXPECT_THAT(e.what(), HasSubstr("system 'source' has 1 output ports, so index " +
                                      std::to_string(index) + " is out of range; its outputs "
                                      "are 'y'"));
    }
  }
  DiagramBuilder builder;
  builder.ExportOutput(builder.AddNamedSystem("c", std::make_unique<test::TestConstant>(
                                                       Eigen::VectorXd::Ones(1)))
                           ->get_output_port(0),
                       "out");
  auto diagram = builder.Build("d");
  const std::unique_ptr<Context> diagram_context = diagram->CreateDefaultContext();
  try {
    diagram_context->EvalAbstractOutput(3);
    FAIL() << "no exception";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("system 'd' has 1 output ports, so index 3 is out of range"));
  }
}

// A leaf whose default state follows from its parameter: x = 2 k, written by
// AdjustDefaultContext() after the declared defaults (x = 0, k = 1.5).
class StateFromParameter final : public LeafSystem {
 public:
  StateFromParameter() {
    DeclareContinuousState(1);
    DeclareNumericParameter("k", Eigen::VectorXd::Constant(1, 1.5));
  }

 private:
  void AdjustDefaultContext(LeafContext* context) const final {
    context->SetContinuousState(2.0 * context->get_numeric_parameter(0));
  }
  void DoCalcTimeDerivatives(const LeafContext&, DerivativeOutput* xdot) const final {
    xdot->setZero();
  }
};

TEST(SystemContextTest, AdjustDefaultContextRunsAfterTheDefaultsAreWritten) {
  const StateFromParameter system;
  const std::unique_ptr<Context> context = system.CreateDefaultContext();
  EXPECT_EQ(context->get_continuous_state_vector()[0], 3.0);  // 2 * 1.5
  // SetDefaultContext() writes the defaults again (k back to 1.5), then adjusts.
  auto& leaf = static_cast<LeafContext&>(*context);
  leaf.SetNumericParameter(0, Eigen::VectorXd::Constant(1, 4.0));
  leaf.SetContinuousState(Eigen::VectorXd::Constant(1, -1.0));
  system.SetDefaultContext(context.get());
  EXPECT_EQ(context->get_continuous_state_vector()[0], 3.0);
  // The system's own defaults are not changed by the hook.
  EXPECT_EQ(system.default_continuous_state()[0], 0.0);
}

}  // namespace
}  // namespace poincare
