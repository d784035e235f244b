// SemiQuadWalker (diagrams/semiquad_walker.h): the SemiQuad walking the Appendix B gait in
// closed loop (the plant alone: tests/models/semiquad_walker_plant_test.cc). With computed torque started on the constraint the phase boundaries are
// those of the reduced dynamics (docs/semiquad_gait.md: 0.237408, 0.838108, 2.936812 from
// the relabelled landing); with the thesis's PID (Appendix A.3) the robot completes the
// step in the designed order with the stance foot loaded; the double support resets the
// uncontrolled variable, so the next half step starts exactly as the first.

#include "poincare/diagrams/semiquad_walker.h"

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "poincare/framework/leaf_context.h"
#include "poincare/framework/simulator.h"
#include "poincare/models/semiquad_gait.h"

namespace poincare::diagrams {
namespace {

using models::MakeSemiQuadDynamicDoubleSupportOptions;
using models::MakeSemiQuadPhaseConstraint;
using models::SemiQuadWalkerMode;
using models::SemiQuadWalkerPlant;

SimulatorOptions TightOptions() {
  SimulatorOptions options;
  options.integrator.relative_tolerance = 1e-10;
  options.integrator.absolute_tolerance = 1e-10;
  return options;
}

std::vector<EventRecord> RunSteps(const SemiQuadWalker& walker, double t_final,
                                  double* min_normal_force = nullptr) {
  auto context = walker.get_diagram().CreateDefaultContext();
  walker.SetStateOnConstraint(context.get(), 3, 0.35, 0.0);  // (B.7), from rest
  Simulator simulator(walker.get_diagram(), std::move(context), TightOptions());
  int log = -1;
  if (min_normal_force != nullptr)
    log = simulator.AddLoggedPort(walker.get_plant().ground_reaction_output_port());
  const SimulatorStatus status = simulator.AdvanceTo(t_final);
  EXPECT_TRUE(status.succeeded()) << status.FormatMessage();
  if (min_normal_force != nullptr) {
    *min_normal_force = 1e300;
    const SignalLog& f = simulator.get_signal_log(log);
    for (int k = 0; k < f.num_samples(); ++k)
      if (std::isfinite(f.sample(k)[1])) *min_normal_force = std::min(*min_normal_force, f.sample(k)[1]);
  }
  return simulator.get_event_log().records();
}

TEST(SemiQuadWalkerTest, ComputedTorqueReproducesTheReducedDynamicsBoundaries) {
  SemiQuadWalkerOptions options;
  options.law = VirtualConstraintControlLaw::kComputedTorque;
  options.kp = 400.0;  // y'' + 40 y' + 400 y = 0: double pole at -20 [1/s]
  options.ki = 0.0;
  options.kd = 40.0;
  const SemiQuadWalker walker(options);
  const std::vector<EventRecord> events = RunSteps(walker, 6.0);
  const std::vector<std::string> order = {"phase3_to_phase4", "phase4_to_phase1",
                                          "phase1_to_phase2", "phase2_to_double_support",
                                          "double_support_to_phase3", "phase3_to_phase4"};
  ASSERT_GE(events.size(), order.size());
  for (std::size_t k = 0; k < order.size(); ++k) EXPECT_EQ(events[k].guard_name, order[k]) << k;
  // On the constraint from the start, y stays 0 and theta follows (2.5): the reduced
  // dynamics' values (gait check) to the simulation tolerance.
  EXPECT_NEAR(events[0].state_before[0], 0.237408, 1e-6);
  EXPECT_NEAR(events[1].state_before[0], 0.838108, 1e-6);
  // Phase 1 starts at the relabelled landing pose, 2e-3 rad off its constraint: the
  // controller removes y within ~0.2 s, and phase 1 rests within 1e-3 of the reduced
  // dynamics' 2.936812 from that pose.
  EXPECT_NEAR(events[2].state_before[0], 2.936812, 1e-3);
  EXPECT_NEAR(events[3].state_before[0], 2.700036, 1e-3);
  // The double support puts the robot back at the phase-3 start at rest, so the second
  // half step's phase 3 ends where the first did.
  EXPECT_NEAR(events[5].state_before[0], events[0].state_before[0], 1e-9);
}

TEST(SemiQuadWalkerTest, ComputedTorqueKeepsTheStanceFootLoaded) {
  const SemiQuadWalker walker;  // computed torque, double pole at -20 1/s
  double min_normal = 0.0;
  const std::vector<EventRecord> events = RunSteps(walker, 3.0, &min_normal);
  ASSERT_GE(events.size(), 4u);
  EXPECT_EQ(events[3].guard_name, "phase2_to_double_support");
  // The reduced dynamics' minimum over the gait is 88.08 N (phase 4, gait check); the
  // closed loop adds the transient of phase 1's 2e-3 rad start error.
  EXPECT_GT(min_normal, 50.0);
  EXPECT_LT(min_normal, 135.85);  // below the weight, 13.848 kg x 9.81
}

TEST(SemiQuadWalkerTest, ThesisPidOnYIsUnstableBecauseTheDecouplingMatrixIsNotPositive) {
  // With u = -(Kp y + Kd y'), y'' = -N (Kp y + Kd y') + R, N = J M^-1 B, J = S - phi' e1^T:
  // decentralised high-gain PD is stable only if N's eigenvalues have positive real parts.
  // At the phase-3 start (B.7)-(B.9) two are negative (-17.9 and -0.27, measured).
  const SemiQuadWalkerPlant plant(SemiQuadWalkerOptions{}.model);
  const ManipulatorDynamics& d = plant.manipulator_dynamics();
  const VirtualConstraint c = MakeSemiQuadPhaseConstraint(models::GetSemiQuadGaitPhase(3));
  Eigen::VectorXd q, phi, dphi;
  c.CalcConfiguration(0.35, &q, nullptr, nullptr);
  c.CalcConstraint(0.35, &phi, &dphi, nullptr);
  Eigen::MatrixXd M;
  d.calc_mass_matrix(q, &M);
  const Eigen::MatrixXd J = c.selection_matrix() - dphi * c.theta_coefficients().transpose();
  const Eigen::VectorXcd eig = (J * M.inverse() * d.actuation_matrix).eigenvalues();
  double min_real = 1e300;
  for (int i = 0; i < eig.size(); ++i) min_real = std::min(min_real, eig[i].real());
  EXPECT_NEAR(min_real, -17.88, 0.01);
  // And the closed loop with P = 800, I = 0.1, D = 10 (Appendix A.3) leaves the constraint
  // within 0.05 s: the robot spins over before phase 3 can end.
  SemiQuadWalkerOptions pid;
  pid.law = VirtualConstraintControlLaw::kPid;
  pid.kp = 800.0;
  pid.ki = 0.1;
  pid.kd = 10.0;
  const SemiQuadWalker walker(pid);
  auto context = walker.get_diagram().CreateDefaultContext();
  walker.SetStateOnConstraint(context.get(), 3, 0.35, 0.0);
  Simulator simulator(walker.get_diagram(), std::move(context), TightOptions());
  simulator.AdvanceTo(0.05);
  const Eigen::VectorXd y = walker.get_controller().output_output_port().Eval(
      walker.get_diagram().GetSubsystemContext(walker.get_controller(), simulator.get_context()));
  EXPECT_GT(y.head(4).cwiseAbs().maxCoeff(), 1.0);  // [rad]; measured about 9
}



// The relabelled phase-2 landing pose (0.5711, 1.3705, 1.3, 2.2, 0.4).
Eigen::VectorXd NominalLandingPose() {
  models::SemiQuadVector q_minus, q_plus;
  Eigen::VectorXd q2;
  MakeSemiQuadPhaseConstraint(models::GetSemiQuadGaitPhase(2)).CalcConfiguration(2.7, &q2, nullptr, nullptr);
  for (int i = 0; i < 5; ++i) q_minus[i] = q2[i];
  models::CalcSemiQuadRelabelling(q_minus, models::SemiQuadImpact::kPhase2To3, &q_plus);
  return q_plus;
}

TEST(SemiQuadWalkerTest, DynamicDoubleSupportGivesBothFeetTheSameFrictionRatio) {
  SemiQuadWalkerOptions options;
  options.plant = MakeSemiQuadDynamicDoubleSupportOptions();
  const SemiQuadWalker walker(options);
  auto context = walker.get_diagram().CreateDefaultContext();
  walker.get_plant().SetState(context.get(), SemiQuadWalkerMode::kDoubleSupport,
                              NominalLandingPose(), Eigen::VectorXd::Zero(5));
  Simulator simulator(walker.get_diagram(), std::move(context), TightOptions());
  for (double t : {0.3, 1.0, 1.7}) {  // of the 2 s reconfiguration
    ASSERT_TRUE(simulator.AdvanceTo(t).succeeded());
    const Context& c =
        walker.get_diagram().GetSubsystemContext(walker.get_plant(), simulator.get_context());
    ASSERT_EQ(walker.get_plant().GetMode(c), SemiQuadWalkerMode::kDoubleSupport);
    const Eigen::VectorXd front = walker.get_plant().ground_reaction_output_port().Eval(c);
    const Eigen::VectorXd rear = walker.get_plant().rear_ground_reaction_output_port().Eval(c);
    // The squeeze makes the rear ratio the total's, so the front's is the same too.
    EXPECT_NEAR(rear[0] / rear[1], front[0] / front[1], 1e-9) << t;
    EXPECT_NEAR(front[1] + rear[1], 135.85, 5.0) << t;  // the weight, give or take m a_z
  }
  // The path ends at the phase-3 start on the ground (Phi_3 at 0.352748), at rest.
  ASSERT_TRUE(simulator.AdvanceTo(2.0 - 1e-9).succeeded());
  const Eigen::VectorXd x = walker.get_plant().state_output_port().Eval(
      walker.get_diagram().GetSubsystemContext(walker.get_plant(), simulator.get_context()));
  EXPECT_LT((x.head(5) - walker.get_plant().phase3_start()).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT(x.tail(5).cwiseAbs().maxCoeff(), 1e-3);
}

// The state of phase 3 a little off its constraint and moving, for the terms tests.
void SetMovingPhase3State(const SemiQuadWalker& walker, Context* root) {
  Eigen::VectorXd q(5), v(5);
  q << 0.36, 0.12, 2.41, -0.2, 0.3;  // [rad], near the phase-3 start
  v << 0.4, -0.3, 0.2, 0.5, -0.6;    // [rad/s], any
  walker.get_plant().SetState(root, SemiQuadWalkerMode::kPhase3, q, v);
}

TEST(SemiQuadWalkerTest, PlantTermsAreTheModelsAndReadOnlyTheState) {
  const SemiQuadWalker walker;
  const SemiQuadWalkerPlant& plant = walker.get_plant();
  auto root = walker.get_diagram().CreateDefaultContext();
  SetMovingPhase3State(walker, root.get());
  const Context& c = walker.get_diagram().GetSubsystemContext(plant, *root);
  const ManipulatorTerms& terms = plant.manipulator_terms_output_port().Eval<ManipulatorTerms>(c);
  const Eigen::VectorXd x = plant.state_output_port().Eval(c);
  Eigen::MatrixXd M;
  Eigen::VectorXd Cv, G;
  plant.manipulator_dynamics().calc_mass_matrix(x.head(5), &M);
  plant.manipulator_dynamics().calc_bias_term(x.head(5), x.tail(5), &Cv);
  plant.manipulator_dynamics().calc_gravity_term(x.head(5), &G);
  // The same MultibodyModel calls with another workspace: equal to the bit.
  EXPECT_EQ(terms.mass_matrix, M);
  EXPECT_EQ(terms.bias_term, Cv);
  EXPECT_EQ(terms.gravity_term, G);
  EXPECT_EQ(terms.mass_matrix_ldlt.matrixLDLT(), M.ldlt().matrixLDLT());
  EXPECT_FALSE(plant.HasDirectFeedthrough(plant.torque_input_port().get_index(),
                                          plant.manipulator_terms_output_port().get_index()));
}

TEST(SemiQuadWalkerTest, ControllerAndPlantShareOneEvaluationOfTheTerms) {
  const SemiQuadWalker walker;  // computed torque
  const SemiQuadWalkerPlant& plant = walker.get_plant();
  const VirtualConstraintController& controller = walker.get_controller();
  auto root = walker.get_diagram().CreateDefaultContext();
  SetMovingPhase3State(walker, root.get());
  Eigen::VectorXd xdot(walker.get_diagram().num_continuous_states());
  walker.get_diagram().CalcTimeDerivatives(*root, &xdot);
  const auto& plant_context =
      static_cast<const LeafContext&>(walker.get_diagram().GetSubsystemContext(plant, *root));
  ASSERT_EQ(xdot.size(), 14);  // the plant's 10, then the controller's integral
  // One evaluation of M, C v, G (and LDLT) for the plant's v' and the controller's torque.
  EXPECT_EQ(plant_context.cache_entry_computation_count(
                plant.GetCacheEntryIndex("output manipulator_terms")),
            1);
  // What the controller and the plant computed before they shared the terms, each from
  // the plant's functions: the same numbers to the bit.
  const auto& x = plant_context.get_continuous_state();
  const Eigen::VectorXd q = x.head(5), v = x.tail(5);
  Eigen::VectorXd u;
  controller.CalcTorque(static_cast<int>(SemiQuadWalkerMode::kPhase3), 0.0, q, v,
                        Eigen::VectorXd::Zero(4), Eigen::VectorXd::Constant(4, 400.0),
                        Eigen::VectorXd::Constant(4, 40.0), Eigen::VectorXd::Zero(4), &u);
  const Context& controller_context =
      walker.get_diagram().GetSubsystemContext(controller, *root);
  EXPECT_EQ(controller.torque_output_port().Eval(controller_context), u);
  const ManipulatorDynamics& d = plant.manipulator_dynamics();
  Eigen::MatrixXd M;
  Eigen::VectorXd Cv, G;
  d.calc_mass_matrix(q, &M);
  d.calc_bias_term(q, v, &Cv);
  d.calc_gravity_term(q, &G);
  const Eigen::VectorXd tau = d.actuation_matrix * u;
  const Eigen::VectorXd vdot = M.ldlt().solve(tau - Cv - G);
  EXPECT_EQ(plant.GetMode(*root), SemiQuadWalkerMode::kPhase3);
  EXPECT_EQ(Eigen::VectorXd(xdot.segment(5, 5)), vdot);
}

}  // namespace
}  // namespace poincare::diagrams
