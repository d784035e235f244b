#include "poincare/models/cart_pole.h"

#include <cmath>

#include <Eigen/Dense>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/systems/context_lookup.h"

namespace poincare::models {
namespace {

void CheckParams(const CartPole::Params& p) {
  const char* fn = "CartPole::CartPole()";
  POINCARE_THROW_UNLESS(std::isfinite(p.cart_mass_kg) && p.cart_mass_kg > 0.0, fn,
                        ": cart_mass_kg must be finite and > 0; it is ", p.cart_mass_kg, ".");
  POINCARE_THROW_UNLESS(std::isfinite(p.pole_mass_kg) && p.pole_mass_kg > 0.0, fn,
                        ": pole_mass_kg must be finite and > 0; it is ", p.pole_mass_kg, ".");
  POINCARE_THROW_UNLESS(std::isfinite(p.pole_com_distance_m) && p.pole_com_distance_m > 0.0, fn,
                        ": pole_com_distance_m must be finite and > 0; it is ",
                        p.pole_com_distance_m, ".");
  POINCARE_THROW_UNLESS(std::isfinite(p.pole_inertia_kg_m2) && p.pole_inertia_kg_m2 >= 0.0, fn,
                        ": pole_inertia_kg_m2 must be finite and >= 0; it is ",
                        p.pole_inertia_kg_m2, ".");
  POINCARE_THROW_UNLESS(std::isfinite(p.gravity) && p.gravity > 0.0, fn,
                        ": gravity must be finite and > 0; it is ", p.gravity, ".");
}

Eigen::Matrix2d MassMatrix(const CartPole::Params& p, double theta) {
  const double ml = p.pole_mass_kg * p.pole_com_distance_m;
  Eigen::Matrix2d m;
  m(0, 0) = p.cart_mass_kg + p.pole_mass_kg;
  m(0, 1) = m(1, 0) = ml * std::cos(theta);
  m(1, 1) = ml * p.pole_com_distance_m + p.pole_inertia_kg_m2;
  return m;
}

Eigen::Vector2d BiasTerm(const CartPole::Params& p, double theta, double theta_dot) {
  const double ml = p.pole_mass_kg * p.pole_com_distance_m;
  return Eigen::Vector2d(-ml * std::sin(theta) * theta_dot * theta_dot, 0.0);
}

Eigen::Vector2d GravityTerm(const CartPole::Params& p, double theta) {
  const double ml = p.pole_mass_kg * p.pole_com_distance_m;
  return Eigen::Vector2d(0.0, -ml * p.gravity * std::sin(theta));
}

}  // namespace

CartPole::CartPole() : CartPole(Params{}) {}

CartPole::CartPole(const Params& params) : params_(params) {
  CheckParams(params_);
  DeclareContinuousState(Eigen::Vector4d::Zero(), {"x", "theta", "x_dot", "theta_dot"});
  DeclareVectorInputPort("force", 1);
  DeclareStateOutputPort("state", 0, 4, {"x", "theta", "x_dot", "theta_dot"});
}

Eigen::Matrix2d CartPole::CalcMassMatrix(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  POINCARE_THROW_UNLESS(q.size() == 2, "CartPole::CalcMassMatrix(): q has dim ", q.size(),
                        "; expected 2 (x, theta).");
  return MassMatrix(params_, q[1]);
}

Eigen::Vector2d CartPole::CalcBiasTerm(const Eigen::Ref<const Eigen::VectorXd>& q,
                                       const Eigen::Ref<const Eigen::VectorXd>& v) const {
  POINCARE_THROW_UNLESS(q.size() == 2 && v.size() == 2, "CartPole::CalcBiasTerm(): q and v have "
                        "dims ", q.size(), " and ", v.size(), "; expected 2 each.");
  return BiasTerm(params_, q[1], v[1]);
}

Eigen::Vector2d CartPole::CalcGravityTerm(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  POINCARE_THROW_UNLESS(q.size() == 2, "CartPole::CalcGravityTerm(): q has dim ", q.size(),
                        "; expected 2 (x, theta).");
  return GravityTerm(params_, q[1]);
}

void CartPole::CalcInverseDynamicsDerivatives(const Eigen::Ref<const Eigen::VectorXd>& q,
                                              const Eigen::Ref<const Eigen::VectorXd>& v,
                                              const Eigen::Ref<const Eigen::VectorXd>& a,
                                              Eigen::MatrixXd* dtau_dq,
                                              Eigen::MatrixXd* dtau_dv) const {
  POINCARE_THROW_UNLESS(q.size() == 2 && v.size() == 2 && a.size() == 2,
                        "CartPole::CalcInverseDynamicsDerivatives(): q, v, a have dims ",
                        q.size(), ", ", v.size(), ", ", a.size(), "; expected 2 each.");
  const Params& p = params_;
  const double ml = p.pole_mass_kg * p.pole_com_distance_m;
  const double s = std::sin(q[1]), c = std::cos(q[1]);
  // tau_0 = (m_c + m_p) a_0 + m_p l c a_1 - m_p l s theta'^2
  // tau_1 = m_p l c a_0 + (m_p l^2 + J) a_1 - m_p g l s
  dtau_dq->setZero(2, 2);
  (*dtau_dq)(0, 1) = -ml * s * a[1] - ml * c * v[1] * v[1];
  (*dtau_dq)(1, 1) = -ml * s * a[0] - ml * p.gravity * c;
  dtau_dv->setZero(2, 2);
  (*dtau_dv)(0, 1) = -2.0 * ml * s * v[1];
}

ManipulatorDynamics CartPole::MakeManipulatorDynamics() const {
  ManipulatorDynamics d;
  d.num_positions = 2;
  d.actuation_matrix = Eigen::Vector2d(1.0, 0.0);
  const Params p = params_;
  d.calc_mass_matrix = [p](const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::MatrixXd* m) {
    *m = MassMatrix(p, q[1]);
  };
  d.calc_bias_term = [p](const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::VectorXd* cv) {
    *cv = BiasTerm(p, q[1], v[1]);
  };
  d.calc_gravity_term = [p](const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::VectorXd* g) {
    *g = GravityTerm(p, q[1]);
  };
  return d;
}

VirtualConstraint CartPole::MakeBalancingConstraint(double k1, double k3) {
  POINCARE_THROW_UNLESS(std::isfinite(k1) && std::isfinite(k3),
                        "CartPole::MakeBalancingConstraint(): k1 = ", k1, " and k3 = ", k3,
                        " must be finite.");
  return VirtualConstraint::MakeWithThetaCoordinate(
      2, 1, {ConstraintCurve::Polynomial(0.0, {0.0, -k1, 0.0, -k3})});
}

void CartPole::SetState(Context* context, const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& v) const {
  POINCARE_THROW_UNLESS(q.size() == 2 && v.size() == 2, "CartPole::SetState(): q and v have dims ",
                        q.size(), " and ", v.size(), "; expected 2 each.");
  LeafContext& leaf = internal::FindMutableLeafContext(*this, context, "CartPole::SetState()");
  leaf.SetContinuousState((Eigen::Vector4d() << q, v).finished());
}

void CartPole::DoCalcTimeDerivatives(const LeafContext& context,
                                     DerivativeOutput* derivatives) const {
  const auto& x = context.get_continuous_state();
  const double u = force_input_port().Eval(context)[0];
  const Eigen::Matrix2d m = MassMatrix(params_, x[1]);
  const Eigen::Vector2d rhs =
      Eigen::Vector2d(u, 0.0) - BiasTerm(params_, x[1], x[3]) - GravityTerm(params_, x[1]);
  derivatives->head(2) = x.tail(2);
  derivatives->tail(2) = m.ldlt().solve(rhs);
}

}  // namespace poincare::models
