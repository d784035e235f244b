// Every seed diagram simulates to the same bits with caching on and off: the declared
// prerequisites of their outputs and cache entries are complete.
#include <gtest/gtest.h>

#include "poincare/diagrams/coupled_hoppers.h"
#include "poincare/diagrams/semiquad_walker.h"
#include "poincare/diagrams/two_ball_juggler.h"
#include "poincare/framework/diagram_builder.h"
#include "poincare/models/vertical_hopper.h"
#include "poincare/systems/constant.h"
#include "poincare/testing/consistency_checks.h"

namespace poincare {
namespace {

TEST(CachingConsistencyTest, CoupledHoppersAgreeWithoutCaching) {
  const diagrams::CoupledHoppers hoppers;
  const auto context = hoppers.get_diagram().CreateDefaultContext();
  testing::CachingCheckOptions options;
  options.duration_sec = 10.0;  // about three hops of each hopper (T = 3.297 s)
  EXPECT_TRUE(testing::CheckSameResultsWithoutCaching(hoppers.get_diagram(), *context, options));
}

TEST(CachingConsistencyTest, TwoBallJugglerAgreesWithoutCaching) {
  const diagrams::TwoBallJuggler juggler;
  const auto context = juggler.get_diagram().CreateDefaultContext();
  testing::CachingCheckOptions options;
  options.duration_sec = 5.0;
  EXPECT_TRUE(testing::CheckSameResultsWithoutCaching(juggler.get_diagram(), *context, options));
}

TEST(CachingConsistencyTest, SingleHopperAgreesWithoutCaching) {
  // The command-line tool's single-hopper diagram: a hopper and its constant set-point.
  DiagramBuilder builder;
  auto* hopper = builder.AddNamedSystem("hopper", std::make_unique<models::VerticalHopper>());
  hopper->set_default_state({.height = 1.0, .velocity = 0.0, .set_point = -2.0});
  auto* set_point = builder.AddNamedSystem("set_point", std::make_unique<Constant>(-2.0));
  builder.Connect(set_point->output_port(), hopper->set_point_input_port());
  const auto diagram = builder.Build("single_hopper");
  const auto context = diagram->CreateDefaultContext();
  testing::CachingCheckOptions options;
  options.duration_sec = 10.0;
  EXPECT_TRUE(testing::CheckSameResultsWithoutCaching(*diagram, *context, options));
}

TEST(CachingConsistencyTest, SemiQuadWalkerAgreesWithoutCaching) {
  const diagrams::SemiQuadWalker walker;
  auto context = walker.get_diagram().CreateDefaultContext();
  walker.SetStateOnConstraint(context.get(), 3, 0.35, 0.0);  // (B.7), from rest
  testing::CachingCheckOptions options;
  options.duration_sec = 1.5;  // phase 3 and its switch to phase 4
  options.simulator.integrator.relative_tolerance = 1e-10;  // the walker's own tests' setting
  options.simulator.integrator.absolute_tolerance = 1e-10;
  EXPECT_TRUE(testing::CheckSameResultsWithoutCaching(walker.get_diagram(), *context, options));
}

}  // namespace
}  // namespace poincare
