// The one module for names (system_names.h): joining, the resolution rule (full name,
// relative name, unique suffix on a segment boundary), and its two errors; and the Simulator
// resolving guard names by it.
#include "poincare/framework/system_names.h"

#include <memory>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/simulator.h"
#include "poincare/testing/matchers.h"
#include "test_systems.h"

namespace poincare {
namespace {

using poincare::testing::ThrowsWithMessage;
using ::testing::ElementsAre;

TEST(JoinSystemPathTest, JoinsWithASlashAndDropsAnEmptyPath) {
  EXPECT_EQ(JoinSystemPath("coupled_hoppers/hopper1", "omega"), "coupled_hoppers/hopper1/omega");
  EXPECT_EQ(JoinSystemPath("", "omega"), "omega");
}

TEST(GetRelativeNameTest, DropsTheRootsPathOnASegmentBoundaryOnly) {
  EXPECT_EQ(GetRelativeName("root/hopper1/omega", "root"), "hopper1/omega");
  EXPECT_EQ(GetRelativeName("root", "root"), "");
  // "rootless/x" is not inside "root": the prefix must end at a '/'.
  EXPECT_EQ(GetRelativeName("rootless/x", "root"), "rootless/x");
}

// The items of a root "r" with leaves "a" and "b", each with a guard "floor", and a leaf "bc"
// with a guard "c".
const std::vector<std::string> kNames = {"r/a/floor", "r/b/floor", "r/bc/c"};

TEST(LookUpSystemNameTest, TheFullNameMatches) {
  EXPECT_EQ(LookUpSystemName(kNames, "r", "r/b/floor").index, 1);
}

TEST(LookUpSystemNameTest, TheNameRelativeToTheRootMatches) {
  EXPECT_EQ(LookUpSystemName(kNames, "r", "b/floor").index, 1);
}

TEST(LookUpSystemNameTest, AUniqueSuffixAfterASlashMatches) {
  EXPECT_EQ(LookUpSystemName(kNames, "r", "c").index, 2);
  EXPECT_EQ(LookUpSystemName(kNames, "r", "bc/c").index, 2);
}

TEST(LookUpSystemNameTest, ASuffixInsideASegmentDoesNotMatch) {
  // "c" is a suffix of "r/bc" but not after a '/'; "loor" of "floor" likewise.
  const std::vector<std::string> names = {"r/bc"};
  EXPECT_FALSE(LookUpSystemName(names, "r", "c").matches_any());
  EXPECT_FALSE(LookUpSystemName(kNames, "r", "loor").matches_any());
}

TEST(LookUpSystemNameTest, ASuffixOfSeveralIsAmbiguousWithItsCandidates) {
  const NameLookup lookup = LookUpSystemName(kNames, "r", "floor");
  EXPECT_FALSE(lookup.found());
  EXPECT_TRUE(lookup.ambiguous());
  EXPECT_THAT(lookup.candidates, ElementsAre(0, 1));
}

TEST(LookUpSystemNameTest, AnExactOrRelativeNameWinsOverLongerSuffixMatches) {
  // "x/p" is the relative name of r/x/p and a suffix of r/y/x/p: it names the first.
  const std::vector<std::string> names = {"r/y/x/p", "r/x/p"};
  EXPECT_EQ(LookUpSystemName(names, "r", "x/p").index, 1);
}

TEST(LookUpSystemNameTest, TheEmptyNameNamesOnlyTheRootItself) {
  EXPECT_FALSE(LookUpSystemName(kNames, "r", "").matches_any());
  // A leaf root's own entry (its relative name is empty).
  const std::vector<std::string> leaf_root = {"pendulum"};
  EXPECT_EQ(LookUpSystemName(leaf_root, "pendulum", "").index, 0);
}

TEST(ResolveSystemNameTest, NotFoundListsEveryName) {
  EXPECT_THAT([&] { ResolveSystemName(kNames, {"F()", "r", "guard"}, "ceiling"); },
              ThrowsWithMessage("F\\(\\): system 'r' has no guard named 'ceiling'; its guards are "
                                "'r/a/floor', 'r/b/floor', 'r/bc/c'. Give the full name"));
}

TEST(ResolveSystemNameTest, AmbiguousListsTheCandidates) {
  EXPECT_THAT([&] { ResolveSystemName(kNames, {"F()", "r", "guard"}, "floor"); },
              ThrowsWithMessage("F\\(\\): the guard name 'floor' is ambiguous in system 'r': it "
                                "matches 'r/a/floor', 'r/b/floor'; give more of the system path."));
}

TEST(ResolveSystemNameTest, AnEmptyListSaysNone) {
  EXPECT_THAT([&] { ResolveSystemName({}, {"F()", "r", "guard"}, "floor"); },
              ThrowsWithMessage("its guards are \\(none\\)"));
}

std::unique_ptr<Diagram> TwoBalls() {
  DiagramBuilder builder;
  builder.AddNamedSystem("left", std::make_unique<test::Ball>(1.0, 1.0));
  builder.AddNamedSystem("right", std::make_unique<test::Ball>(1.0, 2.0));
  return builder.Build("balls");
}

TEST(SimulatorNamesTest, StopAtGuardSaysWhichGuardsAnAmbiguousNameMatches) {
  const std::unique_ptr<Diagram> balls = TwoBalls();
  Simulator simulator(*balls);
  EXPECT_THAT([&] { simulator.StopAtGuard("floor"); },
              ThrowsWithMessage("Simulator::StopAtGuard\\(\\): the guard name 'floor' is ambiguous "
                                "in system 'balls': it matches 'balls/left/floor', "
                                "'balls/right/floor'"));
}

TEST(SimulatorNamesTest, GuardsResolveByFullRelativeAndSuffixNames) {
  const std::unique_ptr<Diagram> balls = TwoBalls();
  Simulator simulator(*balls);
  EXPECT_EQ(simulator.FindGuardSlot("balls/right/floor"), 1);
  EXPECT_EQ(simulator.FindGuardSlot("right/floor"), 1);
  EXPECT_EQ(simulator.FindGuardSlot("floor"), -1);  // ambiguous
  EXPECT_EQ(simulator.FindGuardSlot("t/floor"), -1);  // "right" is one segment
}

TEST(SimulatorNamesTest, EventLogFilterKeepsEveryGuardTheNameMatches) {
  const std::unique_ptr<Diagram> balls = TwoBalls();
  SimulatorOptions options = test::TightOptions();
  options.record_events = true;
  Simulator simulator(*balls, options);
  // The left ball (dropped from 1 m) lands at sqrt(2 / 9.81) = 0.452 s, the right one (2 m)
  // at 0.639 s: by 0.7 s each has landed once.
  simulator.AdvanceTo(0.7);
  EXPECT_EQ(simulator.get_event_log().Filter("floor").size(), 2u);
  EXPECT_EQ(simulator.get_event_log().Filter("left/floor").size(), 1u);
  EXPECT_EQ(simulator.get_event_log().Filter("balls/right/floor").size(), 1u);
  EXPECT_EQ(simulator.get_event_log().Filter("oor").size(), 0u);
}

}  // namespace
}  // namespace poincare
