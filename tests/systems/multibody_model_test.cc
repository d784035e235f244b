// Tests of MultibodyModel (poincare_multibody): dynamics against closed forms, properties of
// the SemiQuad 5-link chain, URDF against code-built descriptions, and error messages.

#include "poincare/systems/multibody/multibody_model.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/framework/output_file.h"

namespace poincare {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.81;  // [m/s^2], the default gravity of MultibodyDescription

// ---------------------------------------------------------------------------------------
// Models built in code.

// A planar link along its x axis, rotating about -y (so that a positive angle turns x
// towards z: counter-clockwise seen with x to the right and z up).
LinkDescription PlanarLink(const std::string& name, double mass_kg, double com_x_m,
                           double inertia_kg_m2) {
  LinkDescription link;
  link.name = name;
  link.mass_kg = mass_kg;
  link.p_LoLcm_L = Eigen::Vector3d(com_x_m, 0.0, 0.0);
  // Only the moment about y matters for the planar motion; the others are arbitrary but
  // valid (triangle inequality).
  link.I_Lcm_L = Eigen::Vector3d(0.6 * inertia_kg_m2, inertia_kg_m2, 0.7 * inertia_kg_m2)
                     .asDiagonal();
  return link;
}

JointDescription PlanarPin(const std::string& name, const std::string& parent,
                           const std::string& child, double offset_x_m) {
  JointDescription joint;
  joint.name = name;
  joint.type = JointType::kRevolute;
  joint.parent_link = parent;
  joint.child_link = child;
  joint.origin_xyz_m = Eigen::Vector3d(offset_x_m, 0.0, 0.0);
  joint.axis = Eigen::Vector3d(0.0, -1.0, 0.0);
  return joint;
}

// Acrobot parameters (those of Spong's acrobot as used by Drake's examples/acrobot).
struct AcrobotParams {
  double m1 = 1.0, m2 = 1.0;      // [kg]
  double l1 = 1.0;                // [m]
  double lc1 = 0.5, lc2 = 1.0;    // [m] from each link's inboard joint
  double I1 = 0.083, I2 = 0.33;   // [kg m^2] about each mass centre
};

MultibodyDescription MakeAcrobot(const AcrobotParams& p = {}) {
  MultibodyDescription d;
  d.name = "acrobot";
  d.planar = true;
  d.links = {PlanarLink("upper", p.m1, p.lc1, p.I1), PlanarLink("lower", p.m2, p.lc2, p.I2)};
  d.joints = {PlanarPin("shoulder", kWorldLinkName, "upper", 0.0),
              PlanarPin("elbow", "upper", "lower", p.l1)};
  return d;
}

// Closed-form Euler-Lagrange model of the two-link planar arm, derived from
//   p_c1 = lc1 (c1, s1),  p_c2 = l1 (c1, s1) + lc2 (c12, s12)   (x right, z up),
//   T = 1/2 sum(m_i |v_ci|^2 + I_i w_i^2),  V = g sum(m_i z_ci),  w1 = qd1, w2 = qd1 + qd2,
// as in M. W. Spong, S. Hutchinson, M. Vidyasagar, "Robot Modeling and Control" (Wiley
// 2006), section 7.4.1 (two-link planar elbow arm; angles from the horizontal x axis).
struct AcrobotClosedForm {
  Eigen::Matrix2d M;
  Eigen::Vector2d Cv;
  Eigen::Vector2d G;
};

AcrobotClosedForm CalcAcrobotClosedForm(const AcrobotParams& p, const Eigen::Vector2d& q,
                                        const Eigen::Vector2d& v) {
  const double c1 = std::cos(q[0]), c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  const double c12 = std::cos(q[0] + q[1]);
  AcrobotClosedForm r;
  r.M(0, 0) = p.m1 * p.lc1 * p.lc1 + p.m2 * (p.l1 * p.l1 + p.lc2 * p.lc2 + 2 * p.l1 * p.lc2 * c2) +
              p.I1 + p.I2;
  r.M(0, 1) = r.M(1, 0) = p.m2 * (p.lc2 * p.lc2 + p.l1 * p.lc2 * c2) + p.I2;
  r.M(1, 1) = p.m2 * p.lc2 * p.lc2 + p.I2;
  const double h = -p.m2 * p.l1 * p.lc2 * s2;  // Christoffel symbol factor
  r.Cv[0] = h * (2.0 * v[0] * v[1] + v[1] * v[1]);
  r.Cv[1] = -h * v[0] * v[0];
  r.G[0] = (p.m1 * p.lc1 + p.m2 * p.l1) * kG * c1 + p.m2 * p.lc2 * kG * c12;
  r.G[1] = p.m2 * p.lc2 * kG * c12;
  return r;
}

// Acceleration of the acrobot's centre of mass (x, z), from differentiating the p_ci above
// twice in time.
Eigen::Vector2d CalcAcrobotComAcceleration(const AcrobotParams& p, const Eigen::Vector2d& q,
                                           const Eigen::Vector2d& v, const Eigen::Vector2d& a) {
  const double a1 = q[0], a12 = q[0] + q[1];
  const double w1 = v[0], w12 = v[0] + v[1];
  const double al1 = a[0], al12 = a[0] + a[1];
  // d^2/dt^2 (L (cos th, sin th)) = L al (-sin, cos) - L w^2 (cos, sin).
  const auto arm = [](double L, double th, double w, double al) {
    return Eigen::Vector2d(L * (-al * std::sin(th) - w * w * std::cos(th)),
                           L * (al * std::cos(th) - w * w * std::sin(th)));
  };
  const Eigen::Vector2d a_c1 = arm(p.lc1, a1, w1, al1);
  const Eigen::Vector2d a_c2 = arm(p.l1, a1, w1, al1) + arm(p.lc2, a12, w12, al12);
  return (p.m1 * a_c1 + p.m2 * a_c2) / (p.m1 + p.m2);
}

// The five-link SemiQuad chain of Breivik's thesis, Table 3.1 (masses [kg], lengths [m],
// mass centres s_i [m] measured here from each link's inboard joint, inertias [kg m^2]),
// pinned at link 1's free end (the stance foot). The models layer has the full model with
// its readings; this copy keeps the multibody tests independent of it.
MultibodyDescription MakeFiveLinkChain() {
  const double m[] = {0.404, 3.211, 6.618, 3.211, 0.404};
  const double l[] = {0.15, 0.15, 0.45, 0.15, 0.15};
  const double s[] = {0.083, 0.139, 0.225, 0.139, 0.083};
  const double I[] = {0.0589, 0.0837, 0.3157, 0.0837, 0.0589};
  MultibodyDescription d;
  d.name = "five_link_chain";
  d.planar = true;
  for (int i = 0; i < 5; ++i) {
    const std::string link = "link" + std::to_string(i + 1);
    d.links.push_back(PlanarLink(link, m[i], s[i], I[i]));
    d.joints.push_back(PlanarPin("q" + std::to_string(i + 1),
                                 i == 0 ? kWorldLinkName : "link" + std::to_string(i), link,
                                 i == 0 ? 0.0 : l[i - 1]));
  }
  return d;
}

class RandomStates {
 public:
  explicit RandomStates(unsigned seed) : engine_(seed) {}
  Eigen::VectorXd Uniform(int n, double low, double high) {
    std::uniform_real_distribution<double> u(low, high);
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i) x[i] = u(engine_);
    return x;
  }

 private:
  std::mt19937 engine_;
};

// ---------------------------------------------------------------------------------------
// Dynamics against the closed form.

TEST(MultibodyModelTest, AcrobotMassMatrixBiasAndGravityMatchClosedFormAt100States) {
  const AcrobotParams params;
  const MultibodyModel model(MakeAcrobot(params));
  ASSERT_EQ(model.num_positions(), 2);
  const auto ws = model.MakeWorkspace();
  RandomStates random(1);
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd q = random.Uniform(2, -kPi, kPi);
    const Eigen::VectorXd v = random.Uniform(2, -3.0, 3.0);  // [rad/s]
    const AcrobotClosedForm expected = CalcAcrobotClosedForm(params, q, v);
    Eigen::MatrixXd M;
    Eigen::VectorXd Cv, G;
    model.CalcMassMatrix(ws.get(), q, &M);
    model.CalcBiasTerm(ws.get(), q, v, &Cv);
    model.CalcGravityTerm(ws.get(), q, &G);
    // 1e-12: entries are O(1..30); double rounding gives ~1e-14.
    EXPECT_LT((M - expected.M).cwiseAbs().maxCoeff(), 1e-12) << "state " << k;
    EXPECT_LT((Cv - expected.Cv).cwiseAbs().maxCoeff(), 1e-12) << "state " << k;
    EXPECT_LT((G - expected.G).cwiseAbs().maxCoeff(), 1e-12) << "state " << k;
  }
}

TEST(MultibodyModelTest, ForwardDynamicsEqualsMassMatrixSolveOnFiveLinkChain) {
  const MultibodyModel model(MakeFiveLinkChain());
  const auto ws = model.MakeWorkspace();
  RandomStates random(2);
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd q = random.Uniform(5, -kPi, kPi);
    const Eigen::VectorXd v = random.Uniform(5, -3.0, 3.0);
    const Eigen::VectorXd tau = random.Uniform(5, -5.0, 5.0);  // [N m]
    Eigen::MatrixXd M;
    Eigen::VectorXd Cv, G, vdot;
    model.CalcMassMatrix(ws.get(), q, &M);
    model.CalcBiasTerm(ws.get(), q, v, &Cv);
    model.CalcGravityTerm(ws.get(), q, &G);
    model.CalcForwardDynamics(ws.get(), q, v, tau, &vdot);
    const Eigen::VectorXd expected = M.ldlt().solve(tau - Cv - G);
    // 1e-12 relative to the acceleration's size (up to ~1e3 rad/s^2 near singular poses
    // of the light end links).
    EXPECT_LT((vdot - expected).norm(), 1e-12 * std::max(1.0, expected.norm())) << k;
  }
}

TEST(MultibodyModelTest, InverseDynamicsInvertsForwardDynamics) {
  const MultibodyModel model(MakeFiveLinkChain());
  const auto ws = model.MakeWorkspace();
  RandomStates random(3);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = random.Uniform(5, -kPi, kPi);
    const Eigen::VectorXd v = random.Uniform(5, -3.0, 3.0);
    const Eigen::VectorXd tau = random.Uniform(5, -5.0, 5.0);
    Eigen::VectorXd vdot, tau_back;
    model.CalcForwardDynamics(ws.get(), q, v, tau, &vdot);
    model.CalcInverseDynamics(ws.get(), q, v, vdot, &tau_back);
    EXPECT_LT((tau_back - tau).norm(), 1e-11) << k;  // vdot up to ~1e3, M ~ 1
  }
}

TEST(MultibodyModelTest, FiveLinkChainMassMatrixIsSymmetricPositiveDefinite) {
  const MultibodyModel model(MakeFiveLinkChain());
  const auto ws = model.MakeWorkspace();
  RandomStates random(4);
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd q = random.Uniform(5, -kPi, kPi);
    Eigen::MatrixXd M;
    model.CalcMassMatrix(ws.get(), q, &M);
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-14) << k;  // rounding only
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
    // The smallest eigenvalue is bounded below by the smallest link inertia 0.0589 kg m^2
    // about a fixed axis in the worst pose; a much looser > 1e-3 shows definiteness.
    EXPECT_GT(eig.eigenvalues().minCoeff(), 1e-3) << k;
  }
}

TEST(MultibodyModelTest, FiveLinkChainGravityTermIsGradientOfPotentialEnergy) {
  const MultibodyModel model(MakeFiveLinkChain());
  const auto ws = model.MakeWorkspace();
  RandomStates random(5);
  const double h = 1e-5;  // [rad]; central differences: truncation ~h^2 V''' ~ 1e-9
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = random.Uniform(5, -kPi, kPi);
    Eigen::VectorXd G;
    model.CalcGravityTerm(ws.get(), q, &G);
    for (int i = 0; i < 5; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const double dV = (model.CalcPotentialEnergy(ws.get(), qp) -
                         model.CalcPotentialEnergy(ws.get(), qm)) /
                        (2.0 * h);
      EXPECT_NEAR(G[i], dV, 1e-7) << "state " << k << " coordinate " << i;
    }
  }
}

TEST(MultibodyModelTest, KineticEnergyIsHalfVTransposeMV) {
  const MultibodyModel model(MakeFiveLinkChain());
  const auto ws = model.MakeWorkspace();
  RandomStates random(6);
  const Eigen::VectorXd q = random.Uniform(5, -kPi, kPi);
  const Eigen::VectorXd v = random.Uniform(5, -3.0, 3.0);
  Eigen::MatrixXd M;
  model.CalcMassMatrix(ws.get(), q, &M);
  EXPECT_NEAR(model.CalcKineticEnergy(ws.get(), q, v), 0.5 * v.dot(M * v), 1e-12);
}

TEST(MultibodyModelTest, AcrobotPotentialEnergyMatchesClosedForm) {
  const AcrobotParams p;
  const MultibodyModel model(MakeAcrobot(p));
  const auto ws = model.MakeWorkspace();
  const Eigen::Vector2d q(0.3, -1.1);
  // V = g (m1 lc1 s1 + m2 (l1 s1 + lc2 s12)), zero with the mass centre at the pivot height.
  const double expected =
      kG * (p.m1 * p.lc1 * std::sin(q[0]) +
            p.m2 * (p.l1 * std::sin(q[0]) + p.lc2 * std::sin(q[0] + q[1])));
  EXPECT_NEAR(model.CalcPotentialEnergy(ws.get(), q), expected, 1e-13);
}

TEST(MultibodyModelTest, ReflectedInertiaAddsToMassMatrixDiagonalAndForwardDynamics) {
  MultibodyDescription d = MakeAcrobot();
  d.joints[1].reflected_inertia = 0.08125;  // [kg m^2], 50^2 * 3.25e-5
  const MultibodyModel plain(MakeAcrobot());
  const MultibodyModel geared(d);
  const auto ws_plain = plain.MakeWorkspace();
  const auto ws = geared.MakeWorkspace();
  const Eigen::Vector2d q(0.4, 0.9), v(1.0, -2.0), tau(0.5, 1.5);
  Eigen::MatrixXd M0, M1;
  plain.CalcMassMatrix(ws_plain.get(), q, &M0);
  geared.CalcMassMatrix(ws.get(), q, &M1);
  Eigen::MatrixXd expected = M0;
  expected(1, 1) += 0.08125;
  EXPECT_LT((M1 - expected).cwiseAbs().maxCoeff(), 1e-15);
  Eigen::VectorXd Cv, G, vdot;
  geared.CalcBiasTerm(ws.get(), q, v, &Cv);
  geared.CalcGravityTerm(ws.get(), q, &G);
  geared.CalcForwardDynamics(ws.get(), q, v, tau, &vdot);
  const Eigen::VectorXd expected_vdot = M1.ldlt().solve(tau - Cv - G);
  EXPECT_LT((vdot - expected_vdot).norm(), 1e-12);
  EXPECT_NEAR(geared.CalcKineticEnergy(ws.get(), q, v), 0.5 * v.dot(M1 * v), 1e-12);
}

// ---------------------------------------------------------------------------------------
// Kinematics and the base reaction.

TEST(MultibodyModelTest, AcrobotPointPositionAndVelocityMatchClosedForm) {
  const AcrobotParams p;
  const MultibodyModel model(MakeAcrobot(p));
  const auto ws = model.MakeWorkspace();
  const Eigen::Vector2d q(0.7, -0.4), v(1.3, 0.6);
  const Eigen::Vector3d tip_L(1.5, 0.0, 0.0);  // a point on the lower link [m]
  Eigen::Vector3d p_W, v_W;
  model.CalcPointPositionInWorld(ws.get(), q, "lower", tip_L, &p_W);
  model.CalcPointVelocityInWorld(ws.get(), q, v, "lower", tip_L, &v_W);
  const double a1 = q[0], a12 = q[0] + q[1];
  // x right, z up, y out of the plane (0).
  const Eigen::Vector3d p_expected(p.l1 * std::cos(a1) + 1.5 * std::cos(a12), 0.0,
                                   p.l1 * std::sin(a1) + 1.5 * std::sin(a12));
  const Eigen::Vector3d v_expected(
      -p.l1 * std::sin(a1) * v[0] - 1.5 * std::sin(a12) * (v[0] + v[1]), 0.0,
      p.l1 * std::cos(a1) * v[0] + 1.5 * std::cos(a12) * (v[0] + v[1]));
  EXPECT_LT((p_W - p_expected).norm(), 1e-14);
  EXPECT_LT((v_W - v_expected).norm(), 1e-14);
}

TEST(MultibodyModelTest, PointJacobianTimesVelocityIsPointVelocity) {
  const MultibodyModel model(MakeFiveLinkChain());
  const auto ws = model.MakeWorkspace();
  RandomStates random(7);
  const Eigen::VectorXd q = random.Uniform(5, -kPi, kPi);
  const Eigen::VectorXd v = random.Uniform(5, -3.0, 3.0);
  const Eigen::Vector3d foot_L(0.15, 0.0, 0.0);  // the free end of link 5 [m]
  Eigen::MatrixXd J;
  Eigen::Vector3d v_W;
  model.CalcPointJacobian(ws.get(), q, "link5", foot_L, &J);
  model.CalcPointVelocityInWorld(ws.get(), q, v, "link5", foot_L, &v_W);
  ASSERT_EQ(J.rows(), 3);
  ASSERT_EQ(J.cols(), 5);
  EXPECT_LT((J * v - v_W).norm(), 1e-14);
}

TEST(MultibodyModelTest, BaseReactionOfStaticPoseIsTotalWeight) {
  const MultibodyModel model(MakeFiveLinkChain());
  const auto ws = model.MakeWorkspace();
  const Eigen::VectorXd q = (Eigen::VectorXd(5) << 1.2, -0.3, -0.8, 0.2, 0.5).finished();
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(5);
  Eigen::VectorXd G, vdot;
  model.CalcGravityTerm(ws.get(), q, &G);
  model.CalcForwardDynamics(ws.get(), q, v, G, &vdot);  // tau = G holds the pose
  EXPECT_LT(vdot.norm(), 1e-12);
  Eigen::Vector3d f_W;
  model.CalcBaseReactionForce(ws.get(), q, v, vdot, &f_W);
  // Total mass of Table 3.1: 0.404 + 3.211 + 6.618 + 3.211 + 0.404 = 13.848 kg.
  EXPECT_NEAR(model.total_mass(), 13.848, 1e-12);
  EXPECT_LT((f_W - Eigen::Vector3d(0.0, 0.0, 13.848 * kG)).norm(), 1e-10);
}

TEST(MultibodyModelTest, BaseReactionOfMovingAcrobotMatchesNewtonWithClosedFormCom) {
  const AcrobotParams p;
  const MultibodyModel model(MakeAcrobot(p));
  const auto ws = model.MakeWorkspace();
  RandomStates random(8);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = random.Uniform(2, -kPi, kPi);
    const Eigen::VectorXd v = random.Uniform(2, -3.0, 3.0);
    const Eigen::VectorXd tau = random.Uniform(2, -5.0, 5.0);
    Eigen::VectorXd vdot;
    model.CalcForwardDynamics(ws.get(), q, v, tau, &vdot);
    Eigen::Vector3d f_W;
    model.CalcBaseReactionForce(ws.get(), q, v, vdot, &f_W);
    const Eigen::Vector2d a = CalcAcrobotComAcceleration(p, q, v, vdot);
    const double m = p.m1 + p.m2;
    // Newton: f = m (a_com - g), g = (0, 0, -9.81).
    EXPECT_NEAR(f_W.x(), m * a.x(), 1e-11) << k;
    EXPECT_NEAR(f_W.y(), 0.0, 1e-11) << k;
    EXPECT_NEAR(f_W.z(), m * (a.y() + kG), 1e-11) << k;
  }
}

TEST(MultibodyModelTest, CenterOfMassVelocityIsDerivativeOfPosition) {
  const MultibodyModel model(MakeFiveLinkChain());
  const auto ws = model.MakeWorkspace();
  RandomStates random(9);
  const Eigen::VectorXd q = random.Uniform(5, -kPi, kPi);
  const Eigen::VectorXd v = random.Uniform(5, -3.0, 3.0);
  const double h = 1e-6;  // [s]; central difference, truncation ~ h^2 |p'''| ~ 1e-11
  Eigen::Vector3d p_plus, p_minus, v_com;
  model.CalcCenterOfMassPositionInWorld(ws.get(), q + h * v, &p_plus);
  model.CalcCenterOfMassPositionInWorld(ws.get(), q - h * v, &p_minus);
  model.CalcCenterOfMassVelocityInWorld(ws.get(), q, v, &v_com);
  EXPECT_LT(((p_plus - p_minus) / (2 * h) - v_com).norm(), 1e-8);
}

// ---------------------------------------------------------------------------------------
// Coordinates, bases and the actuation matrix.

TEST(MultibodyModelTest, CoordinatesFollowDepthFirstOrderOfTheTree) {
  // base -> a -> a2, and base -> b (declared between a and a2).
  MultibodyDescription d;
  d.name = "tree";
  d.links = {PlanarLink("base", 1.0, 0.0, 0.1), PlanarLink("a", 1.0, 0.5, 0.1),
             PlanarLink("b", 1.0, 0.5, 0.1), PlanarLink("a2", 1.0, 0.5, 0.1)};
  d.joints = {PlanarPin("to_base", kWorldLinkName, "base", 0.0), PlanarPin("to_a", "base", "a", 1.0),
              PlanarPin("to_b", "base", "b", -1.0), PlanarPin("to_a2", "a", "a2", 1.0)};
  const MultibodyModel model(d);
  EXPECT_THAT(model.position_names(),
              ::testing::ElementsAre("to_base", "to_a", "to_a2", "to_b"));
  EXPECT_THAT(model.joint_names(), ::testing::ElementsAre("to_base", "to_a", "to_a2", "to_b"));
  EXPECT_EQ(model.GetJointVelocityIndex("to_b"), 3);
}

TEST(MultibodyModelTest, ActuationMatrixMapsInputsToNamedJoints) {
  const MultibodyModel model(MakeFiveLinkChain());
  Eigen::MatrixXd B;
  model.CalcActuationMatrix({"q2", "q3", "q4", "q5"}, &B);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(5, 4);
  expected.bottomRows(4).setIdentity();  // (3.3): tau = (0, tau_2, ..., tau_5)
  EXPECT_EQ(B, expected);
}

TEST(MultibodyModelTest, FloatingBaseBodyFallsFreely) {
  MultibodyDescription d;
  d.name = "brick";
  d.base = BaseJoint::kFloating;
  LinkDescription brick;
  brick.name = "brick";
  brick.mass_kg = 2.0;
  brick.I_Lcm_L = Eigen::Vector3d(0.1, 0.2, 0.25).asDiagonal();
  d.links = {brick};
  const MultibodyModel model(d);
  ASSERT_EQ(model.num_positions(), 7);
  ASSERT_EQ(model.num_velocities(), 6);
  EXPECT_EQ(model.position_names().front(), "base_qw");
  const auto ws = model.MakeWorkspace();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[0] = 1.0;  // identity quaternion
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(6);
  Eigen::VectorXd vdot;
  model.CalcForwardDynamics(ws.get(), q, v, Eigen::VectorXd::Zero(6), &vdot);
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(6);
  expected[5] = -kG;  // free fall; no rotation
  EXPECT_LT((vdot - expected).norm(), 1e-14);
  Eigen::Vector3d f_W;
  model.CalcBaseReactionForce(ws.get(), q, v, vdot, &f_W);
  EXPECT_LT(f_W.norm(), 1e-13);  // nothing holds a falling body
}

TEST(MultibodyModelTest, PlanarFloatingBaseHasThreeCoordinates) {
  MultibodyDescription d = MakeAcrobot();
  d.joints.erase(d.joints.begin());  // the upper link becomes a free planar base
  d.base = BaseJoint::kFloating;
  const MultibodyModel model(d);
  EXPECT_THAT(model.position_names(),
              ::testing::ElementsAre("base_pitch", "base_x", "base_z", "elbow"));
  const auto ws = model.MakeWorkspace();
  // Pitch pi/2 turns the upper link's x axis to world z (counter-clockwise, x right, z up).
  const Eigen::Vector4d q(kPi / 2, 0.2, 0.3, 0.0);
  Eigen::Vector3d p_W;
  model.CalcPointPositionInWorld(ws.get(), q, "upper", Eigen::Vector3d(1.0, 0.0, 0.0), &p_W);
  EXPECT_LT((p_W - Eigen::Vector3d(0.2, 0.0, 1.3)).norm(), 1e-15);
}

TEST(MultibodyModelTest, PrismaticJointMovesAlongItsAxisAgainstGravity) {
  MultibodyDescription d;
  d.name = "lift";
  LinkDescription slider;
  slider.name = "slider";
  slider.mass_kg = 3.0;
  slider.I_Lcm_L = Eigen::Matrix3d::Identity() * 0.01;
  d.links = {slider};
  JointDescription joint;
  joint.name = "z";
  joint.type = JointType::kPrismatic;
  joint.parent_link = kWorldLinkName;
  joint.child_link = "slider";
  joint.axis = Eigen::Vector3d(0.0, 0.0, 2.0);  // not unit: normalized on use
  d.joints = {joint};
  const MultibodyModel model(d);
  const auto ws = model.MakeWorkspace();
  Eigen::MatrixXd M;
  Eigen::VectorXd G;
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 0.5);
  model.CalcMassMatrix(ws.get(), q, &M);
  model.CalcGravityTerm(ws.get(), q, &G);
  EXPECT_NEAR(M(0, 0), 3.0, 1e-15);
  EXPECT_NEAR(G[0], 3.0 * kG, 1e-13);  // m g along +z
}

TEST(MultibodyModelTest, WorkspacesOnSeveralThreadsGiveTheSerialResults) {
  const MultibodyModel model(MakeFiveLinkChain());
  RandomStates random(10);
  const int n = 200;
  std::vector<Eigen::VectorXd> qs, vs, taus;
  for (int k = 0; k < n; ++k) {
    qs.push_back(random.Uniform(5, -kPi, kPi));
    vs.push_back(random.Uniform(5, -3.0, 3.0));
    taus.push_back(random.Uniform(5, -5.0, 5.0));
  }
  // Everything the model computes for one state, stacked in one vector.
  const auto evaluate = [&model](MultibodyWorkspace* ws, const Eigen::VectorXd& q,
                                 const Eigen::VectorXd& v, const Eigen::VectorXd& tau,
                                 Eigen::VectorXd* out) {
    Eigen::VectorXd vdot, Cv, G;
    Eigen::MatrixXd M, J;
    Eigen::Vector3d f, p;
    model.CalcForwardDynamics(ws, q, v, tau, &vdot);
    model.CalcMassMatrix(ws, q, &M);
    model.CalcBiasTerm(ws, q, v, &Cv);
    model.CalcGravityTerm(ws, q, &G);
    model.CalcBaseReactionForce(ws, q, v, vdot, &f);
    model.CalcPointJacobian(ws, q, "link5", Eigen::Vector3d(0.15, 0, 0), &J);
    model.CalcPointPositionInWorld(ws, q, "link3", Eigen::Vector3d(0.2, 0, 0), &p);
    out->resize(5 + 25 + 5 + 5 + 3 + 15 + 3 + 1);
    *out << vdot, M.reshaped(), Cv, G, f, J.reshaped(), p, model.CalcKineticEnergy(ws, q, v);
  };
  std::vector<Eigen::VectorXd> serial(n);
  {
    const auto ws = model.MakeWorkspace();
    for (int k = 0; k < n; ++k) evaluate(ws.get(), qs[k], vs[k], taus[k], &serial[k]);
  }
  const int num_threads = 4;
  std::vector<std::vector<Eigen::VectorXd>> results(num_threads, std::vector<Eigen::VectorXd>(n));
  std::vector<std::thread> threads;
  for (int t = 0; t < num_threads; ++t) {
    threads.emplace_back([&, t] {
      const auto ws = model.MakeWorkspace();
      for (int repeat = 0; repeat < 5; ++repeat) {
        for (int k = 0; k < n; ++k) {
          const int i = (k + 37 * t) % n;  // different orders on different threads
          evaluate(ws.get(), qs[i], vs[i], taus[i], &results[t][i]);
        }
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int t = 0; t < num_threads; ++t) {
    for (int k = 0; k < n; ++k) EXPECT_EQ(results[t][k], serial[k]) << "thread " << t << " " << k;
  }
}

// ---------------------------------------------------------------------------------------
// URDF against code.

// An acrobot whose shoulder frame is pitched by 0.3 rad and whose upper link's inertia is
// given in an inertial frame pitched by 0.4 rad, as URDF. The code-built twin below says
// the same with origin_rpy_rad and the rotated inertia matrix R I R^T.
const char* const kRotatedAcrobotUrdf = R"(<?xml version="1.0"?>
<robot name="acrobot">
  <link name="world"/>
  <link name="upper">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0.4 0"/>
      <mass value="1"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.083" iyz="0" izz="0.06"/>
    </inertial>
  </link>
  <link name="lower">
    <inertial>
      <origin xyz="1 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.2" ixy="0" ixz="0" iyy="0.33" iyz="0" izz="0.23"/>
    </inertial>
  </link>
  <joint name="shoulder" type="continuous">
    <parent link="world"/>
    <child link="upper"/>
    <origin xyz="0 0 0" rpy="0 0.3 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/>
    <child link="lower"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit effort="10" velocity="10" lower="-3" upper="3"/>
  </joint>
</robot>
)";

MultibodyDescription MakeRotatedAcrobotInCode() {
  MultibodyDescription d;
  d.name = "acrobot";
  LinkDescription upper;
  upper.name = "upper";
  upper.mass_kg = 1.0;
  upper.p_LoLcm_L = Eigen::Vector3d(0.5, 0.0, 0.0);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  upper.I_Lcm_L = R * Eigen::Vector3d(0.05, 0.083, 0.06).asDiagonal() * R.transpose();
  LinkDescription lower;
  lower.name = "lower";
  lower.mass_kg = 1.0;
  lower.p_LoLcm_L = Eigen::Vector3d(1.0, 0.0, 0.0);
  lower.I_Lcm_L = Eigen::Vector3d(0.2, 0.33, 0.23).asDiagonal();
  d.links = {upper, lower};
  JointDescription shoulder = PlanarPin("shoulder", kWorldLinkName, "upper", 0.0);
  shoulder.type = JointType::kContinuous;
  shoulder.origin_rpy_rad = Eigen::Vector3d(0.0, 0.3, 0.0);
  d.joints = {shoulder, PlanarPin("elbow", "upper", "lower", 1.0)};
  return d;
}

std::string WriteTempFile(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  OutputFile file(path, "WriteTempFile()");  // checked, then renamed into place
  file.stream() << text;
  file.Commit();
  return path;
}

TEST(MultibodyModelTest, UrdfFileAndCodeBuiltModelHaveIdenticalDynamics) {
  const std::string path = WriteTempFile("acrobot.urdf", kRotatedAcrobotUrdf);
  const MultibodyModel from_file = MultibodyModel::FromUrdfFile(path);
  const MultibodyModel from_code(MakeRotatedAcrobotInCode());
  ASSERT_EQ(from_file.position_names(), from_code.position_names());
  const auto ws_file = from_file.MakeWorkspace();
  const auto ws_code = from_code.MakeWorkspace();
  RandomStates random(11);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = random.Uniform(2, -kPi, kPi);
    const Eigen::VectorXd v = random.Uniform(2, -3.0, 3.0);
    const Eigen::VectorXd tau = random.Uniform(2, -5.0, 5.0);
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
    // The URDF's rpy goes through urdfdom's quaternion and back: equal to rounding, 1e-13.
    EXPECT_LT((M1 - M2).cwiseAbs().maxCoeff(), 1e-13) << k;
    EXPECT_LT((Cv1 - Cv2).cwiseAbs().maxCoeff(), 1e-13) << k;
    EXPECT_LT((G1 - G2).cwiseAbs().maxCoeff(), 1e-13) << k;
    EXPECT_LT((a1 - a2).cwiseAbs().maxCoeff(), 1e-12) << k;
  }
}

TEST(MultibodyModelTest, WrittenUrdfReadsBackToTheSameDescription) {
  const MultibodyDescription d = MakeFiveLinkChain();
  const MultibodyDescription back = ReadUrdfString(WriteUrdfString(d), {.planar = true});
  ASSERT_EQ(back.links.size(), d.links.size());
  ASSERT_EQ(back.joints.size(), d.joints.size());
  for (std::size_t i = 0; i < d.links.size(); ++i) {
    EXPECT_EQ(back.links[i].name, d.links[i].name);
    EXPECT_EQ(back.links[i].mass_kg, d.links[i].mass_kg);  // 17 digits: exact
    EXPECT_EQ(back.links[i].p_LoLcm_L, d.links[i].p_LoLcm_L);
    EXPECT_EQ(back.links[i].I_Lcm_L, d.links[i].I_Lcm_L);
  }
  for (std::size_t j = 0; j < d.joints.size(); ++j) {
    EXPECT_EQ(back.joints[j].name, d.joints[j].name);
    EXPECT_EQ(back.joints[j].parent_link, d.joints[j].parent_link);
    EXPECT_EQ(back.joints[j].origin_xyz_m, d.joints[j].origin_xyz_m);
    EXPECT_EQ(back.joints[j].axis, d.joints[j].axis);
  }
}

TEST(MultibodyModelTest, WriteUrdfStringRefusesReflectedInertia) {
  MultibodyDescription d = MakeAcrobot();
  d.joints[1].reflected_inertia = 0.05;
  EXPECT_THAT([&] { WriteUrdfString(d); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("URDF has no element for it")));
}

// ---------------------------------------------------------------------------------------
// Errors: one message per kind.

// A one-link URDF whose pieces the tests below replace.
std::string OneLinkUrdf(const std::string& inertial, const std::string& joint_type = "continuous",
                        const std::string& extra = "") {
  return "<?xml version=\"1.0\"?>\n"
         "<robot name=\"r\">\n"
         "  <link name=\"world\"/>\n"
         "  <link name=\"arm\">\n" +
         inertial +
         "  </link>\n"
         "  <joint name=\"pivot\" type=\"" +
         joint_type +
         "\">\n"
         "    <parent link=\"world\"/>\n"
         "    <child link=\"arm\"/>\n"
         "    <axis xyz=\"0 -1 0\"/>\n"
         "  </joint>\n" +
         extra + "</robot>\n";
}

std::string Inertial(const std::string& mass, const std::string& ixx = "0.1",
                     const std::string& iyy = "0.1", const std::string& izz = "0.1") {
  return "    <inertial>\n      <mass value=\"" + mass +
         "\"/>\n      <inertia ixx=\"" + ixx + "\" ixy=\"0\" ixz=\"0\" iyy=\"" + iyy +
         "\" iyz=\"0\" izz=\"" + izz + "\"/>\n    </inertial>\n";
}

auto Throws(const std::string& substring) {
  return ThrowsMessage<std::invalid_argument>(HasSubstr(substring));
}

TEST(MultibodyModelErrorTest, TextThatIsNotXmlIsRejected) {
  EXPECT_THAT([] { MultibodyModel::FromUrdfString("robot.urdf"); },
              Throws("<string>: not XML: the text starts with 'robot.urdf'"));
}

TEST(MultibodyModelErrorTest, MalformedXmlNamesLineAndColumn) {
  const std::string xml = "<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n";
  EXPECT_THAT([&] { MultibodyModel::FromUrdfString(xml); },
              Throws("<string> line 3 column 1: not well-formed XML (Error reading end tag.)"));
}

TEST(MultibodyModelErrorTest, RootOtherThanRobotIsRejected) {
  EXPECT_THAT([] { MultibodyModel::FromUrdfString("<sdf version=\"1.6\"/>"); },
              Throws("the root element is <sdf>; expected <robot"));
}

TEST(MultibodyModelErrorTest, MovingLinkWithoutInertialIsRejected) {
  EXPECT_THAT([] { MultibodyModel::FromUrdfString(OneLinkUrdf("")); },
              Throws("<string> line 4, link 'arm': the link has no <inertial>, but it is the "
                     "child of continuous joint 'pivot'"));
}

TEST(MultibodyModelErrorTest, FixedLinkWithoutInertialIsAccepted) {
  const MultibodyModel model = MultibodyModel::FromUrdfString(OneLinkUrdf("", "fixed"));
  EXPECT_EQ(model.num_positions(), 0);
}

TEST(MultibodyModelErrorTest, ZeroMassOfMovingLinkIsRejected) {
  EXPECT_THAT([] { MultibodyModel::FromUrdfString(OneLinkUrdf(Inertial("0"))); },
              Throws("link 'arm': mass is 0 kg, but the link is moved by continuous joint "
                     "'pivot' and needs a mass > 0 kg"));
}

TEST(MultibodyModelErrorTest, NegativeMassIsRejected) {
  EXPECT_THAT([] { MultibodyModel::FromUrdfString(OneLinkUrdf(Inertial("-2"))); },
              Throws("<string> line 4, link 'arm': negative mass -2 kg; a mass must be >= 0 "
                     "kg. Fix the <mass value=...>."));
}

TEST(MultibodyModelErrorTest, InertiaThatIsNotPositiveDefiniteIsRejected) {
  EXPECT_THAT([] { MultibodyModel::FromUrdfString(OneLinkUrdf(Inertial("1", "-0.1"))); },
              Throws("link 'arm': the inertia about the centre of mass is not positive "
                     "definite: its principal moments are (-0.1, 0.1, 0.1) kg m^2"));
}

TEST(MultibodyModelErrorTest, InertiaViolatingTriangleInequalityIsRejected) {
  EXPECT_THAT([] { MultibodyModel::FromUrdfString(OneLinkUrdf(Inertial("1", "0.1", "0.1", "0.3"))); },
              Throws("the inertia violates the triangle inequality: principal moments (0.1, "
                     "0.1, 0.3) kg m^2"));
}

TEST(MultibodyModelErrorTest, UnknownParentLinkIsRejected) {
  const std::string extra =
      "  <link name=\"hand\">" + Inertial("1") +
      "</link>\n  <joint name=\"wrist\" type=\"fixed\">\n    <parent link=\"forearm\"/>\n"
      "    <child link=\"hand\"/>\n  </joint>\n";
  EXPECT_THAT([&] { MultibodyModel::FromUrdfString(OneLinkUrdf(Inertial("1"), "continuous", extra)); },
              Throws("<string> line 20, joint 'wrist': unknown parent link 'forearm'; expected "
                     "one of 'arm', 'hand' or 'world'."));
}

TEST(MultibodyModelErrorTest, UnknownChildLinkIsRejected) {
  const std::string extra =
      "  <joint name=\"wrist\" type=\"fixed\">\n    <parent link=\"arm\"/>\n"
      "    <child link=\"hand\"/>\n  </joint>\n";
  EXPECT_THAT([&] { MultibodyModel::FromUrdfString(OneLinkUrdf(Inertial("1"), "continuous", extra)); },
              Throws("joint 'wrist': unknown child link 'hand'"));
}

TEST(MultibodyModelErrorTest, LinkWithTwoParentsIsRejected) {
  const std::string extra =
      "  <link name=\"hand\">" + Inertial("1") +
      "</link>\n  <joint name=\"wrist\" type=\"fixed\">\n    <parent link=\"arm\"/>\n"
      "    <child link=\"hand\"/>\n  </joint>\n"
      "  <joint name=\"strut\" type=\"fixed\">\n    <parent link=\"world\"/>\n"
      "    <child link=\"hand\"/>\n  </joint>\n";
  EXPECT_THAT([&] { MultibodyModel::FromUrdfString(OneLinkUrdf(Inertial("1"), "continuous", extra)); },
              Throws("link 'hand': the link has two parents: it is the child of joint 'wrist' "
                     "and of joint 'strut'"));
}

TEST(MultibodyModelErrorTest, KinematicLoopIsRejected) {
  MultibodyDescription d;
  d.name = "loop";
  d.links = {PlanarLink("root", 1, 0, 0.1), PlanarLink("a", 1, 0, 0.1), PlanarLink("b", 1, 0, 0.1)};
  d.joints = {PlanarPin("ab", "a", "b", 1.0), PlanarPin("ba", "b", "a", 1.0)};
  EXPECT_THAT([&] { MultibodyModel model(d); },
              Throws("kinematic loop: following parent joints from link"));
}

TEST(MultibodyModelErrorTest, MoreThanOneRootIsRejected) {
  const std::string xml = R"(<robot name="r">
  <link name="a"/>
  <link name="b"/>
</robot>)";
  EXPECT_THAT([&] { MultibodyModel::FromUrdfString(xml); },
              Throws("<string> line 3, link 'b': more than one root: links 'a', 'b' have no "
                     "parent joint"));
}

TEST(MultibodyModelErrorTest, UnsupportedJointTypeIsRejectedWithTheSupportedOnes) {
  EXPECT_THAT([] { MultibodyModel::FromUrdfString(OneLinkUrdf(Inertial("1"), "floating")); },
              Throws("<string> line 10, joint 'pivot': unsupported joint type 'floating'; the "
                     "supported types are 'revolute', 'continuous', 'prismatic' and 'fixed'. "
                     "For a free-flying robot"));
}

TEST(MultibodyModelErrorTest, RevoluteJointWithoutLimitIsRejectedWithTheAlternative) {
  EXPECT_THAT([] { MultibodyModel::FromUrdfString(OneLinkUrdf(Inertial("1"), "revolute")); },
              Throws("<string> line 10, joint 'pivot': a revolute joint needs <limit "
                     "effort=\"...\" velocity=\"...\"/> in URDF"));
}

TEST(MultibodyModelErrorTest, UnknownJointInActuatedListIsRejected) {
  const MultibodyModel model(MakeFiveLinkChain());
  Eigen::MatrixXd B;
  EXPECT_THAT([&] { model.CalcActuationMatrix({"q2", "knee"}, &B); },
              Throws("actuated joint number 2: model 'five_link_chain' has no joint named "
                     "'knee'; its joints with a coordinate are 'q1', 'q2', 'q3', 'q4', 'q5'."));
}

TEST(MultibodyModelErrorTest, MissingFileIsRejected) {
  EXPECT_THAT([] { MultibodyModel::FromUrdfFile("/nonexistent/robot.urdf"); },
              Throws("MultibodyModel::FromUrdfFile(): cannot open the URDF file "
                     "'/nonexistent/robot.urdf'"));
}

TEST(MultibodyModelErrorTest, PlanarModelRejectsAxisOutOfPlane) {
  MultibodyDescription d = MakeAcrobot();
  d.joints[1].axis = Eigen::Vector3d(0.0, 0.0, 1.0);
  EXPECT_THAT([&] { MultibodyModel model(d); },
              Throws("joint 'elbow': the model is planar (x-z plane) but this revolute joint's "
                     "axis is (0, 0, 1)"));
}

TEST(MultibodyModelErrorTest, WrongVectorSizeIsRejected) {
  const MultibodyModel model(MakeAcrobot());
  const auto ws = model.MakeWorkspace();
  Eigen::MatrixXd M;
  EXPECT_THAT([&] { model.CalcMassMatrix(ws.get(), Eigen::VectorXd::Zero(3), &M); },
              Throws("MultibodyModel::CalcMassMatrix(): q has size 3 but model 'acrobot' needs "
                     "2 (num_positions())."));
}

TEST(MultibodyModelErrorTest, WorkspaceOfAnotherModelIsRejected) {
  const MultibodyModel acrobot(MakeAcrobot());
  const MultibodyModel chain(MakeFiveLinkChain());
  const auto ws = chain.MakeWorkspace();
  Eigen::MatrixXd M;
  EXPECT_THAT([&] { acrobot.CalcMassMatrix(ws.get(), Eigen::VectorXd::Zero(2), &M); },
              Throws("the workspace was made by model 'five_link_chain', not by model "
                     "'acrobot'"));
}

TEST(MultibodyModelErrorTest, UnknownLinkInKinematicsIsRejected) {
  const MultibodyModel model(MakeAcrobot());
  const auto ws = model.MakeWorkspace();
  Eigen::Vector3d p;
  EXPECT_THAT(
      [&] {
        model.CalcPointPositionInWorld(ws.get(), Eigen::VectorXd::Zero(2), "forearm",
                                       Eigen::Vector3d::Zero(), &p);
      },
      Throws("model 'acrobot' has no link named 'forearm'; its links are 'upper', 'lower'"));
}

}  // namespace
}  // namespace poincare
