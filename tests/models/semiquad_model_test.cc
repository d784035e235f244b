// Tests of the SemiQuad model (models/semiquad_model.h) and of the Appendix B gait
// (models/semiquad_gait.h) of Breivik's thesis: kinematics at the phase ends, the
// relabelling maps (3.5)-(3.7), the step length, the readings of Table 3.1, the shipped
// URDF, the swing foot's closed-form kinematics and the model as ManipulatorDynamics.

#include "poincare/models/semiquad_model.h"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/models/semiquad_gait.h"

namespace poincare::models {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// The data of Appendix B have 3 or 4 decimals, i.e. a rounding of up to 5e-4 rad in one
// angle. A foot position sums five links (0.15 to 0.45 m) whose absolute angles add up to
// five such roundings, so |error| <= 5 x 5e-4 x 0.45 m ~ 1e-3 m in the worst case.
constexpr double kFootDataTolerance = 1e-3;  // [m]

SemiQuadVector Configuration(int phase_number, bool at_end) {
  const SemiQuadGaitPhase& phase = GetSemiQuadGaitPhase(phase_number);
  SemiQuadVector q;
  CalcSemiQuadGaitConfiguration(phase, at_end ? phase.theta_end_rad : phase.theta_begin_rad, &q);
  return q;
}

// The swing foot in the world, by the multibody model (Simbody), as (x, z) [m].
Eigen::Vector2d SwingFootByModel(const MultibodyModel& model, const SemiQuadVector& q) {
  const auto ws = model.MakeWorkspace();
  Eigen::Vector3d p_W;
  model.CalcPointPositionInWorld(ws.get(), q, kSemiQuadSwingFootFrame, Eigen::Vector3d::Zero(),
                                 &p_W);
  EXPECT_NEAR(p_W.y(), 0.0, 1e-15);  // planar: the motion stays in the x-z plane
  return Eigen::Vector2d(p_W.x(), p_W.z());
}

const SemiQuadMassCentreFrom kAllMassCentreReadings[] = {
    SemiQuadMassCentreFrom::kProximalEnd, SemiQuadMassCentreFrom::kDistalEnd,
    SemiQuadMassCentreFrom::kFootEnd, SemiQuadMassCentreFrom::kBodyEnd};

// ---------------------------------------------------------------------------------------
// The swing foot at the phase ends.

TEST(SemiQuadModelTest, SwingFootIsOnGroundAtEndOfPhase2UnderEveryReading) {
  const SemiQuadVector q = Configuration(2, true);  // theta = 2.7, (B.5)-(B.6)
  for (const SemiQuadMassCentreFrom from : kAllMassCentreReadings) {
    for (const bool includes_rotor : {true, false}) {
      const MultibodyModel model(MakeSemiQuadDescription(
          {.mass_centre_from = from, .inertia_includes_rotor = includes_rotor}));
      // Measured: z = -8.1e-7 m. Kinematics do not depend on the mass readings.
      EXPECT_NEAR(SwingFootByModel(model, q).y(), 0.0, kFootDataTolerance);
    }
  }
  EXPECT_NEAR(CalcSemiQuadSwingFootHeight(q), 0.0, kFootDataTolerance);  // (3.4)
}

TEST(SemiQuadModelTest, SwingFootIsOnGroundAtEndOfPhase4UnderEveryReading) {
  const SemiQuadVector q = Configuration(4, true);  // theta = 0.8376, (B.11)-(B.12)
  for (const SemiQuadMassCentreFrom from : kAllMassCentreReadings) {
    const MultibodyModel model(MakeSemiQuadDescription({.mass_centre_from = from}));
    EXPECT_NEAR(SwingFootByModel(model, q).y(), 0.0, kFootDataTolerance);  // measured 1.16e-5 m
  }
  EXPECT_NEAR(CalcSemiQuadSwingFootHeight(q), 0.0, kFootDataTolerance);
}

TEST(SemiQuadModelTest, ClosedFormKinematicsAgreeWithMultibodyModel) {
  const MultibodyModel model(MakeSemiQuadDescription());
  for (int phase = 1; phase <= 4; ++phase) {
    for (const bool at_end : {false, true}) {
      const SemiQuadVector q = Configuration(phase, at_end);
      Eigen::Matrix<double, 2, 6> P;
      CalcSemiQuadJointPositions(q, &P);
      EXPECT_LT((SwingFootByModel(model, q) - P.col(5)).norm(), 1e-15);
      EXPECT_NEAR(CalcSemiQuadSwingFootHeight(q), P(1, 5), 1e-16);
    }
  }
}

TEST(SemiQuadModelTest, FootIsNotOnGroundIfAnglesWereAbsoluteOrLiteral) {
  // The conventions that the data rule out (foot heights with q2..q5 read otherwise).
  const SemiQuadVector q = Configuration(2, true);
  double absolute = 0.0;  // q_i as absolute angles: sum l_i sin(q_i)
  double literal = 0.0;   // (3.2) as printed: P_5y = (sum_j l_j) sin(sum_k theta_k)
  for (int i = 0; i < 5; ++i) {
    absolute += kSemiQuadTable31[i].length_m * std::sin(q[i]);
    literal += kSemiQuadTable31[i].length_m;
  }
  literal *= std::sin(q.sum());
  EXPECT_GT(std::abs(absolute), 0.3);  // measured -0.445 m
  EXPECT_GT(std::abs(literal), 0.3);   // measured -0.568 m
}

// ---------------------------------------------------------------------------------------
// Relabelling at the impacts.

TEST(SemiQuadModelTest, Phase4EndRelabelledIsPhase1Start) {
  SemiQuadVector q_plus;
  CalcSemiQuadRelabelling(Configuration(4, true), SemiQuadImpact::kPhase4To1, &q_plus);
  // theta+ = 0.8376 + 1.194 + 1.4 + 2.4 + 0.1 - pi = 2.7900073; the sum of five
  // four-decimal values carries up to 2.5e-4 of rounding; q2+..q5+ are exact copies.
  const SemiQuadVector expected = Configuration(1, false);  // (B.1), (B.3)
  EXPECT_NEAR(q_plus[0], expected[0], 2.5e-4);
  for (int i = 1; i < 5; ++i) EXPECT_NEAR(q_plus[i], expected[i], 1e-12) << "q" << i + 1;
}

TEST(SemiQuadModelTest, Phase2EndRelabelledIsNotPhase3StartBecauseOfDoubleSupport) {
  SemiQuadVector q_plus;
  CalcSemiQuadRelabelling(Configuration(2, true), SemiQuadImpact::kPhase2To3, &q_plus);
  const SemiQuadVector phase3 = Configuration(3, false);  // (B.7), (B.9)
  // F^(2.3) gives (0.5711, 1.3705, 1.3, 2.2, 0.4); phase 3 starts at
  // (0.35, 0.1, 2.4, 1.3, 1.245): the robot reconfigures on both feet in between.
  const SemiQuadVector expected_difference =
      (SemiQuadVector() << 0.2211, 1.2705, -1.1, 0.9, -0.845).finished();
  EXPECT_LT((q_plus - phase3 - expected_difference).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(SemiQuadModelTest, DoubleSupportKeepsTheFeetWherePhase2Put) {
  // Both configurations have the same distance between the feet: phase 2 ends with the
  // front foot 0.14036 m ahead; phase 3 starts (from the front foot) with the back foot
  // 0.14039 m behind, and 2.8 mm above the ground.
  Eigen::Matrix<double, 2, 6> end2, start3;
  CalcSemiQuadJointPositions(Configuration(2, true), &end2);
  CalcSemiQuadJointPositions(Configuration(3, false), &start3);
  EXPECT_NEAR(end2(0, 5), -start3(0, 5), 1e-4);
  EXPECT_NEAR(start3(1, 5), 0.0028, 1e-4);
}

TEST(SemiQuadModelTest, RelabellingDescribesTheSamePoseFromTheOtherFoot) {
  // Joint positions seen from the old swing foot, in reverse order, are those of the
  // relabelled configuration: P+_k = P-_(5-k) - P-_5.
  const SemiQuadVector q = (SemiQuadVector() << 2.1, -0.4, -1.9, -0.7, -1.2).finished();
  SemiQuadVector q_plus;
  CalcSemiQuadRelabelling(q, SemiQuadImpact::kPhase2To3, &q_plus);
  Eigen::Matrix<double, 2, 6> P, P_plus;
  CalcSemiQuadJointPositions(q, &P);
  CalcSemiQuadJointPositions(q_plus, &P_plus);
  for (int k = 0; k <= 5; ++k) {
    EXPECT_LT((P_plus.col(k) - (P.col(5 - k) - P.col(5))).norm(), 1e-15) << k;
  }
}

TEST(SemiQuadModelTest, RelabellingsUndoEachOther) {
  const SemiQuadVector q = (SemiQuadVector() << 2.7, -0.4, -2.2, -1.3, -1.3705).finished();
  SemiQuadVector once, twice;
  CalcSemiQuadRelabelling(q, SemiQuadImpact::kPhase2To3, &once);
  CalcSemiQuadRelabelling(once, SemiQuadImpact::kPhase4To1, &twice);
  EXPECT_LT((twice - q).norm(), 1e-15);
  const SemiQuadVector v = (SemiQuadVector() << 0.3, -1.0, 2.0, 0.5, -0.7).finished();
  SemiQuadVector v_once, v_twice;
  CalcSemiQuadVelocityRelabelling(v, &v_once);
  CalcSemiQuadVelocityRelabelling(v_once, &v_twice);
  EXPECT_LT((v_twice - v).norm(), 1e-15);       // F F = I (up to the rounding of sums)
  EXPECT_NEAR(v_once[0], v.sum(), 1e-15);        // theta'+ = sum of all rates (3.7)
  EXPECT_EQ(v_once.tail<4>(), -v.tail<4>().reverse().eval());  // -(q5', q4', q3', q2')
}

TEST(SemiQuadModelTest, SymmetricReadingsKeepTheMassCentreAtRelabelling) {
  // With the robot symmetric, the relabelled pose has the same mass centre, seen from the
  // new stance foot: p_com(q) = p_foot(q) + p_com(F q). Only the mirror-symmetric readings
  // of Table 3.1 satisfy this.
  const SemiQuadVector q = Configuration(2, true);
  SemiQuadVector q_plus;
  CalcSemiQuadRelabelling(q, SemiQuadImpact::kPhase2To3, &q_plus);
  const auto com_jump = [&](SemiQuadMassCentreFrom from) {
    const MultibodyModel model(MakeSemiQuadDescription({.mass_centre_from = from}));
    const auto ws = model.MakeWorkspace();
    Eigen::Vector3d com, com_plus, foot;
    model.CalcCenterOfMassPositionInWorld(ws.get(), q, &com);
    model.CalcCenterOfMassPositionInWorld(ws.get(), q_plus, &com_plus);
    model.CalcPointPositionInWorld(ws.get(), q, kSemiQuadSwingFootFrame, Eigen::Vector3d::Zero(),
                                   &foot);
    return (foot + com_plus - com).norm();
  };
  EXPECT_LT(com_jump(SemiQuadMassCentreFrom::kFootEnd), 1e-15);
  EXPECT_LT(com_jump(SemiQuadMassCentreFrom::kBodyEnd), 1e-15);
  // Measured: 0.0113 m for both chain-order readings at this pose.
  EXPECT_GT(com_jump(SemiQuadMassCentreFrom::kProximalEnd), 0.01);
  EXPECT_GT(com_jump(SemiQuadMassCentreFrom::kDistalEnd), 0.01);
}

// ---------------------------------------------------------------------------------------
// Step length.

TEST(SemiQuadModelTest, EachHalfStepMovesTheSwingFootByAbout187Millimetres) {
  // The thesis (section 3.6): "The resulting step was 1.87cm long". A half step moves the
  // swing foot from where it lifts off (double support) to where it lands.
  Eigen::Matrix<double, 2, 6> lift1, land2, lift3, land4;
  CalcSemiQuadJointPositions(Configuration(1, false), &lift1);
  CalcSemiQuadJointPositions(Configuration(2, true), &land2);
  CalcSemiQuadJointPositions(Configuration(3, false), &lift3);
  CalcSemiQuadJointPositions(Configuration(4, true), &land4);
  const double first = land2(0, 5) - lift1(0, 5);   // measured 0.018623 m
  const double second = land4(0, 5) - lift3(0, 5);  // measured 0.018655 m
  // 1e-4 m: the thesis gives three digits; the data's rounding moves a foot by ~5e-5 m.
  EXPECT_NEAR(first, 0.0187, 1e-4);
  EXPECT_NEAR(second, 0.0187, 1e-4);
  EXPECT_GT(first, 0.0);  // forward, in +x
}

// ---------------------------------------------------------------------------------------
// The readings of Table 3.1 and the motors.

TEST(SemiQuadModelTest, ReflectedRotorInertiasOfTable34) {
  // n^2 J_m with n = 50: 2500 x 3.25e-5 and 2500 x 2.26e-5 [kg m^2].
  EXPECT_NEAR(kSemiQuadHaunchMotor.reflected_inertia_kg_m2(), 0.08125, 1e-15);
  EXPECT_NEAR(kSemiQuadKneeMotor.reflected_inertia_kg_m2(), 0.0565, 1e-15);
}

TEST(SemiQuadModelTest, MassCentreReadingsPlaceTheLinksMassCentres) {
  // Distances from each link's proximal joint [m] for s = (0.083, 0.139, 0.225, 0.139, 0.083)
  // and l = (0.15, 0.15, 0.45, 0.15, 0.15) of Table 3.1.
  const auto centres = [](SemiQuadMassCentreFrom from) {
    const MultibodyDescription d = MakeSemiQuadDescription({.mass_centre_from = from});
    SemiQuadVector c;
    for (int i = 0; i < 5; ++i) c[i] = d.links[i].p_LoLcm_L.x();
    return c;
  };
  const auto expect = [](const SemiQuadVector& actual, std::initializer_list<double> values) {
    SemiQuadVector e;
    int i = 0;
    for (double value : values) e[i++] = value;
    EXPECT_LT((actual - e).cwiseAbs().maxCoeff(), 1e-15) << actual.transpose();
  };
  expect(centres(SemiQuadMassCentreFrom::kProximalEnd), {0.083, 0.139, 0.225, 0.139, 0.083});
  expect(centres(SemiQuadMassCentreFrom::kDistalEnd), {0.067, 0.011, 0.225, 0.011, 0.067});
  expect(centres(SemiQuadMassCentreFrom::kFootEnd), {0.083, 0.139, 0.225, 0.011, 0.067});
  expect(centres(SemiQuadMassCentreFrom::kBodyEnd), {0.067, 0.011, 0.225, 0.139, 0.083});
}

TEST(SemiQuadModelTest, RotorAsJointInertiaAddsReflectedInertiaToMassMatrixDiagonal) {
  // Table 3.1 read as link-only inertias, rotors at the joints: M = M(table) + diag(0, knee,
  // haunch, haunch, knee).
  const MultibodyModel table(MakeSemiQuadDescription());
  const MultibodyModel geared(MakeSemiQuadDescription(
      {.inertia_includes_rotor = false, .rotor_as_joint_inertia = true}));
  const auto ws_table = table.MakeWorkspace();
  const auto ws_geared = geared.MakeWorkspace();
  const SemiQuadVector q = Configuration(1, false);
  Eigen::MatrixXd M_table, M_geared;
  table.CalcMassMatrix(ws_table.get(), q, &M_table);
  geared.CalcMassMatrix(ws_geared.get(), q, &M_geared);
  Eigen::VectorXd rotors(5);
  rotors << 0.0, 0.0565, 0.08125, 0.08125, 0.0565;
  EXPECT_LT((M_geared - M_table - Eigen::MatrixXd(rotors.asDiagonal())).cwiseAbs().maxCoeff(),
            1e-15);
}

TEST(SemiQuadModelTest, InertiaReadingsSetTheLinkInertias) {
  // I_1 = 0.0589, I_2 = 0.0837, I_3 = 0.3157 of Table 3.1; n^2 J_m = 0.0565 (knee, link 1),
  // 0.08125 (haunch, link 2); the platform carries no rotor.
  const auto inertia = [](const SemiQuadOptions& o, int link) {
    return MakeSemiQuadDescription(o).links[link].I_Lcm_L(1, 1);
  };
  const SemiQuadOptions split{.inertia_includes_rotor = true, .rotor_as_joint_inertia = true};
  const SemiQuadOptions lumped_extra{.inertia_includes_rotor = false};
  EXPECT_NEAR(inertia({}, 0), 0.0589, 1e-15);
  EXPECT_NEAR(inertia(split, 0), 0.0589 - 0.0565, 1e-15);
  EXPECT_NEAR(inertia(split, 1), 0.0837 - 0.08125, 1e-15);
  EXPECT_NEAR(inertia(split, 2), 0.3157, 1e-15);
  EXPECT_NEAR(inertia(lumped_extra, 4), 0.0589 + 0.0565, 1e-15);
  EXPECT_NEAR(MakeSemiQuadDescription(split).joints[2].reflected_inertia, 0.08125, 1e-15);
}

TEST(SemiQuadModelTest, ModelHasFiveCoordinatesAndTheThesisActuation) {
  const MultibodyModel model(MakeSemiQuadDescription());
  EXPECT_THAT(model.position_names(), ::testing::ElementsAre("q1", "q2", "q3", "q4", "q5"));
  EXPECT_NEAR(model.total_mass(), 13.848, 1e-12);  // sum of Table 3.1's masses [kg]
  Eigen::MatrixXd B;
  model.CalcActuationMatrix({kSemiQuadActuatedJoints.begin(), kSemiQuadActuatedJoints.end()}, &B);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(5, 4);
  expected.bottomRows(4).setIdentity();  // (3.3): (0, tau2, ..., tau5)
  EXPECT_EQ(B, expected);
}

// ---------------------------------------------------------------------------------------
// The shipped URDF.

std::string ReadText(const std::string& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

const std::string kUrdfPath = std::string(POINCARE_SOURCE_DIR) + "/models/semiquad.urdf";

TEST(SemiQuadModelTest, ShippedUrdfIsTheGeneratorOutput) {
  EXPECT_EQ(ReadText(kUrdfPath), MakeSemiQuadUrdf())
      << "models/semiquad.urdf is out of date; regenerate it from MakeSemiQuadUrdf().";
}

TEST(SemiQuadModelTest, ShippedUrdfAndCodeBuiltModelHaveIdenticalDynamics) {
  const MultibodyModel from_file = MultibodyModel::FromUrdfFile(kUrdfPath, MakeSemiQuadUrdfOptions());
  const MultibodyModel from_code(MakeSemiQuadDescription());
  const auto ws_file = from_file.MakeWorkspace();
  const auto ws_code = from_code.MakeWorkspace();
  const SemiQuadVector v = (SemiQuadVector() << 0.4, -1.2, 0.8, 2.0, -0.5).finished();
  const SemiQuadVector tau = (SemiQuadVector() << 0.0, 1.0, -2.0, 0.5, 0.3).finished();
  for (int phase = 1; phase <= 4; ++phase) {
    const SemiQuadVector q = Configuration(phase, false);
    Eigen::MatrixXd M1, M2;
    Eigen::VectorXd Cv1, Cv2, G1, G2, a1, a2;
    from_file.CalcMassMatrix(ws_file.get(), q, &M1);
    from_code.CalcMassMatrix(ws_code.get(), q, &M2);
    from_file.CalcBiasTerm(ws_file.get(), q, v, &Cv1);
    from_code.CalcBiasTerm(ws_code.get(), q, v, &Cv2);
    from_file.CalcGravityTerm(ws_file.get(), q, &G1);
    from_code.CalcGravityTerm(ws_code.get(), q, &G2);
    from_file.CalcForwardDynamics(ws_file.get(), q, v, tau, &a1);
    from_code.CalcForwardDynamics(ws_code.get(), q, v, tau, &a2);
    // Identical: the URDF holds every number with round-trip precision and no rotations.
    EXPECT_EQ(M1, M2) << phase;
    EXPECT_EQ(Cv1, Cv2) << phase;
    EXPECT_EQ(G1, G2) << phase;
    EXPECT_EQ(a1, a2) << phase;
  }
}

TEST(SemiQuadModelTest, UrdfOfJointRotorReadingIsRefused) {
  EXPECT_THAT([] { MakeSemiQuadUrdf({.rotor_as_joint_inertia = true}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("URDF has no element")));
}

// ---------------------------------------------------------------------------------------
// The gait data.

TEST(SemiQuadGaitTest, ConstraintReproducesAppendixBAtBothEnds) {
  for (const SemiQuadGaitPhase& phase : kSemiQuadAppendixBGait) {
    Eigen::Vector4d begin, end;
    CalcSemiQuadGaitConstraint(phase, phase.theta_begin_rad, &begin);
    CalcSemiQuadGaitConstraint(phase, phase.theta_end_rad, &end);
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(begin[i], phase.phi_begin_rad[i]) << "phase " << phase.number;
      EXPECT_EQ(end[i], phase.phi_end_rad[i]) << "phase " << phase.number;
    }
  }
}

TEST(SemiQuadGaitTest, ConstraintIsLinearWithTheTabulatedSlope) {
  const SemiQuadGaitPhase& phase = GetSemiQuadGaitPhase(4);
  Eigen::Vector4d dphi, ddphi, a, b;
  CalcSemiQuadGaitConstraintDerivative(phase, &dphi);
  CalcSemiQuadGaitConstraintSecondDerivative(phase, &ddphi);
  // Phase 4, phi_2: (1.194 - 0.4378) / (0.8376 - 0.2374) = 1.25991... [-]
  EXPECT_NEAR(dphi[0], (1.194 - 0.4378) / (0.8376 - 0.2374), 1e-15);
  EXPECT_EQ(ddphi, Eigen::Vector4d::Zero());
  CalcSemiQuadGaitConstraint(phase, 0.4, &a);
  CalcSemiQuadGaitConstraint(phase, 0.5, &b);
  EXPECT_LT(((b - a) / 0.1 - dphi).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SemiQuadGaitTest, PhasesTwoAndFourStartOnTheExtrapolatedConstraintsOfOneAndThree) {
  // Phases 1 and 3 end on theta' = 0, beyond their tabulated theta_end: phase 1's line at
  // theta = 2.9369 (B.4) gives (-0.43386, -2.19968, -0.86582, -1.46910), phase 2's first
  // point (B.6) to 1e-4 (its four printed decimals); phase 3's line at 0.2374 (B.10) gives
  // (B.12)'s first column.
  for (const int first : {1, 3}) {
    const SemiQuadGaitPhase& next = GetSemiQuadGaitPhase(first + 1);
    Eigen::Vector4d extrapolated;
    CalcSemiQuadGaitConstraint(GetSemiQuadGaitPhase(first), next.theta_begin_rad, &extrapolated);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(extrapolated[i], next.phi_begin_rad[i], 1e-4) << "phase " << first << " phi_" << i + 2;
    }
  }
}

// theta where the reduced dynamics alpha theta'' + beta theta'^2 + gamma = 0 on a phase's
// constraint, started from rest at theta_begin, come to rest again (theta' = 0): the
// unactuated row of M q'' + C q' + G = B tau with q = (theta, phi(theta)),
//   alpha = (M q_theta)_1, beta = (C(q, q_theta) q_theta)_1, gamma = G_1,  q_theta = (1, phi').
// Integrated for Y = theta'^2, dY/dtheta = -2 (beta Y + gamma) / alpha, by RK4.
double FindTurningAngleFromRest(const MultibodyModel& model, const SemiQuadGaitPhase& phase,
                                double step_rad) {
  const auto ws = model.MakeWorkspace();
  Eigen::Vector4d dphi;
  CalcSemiQuadGaitConstraintDerivative(phase, &dphi);
  Eigen::VectorXd q_theta(5);
  q_theta << 1.0, dphi;
  const auto slope = [&](double theta, double Y) {
    SemiQuadVector q;
    CalcSemiQuadGaitConfiguration(phase, theta, &q);
    Eigen::MatrixXd M;
    Eigen::VectorXd Cv, G;
    model.CalcMassMatrix(ws.get(), q, &M);
    model.CalcBiasTerm(ws.get(), q, q_theta, &Cv);
    model.CalcGravityTerm(ws.get(), q, &G);
    return -2.0 * (Cv[0] * Y + G[0]) / (M.row(0).dot(q_theta));
  };
  // The direction in which gravity starts the motion from rest.
  const double h = slope(phase.theta_begin_rad, 0.0) > 0.0 ? step_rad : -step_rad;
  double theta = phase.theta_begin_rad;
  double Y = 0.0;
  for (int n = 0; n < 10000; ++n) {
    const double k1 = slope(theta, Y);
    const double k2 = slope(theta + h / 2, Y + h / 2 * k1);
    const double k3 = slope(theta + h / 2, Y + h / 2 * k2);
    const double k4 = slope(theta + h, Y + h * k3);
    const double Y_next = Y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    if (n > 0 && Y_next < 0.0) return theta + h * Y / (Y - Y_next);  // linear in the last step
    theta += h;
    Y = Y_next;
  }
  return std::nan("");
}

TEST(SemiQuadModelTest, SwingFootKinematicsAreTheModelsFootAndItsDerivatives) {
  const MultibodyModel model(MakeSemiQuadDescription());
  SemiQuadVector q, v;
  q << 0.36, 0.12, 2.41, -0.2, 0.3;  // [rad], near the phase-3 start
  v << 0.4, -0.3, 0.2, 0.5, -0.6;    // [rad/s], any
  Eigen::Vector2d p, Jdv;
  Eigen::Matrix<double, 2, 5> J;
  CalcSemiQuadSwingFootKinematics(q, v, &p, &J, &Jdv);
  // The closed form against Simbody's swing-foot frame: rounding only.
  EXPECT_LT((p - SwingFootByModel(model, q)).cwiseAbs().maxCoeff(), 1e-12);
  // J against central differences of p with step h: error ~ h^2 (p's third derivative,
  // below 2 m) / 6, under 1e-9.
  const double h = 1e-5;
  for (int i = 0; i < 5; ++i) {
    Eigen::Vector2d p_plus, p_minus;
    CalcSemiQuadSwingFootKinematics(q + h * SemiQuadVector::Unit(i), v, &p_plus, nullptr, nullptr);
    CalcSemiQuadSwingFootKinematics(q - h * SemiQuadVector::Unit(i), v, &p_minus, nullptr, nullptr);
    EXPECT_LT((J.col(i) - (p_plus - p_minus) / (2 * h)).cwiseAbs().maxCoeff(), 1e-9) << i;
  }
  // J' v is the time derivative of J along q(t) = q + t v, times v: the same differences.
  Eigen::Matrix<double, 2, 5> J_plus, J_minus;
  CalcSemiQuadSwingFootKinematics(q + h * v, v, nullptr, &J_plus, nullptr);
  CalcSemiQuadSwingFootKinematics(q - h * v, v, nullptr, &J_minus, nullptr);
  EXPECT_LT((Jdv - (J_plus - J_minus) * v / (2 * h)).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(SemiQuadModelTest, DynamicsAreTheModelsTermsWithTheFourJointTorques) {
  const ManipulatorDynamics d = MakeSemiQuadDynamics();
  EXPECT_EQ(d.num_positions, 5);
  // B selects q2..q5 (tau2..tau5 of the thesis; the stance ankle is not driven).
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(5, 4);
  B.bottomRows(4).setIdentity();
  EXPECT_EQ(d.actuation_matrix, B);
  const MultibodyModel model(MakeSemiQuadDescription());
  const auto ws = model.MakeWorkspace();
  const Eigen::VectorXd q = Configuration(3, false);
  Eigen::MatrixXd M_pool, M_model;
  d.calc_mass_matrix(q, &M_pool);
  model.CalcMassMatrix(ws.get(), q, &M_model);
  EXPECT_EQ(M_pool, M_model);  // the same model's call with another workspace: to the bit
}

TEST(SemiQuadGaitTest, DefaultReadingTurnsWhereAppendixBStartsPhasesTwoAndFour) {
  // With mass centres measured from each leg link's body-side joint and Table 3.1's
  // inertias, phase 1 from rest at 2.79 turns at 2.936873 and phase 3 from rest at 0.35 at
  // 0.237408 (measured with steps of 1e-3 and 1e-5 rad, equal to 2e-6). Appendix B: 2.9369
  // (B.4) and 0.2374 (B.10). Tolerance 5e-5: the data's last decimal.
  const MultibodyModel model(MakeSemiQuadDescription());
  EXPECT_NEAR(FindTurningAngleFromRest(model, GetSemiQuadGaitPhase(1), 1e-3), 2.9369, 5e-5);
  EXPECT_NEAR(FindTurningAngleFromRest(model, GetSemiQuadGaitPhase(3), 1e-3), 0.2374, 5e-5);
}

TEST(SemiQuadGaitTest, ChainOrderReadingDoesNotTurnWhereAppendixBSays) {
  // Mass centres from the proximal joint of every link: phase 1 turns at 3.2582, far from
  // the data's 2.9369.
  const MultibodyModel model(
      MakeSemiQuadDescription({.mass_centre_from = SemiQuadMassCentreFrom::kProximalEnd}));
  EXPECT_GT(std::abs(FindTurningAngleFromRest(model, GetSemiQuadGaitPhase(1), 1e-3) - 2.9369), 0.1);
}

TEST(SemiQuadGaitTest, UnknownPhaseIsRejected) {
  EXPECT_THAT([] { GetSemiQuadGaitPhase(5); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("phase 5 does not exist")));
}

}  // namespace
}  // namespace poincare::models
