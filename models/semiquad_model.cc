#include "poincare/models/semiquad_model.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "poincare/systems/multibody_manipulator.h"

namespace poincare::models {
namespace {

// The distance of link i's mass centre from its proximal joint (chain order), i = 0..4.
double MassCentreFromProximalJoint(int i, SemiQuadMassCentreFrom from) {
  const SemiQuadLinkParams& p = kSemiQuadTable31[i];
  const double proximal = p.mass_centre_m;
  const double distal = p.length_m - p.mass_centre_m;
  switch (from) {
    case SemiQuadMassCentreFrom::kProximalEnd:
      return proximal;
    case SemiQuadMassCentreFrom::kDistalEnd:
      return distal;
    case SemiQuadMassCentreFrom::kFootEnd:
      // Links 1, 2 (stance leg): the foot-side end is proximal. Links 4, 5: distal.
      // Link 3 (i = 2) is the platform; s_3 = l_3 / 2, so either end gives the middle.
      return i <= 2 ? proximal : distal;
    case SemiQuadMassCentreFrom::kBodyEnd:
      return i < 2 ? distal : proximal;
  }
  return proximal;
}

// The motor whose rotor belongs to link i (0-based) and to joint i (q_{i+1}, 0-based i).
// Knee motors drive q2 and q5 and are lumped by the makers into the shins (links 1 and 5);
// haunch motors drive q3 and q4 and are lumped into the thighs (links 2 and 4).
const SemiQuadMotorParams* RotorOfLink(int i) {
  switch (i) {
    case 0:
    case 4:
      return &kSemiQuadKneeMotor;
    case 1:
    case 3:
      return &kSemiQuadHaunchMotor;
    default:
      return nullptr;  // the platform
  }
}

const SemiQuadMotorParams* RotorOfJoint(int i) {
  switch (i) {
    case 1:
    case 4:
      return &kSemiQuadKneeMotor;
    case 2:
    case 3:
      return &kSemiQuadHaunchMotor;
    default:
      return nullptr;  // q1, the unactuated stance ankle
  }
}

}  // namespace

MultibodyDescription MakeSemiQuadDescription(const SemiQuadOptions& options) {
  if (!std::isfinite(options.gravity_m_per_s2)) {
    throw std::invalid_argument("MakeSemiQuadDescription(): gravity_m_per_s2 is " +
                                std::to_string(options.gravity_m_per_s2) +
                                "; expected a finite number such as 9.81.");
  }
  MultibodyDescription d;
  d.name = "semiquad";
  d.planar = true;
  d.base = BaseJoint::kWelded;  // unused: link 1 is attached to the world by q1
  d.gravity_W = Eigen::Vector3d(0.0, 0.0, -options.gravity_m_per_s2);
  for (int i = 0; i < 5; ++i) {
    const SemiQuadLinkParams& p = kSemiQuadTable31[i];
    double inertia = p.inertia_kg_m2;
    const SemiQuadMotorParams* rotor = RotorOfLink(i);
    if (rotor != nullptr) {
      const double n2J = rotor->reflected_inertia_kg_m2();
      if (options.inertia_includes_rotor && options.rotor_as_joint_inertia) inertia -= n2J;
      if (!options.inertia_includes_rotor && !options.rotor_as_joint_inertia) inertia += n2J;
    }
    LinkDescription link;
    link.name = kSemiQuadLinkNames[i];
    link.mass_kg = p.mass_kg;
    link.p_LoLcm_L = Eigen::Vector3d(MassCentreFromProximalJoint(i, options.mass_centre_from), 0.0,
                                     0.0);
    // The planar model uses only the moment about y (normal to the plane). The other two
    // are not given by the thesis and do not affect the planar motion; they are set equal to
    // it so that the tensor is a valid 3-D inertia.
    link.I_Lcm_L = Eigen::Matrix3d::Identity() * inertia;
    d.links.push_back(link);

    JointDescription joint;
    joint.name = kSemiQuadJointNames[i];
    joint.type = JointType::kContinuous;
    joint.parent_link = i == 0 ? std::string(kWorldLinkName) : kSemiQuadLinkNames[i - 1];
    joint.child_link = kSemiQuadLinkNames[i];
    joint.origin_xyz_m =
        Eigen::Vector3d(i == 0 ? 0.0 : kSemiQuadTable31[i - 1].length_m, 0.0, 0.0);
    joint.axis = Eigen::Vector3d(0.0, -1.0, 0.0);  // counter-clockwise in the x-z view
    const SemiQuadMotorParams* motor = RotorOfJoint(i);
    if (motor != nullptr && options.rotor_as_joint_inertia) {
      joint.reflected_inertia = motor->reflected_inertia_kg_m2();
    }
    d.joints.push_back(joint);
  }
  LinkDescription foot;
  foot.name = kSemiQuadSwingFootFrame;  // massless frame
  d.links.push_back(foot);
  JointDescription weld;
  weld.name = "swing_foot_weld";
  weld.type = JointType::kFixed;
  weld.parent_link = kSemiQuadLinkNames[4];
  weld.child_link = kSemiQuadSwingFootFrame;
  weld.origin_xyz_m = Eigen::Vector3d(kSemiQuadTable31[4].length_m, 0.0, 0.0);
  d.joints.push_back(weld);
  return d;
}

std::string MakeSemiQuadUrdf(const SemiQuadOptions& options) {
  if (options.rotor_as_joint_inertia) {
    throw std::invalid_argument(
        "MakeSemiQuadUrdf(): rotor_as_joint_inertia is true, but URDF has no element for a "
        "joint's reflected inertia; use MakeSemiQuadDescription() and build the "
        "MultibodyModel from it.");
  }
  std::string urdf = WriteUrdfString(MakeSemiQuadDescription(options));
  const char* from = "";
  switch (options.mass_centre_from) {
    case SemiQuadMassCentreFrom::kProximalEnd: from = "kProximalEnd"; break;
    case SemiQuadMassCentreFrom::kDistalEnd: from = "kDistalEnd"; break;
    case SemiQuadMassCentreFrom::kFootEnd: from = "kFootEnd"; break;
    case SemiQuadMassCentreFrom::kBodyEnd: from = "kBodyEnd"; break;
  }
  const std::string comment =
      "<!-- The SemiQuad in single support (B. Breivik's thesis, Table 3.1), written by\n"
      "     poincare::models::MakeSemiQuadUrdf() with mass_centre_from = " + std::string(from) +
      ",\n     inertia_includes_rotor = " + (options.inertia_includes_rotor ? "true" : "false") +
      ", rotor_as_joint_inertia = false. Frames, angle conventions and the\n"
      "     readings of Table 3.1: models/semiquad_model.h, docs/semiquad_model.md.\n"
      "     Read it with UrdfOptions{.planar = true} (gravity -z). Do not edit by hand: a test\n"
      "     checks that models/semiquad.urdf equals the generator's output. -->\n";
  const std::size_t after_declaration = urdf.find('\n') + 1;
  urdf.insert(after_declaration, comment);
  return urdf;
}

UrdfOptions MakeSemiQuadUrdfOptions(const SemiQuadOptions& options) {
  return UrdfOptions{.base = BaseJoint::kWelded,
                     .planar = true,
                     .gravity_W = Eigen::Vector3d(0.0, 0.0, -options.gravity_m_per_s2)};
}

void CalcSemiQuadLinkAngles(const SemiQuadVector& q, SemiQuadVector* alpha) {
  double sum = 0.0;
  for (int i = 0; i < 5; ++i) {
    sum += q[i];
    (*alpha)[i] = sum;
  }
}

void CalcSemiQuadJointPositions(const SemiQuadVector& q, Eigen::Matrix<double, 2, 6>* P) {
  SemiQuadVector alpha;
  CalcSemiQuadLinkAngles(q, &alpha);
  P->col(0).setZero();
  for (int i = 0; i < 5; ++i) {
    const double l = kSemiQuadTable31[i].length_m;
    P->col(i + 1) = P->col(i) + l * Eigen::Vector2d(std::cos(alpha[i]), std::sin(alpha[i]));
  }
}

double CalcSemiQuadSwingFootHeight(const SemiQuadVector& q) {
  // (3.4): l1 sin(theta) + l2 sin(theta + q2) + ... + l5 sin(theta + q2 + ... + q5).
  SemiQuadVector alpha;
  CalcSemiQuadLinkAngles(q, &alpha);
  double height = 0.0;
  for (int i = 0; i < 5; ++i) height += kSemiQuadTable31[i].length_m * std::sin(alpha[i]);
  return height;
}

void CalcSemiQuadRelabellingMatrix(Eigen::Matrix<double, 5, 5>* F) {
  *F << 1, 1, 1, 1, 1,  //
      0, 0, 0, 0, -1,   //
      0, 0, 0, -1, 0,   //
      0, 0, -1, 0, 0,   //
      0, -1, 0, 0, 0;
}

void CalcSemiQuadRelabelling(const SemiQuadVector& q_minus, SemiQuadImpact impact,
                             SemiQuadVector* q_plus) {
  Eigen::Matrix<double, 5, 5> F;
  CalcSemiQuadRelabellingMatrix(&F);
  *q_plus = F * q_minus;
  (*q_plus)[0] += impact == SemiQuadImpact::kPhase2To3 ? std::numbers::pi : -std::numbers::pi;
}

void CalcSemiQuadVelocityRelabelling(const SemiQuadVector& v_minus, SemiQuadVector* v_plus) {
  Eigen::Matrix<double, 5, 5> F;
  CalcSemiQuadRelabellingMatrix(&F);
  *v_plus = F * v_minus;
}

void CalcSemiQuadSwingFootKinematics(const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& v,
                                     Eigen::Vector2d* p, Eigen::Matrix<double, 2, 5>* J,
                                     Eigen::Vector2d* Jdot_v) {
  // p = sum_j l_j (cos a_j, sin a_j), a_j = q1 + ... + qj; dp/dq_i = sum_{j >= i} l_j
  // (-sin a_j, cos a_j); J' v = -sum_j l_j (cos a_j, sin a_j) (a_j')^2.
  double a = 0.0, a_dot = 0.0;
  Eigen::Matrix<double, 2, 5> dp_da;  // column j: l_j (-sin a_j, cos a_j)
  Eigen::Vector2d pos = Eigen::Vector2d::Zero(), jdv = Eigen::Vector2d::Zero();
  for (int j = 0; j < 5; ++j) {
    a += q[j];
    a_dot += v[j];
    const double l = kSemiQuadTable31[j].length_m;
    const Eigen::Vector2d r(l * std::cos(a), l * std::sin(a));
    pos += r;
    jdv -= r * a_dot * a_dot;
    dp_da.col(j) << -r.y(), r.x();
  }
  if (p != nullptr) *p = pos;
  if (Jdot_v != nullptr) *Jdot_v = jdv;
  if (J != nullptr) {
    for (int i = 0; i < 5; ++i) J->col(i) = dp_da.rightCols(5 - i).rowwise().sum();
  }
}

ManipulatorDynamics MakeSemiQuadDynamics(const MultibodyModel& model) {
  const std::vector<std::string> actuated(kSemiQuadActuatedJoints.begin(),
                                          kSemiQuadActuatedJoints.end());
  return MakeMultibodyManipulatorDynamics(model, actuated);
}

ManipulatorDynamics MakeSemiQuadDynamics(const SemiQuadOptions& options) {
  return MakeSemiQuadDynamics(MultibodyModel(MakeSemiQuadDescription(options)));
}

}  // namespace poincare::models
