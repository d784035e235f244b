// The SemiQuad's Appendix B gait as a hybrid orbit (studies/semiquad_transverse.h): the
// orbit closes, its transverse linearization predicts the nonlinear closed loop to first
// order over a whole period with its four jumps, and the periodic Riccati solution and the
// closed loops behave as docs/transverse_linearization.md reports.

#include "poincare/studies/semiquad_transverse.h"

#include <iostream>
#include <memory>

#include <gtest/gtest.h>

#include <Eigen/Dense>

namespace poincare {
namespace {

// One study for the whole suite (building it takes the linearization and a Riccati solve).
const SemiQuadTransverseStudy& Study() {
  static const std::unique_ptr<SemiQuadTransverseStudy> study = MakeSemiQuadTransverseStudy();
  return *study;
}

TEST(SemiQuadTransverseTest, OrbitClosesThroughItsFourJumps) {
  const SemiQuadTransverseStudy& s = Study();
  const TransverseLinearization& lin = *s.linearization;
  ASSERT_EQ(lin.num_phases(), 4);
  // The resets land on the next constraint by construction, and the double support closes the
  // motion at the phase-3 start: only the integrator's error is left (tolerance 1e-12).
  EXPECT_LT(lin.closure_error(), 1e-9);
  // Phase 3 from rest at 0.35 under the unchanged Appendix B line rests where the gait check
  // says (docs/semiquad_gait.md: 0.237408, printed 0.2374 in (B.10)).
  EXPECT_NEAR(s.gait.theta_end[2], 0.237408, 1e-6);
  // Phase 4 lands within 2e-4 rad of the gait check's 0.838108: its line goes through the
  // phase-3 rest pose, which moves it by the data's rounding (1e-4).
  EXPECT_NEAR(s.gait.theta_end[3], 0.838108, 2e-4);
  // Single support of the gait check: 2.583 s; the anchored lines change it by a few ms.
  EXPECT_NEAR(lin.period_sec(), 2.583, 0.01);
}

TEST(SemiQuadTransverseTest, LinearPredictionErrorIsSecondOrderInTheAmplitude) {
  // PD on y (double pole at -20 1/s) in both the linear and the nonlinear closed loop; the
  // motors are out of both (torques act on the joints directly). From x_perp(0) = eps d at the
  // start of phase 1, over one period with its four jumps.
  Eigen::VectorXd d(9);
  d << 1.0, 0.2, -0.3, 0.1, 0.2, -0.2, 0.3, 0.1, -0.1;
  std::vector<double> ratios;
  for (const double eps : {1e-2, 1e-3, 1e-4}) {
    const TransversePredictionCheck check = CheckSemiQuadLinearPrediction(
        Study(), SemiQuadTransverseControl::kPdOnY, d, eps, Study().linearization->period_sec());
    ASSERT_TRUE(check.simulation_succeeded);
    // 400 samples a period, less those within half a sample of the 4 jumps (2 or 3 each).
    EXPECT_GT(check.compared, 380);
    ratios.push_back(check.error_over_amplitude);
  }
  std::cout << "SemiQuad, PD on y: max |x_perp nonlinear - linear| / eps over a period at eps = "
            << "1e-2, 1e-3, 1e-4: " << ratios[0] << ", " << ratios[1] << ", " << ratios[2] << "\n";
  // Second order: error / eps = C eps, each ratio 10x the next (within 20 %).
  EXPECT_NEAR(ratios[0] / ratios[1], 10.0, 2.0);
  EXPECT_NEAR(ratios[1] / ratios[2], 10.0, 2.0);
  EXPECT_LT(ratios[2], 1e-2);
}

TEST(SemiQuadTransverseTest, RiccatiSolutionIsPeriodicSymmetricAndPositiveDefiniteOnTheArcs) {
  const PeriodicRiccatiSummary& summary = Study().riccati->summary();
  ASSERT_TRUE(summary.converged) << summary.message;
  // The brief's requirement: periodic to 1e-8 (the fixed point is reached in two sweeps: the
  // landings stop the robot, so the closed-loop monodromy is nearly zero).
  EXPECT_LT(summary.periodicity_error, 1e-8);
  EXPECT_LT(summary.symmetry_error, 1e-10);  // measured 4.9e-12: rounding on entries up to 3.4e6
  // P- = eta^T P+ eta just before a landing has the rank of eta (the velocities are zeroed:
  // at most 5 of 9), so P is only semidefinite at those two instants; on every open arc it is
  // positive definite (Q > 0 integrated backward). Checked at 20 interior times per arc.
  const TransverseLinearization& lin = *Study().linearization;
  for (int j = 0; j < 4; ++j) {
    for (int k = 1; k < 20; ++k) {
      const Eigen::MatrixXd P = Study().riccati->CalcCostToGo(j, lin.phase_duration_sec(j) * k / 20.0);
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P).eigenvalues().minCoeff(), 0.0)
          << "phase " << j + 1 << ", sample " << k;
    }
  }
  EXPECT_LT(summary.min_eigenvalue, 1e-9);  // the semidefinite instants are among the samples
}

TEST(SemiQuadTransverseTest, StepMultipliersOfBothClosedLoopsAreBelowOne) {
  // The limit-cycle finder on the closed loops, section after the phase-4 landing (q1..q5).
  // Both are far below 1: the landings stop the robot (v+ = 0), so only the landing pose
  // carries an error to the next step, and PD on y holds the poses already. Numbers of
  // docs/transverse_linearization.md, section 5: spectral radius 4.3e-8 (PD), 6.0e-7 (LQR).
  for (const auto control :
       {SemiQuadTransverseControl::kPdOnY, SemiQuadTransverseControl::kTransverseLqr}) {
    const SemiQuadTransverseLoop loop = MakeSemiQuadTransverseLoop(Study(), control);
    const LimitCycleSummary cycle = FindLimitCycle(*loop.diagram, *loop.context, loop.finder);
    ASSERT_TRUE(cycle.converged) << cycle.message;
    EXPECT_NEAR(cycle.period_sec, Study().linearization->period_sec(), 1e-8);
    EXPECT_LT(cycle.spectral_radius, 1e-5);
  }
}

TEST(SemiQuadTransverseTest, BothControllersRecoverFromAStopInPhaseFour) {
  // Every velocity set to zero in the middle of the back leg's swing: the pose lifts the
  // robot again by gravity (phase 4 starts from rest on the orbit too), and the next landing
  // stops it, so both controllers are back on the orbit (to 1e-3 rad) after 2 steps.
  for (const auto control :
       {SemiQuadTransverseControl::kPdOnY, SemiQuadTransverseControl::kTransverseLqr}) {
    const SemiQuadPushResponse r = SimulateSemiQuadPush(Study(), control, 0.0, 2);
    EXPECT_TRUE(r.recovered) << r.message;
  }
}

}  // namespace
}  // namespace poincare
