// SimbodyPlant: its state, ports and prerequisites; derivatives and outputs against the
// MultibodyModel it wraps; the per-context forward-dynamics cache and workspace; the
// reflected-inertia option; error messages; energy conservation under Dormand-Prince.

#include "poincare/systems/simbody_plant.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Cholesky>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/simulator.h"
#include "poincare/systems/constant.h"
#include "poincare/systems/manipulator_terms.h"
#include "poincare/systems/virtual_constraint_controller.h"
#include "poincare/testing/matchers.h"
#include "poincare/tests/systems/simbody_plant_test_models.h"

namespace poincare {
namespace {

using poincare::testing::IsNear;
using poincare::testing::ThrowsWithMessage;
using test::MakeDoublePendulum;
using test::MakeTable31Chain;

// A generic moving state of the five-link chain (q [rad], v [rad/s]).
Eigen::VectorXd ChainQ() {
  Eigen::VectorXd q(5);
  q << 1.3, -0.4, 0.7, -0.9, 0.35;
  return q;
}
Eigen::VectorXd ChainV() {
  Eigen::VectorXd v(5);
  v << 0.8, -1.1, 0.5, 1.4, -0.6;
  return v;
}

SimbodyPlantOptions ActuatedChainOptions() {
  SimbodyPlantOptions options;
  options.actuated_joints = {"q2", "q3", "q4", "q5"};
  options.declare_applied_generalized_force_input = true;
  return options;
}

int ForwardDynamicsCacheIndex(const SimbodyPlant& plant) {
  return plant.GetCacheEntryIndex("forward_dynamics");
}

LeafContext& AsLeaf(Context& context) { return static_cast<LeafContext&>(context); }

// ---------------------------------------------------------------------------------------
// State and ports.

TEST(SimbodyPlantTest, StateIsQThenVNamedByTheModelCoordinates) {
  const SimbodyPlant plant{MultibodyModel(MakeTable31Chain())};
  ASSERT_EQ(plant.num_continuous_states(), 10);
  const std::vector<std::string> expected = {"q1",     "q2",     "q3",     "q4",     "q5",
                                             "q1_dot", "q2_dot", "q3_dot", "q4_dot", "q5_dot"};
  EXPECT_EQ(plant.continuous_state_names(), expected);
}

TEST(SimbodyPlantTest, UnactuatedPlantHasNoInputPorts) {
  const SimbodyPlant plant{MultibodyModel(MakeTable31Chain())};
  EXPECT_EQ(plant.num_input_ports(), 0);
  EXPECT_FALSE(plant.has_actuation_input_port());
  EXPECT_THAT([&] { plant.actuation_input_port(); },
              ThrowsWithMessage("has no actuation input because it has no actuated joints"));
}

TEST(SimbodyPlantTest, ActuationPortHasOneElementPerListedJointNamedByTheJoint) {
  const SimbodyPlant plant(MultibodyModel(MakeTable31Chain()), ActuatedChainOptions());
  EXPECT_EQ(plant.actuation_input_port().get_name(), "actuation");
  EXPECT_EQ(plant.actuation_input_port().size(), 4);
  EXPECT_EQ(plant.actuation_input_port().element_names(),
            (std::vector<std::string>{"q2", "q3", "q4", "q5"}));
  EXPECT_EQ(plant.applied_generalized_force_input_port().size(), 5);
}

TEST(SimbodyPlantTest, StateOutputsEqualTheContextState) {
  const SimbodyPlant plant{MultibodyModel(MakeTable31Chain())};
  auto context = plant.CreateDefaultContext();
  plant.SetPositions(context.get(), ChainQ());
  plant.SetVelocities(context.get(), ChainV());
  Eigen::VectorXd x(10);
  x << ChainQ(), ChainV();
  EXPECT_THAT(plant.state_output_port().Eval(*context), IsNear(x, 0.0));
  EXPECT_THAT(plant.q_output_port().Eval(*context), IsNear(ChainQ(), 0.0));
  EXPECT_THAT(plant.v_output_port().Eval(*context), IsNear(ChainV(), 0.0));
}

TEST(SimbodyPlantTest, StateAndPointOutputsHaveNoDirectFeedthrough) {
  SimbodyPlantOptions options = ActuatedChainOptions();
  options.points = {{"swing_foot", "link5", Eigen::Vector3d(0.15, 0.0, 0.0)}};
  const SimbodyPlant plant(MultibodyModel(MakeTable31Chain()), options);
  const std::vector<const OutputPort*> state_outputs = {
      &plant.state_output_port(), &plant.q_output_port(), &plant.v_output_port(),
      &plant.GetPointPositionOutputPort("swing_foot"),
      &plant.GetPointVelocityOutputPort("swing_foot")};
  for (int input = 0; input < plant.num_input_ports(); ++input)
    for (const OutputPort* output : state_outputs)
      EXPECT_FALSE(plant.HasDirectFeedthrough(input, output->get_index()))
          << output->get_name() << " from input " << input;
}

TEST(SimbodyPlantTest, AccelerationAndBaseReactionOutputsDependDirectlyOnBothInputs) {
  const SimbodyPlant plant(MultibodyModel(MakeTable31Chain()), ActuatedChainOptions());
  for (int input = 0; input < 2; ++input) {
    EXPECT_TRUE(plant.HasDirectFeedthrough(
        input, plant.generalized_acceleration_output_port().get_index()));
    EXPECT_TRUE(
        plant.HasDirectFeedthrough(input, plant.base_reaction_force_output_port().get_index()));
  }
}

// ---------------------------------------------------------------------------------------
// Dynamics against the model.

TEST(SimbodyPlantTest, DerivativesEqualModelForwardDynamicsOfActuationPlusAppliedForce) {
  const MultibodyModel model(MakeTable31Chain());
  const SimbodyPlant plant(model, ActuatedChainOptions());
  auto context = plant.CreateDefaultContext();
  plant.SetPositions(context.get(), ChainQ());
  plant.SetVelocities(context.get(), ChainV());
  const Eigen::Vector4d u(1.5, -2.0, 0.7, 3.1);  // [N m] on q2..q5
  Eigen::VectorXd applied(5);
  applied << 0.3, -0.2, 0.1, 0.05, -0.4;  // [N m] on q1..q5
  context->FixInputPortValue(plant.actuation_input_port().get_index(), u);
  context->FixInputPortValue(plant.applied_generalized_force_input_port().get_index(), applied);

  // tau = B u + applied, then the model's own forward dynamics: the plant must add nothing.
  Eigen::VectorXd tau = applied;
  tau.tail(4) += u;
  auto workspace = model.MakeWorkspace();
  Eigen::VectorXd vdot;
  model.CalcForwardDynamics(workspace.get(), ChainQ(), ChainV(), tau, &vdot);
  Eigen::VectorXd expected(10);
  expected << ChainV(), vdot;

  Eigen::VectorXd xdot;
  plant.CalcTimeDerivatives(*context, &xdot);
  // The same computation on the same numbers: equal to the last bit.
  EXPECT_THAT(xdot, IsNear(expected, 0.0));
  EXPECT_THAT(plant.generalized_acceleration_output_port().Eval(*context), IsNear(vdot, 0.0));
  EXPECT_THAT(plant.EvalForwardDynamics(*context), IsNear(vdot, 0.0));
}

TEST(SimbodyPlantTest, ActuationElementKDrivesTheKthListedJoint) {
  const MultibodyModel model(MakeTable31Chain());
  SimbodyPlantOptions options;
  options.actuated_joints = {"q4", "q2"};  // deliberately not in coordinate order
  const SimbodyPlant plant(model, options);
  EXPECT_THAT(plant.actuation_matrix(),
              IsNear((Eigen::MatrixXd(5, 2) << 0, 0, 0, 1, 0, 0, 1, 0, 0, 0).finished(), 0.0));
  auto context = plant.CreateDefaultContext();
  plant.SetPositions(context.get(), ChainQ());
  context->FixInputPortValue(0, Eigen::Vector2d(2.0, -5.0));  // 2 N m on q4, -5 N m on q2
  Eigen::VectorXd tau(5);
  tau << 0.0, -5.0, 0.0, 2.0, 0.0;
  auto workspace = model.MakeWorkspace();
  Eigen::VectorXd vdot;
  model.CalcForwardDynamics(workspace.get(), ChainQ(), Eigen::VectorXd::Zero(5), tau, &vdot);
  EXPECT_THAT(plant.EvalForwardDynamics(*context), IsNear(vdot, 0.0));
  Eigen::VectorXd generalized_force;
  plant.CalcGeneralizedForce(*context, &generalized_force);
  EXPECT_THAT(generalized_force, IsNear(tau, 0.0));
}

TEST(SimbodyPlantTest, MissingAppliedForceValueCountsAsZeroInABareContext) {
  const SimbodyPlant plant(MultibodyModel(MakeTable31Chain()), ActuatedChainOptions());
  auto with = plant.CreateDefaultContext();
  auto without = plant.CreateDefaultContext();
  for (Context* c : {with.get(), without.get()}) {
    plant.SetPositions(c, ChainQ());
    c->FixInputPortValue(0, Eigen::Vector4d(1.0, 2.0, 3.0, 4.0));
  }
  with->FixInputPortValue(1, Eigen::VectorXd::Zero(5));
  EXPECT_THAT(plant.EvalForwardDynamics(*without), IsNear(plant.EvalForwardDynamics(*with), 0.0));
}

TEST(SimbodyPlantTest, MassMatrixBiasAndGravityEqualTheModel) {
  const MultibodyModel model(MakeTable31Chain());
  const SimbodyPlant plant(model);
  auto context = plant.CreateDefaultContext();
  plant.SetPositions(context.get(), ChainQ());
  plant.SetVelocities(context.get(), ChainV());
  auto ws = model.MakeWorkspace();
  Eigen::MatrixXd M, M_model;
  Eigen::VectorXd Cv, Cv_model, G, G_model;
  plant.CalcMassMatrix(*context, &M);
  plant.CalcBiasTerm(*context, &Cv);
  plant.CalcGravityTerm(*context, &G);
  model.CalcMassMatrix(ws.get(), ChainQ(), &M_model);
  model.CalcBiasTerm(ws.get(), ChainQ(), ChainV(), &Cv_model);
  model.CalcGravityTerm(ws.get(), ChainQ(), &G_model);
  EXPECT_THAT(M, IsNear(M_model, 0.0));
  EXPECT_THAT(Cv, IsNear(Cv_model, 0.0));
  EXPECT_THAT(G, IsNear(G_model, 0.0));
  EXPECT_DOUBLE_EQ(plant.total_mass(), 13.848);  // sum of Table 3.1's masses [kg]
}

TEST(SimbodyPlantTest, PointOutputsEqualModelKinematics) {
  const MultibodyModel model(MakeTable31Chain());
  SimbodyPlant plant(model);
  const Eigen::Vector3d p_L5F(0.15, 0.0, 0.0);  // the swing foot, end of link 5 [m]
  plant.AddPointOutput("swing_foot", "link5", p_L5F);
  auto context = plant.CreateDefaultContext();
  plant.SetPositions(context.get(), ChainQ());
  plant.SetVelocities(context.get(), ChainV());
  auto ws = model.MakeWorkspace();
  Eigen::Vector3d p, v;
  model.CalcPointPositionInWorld(ws.get(), ChainQ(), "link5", p_L5F, &p);
  model.CalcPointVelocityInWorld(ws.get(), ChainQ(), ChainV(), "link5", p_L5F, &v);
  EXPECT_THAT(plant.GetPointPositionOutputPort("swing_foot").Eval(*context), IsNear(p, 0.0));
  EXPECT_THAT(plant.GetPointVelocityOutputPort("swing_foot").Eval(*context), IsNear(v, 0.0));
  EXPECT_EQ(plant.GetPointPositionOutputPort("swing_foot").get_name(), "swing_foot_position");
  Eigen::MatrixXd J;
  plant.CalcPointJacobian(*context, "link5", p_L5F, &J);
  // v_WP = J v, to rounding of a 3x5 product of O(1) numbers.
  EXPECT_THAT(Eigen::VectorXd(J * ChainV()), IsNear(v, 1e-14));
}

TEST(SimbodyPlantTest, BaseReactionOfAStillChainHeldByItsGravityTermIsItsWeight) {
  const SimbodyPlant plant(MultibodyModel(MakeTable31Chain()), ActuatedChainOptions());
  auto context = plant.CreateDefaultContext();
  plant.SetPositions(context.get(), ChainQ());
  Eigen::VectorXd G;
  plant.CalcGravityTerm(*context, &G);
  // tau = G on every coordinate (the ankle through the applied force) holds it still.
  context->FixInputPortValue(0, Eigen::VectorXd(G.tail(4)));
  Eigen::VectorXd applied = Eigen::VectorXd::Zero(5);
  applied[0] = G[0];
  context->FixInputPortValue(1, applied);
  EXPECT_THAT(plant.EvalForwardDynamics(*context), IsNear(Eigen::VectorXd::Zero(5), 1e-12));
  // The pin carries the weight: 13.848 kg x 9.81 m/s^2 = 135.84888 N upwards.
  Eigen::Vector3d f;
  plant.CalcBaseReactionForce(*context, &f);
  EXPECT_THAT(f, IsNear(Eigen::Vector3d(0.0, 0.0, 13.848 * 9.81), 1e-10));
  EXPECT_THAT(plant.base_reaction_force_output_port().Eval(*context), IsNear(f, 0.0));
}

TEST(SimbodyPlantTest, QueriesAcceptTheRootContextOfADiagram) {
  DiagramBuilder builder;
  SimbodyPlantOptions options;
  options.actuated_joints = {"q2", "q3", "q4", "q5"};
  auto* plant = builder.AddNamedSystem(
      "plant", std::make_unique<SimbodyPlant>(MultibodyModel(MakeTable31Chain()), options));
  auto* torque = builder.AddNamedSystem("torque", std::make_unique<Constant>(
                                                      Eigen::Vector4d(0.1, 0.2, 0.3, 0.4)));
  builder.Connect(torque->output_port(), plant->actuation_input_port());
  auto diagram = builder.Build();
  auto root = diagram->CreateDefaultContext();
  plant->SetPositions(root.get(), ChainQ());
  EXPECT_THAT(plant->GetPositions(*root), IsNear(ChainQ(), 0.0));
  const Context& mine = diagram->GetSubsystemContext(*plant, *root);
  EXPECT_THAT(plant->EvalForwardDynamics(*root), IsNear(plant->EvalForwardDynamics(mine), 0.0));
}

// ---------------------------------------------------------------------------------------
// The manipulator_terms output.

TEST(SimbodyPlantTest, ManipulatorTermsAreTheMassMatrixBiasAndGravityWithReflectedInertia) {
  SimbodyPlantOptions options = ActuatedChainOptions();
  options.reflected_rotor_inertias = {{"q2", 0.05}, {"q4", 0.02}};  // [kg m^2]
  const SimbodyPlant plant(MultibodyModel(MakeTable31Chain()), options);
  auto context = plant.CreateDefaultContext();
  plant.SetPositions(context.get(), ChainQ());
  plant.SetVelocities(context.get(), ChainV());
  context->FixInputPortValue(0, Eigen::Vector4d(1.0, -2.0, 3.0, 0.5));
  const ManipulatorTerms& terms =
      plant.manipulator_terms_output_port().Eval<ManipulatorTerms>(*context);
  Eigen::MatrixXd M;
  Eigen::VectorXd Cv, G, tau;
  plant.CalcMassMatrix(*context, &M);
  plant.CalcBiasTerm(*context, &Cv);
  plant.CalcGravityTerm(*context, &G);
  // The same model calls: equal to the bit, M with the reflected inertias on its diagonal.
  EXPECT_EQ(terms.mass_matrix, M);
  EXPECT_EQ(terms.bias_term, Cv);
  EXPECT_EQ(terms.gravity_term, G);
  // Its factorization gives the plant's v' (computed with C v + G in one inverse-dynamics
  // call, so to rounding: |v'| ~ 10..100, 1e-12 relative).
  plant.CalcGeneralizedForce(*context, &tau);
  const Eigen::VectorXd vdot = terms.mass_matrix_ldlt.solve(tau - Cv - G);
  EXPECT_THAT(vdot, IsNear(plant.EvalForwardDynamics(*context), 1e-10));
  for (int input = 0; input < plant.num_input_ports(); ++input)
    EXPECT_FALSE(
        plant.HasDirectFeedthrough(input, plant.manipulator_terms_output_port().get_index()));
}

TEST(SimbodyPlantTest, ManipulatorTermsFeedAComputedTorqueController) {
  // A controller on a URDF plant reads the plant's terms: no functions needed, and the
  // closed loop holds q2 = 0.3 + 0.2 q1 as computed torque makes it (y'' = -Kd y' - Kp y
  // from y(0) = 0, y'(0) = 0 stays 0 to the integrator's tolerance).
  const SimbodyPlant* plant = nullptr;
  VirtualConstraintController* controller = nullptr;
  DiagramBuilder builder;
  SimbodyPlantOptions options;
  options.actuated_joints = {"elbow"};
  plant = builder.AddNamedSystem("pendulum", std::make_unique<SimbodyPlant>(
                                                  MultibodyModel(MakeDoublePendulum()), options));
  ManipulatorDynamics sizes;
  sizes.num_positions = 2;
  sizes.actuation_matrix = plant->actuation_matrix();
  VirtualConstraintControllerOptions law;
  law.manipulator_terms_input = true;
  controller = builder.AddNamedSystem(
      "controller", std::make_unique<VirtualConstraintController>(
                        std::vector<VirtualConstraint>{VirtualConstraint::MakeWithThetaCoordinate(
                            2, 0, {ConstraintCurve::Polynomial(0.0, {0.3, 0.2})})},
                        sizes, law));
  builder.Connect(plant->state_output_port(), controller->state_input_port());
  builder.Connect(plant->manipulator_terms_output_port(),
                  controller->manipulator_terms_input_port());
  builder.Connect(controller->torque_output_port(), plant->actuation_input_port());
  const auto diagram = builder.Build("closed_loop");
  auto context = diagram->CreateDefaultContext();
  const double q1 = 0.5;
  plant->SetPositions(context.get(), Eigen::Vector2d(q1, 0.3 + 0.2 * q1));
  Simulator simulator(*diagram, std::move(context),
                      {.integrator = {.relative_tolerance = 1e-10, .absolute_tolerance = 1e-10}});
  ASSERT_TRUE(simulator.AdvanceTo(1.0).succeeded());
  const Eigen::VectorXd q = plant->GetPositions(simulator.get_context());
  EXPECT_GT(std::abs(q[0] - q1), 0.05);  // it swung
  EXPECT_NEAR(q[1], 0.3 + 0.2 * q[0], 1e-7);
}

// ---------------------------------------------------------------------------------------
// Caching and threads.

TEST(SimbodyPlantTest, ForwardDynamicsIsComputedOncePerStateAndInput) {
  SimbodyPlantOptions options = ActuatedChainOptions();
  options.points = {{"hip", "link3", Eigen::Vector3d::Zero()}};
  const SimbodyPlant plant(MultibodyModel(MakeTable31Chain()), options);
  const int cache = ForwardDynamicsCacheIndex(plant);
  ASSERT_GE(cache, 0);
  auto context = plant.CreateDefaultContext();
  LeafContext& leaf = AsLeaf(*context);
  plant.SetPositions(context.get(), ChainQ());
  context->FixInputPortValue(0, Eigen::Vector4d(1.0, 2.0, 3.0, 4.0));
  Eigen::VectorXd xdot;
  Eigen::Vector3d f;
  plant.CalcTimeDerivatives(*context, &xdot);
  plant.generalized_acceleration_output_port().Eval(*context);
  plant.base_reaction_force_output_port().Eval(*context);
  plant.CalcBaseReactionForce(*context, &f);
  plant.CalcTimeDerivatives(*context, &xdot);
  EXPECT_EQ(leaf.cache_entry_computation_count(cache), 1);
  // Outputs that do not need the dynamics do not compute them.
  plant.GetPointPositionOutputPort("hip").Eval(*context);
  EXPECT_EQ(leaf.cache_entry_computation_count(cache), 1);
  // A new state, a new input and a new parameter each invalidate it once.
  plant.SetVelocities(context.get(), ChainV());
  plant.CalcTimeDerivatives(*context, &xdot);
  EXPECT_EQ(leaf.cache_entry_computation_count(cache), 2);
  context->FixInputPortValue(0, Eigen::Vector4d(1.0, 2.0, 3.0, 5.0));
  plant.CalcTimeDerivatives(*context, &xdot);
  EXPECT_EQ(leaf.cache_entry_computation_count(cache), 3);
  leaf.SetNumericParameter(plant.reflected_rotor_inertia_parameter_index(),
                           Eigen::VectorXd::Constant(5, 0.01));
  plant.CalcTimeDerivatives(*context, &xdot);
  EXPECT_EQ(leaf.cache_entry_computation_count(cache), 4);
}

TEST(SimbodyPlantTest, ClonedContextHasTheSameValuesAndItsOwnWorkspace) {
  const SimbodyPlant plant{MultibodyModel(MakeTable31Chain())};
  auto context = plant.CreateDefaultContext();
  plant.SetPositions(context.get(), ChainQ());
  plant.SetVelocities(context.get(), ChainV());
  const Eigen::VectorXd vdot = plant.EvalForwardDynamics(*context);
  auto clone = context->Clone();
  // Interleave the two contexts: neither may see the other's workspace contents.
  plant.SetVelocities(context.get(), 2.0 * ChainV());  // C v is quadratic in v: a new vdot
  const Eigen::VectorXd vdot_faster = plant.EvalForwardDynamics(*context);
  EXPECT_THAT(plant.EvalForwardDynamics(*clone), IsNear(vdot, 0.0));
  EXPECT_THAT(vdot_faster, ::testing::Not(IsNear(vdot, 1e-6)));
}

TEST(SimbodyPlantTest, ThreadsWithTheirOwnContextsGiveTheSerialResults) {
  const SimbodyPlant plant(MultibodyModel(MakeTable31Chain()), ActuatedChainOptions());
  constexpr int kThreads = 4;
  constexpr int kStates = 200;
  auto state = [](int t, int k) {
    Eigen::VectorXd x(10);
    for (int i = 0; i < 10; ++i) x[i] = std::sin(0.37 * (i + 1) * (k + 1) + 1.9 * t);
    return x;
  };
  auto run = [&](int t, std::vector<Eigen::VectorXd>* out) {
    auto context = plant.CreateDefaultContext();
    context->FixInputPortValue(0, Eigen::Vector4d(0.1 * t, -0.2, 0.3, 0.4));
    Eigen::VectorXd xdot;
    for (int k = 0; k < kStates; ++k) {
      context->SetContinuousStateVector(state(t, k));
      plant.CalcTimeDerivatives(*context, &xdot);
      out->push_back(xdot);
    }
  };
  std::vector<std::vector<Eigen::VectorXd>> serial(kThreads), parallel(kThreads);
  for (int t = 0; t < kThreads; ++t) run(t, &serial[t]);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) threads.emplace_back(run, t, &parallel[t]);
  for (std::thread& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t)
    for (int k = 0; k < kStates; ++k)
      ASSERT_THAT(parallel[t][k], IsNear(serial[t][k], 0.0)) << "thread " << t << " state " << k;
}

// ---------------------------------------------------------------------------------------
// Reflected rotor inertia.

TEST(SimbodyPlantTest, ReflectedRotorInertiaAddsExactlyItsDiagonalToTheMassMatrix) {
  const MultibodyModel model(MakeTable31Chain());
  SimbodyPlant plant(model);
  // Table 3.4 (second seed): knee motors on q2 and q5, haunch motors on q3 and q4, n = 50.
  const double knee = 50.0 * 50.0 * 2.26e-5;    // 0.0565 kg m^2
  const double haunch = 50.0 * 50.0 * 3.25e-5;  // 0.08125 kg m^2
  plant.AddReflectedRotorInertia("q2", knee);
  plant.AddReflectedRotorInertia("q3", haunch);
  plant.AddReflectedRotorInertia("q4", haunch);
  plant.AddReflectedRotorInertia("q5", knee);
  Eigen::VectorXd r(5);
  r << 0.0, knee, haunch, haunch, knee;
  EXPECT_THAT(plant.default_reflected_rotor_inertia(), IsNear(r, 0.0));
  auto context = plant.CreateDefaultContext();
  plant.SetPositions(context.get(), ChainQ());
  Eigen::MatrixXd M, M_model;
  plant.CalcMassMatrix(*context, &M);
  auto ws = model.MakeWorkspace();
  model.CalcMassMatrix(ws.get(), ChainQ(), &M_model);
  const Eigen::MatrixXd expected = M_model + Eigen::MatrixXd(r.asDiagonal());
  EXPECT_THAT(M, IsNear(expected, 0.0));  // exactly: the same additions
}

TEST(SimbodyPlantTest, ReflectedRotorInertiaForwardDynamicsSolveTheAugmentedEquations) {
  const MultibodyModel model(MakeTable31Chain());
  SimbodyPlantOptions options = ActuatedChainOptions();
  options.reflected_rotor_inertias = {{"q2", 0.0565}, {"q3", 0.08125}};
  const SimbodyPlant plant(model, options);
  auto context = plant.CreateDefaultContext();
  plant.SetPositions(context.get(), ChainQ());
  plant.SetVelocities(context.get(), ChainV());
  const Eigen::Vector4d u(1.0, -1.0, 0.5, 0.25);
  context->FixInputPortValue(0, u);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(5);
  tau.tail(4) = u;
  Eigen::MatrixXd M;
  Eigen::VectorXd Cv, G;
  plant.CalcMassMatrix(*context, &M);  // includes the reflected terms
  plant.CalcBiasTerm(*context, &Cv);
  plant.CalcGravityTerm(*context, &G);
  const Eigen::VectorXd expected = M.ldlt().solve(tau - Cv - G);
  // Two solves of one SPD system of condition about 1e3: agree to about 1e-13 of |vdot|.
  EXPECT_THAT(plant.EvalForwardDynamics(*context), IsNear(expected, 1e-11));

  // The same as the multibody layer's own joint reflected inertia.
  MultibodyDescription d = MakeTable31Chain();
  d.joints[1].reflected_inertia = 0.0565;
  d.joints[2].reflected_inertia = 0.08125;
  const MultibodyModel with_rotors(d);
  auto ws = with_rotors.MakeWorkspace();
  Eigen::VectorXd vdot;
  with_rotors.CalcForwardDynamics(ws.get(), ChainQ(), ChainV(), tau, &vdot);
  EXPECT_THAT(plant.EvalForwardDynamics(*context), IsNear(vdot, 1e-11));
  EXPECT_NEAR(plant.CalcKineticEnergy(*context),
              with_rotors.CalcKineticEnergy(ws.get(), ChainQ(), ChainV()), 1e-13);
}

// ---------------------------------------------------------------------------------------
// Errors.

TEST(SimbodyPlantErrorTest, UnknownActuatedJointIsRejectedWithTheValidJoints) {
  SimbodyPlantOptions options;
  options.actuated_joints = {"q2", "knee"};
  EXPECT_THAT([&] { SimbodyPlant plant(MultibodyModel(MakeTable31Chain()), options); },
              ThrowsWithMessage("SimbodyPlant::SimbodyPlant\\(\\): actuated joint 'knee': model "
                                "'table31_chain' has no joint with a coordinate of this name; "
                                "its joints with a coordinate are 'q1', 'q2', 'q3', 'q4', "
                                "'q5'\\."));
}

TEST(SimbodyPlantErrorTest, JointListedTwiceAsActuatedIsRejected) {
  SimbodyPlantOptions options;
  options.actuated_joints = {"q2", "q3", "q2"};
  EXPECT_THAT([&] { SimbodyPlant plant(MultibodyModel(MakeTable31Chain()), options); },
              ThrowsWithMessage("actuated joint 'q2' of model 'table31_chain' is listed twice "
                                "\\(elements 0 and 2 of actuated_joints\\)"));
}

TEST(SimbodyPlantErrorTest, ActuationOfTheWrongSizeIsRejected) {
  const SimbodyPlant plant(MultibodyModel(MakeTable31Chain()), ActuatedChainOptions());
  auto context = plant.CreateDefaultContext();
  EXPECT_THAT([&] { context->FixInputPortValue(0, Eigen::VectorXd::Zero(5)); },
              ThrowsWithMessage("input port 'actuation' .* has size 4 but the value has size 5"));
}

TEST(SimbodyPlantErrorTest, ActuationWithoutAValueSaysHowToGiveIt) {
  const SimbodyPlant plant(MultibodyModel(MakeTable31Chain()), ActuatedChainOptions());
  auto context = plant.CreateDefaultContext();
  EXPECT_THAT([&] { plant.EvalForwardDynamics(*context); },
              ThrowsWithMessage("input port 'actuation' .* has no value.*FixInputPortValue"));
}

TEST(SimbodyPlantErrorTest, PositionsOfTheWrongSizeAreRejected) {
  const SimbodyPlant plant{MultibodyModel(MakeTable31Chain())};
  auto context = plant.CreateDefaultContext();
  EXPECT_THAT([&] { plant.SetPositions(context.get(), Eigen::VectorXd::Zero(4)); },
              ThrowsWithMessage("SimbodyPlant::SetPositions\\(\\): .*q has size 4; expected "
                                "num_positions\\(\\) = 5 \\('q1', 'q2', 'q3', 'q4', 'q5'\\)"));
}

TEST(SimbodyPlantErrorTest, PointOnUnknownLinkIsRejectedWithTheLinks) {
  SimbodyPlant plant{MultibodyModel(MakeTable31Chain())};
  EXPECT_THAT([&] { plant.AddPointOutput("toe", "foot", Eigen::Vector3d::Zero()); },
              ThrowsWithMessage("point 'toe': model 'table31_chain' has no link 'foot'; its links "
                                "are 'link1', 'link2', 'link3', 'link4', 'link5'\\."));
}

TEST(SimbodyPlantErrorTest, PointNameUsedTwiceIsRejected) {
  SimbodyPlant plant{MultibodyModel(MakeTable31Chain())};
  plant.AddPointOutput("foot", "link5", Eigen::Vector3d(0.15, 0, 0));
  EXPECT_THAT([&] { plant.AddPointOutput("foot", "link1", Eigen::Vector3d::Zero()); },
              ThrowsWithMessage("already has a point 'foot' \\(on link 'link5'\\)"));
}

TEST(SimbodyPlantErrorTest, DeclarationsAfterTheFirstContextAreRejected) {
  SimbodyPlant plant{MultibodyModel(MakeTable31Chain())};
  plant.CreateDefaultContext();
  EXPECT_THAT([&] { plant.AddPointOutput("foot", "link5", Eigen::Vector3d::Zero()); },
              ThrowsWithMessage("AddPointOutput\\(\\): plant '.*' already made a context"));
  EXPECT_THAT([&] { plant.AddReflectedRotorInertia("q2", 0.05); },
              ThrowsWithMessage("AddReflectedRotorInertia\\(\\): plant '.*' already made a "
                                "context"));
}

TEST(SimbodyPlantErrorTest, NegativeReflectedInertiaIsRejected) {
  SimbodyPlant plant{MultibodyModel(MakeTable31Chain())};
  EXPECT_THAT([&] { plant.AddReflectedRotorInertia("q3", -0.25); },
              ThrowsWithMessage("joint 'q3' of plant '.*': the reflected inertia is -0.25; "
                                "expected a finite n\\^2 J_m >= 0"));
}

TEST(SimbodyPlantErrorTest, UnknownPointPortListsThePoints) {
  SimbodyPlantOptions options;
  options.points = {{"hip", "link3", Eigen::Vector3d::Zero()}};
  const SimbodyPlant plant(MultibodyModel(MakeTable31Chain()), options);
  EXPECT_THAT([&] { plant.GetPointVelocityOutputPort("knee"); },
              ThrowsWithMessage("has no point 'knee'; its points are 'hip'"));
}

TEST(SimbodyPlantErrorTest, ContextOfAnotherSystemIsRejected) {
  const SimbodyPlant plant{MultibodyModel(MakeTable31Chain())};
  const Constant other(1.0);
  auto context = other.CreateDefaultContext();
  Eigen::MatrixXd M;
  EXPECT_THAT([&] { plant.CalcMassMatrix(*context, &M); },
              ThrowsWithMessage("SimbodyPlant::CalcMassMatrix\\(\\): the context belongs to "
                                "system"));
}

// ---------------------------------------------------------------------------------------
// Energy conservation through the Simulator.

// Runs the unactuated plant from (q0, v0) for 10 s under Dormand-Prince with relative and
// absolute tolerances 1e-12 and returns max |E(t) - E(0)| / |E(0)| over samples every 0.05 s.
double MaxRelativeEnergyDrift(const MultibodyDescription& description, const Eigen::VectorXd& q0,
                              const Eigen::VectorXd& v0, double* E0_out = nullptr) {
  SimbodyPlant plant{MultibodyModel(description)};
  plant.set_default_positions(q0);
  plant.set_default_velocities(v0);
  SimulatorOptions options;
  options.scheme = IntegrationScheme::kDormandPrince;
  options.integrator.relative_tolerance = 1e-12;
  options.integrator.absolute_tolerance = 1e-12;
  Simulator simulator(plant, options);
  auto energy = [&] {
    return plant.CalcKineticEnergy(simulator.get_context()) +
           plant.CalcPotentialEnergy(simulator.get_context());
  };
  const double E0 = energy();
  if (E0_out != nullptr) *E0_out = E0;
  double worst = 0.0;
  for (int k = 1; k <= 200; ++k) {
    const SimulatorStatus status = simulator.AdvanceTo(0.05 * k);
    EXPECT_TRUE(status.succeeded()) << status.FormatMessage();
    worst = std::max(worst, std::abs(energy() - E0) / std::abs(E0));
  }
  return worst;
}

TEST(SimbodyPlantEnergyTest, UnactuatedTable31ChainConservesEnergyOverTenSeconds) {
  // Released nearly upright and moving: the chain falls and tumbles about its pin.
  double E0 = 0.0;
  const double drift = MaxRelativeEnergyDrift(MakeTable31Chain(), ChainQ(), ChainV(), &E0);
  RecordProperty("max_relative_energy_drift", std::to_string(drift));
  std::printf("Table 3.1 chain: E0 = %.6f J, max relative energy drift over 10 s = %.3e\n", E0,
              drift);
  EXPECT_LE(drift, 1e-8);
}

TEST(SimbodyPlantEnergyTest, DoublePendulumConservesEnergyOverTenSeconds) {
  double E0 = 0.0;
  const double drift = MaxRelativeEnergyDrift(MakeDoublePendulum(), Eigen::Vector2d(2.0, -1.0),
                                              Eigen::Vector2d(0.5, 3.0), &E0);
  RecordProperty("max_relative_energy_drift", std::to_string(drift));
  std::printf("double pendulum: E0 = %.6f J, max relative energy drift over 10 s = %.3e\n", E0,
              drift);
  EXPECT_LE(drift, 1e-8);
}

}  // namespace
}  // namespace poincare
