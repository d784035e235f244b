// SemiQuadWalkerPlant (models/semiquad_walker_plant.h): the SemiQuad's hybrid plant on its
// own: its modes and transitions as a HybridSystem, the double support's path, its end on
// the ground, its constrained dynamics, and the double support as a jump. The closed loop is
// tested in tests/diagrams/semiquad_walker_test.cc.

#include "poincare/models/semiquad_walker_plant.h"

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/framework/leaf_context.h"
#include "poincare/models/semiquad_double_support_dynamics.h"
#include "poincare/models/semiquad_gait.h"

namespace poincare::models {
namespace {

using ::testing::HasSubstr;

// The reading of Table 3.1 that the walker uses (the one that reproduces the thesis).
SemiQuadOptions WalkerModel() { return {.mass_centre_from = SemiQuadMassCentreFrom::kBodyEnd}; }

// The relabelled phase-2 landing pose (0.5711, 1.3705, 1.3, 2.2, 0.4).
Eigen::VectorXd NominalLandingPose() {
  SemiQuadVector q_minus, q_plus;
  CalcSemiQuadGaitConfiguration(GetSemiQuadGaitPhase(2), 2.7, &q_minus);
  CalcSemiQuadRelabelling(q_minus, SemiQuadImpact::kPhase2To3, &q_plus);
  return q_plus;
}

TEST(SemiQuadWalkerPlantTest, IsAHybridSystemWithTheGaitsModesAndTransitions) {
  const SemiQuadWalkerPlant plant(WalkerModel());
  const HybridSystem& hybrid = plant;
  ASSERT_EQ(hybrid.num_modes(), 5);
  const char* names[5] = {"phase1", "phase2", "phase3", "phase4", "double_support"};
  for (int k = 0; k < 5; ++k) EXPECT_EQ(hybrid.get_mode_name(k), names[k]) << k;
  EXPECT_EQ(hybrid.GetModeIndex("double_support"),
            static_cast<int>(SemiQuadWalkerMode::kDoubleSupport));
  // The default context starts phase 3 from rest at (B.7).
  const auto context = plant.CreateDefaultContext();
  EXPECT_EQ(plant.GetMode(*context), SemiQuadWalkerMode::kPhase3);
  EXPECT_EQ(hybrid.GetModeName(*context), "phase3");
  EXPECT_EQ(plant.mode_output_port().Eval(*context)[0], 2.0);
  // One transition out of each mode, to the next one of the gait.
  const char* transitions[5][2] = {{"phase1_to_phase2", "phase2"},
                                   {"phase2_to_double_support", "double_support"},
                                   {"phase3_to_phase4", "phase4"},
                                   {"phase4_to_phase1", "phase1"},
                                   {"double_support_to_phase3", "phase3"}};
  for (int k = 0; k < 5; ++k) {
    const std::vector<const HybridSystem::Transition*> out = hybrid.GetTransitionsFrom(k);
    ASSERT_EQ(out.size(), 1u) << k;
    EXPECT_EQ(out[0]->name, transitions[k][0]);
    EXPECT_EQ(hybrid.get_mode_name(out[0]->to_mode), transitions[k][1]);
  }
}

TEST(SemiQuadWalkerPlantTest, TransitionsRestartTheModeTime) {
  const SemiQuadWalkerPlant plant(WalkerModel());
  auto context = plant.CreateDefaultContext();
  auto& leaf = static_cast<LeafContext&>(*context);
  Eigen::VectorXd q = plant.phase3_start(), v = Eigen::VectorXd::Zero(5);
  plant.SetState(context.get(), SemiQuadWalkerMode::kPhase3, q, v);
  context->SetTime(1.25);  // [s], any
  EXPECT_DOUBLE_EQ(plant.mode_time_output_port().Eval(*context)[0], 1.25);
  plant.GetTransition("phase3_to_phase4").guard->ApplyReset(&leaf);
  EXPECT_EQ(plant.GetMode(*context), SemiQuadWalkerMode::kPhase4);
  EXPECT_EQ(plant.mode_time_output_port().Eval(*context)[0], 0.0);
  EXPECT_EQ(Eigen::VectorXd(plant.state_output_port().Eval(*context).head(5)), q);
}

TEST(SemiQuadWalkerPlantTest, DoubleSupportPathKeepsTheRearFootOnItsLine) {
  const SemiQuadWalkerPlant plant(WalkerModel());
  // The phase-2 landing, relabelled (docs/semiquad_model.md): (0.5711, 1.3705, 1.3, 2.2, 0.4).
  SemiQuadVector q_minus, q_plus;
  Eigen::VectorXd q2;
  MakeSemiQuadPhaseConstraint(GetSemiQuadGaitPhase(2))
      .CalcConfiguration(2.7, &q2, nullptr, nullptr);
  for (int i = 0; i < 5; ++i) q_minus[i] = q2[i];
  CalcSemiQuadRelabelling(q_minus, SemiQuadImpact::kPhase2To3, &q_plus);
  const Eigen::VectorXd start = q_plus;
  Eigen::VectorXd q;
  plant.CalcDoubleSupportPath(start, 0.0, &q, nullptr);
  EXPECT_LT((q - start).cwiseAbs().maxCoeff(), 1e-12);
  plant.CalcDoubleSupportPath(start, 0.5, &q, nullptr);  // the default duration
  Eigen::VectorXd q3;
  MakeSemiQuadPhaseConstraint(GetSemiQuadGaitPhase(3))
      .CalcConfiguration(0.35, &q3, nullptr, nullptr);
  EXPECT_LT((q - q3).cwiseAbs().maxCoeff(), 1e-12);
  // In between the rear foot stays within the 2.8 mm between its two end heights.
  for (double t = 0.05; t < 0.5; t += 0.05) {
    plant.CalcDoubleSupportPath(start, t, &q, nullptr);
    SemiQuadVector qs;
    for (int i = 0; i < 5; ++i) qs[i] = q[i];
    const double h = CalcSemiQuadSwingFootHeight(qs);
    EXPECT_GE(h, -1e-12) << t;
    EXPECT_LE(h, 0.0028) << t;
  }
}

TEST(SemiQuadWalkerPlantTest, Phase3GroundThetaPutsTheRearFootOnTheGroundWhereItLanded) {
  const double theta = CalcSemiQuadPhase3GroundTheta();
  EXPECT_NEAR(theta, 0.352748, 1e-6);  // the printed start 0.35 has the foot 2.76 mm up
  Eigen::VectorXd q;
  MakeSemiQuadPhaseConstraint(GetSemiQuadGaitPhase(3))
      .CalcConfiguration(theta, &q, nullptr, nullptr);
  Eigen::Vector2d foot, landed;
  CalcSemiQuadSwingFootKinematics(q, Eigen::VectorXd::Zero(5), &foot, nullptr, nullptr);
  CalcSemiQuadSwingFootKinematics(NominalLandingPose(), Eigen::VectorXd::Zero(5), &landed, nullptr,
                                  nullptr);
  EXPECT_NEAR(foot.y(), 0.0, 1e-12);
  EXPECT_NEAR(foot.x(), landed.x(), 1e-4);  // [m]; measured 0.07 mm apart
  const SemiQuadWalkerPlant dynamic(WalkerModel(),
                                    MakeSemiQuadDynamicDoubleSupportOptions());
  EXPECT_DOUBLE_EQ(dynamic.phase3_start_theta(), theta);
  const SemiQuadWalkerPlant kinematic(WalkerModel());
  EXPECT_DOUBLE_EQ(kinematic.phase3_start_theta(), 0.35);
}

TEST(SemiQuadWalkerPlantTest, DoubleSupportAffineMapIsTheDynamicsForEveryTorque) {
  const SemiQuadWalkerPlant plant(WalkerModel());
  const Eigen::VectorXd q = NominalLandingPose();
  Eigen::VectorXd v(5);
  v << -0.1, -0.5, 0.4, 0.2, -0.3;  // [rad/s], any
  Eigen::Vector2d anchor;
  CalcSemiQuadSwingFootKinematics(q, Eigen::VectorXd::Zero(5), &anchor, nullptr, nullptr);
  SemiQuadDoubleSupportAffineMap map;
  CalcSemiQuadDoubleSupportAffineMap(plant.manipulator_dynamics(), q, v, anchor, 20.0, &map);
  Eigen::Vector4d u;
  u << 3.0, -12.0, 5.0, 1.5;  // [N m]
  Eigen::VectorXd vdot;
  Eigen::Vector2d lambda;
  CalcSemiQuadDoubleSupportDynamics(plant.manipulator_dynamics(), q, v, u, anchor, 20.0, &vdot,
                                    &lambda);
  // One factorization for all u against the solve for this u: equal to rounding.
  EXPECT_LT((map.vdot0 + map.vdot_per_u * u - vdot).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((map.lambda0 + map.lambda_per_u * u - lambda).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(SemiQuadWalkerPlantTest, JumpLandsAtTheDisplacedPoseAtRestInPhaseThree) {
  SemiQuadWalkerPlantOptions options;
  options.double_support = SemiQuadDoubleSupport::kJump;
  options.double_support_displacement << 0.01, -0.02, 0.03, -0.04, 0.05;  // [rad], any
  const SemiQuadWalkerPlant plant(WalkerModel(), options);
  // The phase-2 landing goes straight to phase 3: the double-support mode is never entered.
  EXPECT_EQ(plant.GetTransitionsFrom(static_cast<int>(SemiQuadWalkerMode::kDoubleSupport)).size(),
            0u);
  EXPECT_THROW(plant.GetTransition("phase2_to_double_support"), std::exception);
  auto context = plant.CreateDefaultContext();
  SemiQuadVector q_minus;
  CalcSemiQuadGaitConfiguration(GetSemiQuadGaitPhase(2), 2.7, &q_minus);
  Eigen::VectorXd v(5);
  v << -0.4, 0.1, 0.2, -0.3, 0.5;  // [rad/s], any: the landing stops the robot
  plant.SetState(context.get(), SemiQuadWalkerMode::kPhase2, q_minus, v);
  plant.GetTransition("phase2_to_phase3").guard->ApplyReset(&static_cast<LeafContext&>(*context));
  EXPECT_EQ(plant.GetMode(*context), SemiQuadWalkerMode::kPhase3);
  // q+ = F q- + pi e_1 + Delta (3.5), v+ = 0: the same arithmetic, so equal to the bit.
  const Eigen::VectorXd x = plant.state_output_port().Eval(*context);
  EXPECT_EQ(Eigen::VectorXd(x.head(5)),
            Eigen::VectorXd(NominalLandingPose() + options.double_support_displacement));
  EXPECT_EQ(Eigen::VectorXd(x.tail(5)), Eigen::VectorXd::Zero(5));
}

TEST(SemiQuadWalkerPlantTest, JumpHasNoDoubleSupportToStartIn) {
  SemiQuadWalkerPlantOptions options;
  options.double_support = SemiQuadDoubleSupport::kJump;
  const SemiQuadWalkerPlant plant(WalkerModel(), options);
  auto context = plant.CreateDefaultContext();
  try {
    plant.SetState(context.get(), SemiQuadWalkerMode::kDoubleSupport, NominalLandingPose(),
                   Eigen::VectorXd::Zero(5));
    FAIL() << "expected an exception";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("SemiQuadWalkerPlant::SetState()"));
    EXPECT_THAT(e.what(), HasSubstr("kJump"));
    EXPECT_THAT(e.what(), HasSubstr("start it in a phase 1..4"));
  }
}

TEST(SemiQuadWalkerPlantTest, RejectsANonFiniteDisplacement) {
  SemiQuadWalkerPlantOptions options;
  options.double_support = SemiQuadDoubleSupport::kJump;
  options.double_support_displacement[2] = std::numeric_limits<double>::quiet_NaN();
  try {
    const SemiQuadWalkerPlant plant(WalkerModel(), options);
    FAIL() << "expected an exception";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("double_support_displacement"));
    EXPECT_THAT(e.what(), HasSubstr("expected finite [rad]"));
  }
}

}  // namespace
}  // namespace poincare::models
