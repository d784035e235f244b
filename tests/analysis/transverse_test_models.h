#pragma once
// Plants, constraints and closed loops shared by the tests of the transverse linearization
// (tests/analysis/transverse_linearization_test.cc, periodic_riccati_test.cc) and of the
// transverse feedback controller (tests/systems/transverse_feedback_controller_test.cc).
//
//  - The cart-pole of models/cart_pole.h under x = -k1 theta - k3 theta^3 (k1 = 1.5 m/rad,
//    k3 = 1 m/rad^3), which makes the upright a center of the reduced dynamics (alpha(0) =
//    m_p l (l - k1) + J = -0.2083 kg m^2 < 0 with the default plant), oscillating from rest
//    at theta = 0.4 rad. Test values, not from a paper.
//  - An acrobot (hand-written M, C, G; only the elbow actuated) under q2 = phi(q1),
//    oscillating about its hanging position: its g-functions g_y, g_y' are not zero, unlike
//    the cart-pole's, so it exercises every term of (2.39).
//  - A hybrid motion of the cart-pole ("flipping cart-pole"): two phases under two balancing
//    constraints, each arc passing over the upright from theta = -0.3 to +0.3 rad, ending on
//    the surface theta - 0.3 + 0.5 y = 0, where a jump mirrors the configuration (theta+ =
//    -theta, as a walker's legs swap at impact), scales theta' by e_j (0.9, then 1/0.9) and
//    resets the cart so that y+ = -y-, y+' = -y-' with respect to the next phase's
//    constraint. The reset and the surface are made up for the test (not an impact law); the
//    surface's dependence on y and the scaling of theta' make the jump matrices (2.44)
//    nontrivial in every row.

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include <Eigen/Dense>

#include "common/acrobot.h"
#include "poincare/analysis/reduced_dynamics.h"
#include "poincare/analysis/transverse_linearization.h"
#include "poincare/framework/diagram.h"
#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/models/cart_pole.h"
#include "poincare/systems/transverse_feedback_controller.h"

namespace poincare::test {

inline constexpr double kCartPoleK1 = 1.5;      // [m/rad]
inline constexpr double kCartPoleK3 = 1.0;      // [m/rad^3]
inline constexpr double kCartPoleTheta0 = 0.4;  // [rad], the orbit's turning point

inline ReducedDynamics MakeCartPoleReducedDynamics(const models::CartPole& plant) {
  return ReducedDynamics(plant.MakeManipulatorDynamics(),
                         models::CartPole::MakeBalancingConstraint(kCartPoleK1, kCartPoleK3));
}

inline InverseDynamicsDerivativesFunction MakeCartPoleDerivatives(
    const models::CartPole::Params& params) {
  auto plant = std::make_shared<const models::CartPole>(params);
  return [plant](const Eigen::Ref<const Eigen::VectorXd>& q,
                 const Eigen::Ref<const Eigen::VectorXd>& v,
                 const Eigen::Ref<const Eigen::VectorXd>& a, Eigen::MatrixXd* dq,
                 Eigen::MatrixXd* dv) { plant->CalcInverseDynamicsDerivatives(q, v, a, dq, dv); };
}

/// The cart-pole's smooth orbit, with the closed-form inverse-dynamics derivatives (or, with
/// closed_form = false, central differences).
inline TransverseLinearization MakeCartPoleLinearization(bool closed_form = true,
                                                         TransverseLinearizationOptions options = {}) {
  const models::CartPole plant;
  return TransverseLinearization::MakeSmooth(
      MakeCartPoleReducedDynamics(plant), kCartPoleTheta0, 0.0,
      closed_form ? MakeCartPoleDerivatives(plant.params()) : InverseDynamicsDerivativesFunction{},
      options);
}

// Acrobot and AcrobotPlant: tests/common/acrobot.h.

inline constexpr double kAcrobotThetaDown = -std::numbers::pi / 2;  // hanging [rad]

// q2 = 0.3 + 0.5 (q1 - theta_down) + 0.4 (q1 - theta_down)^2 [rad].
inline VirtualConstraint MakeAcrobotConstraint() {
  return VirtualConstraint::MakeWithThetaCoordinate(
      2, 0, {ConstraintCurve::Polynomial(kAcrobotThetaDown, {0.3, 0.5, 0.4})});
}

/// The acrobot's smooth orbit from rest at q1 = theta_down + 0.35 rad (central-difference
/// inverse-dynamics derivatives: the acrobot has no closed form here).
inline TransverseLinearization MakeAcrobotLinearization(TransverseLinearizationOptions options = {}) {
  return TransverseLinearization::MakeSmooth(
      ReducedDynamics(Acrobot{}.MakeDynamics(), MakeAcrobotConstraint()), kAcrobotThetaDown + 0.35,
      0.0, {}, options);
}

/// A gain that is the same at every time.
inline TransverseGainFunction ConstantGain(Eigen::MatrixXd gain) {
  return [gain](int, double) { return gain; };
}

/// PD on y alone for one output: v = -kp y - kd y' (x_perp = (I, y, y')).
inline Eigen::MatrixXd PdGain(double kp, double kd) {
  return (Eigen::MatrixXd(1, 3) << 0.0, -kp, -kd).finished();
}

/// A plant (with a `state` output of 2n and a 1-dim actuation input at index 0) and a
/// TransverseFeedbackController in a loop.
struct TransverseLoop {
  std::unique_ptr<Diagram> diagram;
  LeafSystem* plant = nullptr;
  TransverseFeedbackController* controller = nullptr;
};

inline TransverseLoop MakeTransverseLoop(std::unique_ptr<LeafSystem> plant,
                                         ManipulatorDynamics dynamics,
                                         TransverseFeedbackSchedule schedule) {
  DiagramBuilder builder;
  TransverseLoop loop;
  loop.plant = builder.AddNamedSystem("plant", std::move(plant));
  loop.controller = builder.AddNamedSystem(
      "controller",
      std::make_unique<TransverseFeedbackController>(std::move(dynamics), std::move(schedule)));
  builder.Connect(loop.plant->GetOutputPort("state"), loop.controller->state_input_port());
  builder.Connect(loop.controller->torque_output_port(), loop.plant->get_input_port(0));
  loop.diagram = builder.Build("closed_loop");
  return loop;
}

inline TransverseLoop MakeCartPoleLoop(TransverseFeedbackSchedule schedule) {
  auto plant = std::make_unique<models::CartPole>();
  ManipulatorDynamics dynamics = plant->MakeManipulatorDynamics();
  return MakeTransverseLoop(std::move(plant), std::move(dynamics), std::move(schedule));
}

inline TransverseLoop MakeAcrobotLoop(TransverseFeedbackSchedule schedule) {
  return MakeTransverseLoop(std::make_unique<AcrobotPlant>(Acrobot{}), Acrobot{}.MakeDynamics(),
                            std::move(schedule));
}

// ---------------------------------------------------------------------------------------
// The flipping cart-pole (hybrid).

inline constexpr double kFlipAngle = 0.3;  // [rad]: the jump happens at theta = +0.3
inline constexpr double kFlipSpeed = 1.0;  // [rad/s]: theta' at the jumps of the orbit
// (k1, k3) of x = -k1 theta - k3 theta^3 in phases 0 and 1.
inline constexpr double kFlipK1[2] = {1.5, 2.0};
inline constexpr double kFlipK3[2] = {1.0, 0.5};
// theta'+ = e_j theta'- at the jump ending phase j; the product is 1, so the motion closes.
inline constexpr double kFlipRestitution[2] = {0.9, 1.0 / 0.9};
// The switching surface of phase j: s_j = theta - 0.3 + 0.5 (x - phi_j(theta)) = 0, rising.
inline constexpr double kFlipSurfaceSlope = 0.5;

inline double FlipPhi(int phase, double theta) {
  return -kFlipK1[phase] * theta - kFlipK3[phase] * theta * theta * theta;
}
inline double FlipDPhi(int phase, double theta) {
  return -kFlipK1[phase] - 3 * kFlipK3[phase] * theta * theta;
}
inline double FlipSurface(int phase, const Eigen::VectorXd& q) {
  return q[1] - kFlipAngle + kFlipSurfaceSlope * (q[0] - FlipPhi(phase, q[1]));
}

/// The jump from `from` into the other phase, with e = kFlipRestitution[from]:
/// (x, theta) -> (-x + phi_from - phi_to, -theta), theta' -> e theta',
/// x' -> -(x' - phi_from' theta') + phi_to' e theta'. With phi odd and phi' even, y+ = -y- and
/// y+' = -y-' with respect to the next phase's constraint.
inline void FlipReset(int from, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                      Eigen::VectorXd* q_plus, Eigen::VectorXd* v_plus) {
  const int to = 1 - from;
  const double theta = q[1], e = kFlipRestitution[from];
  *q_plus = Eigen::Vector2d(-q[0] + FlipPhi(from, theta) - FlipPhi(to, theta), -theta);
  *v_plus = Eigen::Vector2d(
      -(v[0] - FlipDPhi(from, theta) * v[1]) + FlipDPhi(to, theta) * e * v[1], e * v[1]);
}

/// The hybrid motion's linearization: phase j under (kFlipK1[j], kFlipK3[j]), phase 0 starting
/// at (-0.3 rad, 1 rad/s). (2.5) is odd in theta under these constraints, so every arc arrives
/// at +0.3 with the speed it left -0.3 with; the jumps scale it by 0.9 and 1/0.9, so the
/// motion is periodic (and one of a family: every speed closes).
inline TransverseLinearization MakeFlippingCartPoleLinearization(
    TransverseLinearizationOptions options = {}) {
  const models::CartPole plant;
  std::vector<TransversePhase> phases;
  for (int j = 0; j < 2; ++j) {
    phases.push_back(TransversePhase{
        .name = j == 0 ? "first" : "second",
        .dynamics = ReducedDynamics(plant.MakeManipulatorDynamics(),
                                    models::CartPole::MakeBalancingConstraint(kFlipK1[j],
                                                                              kFlipK3[j])),
        .theta_start = -kFlipAngle,
        .theta_dot_start = kFlipSpeed,
        .switching_function = [j](const Eigen::VectorXd& q,
                                  const Eigen::VectorXd&) { return FlipSurface(j, q); },
        .switching_direction = CrossingDirection::kRising,
        .reset = [j](const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::VectorXd* qp,
                     Eigen::VectorXd* vp) { FlipReset(j, q, v, qp, vp); },
        .calc_inverse_dynamics_derivatives = MakeCartPoleDerivatives(plant.params())});
  }
  return TransverseLinearization(std::move(phases), options);
}

/// The flipping cart-pole as a hybrid plant: the cart-pole's state and `force` input, a
/// discrete state with the phase (0 or 1), and the guard "flip" (FlipSurface() of the phase,
/// rising) whose reset is FlipReset() and switches the phase. Outputs `state` (4) and `phase` (1).
class FlippingCartPole final : public LeafSystem {
 public:
  FlippingCartPole() {
    DeclareContinuousState(Eigen::Vector4d::Zero(), {"x", "theta", "x_dot", "theta_dot"});
    DeclareDiscreteState(Eigen::VectorXd::Zero(1));
    DeclareVectorInputPort("force", 1);
    DeclareVectorOutputPort(
        "state", 4,
        [](const LeafContext& context, Eigen::VectorXd* x) { *x = context.get_continuous_state(); },
        Prerequisites::Of({Source::kContinuousState}));
    DeclareVectorOutputPort(
        "phase", 1,
        [](const LeafContext& context, Eigen::VectorXd* p) { *p = context.get_discrete_state(0); },
        Prerequisites::Of({Source::kDiscreteState}));
    DeclareGuard(
        "flip", CrossingDirection::kRising,
        [](const LeafContext& context) {
          return FlipSurface(static_cast<int>(context.get_discrete_state(0)[0]),
                             context.get_continuous_state().head(2));
        },
        [](LeafContext* context) {
          const Eigen::VectorXd x = context->get_continuous_state();
          const int phase = static_cast<int>(context->get_discrete_state(0)[0]);
          Eigen::VectorXd q, v;
          FlipReset(phase, x.head(2), x.tail(2), &q, &v);
          context->SetContinuousState((Eigen::Vector4d() << q, v).finished());
          context->SetDiscreteState(0, Eigen::VectorXd::Constant(1, 1 - phase));
        });
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& context, DerivativeOutput* xdot) const final {
    const auto& x = context.get_continuous_state();
    const double u = get_input_port(0).Eval(context)[0];
    const Eigen::Matrix2d m = plant_.CalcMassMatrix(x.head(2));
    xdot->head(2) = x.tail(2);
    xdot->tail(2) = m.ldlt().solve(Eigen::Vector2d(u, 0.0) - plant_.CalcBiasTerm(x.head(2), x.tail(2)) -
                                   plant_.CalcGravityTerm(x.head(2)));
  }
  models::CartPole plant_;
};

/// The flipping cart-pole and a two-phase TransverseFeedbackController (phase from the plant).
inline TransverseLoop MakeFlippingCartPoleLoop(TransverseFeedbackSchedule schedule) {
  DiagramBuilder builder;
  TransverseLoop loop;
  loop.plant = builder.AddNamedSystem("plant", std::make_unique<FlippingCartPole>());
  loop.controller = builder.AddNamedSystem(
      "controller", std::make_unique<TransverseFeedbackController>(
                        models::CartPole().MakeManipulatorDynamics(), std::move(schedule)));
  builder.Connect(loop.plant->GetOutputPort("state"), loop.controller->state_input_port());
  builder.Connect(loop.plant->GetOutputPort("phase"), loop.controller->phase_input_port());
  builder.Connect(loop.controller->torque_output_port(), loop.plant->get_input_port(0));
  loop.diagram = builder.Build("flipping_loop");
  return loop;
}

}  // namespace poincare::test
