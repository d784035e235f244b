#pragma once
/// @file
/// CartPole: a pendulum on a cart driven by a horizontal force, with its equations of
/// motion in closed form (mass matrix, Coriolis and gravity terms, and the derivatives of
/// the inverse dynamics), and the virtual holonomic constraint that turns its upright
/// equilibrium into a center (the cart-pendulum example of Shiriaev, Perram and
/// Canudas-de-Wit, "Constructive tool for orbital stabilization of underactuated nonlinear
/// systems: virtual constraints approach", IEEE TAC 50(8), 2005: the cart position is made
/// a function of the pendulum angle).
///
/// Coordinates q = (x, theta): x the cart position [m], theta the pendulum angle from the
/// upright [rad], positive when the pole leans towards +x. The pole has mass m_p, its mass
/// centre at distance l from the pivot and inertia J about that centre; the cart has mass
/// m_c. With s = sin(theta), c = cos(theta), the Lagrangian
///     T = (m_c + m_p) x'^2 / 2 + m_p l c x' theta' + (m_p l^2 + J) theta'^2 / 2,
///     V = m_p g l c
/// gives M(q) v' + C(q, v) v + G(q) = B u with
///     M = [m_c + m_p, m_p l c; m_p l c, m_p l^2 + J],
///     C(q, v) v = (-m_p l s theta'^2, 0),   G = (0, -m_p g l s),   B = (1, 0).
///
/// Units: SI (m, rad, s, kg, N).

#include <Eigen/Core>

#include "poincare/framework/leaf_system.h"
#include "poincare/systems/manipulator_dynamics.h"
#include "poincare/systems/virtual_constraint.h"

namespace poincare::models {

/// The cart-pole plant (see the file comment for the equations).
///
/// @system
/// name: CartPole
/// input_ports:
/// - force
/// output_ports:
/// - state
/// @endsystem
///
/// - Ports: `force` (1) [N], the horizontal force u on the cart. `state` (4): (x [m],
///   theta [rad], x' [m/s], theta' [rad/s]); it depends only on the state (no direct
///   feedthrough).
/// - State: continuous (x, theta, x', theta'), named "x", "theta", "x_dot", "theta_dot";
///   zero (upright, at rest) by default.
/// - Parameters: fixed at construction (Params).
/// - Guards: none.
class CartPole final : public LeafSystem {
 public:
  /// The physical parameters. The defaults: a 1 kg cart and a uniform 1 m rod of 0.5 kg
  /// pivoted at one end (l = 0.5 m, J = m_p (2 l)^2 / 12).
  struct Params {
    double cart_mass_kg = 1.0;               ///< m_c > 0.
    double pole_mass_kg = 0.5;               ///< m_p > 0.
    double pole_com_distance_m = 0.5;        ///< l > 0, pivot to the pole's mass centre.
    double pole_inertia_kg_m2 = 0.5 / 12.0;  ///< J >= 0, about the pole's mass centre.
    double gravity = 9.81;                   ///< g > 0 [m/s^2].
  };

  /// @throws std::exception if a parameter is not finite or out of its range.
  explicit CartPole(const Params& params);
  CartPole();
  CartPole(const CartPole&) = delete;
  CartPole& operator=(const CartPole&) = delete;

  const Params& params() const { return params_; }
  const InputPort& force_input_port() const { return get_input_port(0); }
  const OutputPort& state_output_port() const { return get_output_port(0); }

  /// M(q) (2 x 2). q = (x, theta).
  Eigen::Matrix2d CalcMassMatrix(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// C(q, v) v (dim 2).
  Eigen::Vector2d CalcBiasTerm(const Eigen::Ref<const Eigen::VectorXd>& q,
                               const Eigen::Ref<const Eigen::VectorXd>& v) const;
  /// G(q) (dim 2).
  Eigen::Vector2d CalcGravityTerm(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// The partial derivatives of the inverse dynamics tau(q, v, a) = M(q) a + C(q, v) v + G(q),
  /// in closed form: dtau/dq (2 x 2) and dtau/dv (2 x 2).
  void CalcInverseDynamicsDerivatives(const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Ref<const Eigen::VectorXd>& v,
                                      const Eigen::Ref<const Eigen::VectorXd>& a,
                                      Eigen::MatrixXd* dtau_dq, Eigen::MatrixXd* dtau_dv) const;
  /// The equations of motion as ManipulatorDynamics (B = (1, 0)). The functions copy the
  /// parameters; they do not refer to this system.
  ManipulatorDynamics MakeManipulatorDynamics() const;

  /// The virtual holonomic constraint x = phi(theta) = -k1 theta - k3 theta^3 (theta = q_1,
  /// the constrained coordinate x = q_0). On it the reduced dynamics (2.5) have
  ///     alpha = m_p l cos(theta) phi'(theta) + m_p l^2 + J,
  ///     beta = m_p l cos(theta) phi''(theta),   gamma = -m_p g l sin(theta),
  /// and the upright theta = 0 is a center when alpha(0) = m_p l (l - k1) + J < 0, i.e.
  /// k1 > l + J / (m_p l): the cart moves under the falling pole faster than it falls.
  static VirtualConstraint MakeBalancingConstraint(double k1, double k3);

  /// Sets (q, v) in `context` (this system's, or a diagram's containing it).
  void SetState(Context* context, const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& v) const;

 private:
  void DoCalcTimeDerivatives(const LeafContext& context, DerivativeOutput* derivatives) const final;

  Params params_;
};

}  // namespace poincare::models
