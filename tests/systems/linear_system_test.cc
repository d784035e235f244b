// LinearSystem: x' = A x + B u, y = C x + D u; dimension checks by message, feedthrough
// declared from D, and a simulated free response against the matrix exponential.
#include "poincare/systems/linear_system.h"

#include <cmath>
#include <memory>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>
#include <gtest/gtest.h>

#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/error.h"
#include "poincare/framework/evaluation_plan.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/simulator.h"
#include "poincare/systems/gain.h"
#include "poincare/systems/integrator_system.h"
#include "poincare/testing/matchers.h"

namespace poincare {
namespace {

using poincare::testing::IsNear;
using poincare::testing::ThrowsWithMessage;

// n = 2, m = 1, p = 2.
struct Matrices {
  Eigen::MatrixXd A{{0.0, 1.0}, {-2.0, -3.0}};
  Eigen::MatrixXd B{{0.0}, {1.0}};
  Eigen::MatrixXd C{{1.0, 0.0}, {0.0, 2.0}};
  Eigen::MatrixXd D{{0.0}, {0.0}};
};

TEST(LinearSystemTest, DerivativesAreAxPlusBu) {
  const Matrices m;
  LinearSystem system(m.A, m.B, m.C, m.D);
  system.set_default_state(Eigen::Vector2d(1.0, 2.0));
  auto context = system.CreateDefaultContext();
  context->FixInputPortValue(0, Eigen::VectorXd::Constant(1, 4.0));
  Eigen::VectorXd xdot;
  system.CalcTimeDerivatives(*context, &xdot);
  // [0 1; -2 -3] [1; 2] + [0; 1] 4 = [2; -4].
  EXPECT_THAT(xdot, IsNear(Eigen::Vector2d(2.0, -4.0), 0.0));
}

TEST(LinearSystemTest, OutputIsCxPlusDu) {
  Matrices m;
  m.D = Eigen::MatrixXd{{1.0}, {-1.0}};
  LinearSystem system(m.A, m.B, m.C, m.D);
  system.set_default_state(Eigen::Vector2d(1.0, 2.0));
  auto context = system.CreateDefaultContext();
  context->FixInputPortValue(0, Eigen::VectorXd::Constant(1, 4.0));
  // [1 0; 0 2] [1; 2] + [1; -1] 4 = [5; 0].
  EXPECT_THAT(system.output_port().Eval(*context), IsNear(Eigen::Vector2d(5.0, 0.0), 0.0));
}

TEST(LinearSystemTest, EveryShapeComputesEigensProductsToTheBit) {
  // The small shapes have kernels with their sizes fixed at compile time, the others the
  // general ones; both must give Eigen's x' = A x; x' += B u and y = C x; y += D u exactly.
  // Random (inexact) values, so a different order of the sums shows in the last bits.
  std::srand(11);
  for (int n = 0; n <= 5; ++n) {
    for (int m = 0; m <= 3; ++m) {
      for (int p = 0; p <= 3; ++p) {
        if (n + m + p == 0) continue;
        for (bool feedthrough : {false, true}) {
          if (feedthrough && (m == 0 || p == 0)) continue;
          const Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n);
          const Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, m);
          const Eigen::MatrixXd C = Eigen::MatrixXd::Random(p, n);
          const Eigen::MatrixXd D =
              feedthrough ? Eigen::MatrixXd(Eigen::MatrixXd::Random(p, m)) : Eigen::MatrixXd::Zero(p, m);
          const Eigen::VectorXd x = Eigen::VectorXd::Random(n), u = Eigen::VectorXd::Random(m);
          LinearSystem system(A, B, C, D);
          system.set_default_state(x);
          auto context = system.CreateDefaultContext();
          if (m > 0) context->FixInputPortValue(0, u);
          const std::string shape = internal::StrCat("n = ", n, ", m = ", m, ", p = ", p,
                                                     feedthrough ? ", D != 0" : "");
          Eigen::VectorXd expected(n);
          expected.noalias() = A * x;
          expected.noalias() += B * u;
          Eigen::VectorXd xdot;
          system.CalcTimeDerivatives(*context, &xdot);
          EXPECT_EQ(xdot, expected) << shape;
          if (p == 0) continue;
          expected.resize(p);
          expected.noalias() = C * x;
          if (feedthrough) expected.noalias() += D * u;
          EXPECT_EQ(system.output_port().Eval(*context), expected) << shape;
        }
      }
    }
  }
}

TEST(LinearSystemTest, ZeroDDeclaresNoFeedthrough) {
  const Matrices m;
  EXPECT_FALSE(LinearSystem(m.A, m.B, m.C, m.D).HasDirectFeedthrough(0, 0));
}

TEST(LinearSystemTest, NonzeroDDeclaresFeedthrough) {
  Matrices m;
  m.D(1, 0) = 1e-300;
  EXPECT_TRUE(LinearSystem(m.A, m.B, m.C, m.D).HasDirectFeedthrough(0, 0));
}

TEST(LinearSystemTest, ZeroDOutputEvaluatesWithoutAnInput) {
  // The honest prerequisite: with D = 0 the output never reads u, so it needs no value.
  const Matrices m;
  LinearSystem system(m.A, m.B, m.C, m.D);
  system.set_default_state(Eigen::Vector2d(3.0, 1.0));
  auto context = system.CreateDefaultContext();
  EXPECT_THAT(system.output_port().Eval(*context), IsNear(Eigen::Vector2d(3.0, 2.0), 0.0));
}

TEST(LinearSystemTest, ASelectionOfStatesWithZeroDIsAStateOutput) {
  // A state output gets no step in a diagram's evaluation plan: y feeds an integrator (a
  // derivative kernel) whose own y feeds u back, so the plan's output steps are the
  // LinearSystem's y (none if it is a state output) and nothing else.
  auto output_steps = [](const Eigen::MatrixXd& C, const Eigen::MatrixXd& D) {
    DiagramBuilder builder;
    auto* system = builder.AddNamedSystem(
        "linear", std::make_unique<LinearSystem>(Eigen::Matrix3d::Identity(),
                                                 Eigen::MatrixXd::Ones(3, 1), C, D));
    auto* sum = builder.AddNamedSystem("sum", std::make_unique<IntegratorSystem>(2));
    auto* back = builder.AddNamedSystem("back", std::make_unique<Gain>(Eigen::MatrixXd::Ones(1, 2)));
    builder.Connect(system->output_port(), sum->get_input_port(0));
    builder.Connect(sum->get_output_port(0), back->get_input_port(0));
    builder.Connect(back->get_output_port(0), system->get_input_port(0));
    const auto diagram = builder.Build();
    const auto context = diagram->CreateDefaultContext();
    return context->GetDerivativePlan()->num_output_steps() - 1;  // less the gain's
  };
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(2, 1);
  EXPECT_EQ(output_steps(Eigen::MatrixXd{{0, 1, 0}, {0, 0, 1}}, zero), 0);
  EXPECT_EQ(output_steps(Eigen::MatrixXd{{1, 0, 0}, {0, 1, 0}}, zero), 0);
  EXPECT_EQ(output_steps(Eigen::MatrixXd{{0, 1, 0}, {1, 0, 0}}, zero), 1);  // a permutation
  EXPECT_EQ(output_steps(Eigen::MatrixXd{{0, 2, 0}, {0, 0, 1}}, zero), 1);  // a gain
  EXPECT_EQ(output_steps(Eigen::MatrixXd{{0, 1, 0}, {0, 0, 1}}, Eigen::MatrixXd{{0}, {1}}), 1);
  // And the value is those states.
  LinearSystem system(Eigen::Matrix3d::Identity(), Eigen::MatrixXd::Ones(3, 1),
                      Eigen::MatrixXd{{0, 1, 0}, {0, 0, 1}}, zero);
  system.set_default_state(Eigen::Vector3d(4.0, 5.0, 6.0));
  const auto context = system.CreateDefaultContext();
  EXPECT_THAT(system.output_port().Eval(*context), IsNear(Eigen::Vector2d(5.0, 6.0), 0.0));
}

TEST(LinearSystemTest, ZeroDClosesALoopWithAGainWithoutAlgebraicLoop) {
  const Matrices m;
  DiagramBuilder builder;
  auto* plant = builder.AddNamedSystem("plant", std::make_unique<LinearSystem>(m.A, m.B, m.C, m.D));
  auto* gain = builder.AddNamedSystem("gain", std::make_unique<Gain>(Eigen::MatrixXd{{-1.0, 0.0}}));
  builder.Connect(plant->output_port(), gain->input_port());
  builder.Connect(gain->output_port(), plant->input_port());
  EXPECT_NO_THROW(builder.Build());
}

TEST(LinearSystemTest, NoInputColumnsMeansNoInputPort) {
  const LinearSystem system(Eigen::MatrixXd{{-1.0}}, Eigen::MatrixXd(1, 0), Eigen::MatrixXd{{1.0}},
                            Eigen::MatrixXd(1, 0));
  EXPECT_EQ(system.num_input_ports(), 0);
  EXPECT_EQ(system.num_output_ports(), 1);
}

TEST(LinearSystemTest, ZeroStatesIsAStaticGainYEqualsDu) {
  const LinearSystem system(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 2), Eigen::MatrixXd(1, 0),
                            Eigen::MatrixXd{{2.0, -1.0}});
  auto context = system.CreateDefaultContext();
  context->FixInputPortValue(0, Eigen::Vector2d(3.0, 1.0));
  EXPECT_EQ(system.num_continuous_states(), 0);
  EXPECT_EQ(system.output_port().Eval(*context)[0], 5.0);
  EXPECT_TRUE(system.HasDirectFeedthrough(0, 0));
}

TEST(LinearSystemTest, RejectsNonSquareA) {
  EXPECT_THAT([] { LinearSystem(Eigen::MatrixXd(2, 3), Eigen::MatrixXd(2, 1), Eigen::MatrixXd(1, 2),
                                Eigen::MatrixXd(1, 1)); },
              ThrowsWithMessage("LinearSystem::LinearSystem\\(\\): A must be square \\(n x n\\) "
                                "but it is 2 x 3"));
}

TEST(LinearSystemTest, RejectsBWithWrongRowsAndListsAllShapes) {
  const Matrices m;
  EXPECT_THAT([&] { LinearSystem(m.A, Eigen::MatrixXd::Zero(3, 1), m.C, m.D); },
              ThrowsWithMessage("B must have n = 2 rows \\(as A\\) but it is 3 x 1 \\(A is 2 x 2, "
                                "B is 3 x 1, C is 2 x 2, D is 2 x 1\\)"));
}

TEST(LinearSystemTest, RejectsCWithWrongColumns) {
  const Matrices m;
  EXPECT_THAT([&] { LinearSystem(m.A, m.B, Eigen::MatrixXd::Zero(2, 3), m.D); },
              ThrowsWithMessage("C must have n = 2 columns \\(as A\\) but it is 2 x 3"));
}

TEST(LinearSystemTest, RejectsDWithWrongShape) {
  const Matrices m;
  EXPECT_THAT([&] { LinearSystem(m.A, m.B, m.C, Eigen::MatrixXd::Zero(1, 1)); },
              ThrowsWithMessage("D must be p x m = 2 x 1 \\(rows of C by columns of B\\) but it "
                                "is 1 x 1"));
}

TEST(LinearSystemTest, RejectsNonFiniteElementAndNamesIt) {
  Matrices m;
  m.A(1, 0) = std::nan("");
  EXPECT_THAT([&] { LinearSystem(m.A, m.B, m.C, m.D); }, ThrowsWithMessage("A\\(1, 0\\) is nan"));
}

TEST(LinearSystemTest, RejectsDefaultStateOfWrongSize) {
  const Matrices m;
  LinearSystem system(m.A, m.B, m.C, m.D);
  EXPECT_THAT([&] { system.set_default_state(Eigen::Vector3d::Zero()); },
              ThrowsWithMessage("has n = 2 states but the value has size 3"));
}

TEST(LinearSystemTest, SimulatedFreeResponseMatchesMatrixExponential) {
  // x' = A x with A = [0 1; -2 -3] (eigenvalues -1, -2), x(0) = (1, 0): x(t) = expm(A t) x0.
  // Dormand-Prince at 1e-12 on [0, 3]: error below 1e-9.
  const Matrices m;
  DiagramBuilder builder;
  auto* plant = builder.AddNamedSystem(
      "plant", std::make_unique<LinearSystem>(m.A, Eigen::MatrixXd(2, 0), m.C, Eigen::MatrixXd(2, 0)));
  plant->set_default_state(Eigen::Vector2d(1.0, 0.0));
  builder.ExportOutput(plant->output_port());
  auto diagram = builder.Build();
  SimulatorOptions options;
  options.integrator.relative_tolerance = 1e-12;
  options.integrator.absolute_tolerance = 1e-12;
  Simulator simulator(*diagram, options);
  ASSERT_TRUE(simulator.AdvanceTo(3.0).succeeded());
  const Eigen::Vector2d expected = (m.A * 3.0).exp() * Eigen::Vector2d(1.0, 0.0);
  EXPECT_THAT(simulator.get_context().CopyContinuousStateVector(), IsNear(expected, 1e-9));
}

}  // namespace
}  // namespace poincare
