// The SemiQuad's Appendix B gait as a hybrid orbit (analysis/semiquad_transverse.h): the
// orbit closes, its transverse linearization predicts the nonlinear closed loop to first
// order over a whole period with its four jumps, and the periodic Riccati solution and the
// closed loops behave as docs/transverse_linearization.md reports.

#include "poincare/analysis/semiquad_transverse.h"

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

}  // namespace
}  // namespace poincare
