#pragma once
// The acrobot that the tests of the reduced dynamics (tests/analysis/reduced_dynamics_test.cc),
// the transverse linearization (tests/analysis/transverse_test_models.h) and the
// virtual-constraint controller (tests/systems/virtual_constraint_controller_test.cc) share:
// two links in the vertical x-z plane, gravity -z, link 1 pinned at the origin, q1 its
// absolute angle from the x axis (positive turning x towards z), q2 the elbow angle relative
// to link 1. M, C, G of Spong, Hutchinson and Vidyasagar, Robot Modeling and Control,
// section 7.4 (the planar elbow manipulator), with the angles measured from the horizontal;
// lc is the mass centre's distance from the link's proximal joint. Parameters chosen for the
// tests (not from a seed).

#include <cmath>
#include <string>

#include <Eigen/Dense>

#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/systems/manipulator_dynamics.h"
#include "poincare/systems/multibody/multibody_description.h"

namespace poincare::test {

struct Acrobot {
  double m1 = 1.0, m2 = 1.5;    // [kg]
  double l1 = 1.0, l2 = 1.4;    // [m]
  double lc1 = 0.5, lc2 = 0.7;  // [m]
  double I1 = 0.08, I2 = 0.25;  // [kg m^2] about the mass centres
  double g = 9.81;              // [m/s^2]

  Eigen::Matrix2d M(const Eigen::Ref<const Eigen::VectorXd>& q) const {
    const double c2 = std::cos(q[1]);
    Eigen::Matrix2d m;
    m(0, 0) = I1 + I2 + m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2);
    m(0, 1) = m(1, 0) = I2 + m2 * (lc2 * lc2 + l1 * lc2 * c2);
    m(1, 1) = I2 + m2 * lc2 * lc2;
    return m;
  }
  Eigen::Vector2d Cv(const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v) const {
    const double h = m2 * l1 * lc2 * std::sin(q[1]);
    return Eigen::Vector2d(-h * (2 * v[0] * v[1] + v[1] * v[1]), h * v[0] * v[0]);
  }
  Eigen::Vector2d G(const Eigen::Ref<const Eigen::VectorXd>& q) const {
    const double c1 = std::cos(q[0]), c12 = std::cos(q[0] + q[1]);
    return Eigen::Vector2d((m1 * lc1 + m2 * l1) * g * c1 + m2 * lc2 * g * c12,
                           m2 * lc2 * g * c12);
  }

  /// M, C v, G and the actuation B (the elbow only by default; (1, 0) is the pendubot).
  /// The functions hold a copy of the acrobot, so a temporary's dynamics stay valid.
  ManipulatorDynamics MakeDynamics(const Eigen::Vector2d& B = Eigen::Vector2d(0.0, 1.0)) const {
    ManipulatorDynamics d;
    d.num_positions = 2;
    d.actuation_matrix = B;
    const Acrobot a = *this;
    d.calc_mass_matrix = [a](const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::MatrixXd* m) {
      *m = a.M(q);
    };
    d.calc_bias_term = [a](const Eigen::Ref<const Eigen::VectorXd>& q,
                           const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::VectorXd* cv) {
      *cv = a.Cv(q, v);
    };
    d.calc_gravity_term = [a](const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::VectorXd* gq) {
      *gq = a.G(q);
    };
    return d;
  }

  /// The same acrobot for MultibodyModel (joints "shoulder", "elbow").
  MultibodyDescription MakeDescription() const {
    MultibodyDescription d;
    d.name = "acrobot";
    d.planar = true;
    d.gravity_W = Eigen::Vector3d(0.0, 0.0, -g);
    const double m[2] = {m1, m2}, lc[2] = {lc1, lc2}, I[2] = {I1, I2};
    for (int i = 0; i < 2; ++i) {
      LinkDescription link;
      link.name = i == 0 ? "link1" : "link2";
      link.mass_kg = m[i];
      link.p_LoLcm_L = Eigen::Vector3d(lc[i], 0.0, 0.0);
      link.I_Lcm_L = Eigen::Matrix3d::Identity() * I[i];
      d.links.push_back(link);
      JointDescription joint;
      joint.name = i == 0 ? "shoulder" : "elbow";
      joint.type = JointType::kContinuous;
      joint.parent_link = i == 0 ? std::string(kWorldLinkName) : "link1";
      joint.child_link = link.name;
      joint.origin_xyz_m = Eigen::Vector3d(i == 0 ? 0.0 : l1, 0.0, 0.0);
      joint.axis = Eigen::Vector3d(0.0, -1.0, 0.0);  // positive turns x towards z
      d.joints.push_back(joint);
    }
    return d;
  }
};

/// The acrobot as a plant: state (q1, q2, v1, v2), input `torque` (elbow), output `state`.
class AcrobotPlant final : public LeafSystem {
 public:
  explicit AcrobotPlant(const Acrobot& a) : a_(a) {
    DeclareContinuousState(Eigen::Vector4d::Zero(), {"q1", "q2", "v1", "v2"});
    DeclareVectorInputPort("torque", 1);
    DeclareVectorOutputPort(
        "state", 4,
        [](const LeafContext& context, Eigen::VectorXd* x) { *x = context.get_continuous_state(); },
        Prerequisites::Of({Source::kContinuousState}));
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& context, DerivativeOutput* xdot) const final {
    const auto& x = context.get_continuous_state();
    const Eigen::VectorXd q = x.head(2), v = x.tail(2);
    const double u = get_input_port(0).Eval(context)[0];
    xdot->head(2) = v;
    xdot->tail(2) = a_.M(q).ldlt().solve(Eigen::Vector2d(0.0, u) - a_.Cv(q, v) - a_.G(q));
  }
  Acrobot a_;
};

}  // namespace poincare::test
