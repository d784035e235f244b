// SimulateSemiQuadWalk() (studies/semiquad_walk.h): the SemiQuad walking the Appendix B gait
// for 20 steps under the thesis's PID (Appendix A.3, on the joints against references in
// time, with and without the DC motors of Table 3.4) and under computed torque; what makes
// it fall; and the step-to-step cycle. Numbers measured with these options are quoted in
// docs/semiquad_gait.md ("Walking 20 steps").

#include "poincare/studies/semiquad_walk.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/testing/matchers.h"

namespace poincare {
namespace {

using diagrams::MakeSemiQuadWalkerOptions;
using diagrams::SemiQuadWalkerOptions;
using models::SemiQuadMotorTorqueLimit;
using diagrams::SemiQuadWalker;

// The tolerances of a test run: 1e-6 keeps a 20-step PID walk near 3 s of CPU; the
// deviations then agree with a 1e-8 run to 3e-2 rad/s (docs/semiquad_gait.md).
SemiQuadWalkOptions TestWalk(VirtualConstraintControlLaw law, bool motors) {
  SemiQuadWalkOptions o;
  o.walker = MakeSemiQuadWalkerOptions(law, motors);
  o.steps = 20;
  o.simulator.integrator.relative_tolerance = 1e-6;
  o.simulator.integrator.absolute_tolerance = 1e-6;
  return o;
}

void ExpectWalksTwentySteps(const SemiQuadWalkReport& r) {
  EXPECT_FALSE(r.fell) << r.message;
  EXPECT_FALSE(r.zeno);
  EXPECT_EQ(r.steps_completed, 20) << r.message;
  // The reduced dynamics' minimum is 88.08 N (phase 4, gait check); weight 135.85 N.
  EXPECT_GT(r.min_normal_force_N, 50.0);
  // The kinematic double support resets the state every step, so the deviation at the
  // phase-4 landing repeats up to the integration error (1e-6 here): growth within 5 %.
  EXPECT_LT(r.deviation_growth, 1.05);
  ASSERT_EQ(r.steps.size(), 20u);
  EXPECT_NEAR(r.steps.back().theta_deviation, r.steps.front().theta_deviation, 1e-3);
}

TEST(SemiQuadWalkTest, ThesisPidAgainstReferencesInTimeWalksTwentySteps) {
  const SemiQuadWalkReport r =
      SimulateSemiQuadWalk(TestWalk(VirtualConstraintControlLaw::kPidOnTimeReference, false));
  ExpectWalksTwentySteps(r);
  // Measured: the back foot lands 1.3e-3 rad late and 0.18 rad/s faster than the nominal
  // (0.838108, 2.51429); the PID's 800 N m/rad leaves joint errors of a few mrad.
  EXPECT_LT(std::abs(r.steps.front().theta_deviation), 5e-3);
  EXPECT_LT(std::abs(r.steps.front().theta_dot_deviation), 0.3);
  // A step: measured 1.45 cm in 3.205 s at 1e-8 and 1.62 cm in 3.184 s at 1e-6 (phase 2's
  // landing is sensitive to the joint errors); the nominal gait moves 1.862 cm.
  EXPECT_NEAR(r.step_time_sec, 3.195, 0.03);
  EXPECT_NEAR(r.step_length_m, 0.0155, 0.003);
}

TEST(SemiQuadWalkTest, ThesisPidWithDcMotorsWalksTwentySteps) {
  const SemiQuadWalkReport r =
      SimulateSemiQuadWalk(TestWalk(VirtualConstraintControlLaw::kPidOnTimeReference, true));
  EXPECT_TRUE(r.motors);
  ExpectWalksTwentySteps(r);
}

TEST(SemiQuadWalkTest, ComputedTorqueWalksTwentyStepsCloseToTheNominalGait) {
  const SemiQuadWalkReport r =
      SimulateSemiQuadWalk(TestWalk(VirtualConstraintControlLaw::kComputedTorque, false));
  ExpectWalksTwentySteps(r);
  // Phase 4 starts on its constraint at rest, so computed torque keeps y = 0 and lands at
  // the reduced dynamics' 0.838108 (gait check) to the tolerance.
  EXPECT_NEAR(r.steps.front().theta_deviation, 0.0, 1e-4);
  // The nominal step: the front foot 0.140357 m ahead of the stance foot at the phase-2
  // landing, the back foot 0.121734 m behind at the phase-4 landing (docs/semiquad_model.md).
  EXPECT_NEAR(r.step_length_m, 0.140357 - 0.121734, 2e-4);
  // I stays small along the closed loop: phase 3 and 4 start on the nominal solution.
  EXPECT_LT(r.max_abs_integral[2], 1e-6);
  EXPECT_LT(r.max_abs_integral[3], 1e-3);
}

TEST(SemiQuadWalkTest, PidWithoutTheNominalTorquesFallsInTheFirstStep) {
  SemiQuadWalkOptions o = TestWalk(VirtualConstraintControlLaw::kPidOnTimeReference, false);
  o.walker.feedforward = false;
  o.steps = 2;
  const SemiQuadWalkReport r = SimulateSemiQuadWalk(o);
  // P = 800 N m/rad must build a 0.045 rad error to hold the stance hip's 36 N m: phase 3
  // ends after 0.15 s instead of 0.46 s and the robot topples in the first step.
  EXPECT_TRUE(r.fell);
  EXPECT_LT(r.steps_completed, 2);
}

TEST(SemiQuadWalkTest, MotorTorqueLimitsOfTable34CannotHoldTheGait) {
  SemiQuadWalkOptions o = TestWalk(VirtualConstraintControlLaw::kPidOnTimeReference, true);
  o.walker.motor_torque_limit = SemiQuadMotorTorqueLimit::kTable34;
  o.steps = 1;
  const SemiQuadWalkReport r = SimulateSemiQuadWalk(o);
  // n T_max = 50 x 0.086 = 4.3 N m (knee), 50 x 0.114 = 5.7 N m (haunch), against the
  // 20 and 36 N m that the gait needs (ReducedDynamics::CalcConstrainedMotion()).
  EXPECT_TRUE(r.fell);
  EXPECT_EQ(r.steps_completed, 0);
  EXPECT_LT(r.final_time_sec, 0.5);  // measured: theta leaves phase 3's range at 0.18 s
}

TEST(SemiQuadWalkTest, StepToStepCycleOfComputedTorqueHasZeroMultipliers) {
  const auto walker = MakeSemiQuadWalker(VirtualConstraintControlLaw::kComputedTorque);
  const auto context = MakeSemiQuadWalkStartContext(*walker);
  LimitCycleFinderOptions o = MakeSemiQuadStepToStepFinderOptions(*walker);
  o.max_iterations = 5;
  const LimitCycleSummary s = FindLimitCycle(walker->get_diagram(), *context, o);
  ASSERT_TRUE(s.converged) << s.message;
  // The kinematic double support puts the robot at the phase-3 start whatever the step
  // before did: the return map is constant, so its Jacobian vanishes up to the
  // integration noise divided by the difference step.
  EXPECT_LT(s.spectral_radius, 1e-2);
  EXPECT_NEAR(s.period_sec, 3.0798, 1e-3);  // 2.58 s single support + 0.5 s double support
}

// The double support as dynamics (rear foot held, 3 dof, 4 torques) for 2 s, under
// computed torque; docs/semiquad_gait.md ("The double support as dynamics").
SemiQuadWalkOptions DynamicDoubleSupportWalk() {
  SemiQuadWalkOptions o;
  o.walker = MakeSemiQuadWalkerOptions(VirtualConstraintControlLaw::kComputedTorque);
  o.walker.plant = models::MakeSemiQuadDynamicDoubleSupportOptions();
  o.steps = 20;
  o.simulator.integrator.relative_tolerance = 1e-6;
  o.simulator.integrator.absolute_tolerance = 1e-6;
  return o;
}

TEST(SemiQuadWalkTest, DynamicDoubleSupportWalksTwentyStepsUnderComputedTorque) {
  const SemiQuadWalkReport r = SimulateSemiQuadWalk(DynamicDoubleSupportWalk());
  EXPECT_FALSE(r.fell) << r.message;
  EXPECT_EQ(r.steps_completed, 20) << r.message;
  EXPECT_EQ(r.double_support, "dynamic");
  // Measured 20.05 N on the front foot (in the double support, as the mass centre passes
  // over it), 89.9 N in phase 4.
  EXPECT_GT(r.min_normal_force_N, 15.0);
  // The rear foot pulls at the end: at rest at the phase-3 start its static load is
  // -7.5 N (the mass centre ahead of the front foot), and the braking of the
  // rest-to-rest path adds to it (measured -11.81 N).
  EXPECT_LT(r.min_rear_normal_force_N, -7.4);
  EXPECT_GT(r.min_rear_normal_force_N, -15.0);
  // 2.58 s of single support and the 2 s double support (measured 4.57907 s).
  EXPECT_NEAR(r.step_time_sec, 4.5791, 1e-3);
  EXPECT_LT(r.deviation_growth, 1.01);
}

TEST(SemiQuadWalkTest, DynamicDoubleSupportWithAUnilateralRearFootLiftsOffBeforeThePhase3Start) {
  // The rear foot may only push: it unloads 83 % of the way (measured: q1 = 0.3905 after
  // 1.385 s of 2 s), and the robot enters phase 3 short of its start and falls.
  SemiQuadWalkOptions o = DynamicDoubleSupportWalk();
  o.walker.plant.rear_contact = models::SemiQuadRearContact::kUnilateral;
  o.steps = 2;
  const SemiQuadWalkReport r = SimulateSemiQuadWalk(o);
  EXPECT_TRUE(r.fell);
  EXPECT_EQ(r.steps_completed, 1) << r.message;
  EXPECT_GE(r.min_rear_normal_force_N, -1e-6);
}

TEST(SemiQuadWalkTest, StepToStepCycleWithTheDynamicDoubleSupportHasVanishingMultipliers) {
  SemiQuadWalkerOptions options =
      MakeSemiQuadWalkerOptions(VirtualConstraintControlLaw::kComputedTorque);
  options.plant = models::MakeSemiQuadDynamicDoubleSupportOptions();
  AddSemiQuadNominalPhases(&options);
  const SemiQuadWalker walker(options);
  const auto context = MakeSemiQuadWalkStartContext(walker);
  LimitCycleFinderOptions o = MakeSemiQuadStepToStepFinderOptions(walker);
  o.max_iterations = 5;
  const LimitCycleSummary s = FindLimitCycle(walker.get_diagram(), *context, o);
  ASSERT_TRUE(s.converged) << s.message;
  // No reset now: a landing error is tracked out by the double support's PD (a double pole
  // at -20 1/s over 2 s, e^-40), so the map is contracting far below 1 (measured 6.2e-11, rounding noise).
  EXPECT_LT(s.spectral_radius, 1e-6);
  EXPECT_NEAR(s.period_sec, 4.5791, 1e-3);
}

TEST(SemiQuadWalkTest, PidAgainstReferencesInTimeNeedsTheNominalPhases) {
  // The diagram takes the nominal phases as data; without them it names the option.
  EXPECT_THAT(
      [] {
        SemiQuadWalker walker(
            MakeSemiQuadWalkerOptions(VirtualConstraintControlLaw::kPidOnTimeReference));
      },
      testing::ThrowsWithMessage("SemiQuadWalkerOptions::nominal_phases"));
}

TEST(SemiQuadWalkTest, NominalPhasesEndWhereTheGaitCheckEnds) {
  const auto walker = MakeSemiQuadWalker(VirtualConstraintControlLaw::kPidOnTimeReference);
  ASSERT_EQ(walker->nominal_phases().size(), 4u);
  // Phase 3 rests at 0.237408 and phase 1 at 2.936873 (docs/semiquad_gait.md, gait check).
  EXPECT_NEAR(walker->nominal_phases()[2].theta_end(), 0.237408, 1e-5);
  EXPECT_NEAR(walker->nominal_phases()[0].theta_end(), 2.936873, 1e-5);
}

}  // namespace
}  // namespace poincare
