// Finding leaves, numeric parameters and continuous-state elements by name
// (analysis/system_paths.h), by the rule of framework/system_names.h: full, relative, or a
// unique suffix after a '/'.
#include "poincare/analysis/system_paths.h"

#include <memory>

#include <gtest/gtest.h>

#include "poincare/framework/diagram.h"
#include "poincare/framework/diagram_builder.h"
#include "poincare/testing/matchers.h"
#include "test_systems.h"

namespace poincare {
namespace {

using poincare::testing::ThrowsWithMessage;
using test::VanDerPol;

// Two oscillators "a" and "b" in the diagram "pair"; "b" has mu = 3.
std::unique_ptr<Diagram> Pair() {
  DiagramBuilder builder;
  builder.AddNamedSystem("a", std::make_unique<VanDerPol>(1.0));
  builder.AddNamedSystem("b", std::make_unique<VanDerPol>(3.0));
  return builder.Build("pair");
}

TEST(SystemPathsTest, AParameterResolvesByItsFullAndRelativeName) {
  const std::unique_ptr<Diagram> pair = Pair();
  EXPECT_EQ(FindNumericParameter(*pair, "pair/b/mu").leaf.leaf_index, 1);
  const ParameterLocator relative = FindNumericParameter(*pair, "b/mu");
  EXPECT_EQ(relative.leaf.leaf_index, 1);
  EXPECT_EQ(relative.name, "b/mu");  // names returned are relative to the root
}

TEST(SystemPathsTest, AParameterNameSharedByTwoLeavesIsAmbiguous) {
  const std::unique_ptr<Diagram> pair = Pair();
  EXPECT_THAT([&] { FindNumericParameter(*pair, "mu"); },
              ThrowsWithMessage("FindNumericParameter\\(\\): the numeric parameter name 'mu' is "
                                "ambiguous in system 'pair': it matches 'pair/a/mu', "
                                "'pair/b/mu'"));
}

TEST(SystemPathsTest, AUniqueSuffixResolves) {
  // One oscillator in a diagram: "mu" and "x" alone name its parameter and state element.
  DiagramBuilder builder;
  builder.AddNamedSystem("only", std::make_unique<VanDerPol>(2.0));
  const std::unique_ptr<Diagram> diagram = builder.Build("one");
  const ParameterLocator mu = FindNumericParameter(*diagram, "mu");
  EXPECT_EQ(mu.name, "only/mu");
  EXPECT_EQ(mu.parameter_index, 0);
  const ContinuousStateLocator y = FindContinuousState(*diagram, "y");
  EXPECT_EQ(y.root_index, 1);
  EXPECT_EQ(y.name, "only/y");
}

TEST(SystemPathsTest, AStateElementResolvesByIndexToo) {
  const std::unique_ptr<Diagram> pair = Pair();
  // "b/x1" is b's element 1, "y": root index 2 + 1.
  const ContinuousStateLocator by_index = FindContinuousState(*pair, "b/x1");
  EXPECT_EQ(by_index.root_index, 3);
  EXPECT_EQ(by_index.name, "b/y");
}

TEST(SystemPathsTest, AnUnknownStateElementListsTheElements) {
  const std::unique_ptr<Diagram> pair = Pair();
  EXPECT_THAT([&] { FindContinuousState(*pair, "b/z"); },
              ThrowsWithMessage("FindContinuousState\\(\\): system 'pair' has no "
                                "continuous-state element named 'b/z'; its continuous-state "
                                "elements are 'pair/a/x', 'pair/a/y', 'pair/b/x', 'pair/b/y'"));
}

TEST(SystemPathsTest, ALeafRootIsNamedByTheEmptyPathAndItsName) {
  VanDerPol vdp;
  vdp.set_name("vdp");
  EXPECT_EQ(FindLeaf(vdp, "").leaf, &vdp);
  EXPECT_EQ(FindLeaf(vdp, "vdp").leaf, &vdp);
  EXPECT_THAT([&] { FindLeaf(vdp, "other"); },
              ThrowsWithMessage("FindLeaf\\(\\): system 'vdp' has no leaf system named 'other'; "
                                "its leaf systems are 'vdp'"));
}

TEST(SystemPathsTest, ASuffixInsideASegmentDoesNotResolve) {
  const std::unique_ptr<Diagram> pair = Pair();
  // "u" ends "mu" but not after a '/'.
  EXPECT_THAT([&] { FindNumericParameter(*pair, "b/u"); },
              ThrowsWithMessage("has no numeric parameter named 'b/u'"));
}

}  // namespace
}  // namespace poincare
