// System::ValidateContext(): a context of another system is refused with both systems named.
#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/framework/context.h"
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

}  // namespace
}  // namespace poincare
