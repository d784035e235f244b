// CheckSemiQuadGait() (studies/gait_check.h): the reduced dynamics of Breivik's Appendix B
// gait reproduce the thesis's phase boundaries under one reading of Table 3.1 and of the
// phase-1 start, and not under the others; the integral of motion stays zero; the normal
// force stays positive; the JSON report has the fields the command-line tool prints.
// docs/semiquad_gait.md lists every reading with its numbers.

#include "poincare/studies/gait_check.h"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/studies/json.h"
#include "poincare/systems/multibody_manipulator.h"

namespace poincare {
namespace {

using models::SemiQuadMassCentreFrom;
using ::testing::HasSubstr;

// The thesis prints the boundaries with four decimals: a match is |ours - printed| < 5e-5.
constexpr double kPrintedDigits = 5e-5;
// Appendix B: phase 4 starts where phase 3 comes to rest (B.10), phase 2 where phase 1 does
// (B.4).
constexpr double kThesisPhase3Rest = 0.2374;
constexpr double kThesisPhase1Rest = 2.9369;

// One check is four reduced simulations at 1e-12; share the default one.
const SemiQuadGaitCheck& DefaultCheck() {
  static const SemiQuadGaitCheck check = CheckSemiQuadGait();
  return check;
}

TEST(GaitCheckTest, DefaultReadingReproducesThePrintedPhaseBoundaries) {
  // Mass centres from each leg link's end nearer the platform, Table 3.1's inertias as
  // printed, phase 1 from rest at theta = 2.7900 (B.1), phase 3 from rest at 0.35 (B.7).
  const SemiQuadGaitCheck& check = DefaultCheck();
  ASSERT_EQ(check.phases.size(), 4u);
  EXPECT_EQ(check.mass_centre_reading, "body_end");
  EXPECT_EQ(check.inertia_reading, "table_as_given");
  EXPECT_EQ(check.phase1_start, "from_rest");
  const SemiQuadGaitCheckPhase& p1 = check.phases[0];
  const SemiQuadGaitCheckPhase& p3 = check.phases[2];
  EXPECT_EQ(p1.ending, "rest");
  EXPECT_EQ(p3.ending, "rest");
  EXPECT_NEAR(p3.theta_end, kThesisPhase3Rest, kPrintedDigits);  // measured 0.237408
  EXPECT_NEAR(p1.theta_end, kThesisPhase1Rest, kPrintedDigits);  // measured 2.936873
  EXPECT_NEAR(p1.theta_start, 2.79, 0.0);
  EXPECT_NEAR(p3.theta_start, 0.35, 0.0);
  EXPECT_NEAR(p1.thetadot_end, 0.0, 1e-9);
  // The swing phases end at the foot contact (3.4) next to the printed theta_end: 2.7000
  // (B.5) and 0.8376 (B.11); measured 2.700036 and 0.838108. The data's foot heights there
  // are -8.1e-7 m and 1.16e-5 m and the foot meets the ground at a shallow angle, so
  // contact and theta_end differ by up to 6e-4 rad.
  EXPECT_EQ(check.phases[1].ending, "switching surface");
  EXPECT_EQ(check.phases[3].ending, "switching surface");
  EXPECT_NEAR(check.phases[1].theta_end, 2.7, 1e-3);
  EXPECT_NEAR(check.phases[3].theta_end, 0.8376, 1e-3);
  EXPECT_TRUE(check.ok) << check.message;
}

TEST(GaitCheckTest, IntegralOfMotionStaysZeroAndNormalForceStaysPositive) {
  const SemiQuadGaitCheck& check = DefaultCheck();
  double min_normal = 1e300;
  for (const SemiQuadGaitCheckPhase& p : check.phases) {
    EXPECT_LT(p.max_abs_integral, 1e-9) << "phase " << p.phase;  // the brief's bound
    EXPECT_GT(p.min_normal_force, 0.0) << "phase " << p.phase;
    EXPECT_LT(p.max_abs_friction_ratio, 1.0) << "phase " << p.phase;
    EXPECT_TRUE(p.feasible) << "phase " << p.phase;
    min_normal = std::min(min_normal, p.min_normal_force);
  }
  // The robot weighs 13.848 kg x 9.81 = 135.85 N (Table 3.1). The smallest normal force is
  // in phase 4, as the swing leg is thrown forward: measured 88.08 N (a regression value
  // of this implementation, not a number of the thesis, which plots but does not print it).
  EXPECT_NEAR(check.phases[3].min_normal_force, min_normal, 0.0);
  EXPECT_NEAR(min_normal, 88.08, 0.05);
  EXPECT_LT(min_normal, 135.85);
}

TEST(GaitCheckTest, ProximalMassCentresDoNotReproducePhaseThree) {
  // s_i from each link's proximal joint in chain order (the serial-chain convention):
  // phase 3 swings on to theta = -0.0062 before it comes to rest.
  SemiQuadGaitCheckOptions options;
  options.model.mass_centre_from = SemiQuadMassCentreFrom::kProximalEnd;
  const SemiQuadGaitCheck check = CheckSemiQuadGait(options);
  EXPECT_EQ(check.phases[2].ending, "rest");
  EXPECT_NEAR(check.phases[2].theta_end, -0.0062, 1e-3);
  EXPECT_GT(std::abs(check.phases[2].theta_end - kThesisPhase3Rest), 0.2);
  EXPECT_FALSE(check.ok);
}

TEST(GaitCheckTest, ReadingsWithAlphaCrossingZeroFail) {
  // s_i from the distal end, or from each leg link's foot end: alpha of phase 3 vanishes
  // (at theta = 0.134 and 0.303) before any rest, and the reduced dynamics are singular.
  for (const SemiQuadMassCentreFrom from :
       {SemiQuadMassCentreFrom::kDistalEnd, SemiQuadMassCentreFrom::kFootEnd}) {
    SemiQuadGaitCheckOptions options;
    options.model.mass_centre_from = from;
    const SemiQuadGaitCheck check = CheckSemiQuadGait(options);
    EXPECT_EQ(check.phases[2].ending, "failed") << to_string(from);
    EXPECT_FALSE(check.ok);
  }
}

TEST(GaitCheckTest, RotorInertiaReadingsMissTheFourthDigit) {
  // With the makers' inertias plus n^2 J_m lumped in the links, or minus it (rotors at the
  // joints), phase 3 rests at 0.237818 and 0.237091: the fourth digit differs.
  SemiQuadGaitCheckOptions plus;
  plus.model.inertia_includes_rotor = false;
  const SemiQuadGaitCheck p = CheckSemiQuadGait(plus);
  EXPECT_NEAR(p.phases[2].theta_end, 0.237818, 5e-6);
  EXPECT_GT(std::abs(p.phases[2].theta_end - kThesisPhase3Rest), kPrintedDigits);
  EXPECT_NEAR(p.phases[0].theta_end, 2.940092, 5e-6);
  SemiQuadGaitCheckOptions minus;
  minus.model.rotor_as_joint_inertia = true;
  const SemiQuadGaitCheck m = CheckSemiQuadGait(minus);
  EXPECT_NEAR(m.phases[2].theta_end, 0.237091, 5e-6);
  EXPECT_GT(std::abs(m.phases[2].theta_end - kThesisPhase3Rest), kPrintedDigits);
  // Rotor inertia at the joints on top of the printed inertias does not enter (2.5): the
  // rotor's kinetic energy n^2 J_m q_i'^2 / 2 has no q1' term, so B_perp = e_1^T sees
  // none of it, and the boundaries are those of the default.
  SemiQuadGaitCheckOptions joint;
  joint.model.inertia_includes_rotor = false;
  joint.model.rotor_as_joint_inertia = true;
  const SemiQuadGaitCheck j = CheckSemiQuadGait(joint);
  EXPECT_NEAR(j.phases[2].theta_end, DefaultCheck().phases[2].theta_end, 1e-12);
  EXPECT_NEAR(j.phases[0].theta_end, DefaultCheck().phases[0].theta_end, 1e-12);
}

TEST(GaitCheckTest, OtherPhaseOneStartsDoNotReproduceTwoPointNineThreeSixNine) {
  // Measured (docs/semiquad_gait.md): from rest at the relabelled phase-4 end
  // (theta = 2.790076) 2.936812; carried velocity through (3.7), theta' = 0.3376,
  // 2.950100; a passive rigid impact, theta' = 0.8061, 2.993446; an impact onto the
  // constraint, theta' = 8.888, runs into alpha = 0 (fails).
  struct Case {
    SemiQuadPhase1Start start;
    bool at_appendix_b_theta;
    double theta_end;  // measured, or NAN for a failure
  };
  for (const Case& c : {Case{SemiQuadPhase1Start::kFromRest, false, 2.936812},
                        Case{SemiQuadPhase1Start::kCarriedVelocity, true, 2.950100},
                        Case{SemiQuadPhase1Start::kRigidImpactPassiveJoints, true, 2.993446},
                        Case{SemiQuadPhase1Start::kRigidImpactOnConstraint, true, NAN}}) {
    SemiQuadGaitCheckOptions options;
    options.phase1_start = c.start;
    options.phase1_starts_at_appendix_b_theta = c.at_appendix_b_theta;
    const SemiQuadGaitCheck check = CheckSemiQuadGait(options);
    const SemiQuadGaitCheckPhase& p1 = check.phases[0];
    if (std::isnan(c.theta_end)) {
      EXPECT_EQ(p1.ending, "failed") << to_string(c.start);
      continue;
    }
    EXPECT_EQ(p1.ending, "rest") << to_string(c.start);
    EXPECT_NEAR(p1.theta_end, c.theta_end, 5e-6) << to_string(c.start);
    EXPECT_GT(std::abs(p1.theta_end - kThesisPhase1Rest), kPrintedDigits) << to_string(c.start);
  }
}

// The Appendix B data in model coordinates under a reading of the angles: 0, the model's
// (q2..q5 relative, counter-clockwise); 1, relative with the opposite sign; 2, absolute
// link angles; 3, the mirror image (theta -> pi - theta, every relative angle negated).
VirtualConstraint MakeReadingConstraint(const models::SemiQuadGaitPhase& p, int reading) {
  std::vector<ConstraintCurve> curves;
  const double flip = reading == 3 ? std::numbers::pi : 0.0;
  const double tb = reading == 3 ? flip - p.theta_begin_rad : p.theta_begin_rad;
  const double te = reading == 3 ? flip - p.theta_end_rad : p.theta_end_rad;
  for (int i = 0; i < 4; ++i) {
    double b = p.phi_begin_rad[i], e = p.phi_end_rad[i];
    if (reading == 1 || reading == 3) {
      b = -b;
      e = -e;
    }
    if (reading == 2) {  // relative = absolute minus the previous link's absolute angle
      b -= i == 0 ? p.theta_begin_rad : p.phi_begin_rad[i - 1];
      e -= i == 0 ? p.theta_end_rad : p.phi_end_rad[i - 1];
    }
    curves.push_back(ConstraintCurve::Linear(tb, te, b, e));
  }
  return VirtualConstraint::MakeWithThetaCoordinate(5, 0, std::move(curves));
}

TEST(GaitCheckTest, OtherAngleConventionsFailAndTheMirrorImageIsTheSame) {
  const MultibodyModel model(
      models::MakeSemiQuadDescription({.mass_centre_from = SemiQuadMassCentreFrom::kBodyEnd}));
  const ManipulatorDynamics plant =
      MakeMultibodyManipulatorDynamics(model, {"q2", "q3", "q4", "q5"});
  const models::SemiQuadGaitPhase& p3 = models::GetSemiQuadGaitPhase(3);
  const models::SemiQuadGaitPhase& p4 = models::GetSemiQuadGaitPhase(4);
  double rest[4], foot[4];
  for (int reading = 0; reading < 4; ++reading) {
    const ReducedDynamics reduced(plant, MakeReadingConstraint(p3, reading));
    const double start = reading == 3 ? std::numbers::pi - 0.35 : 0.35;
    const ReducedTrajectory t = SimulateReducedDynamics(reduced, start, 0.0);
    ASSERT_EQ(t.ending, ReducedTrajectory::Ending::kRest) << reading;
    rest[reading] = reading == 3 ? std::numbers::pi - t.theta_end : t.theta_end;
    Eigen::VectorXd q;
    MakeReadingConstraint(p4, reading)
        .CalcConfiguration(reading == 3 ? std::numbers::pi - 0.8376 : 0.8376, &q, nullptr, nullptr);
    foot[reading] = models::CalcSemiQuadSwingFootHeight(q);
  }
  EXPECT_NEAR(rest[0], kThesisPhase3Rest, kPrintedDigits);
  EXPECT_NEAR(foot[0], 0.0, 2e-5);  // the data's 1.16e-5 m
  // Measured: negated relative angles rest at -0.1118 with the phase-4 foot 0.121 m below
  // the ground; absolute angles at -9.70 with the foot 0.811 m above it.
  EXPECT_NEAR(rest[1], -0.1118, 1e-4);
  EXPECT_NEAR(foot[1], -0.1211, 1e-4);
  EXPECT_NEAR(rest[2], -9.6956, 1e-4);
  EXPECT_NEAR(foot[2], 0.8107, 1e-4);
  // The mirror image has the same dynamics (gravity is symmetric under x -> -x).
  EXPECT_NEAR(rest[3], rest[0], 1e-9);
  EXPECT_NEAR(foot[3], foot[0], 1e-15);
}

TEST(GaitCheckTest, JsonHasTheCommandLineFields) {
  const std::string json = DumpJson(nlohmann::ordered_json(DefaultCheck()));
  for (const char* key : {"\"phase\":", "\"theta_start\":", "\"thetadot_start\":",
                          "\"theta_end\":", "\"thetadot_end\":", "\"duration\":",
                          "\"min_normal_force\":", "\"max_abs_integral\":", "\"phases\":",
                          "\"mass_centre\":\"body_end\"", "\"phase1_start\":\"from_rest\"",
                          "\"ok\":true"}) {
    EXPECT_THAT(json, HasSubstr(key));
  }
  EXPECT_THAT(DefaultCheck().FormatTable(), HasSubstr("rest"));
}

TEST(GaitCheckTest, RejectsNegativeFrictionCoefficient) {
  SemiQuadGaitCheckOptions options;
  options.friction_coefficient = -0.1;
  EXPECT_THAT([&] { CheckSemiQuadGait(options); },
              ::testing::ThrowsMessage<std::logic_error>(HasSubstr("expected mu >= 0")));
}

}  // namespace
}  // namespace poincare
