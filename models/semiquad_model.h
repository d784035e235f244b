#pragma once

/// @file
/// The SemiQuad, a planar five-link walking robot (a platform with two two-link legs and
/// point feet), in single support, as modelled in B. Breivik's thesis (the second seed,
/// docs/semiquad_model.md): section 3.1 (Table 3.1, eqs. 3.1-3.7), section 3.3 (Table 3.4)
/// and Appendix B (the gait, see semiquad_gait.h).
///
/// Model: a serial chain of five links pinned to the ground at the stance foot, links
/// numbered from the stance foot: 1 stance shin, 2 stance thigh, 3 platform (body),
/// 4 swing thigh, 5 swing shin. Coordinates (eq. 3.3, Figures 3.1-3.2):
///   q1 = theta, the absolute angle of link 1; q2..q5 the relative angle of link i to link
///   i-1. Link i's absolute angle is alpha_i = q1 + ... + qi. Angles [rad] are measured from
///   the ground's x axis, counter-clockwise positive, which is what (3.1), (3.2) and the
///   switching surface (3.4), l1 sin(theta) + ... + l5 sin(theta + q2 + ... + q5) = 0, say.
///   tau = (0, tau2, ..., tau5): the stance ankle is unactuated, q2..q5 are driven by the
///   knee, haunch, haunch and knee motors (Table 3.4).
///
/// Frames (SI units; see poincare/systems/multibody/multibody_description.h):
/// - World W: origin at the stance foot, x forward (the x of eq. 3.1), z up (the y of
///   eq. 3.2, the vertical), y = z cross x, pointing into the sagittal plane as seen with x
///   to the right and z up. Gravity is (0, 0, -g). The thesis's (x, y) is our (x, z).
/// - Link frame Li: origin at link i's proximal joint (for link 1, the stance foot), x along
///   the link towards its distal joint, y parallel to W's y. Every joint axis is -y, so a
///   positive angle turns x towards z: counter-clockwise in the x-z view, as in the thesis.
/// - The swing foot is the point (l5, 0, 0) of link 5, also the origin of the massless frame
///   link "swing_foot" welded there.
///
/// The robot is symmetric (Table 3.1: link 1 = link 5, link 2 = link 4), so one model
/// serves both half steps: at an impact the coordinates are relabelled by (3.5)-(3.7)
/// (CalcSemiQuadRelabelling()), which describe the same pose from the other foot.
///
/// Readings of Table 3.1 that the thesis leaves open (SemiQuadOptions):
/// - From which end of each link its mass centre s_i is measured.
/// - Whether the inertias I_i already include the reflected rotor inertia n^2 J_m of the
///   motor that drives the link (50^2 x 2.26e-5 = 0.0565 kg m^2 for a knee motor, close to
///   I_1 = 0.0589; 50^2 x 3.25e-5 = 0.08125 kg m^2 for a haunch motor, close to
///   I_2 = 0.0837), and whether the model carries the rotors in the links or at the joints.
/// The default reading (mass centres from each leg link's body-side joint, Table 3.1's
/// inertias used as they are) is the one whose reduced dynamics reproduce Appendix B's
/// switching angles; docs/semiquad_model.md gives what was measured with each reading.

#include <array>
#include <string>

#include <Eigen/Core>

#include "poincare/systems/manipulator_dynamics.h"
#include "poincare/systems/multibody/multibody_description.h"
#include "poincare/systems/multibody/multibody_model.h"

namespace poincare::models {

/// One row of Table 3.1 ("Physical properties of the SemiQuad", given by the makers).
struct SemiQuadLinkParams {
  double mass_kg;        ///< m_i [kg]
  double length_m;       ///< l_i [m]
  double mass_centre_m;  ///< s_i [m], distance of the mass centre from one end (see options)
  double inertia_kg_m2;  ///< I_i [kg m^2], about the mass centre, normal to the plane
};

/// Table 3.1, links 1..5 in chain order from the stance foot (thesis section 3.1.1).
inline constexpr std::array<SemiQuadLinkParams, 5> kSemiQuadTable31 = {{
    {0.404, 0.15, 0.083, 0.0589},  // link 1: m_1, l_1, s_1, I_1
    {3.211, 0.15, 0.139, 0.0837},  // link 2
    {6.618, 0.45, 0.225, 0.3157},  // link 3
    {3.211, 0.15, 0.139, 0.0837},  // link 4
    {0.404, 0.15, 0.083, 0.0589},  // link 5
}};

/// One row of Table 3.4 ("Parameters of actuators", from the makers).
struct SemiQuadMotorParams {
  double length_m;             ///< [m]
  double mass_kg;              ///< [kg]
  double gear_ratio;           ///< n [-]
  double rotor_inertia_kg_m2;  ///< J_m [kg m^2], on the motor side of the gearbox
  double torque_N_m;           ///< T [N m], motor side
  /// n^2 J_m: the rotor inertia seen at the joint [kg m^2].
  constexpr double reflected_inertia_kg_m2() const {
    return gear_ratio * gear_ratio * rotor_inertia_kg_m2;
  }
};

/// Table 3.4, "Haunch" (hip) motors: they drive q3 and q4 (links 2 and 4 against link 3).
inline constexpr SemiQuadMotorParams kSemiQuadHaunchMotor{0.23, 2.82, 50.0, 3.25e-5, 0.114};
/// Table 3.4, "Knee" motors: they drive q2 and q5 (links 1 and 5 against links 2 and 4).
inline constexpr SemiQuadMotorParams kSemiQuadKneeMotor{0.23, 2.82, 50.0, 2.26e-5, 0.086};

/// From which end of each link Table 3.1's s_i is measured.
enum class SemiQuadMassCentreFrom {
  /// From the link's joint nearer the stance foot (its proximal end in chain order), for
  /// every link: the serial-chain convention (Spong's l_ci) in which (3.1)-(3.3) are
  /// written. Not mirror-symmetric: the model's link 4 is not link 2 seen from the other
  /// foot, so the relabelling (3.5) moves the robot's mass centre (by 11 mm at the end of
  /// phase 2).
  kProximalEnd,
  /// From the link's distal end in chain order, for every link. Not symmetric either.
  kDistalEnd,
  /// From each leg link's end nearer its foot (shin: from the foot; thigh: from the knee):
  /// proximal for links 1-2, distal for links 4-5. Symmetric under (3.5).
  kFootEnd,
  /// From each leg link's end nearer the platform (shin: from the knee; thigh: from the
  /// hip): distal for links 1-2, proximal for links 4-5. Symmetric under (3.5). The thighs'
  /// mass centres are then near the knees, where the knee motors (2.82 kg of a thigh's
  /// 3.211 kg, Table 3.4) would sit. With Table 3.1's inertias as link inertias, the
  /// reduced dynamics of this reading reproduce Appendix B's switching angles (phase 1 from
  /// rest at 2.79 turns at theta = 2.9369, phase 3 from rest at 0.35 at 0.2374, the printed
  /// starts of phases 2 and 4); no other reading does. This is the default.
  kBodyEnd,
};
// Link 3 (the platform) has s_3 = l_3 / 2, so every reading puts it at the middle.

/// The choices that Table 3.1 leaves open, and gravity.
struct SemiQuadOptions {
  /// Default: kBodyEnd, the reading that reproduces the gait data (see above).
  SemiQuadMassCentreFrom mass_centre_from{SemiQuadMassCentreFrom::kBodyEnd};
  /// Whether I_1, I_2, I_4, I_5 of Table 3.1 already contain the reflected rotor inertia
  /// n^2 J_m of the motor that drives the link (knee motor: links 1, 5; haunch: links 2, 4).
  /// Default: true (the table's values are the link inertias the model uses, as in the
  /// thesis; the gait data fit them; with I_i - n^2 J_m phase 1 turns at 2.9229, not 2.9369).
  bool inertia_includes_rotor{true};
  /// Where the model puts the rotors: false, inside the link inertias (lumped, as the
  /// makers' table does when inertia_includes_rotor); true, as a reflected inertia n^2 J_m
  /// on the joint coordinates q2..q5 (JointDescription::reflected_inertia). With
  /// inertia_includes_rotor = true and this false, the model uses Table 3.1 as it is (the
  /// thesis's model); with it true, the link inertias become I_i - n^2 J_m. With
  /// inertia_includes_rotor = false they are I_i + n^2 J_m (lumped) or I_i plus the joint
  /// terms. Default: false. (Joint terms on q2..q5 do not change the first row of M, so
  /// they leave the reduced dynamics of theta, and with them the gait data, unchanged.)
  bool rotor_as_joint_inertia{false};
  /// g [m/s^2]; the thesis does not state it.
  double gravity_m_per_s2{9.81};
};

/// The link names in chain order: "link1" (stance shin) ... "link5" (swing shin).
inline constexpr std::array<const char*, 5> kSemiQuadLinkNames = {"link1", "link2", "link3",
                                                                  "link4", "link5"};
/// The joint (= coordinate) names: "q1" (theta, stance foot to link 1) ... "q5".
inline constexpr std::array<const char*, 5> kSemiQuadJointNames = {"q1", "q2", "q3", "q4",
                                                                   "q5"};
/// The massless frame at the swing foot, welded to link 5 at (l5, 0, 0).
inline constexpr const char* kSemiQuadSwingFootFrame = "swing_foot";
/// The actuated joints, in the order of the thesis's input (tau2, tau3, tau4, tau5).
inline constexpr std::array<const char*, 4> kSemiQuadActuatedJoints = {"q2", "q3", "q4", "q5"};

/// A SemiQuad configuration or velocity (q1..q5) [rad] or [rad/s].
using SemiQuadVector = Eigen::Matrix<double, 5, 1>;

/// The SemiQuad as a MultibodyDescription (planar, pinned at the stance foot). See the file
/// comment for frames and names. @throws std::logic_error if gravity is not finite.
MultibodyDescription MakeSemiQuadDescription(const SemiQuadOptions& options = {});

/// The same as URDF text (WriteUrdfString() of the description); read it back with
/// UrdfOptions{.planar = true, .gravity_W = {0, 0, -g}}. models/semiquad.urdf is this text
/// for the default options.
/// @throws std::logic_error if rotor_as_joint_inertia is true (URDF has no element for a
///         joint's reflected inertia).
std::string MakeSemiQuadUrdf(const SemiQuadOptions& options = {});

/// The UrdfOptions that go with MakeSemiQuadUrdf() (planar, gravity).
UrdfOptions MakeSemiQuadUrdfOptions(const SemiQuadOptions& options = {});

/// The absolute angles alpha_i = q1 + ... + qi of the links [rad].
void CalcSemiQuadLinkAngles(const SemiQuadVector& q, SemiQuadVector* alpha);

/// Closed-form forward kinematics (3.1)-(3.2) with the summation indices read as
/// P_i = sum_{j<=i} l_j (cos alpha_j, sin alpha_j): column 0 is the stance foot (0, 0),
/// column i the end of link i; column 5 is the swing foot. Rows are (x, z) [m].
void CalcSemiQuadJointPositions(const SemiQuadVector& q, Eigen::Matrix<double, 2, 6>* P);

/// The height of the swing foot above the ground [m], the switching function of (3.4).
double CalcSemiQuadSwingFootHeight(const SemiQuadVector& q);

/// The swing (rear) foot in closed form: its position p(q) (x, z) [m], the Jacobian
/// J = dp/dq (2 x 5) and J'(q, v) v (2) [m/s^2]. Any output may be null.
void CalcSemiQuadSwingFootKinematics(const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& v,
                                     Eigen::Vector2d* p, Eigen::Matrix<double, 2, 5>* J,
                                     Eigen::Vector2d* Jdot_v);

/// M(q), C(q, v) v, G(q), B and the stance-foot reaction of the SemiQuad `model` (a
/// MultibodyModel of MakeSemiQuadDescription()) as ManipulatorDynamics, B for
/// kSemiQuadActuatedJoints: MakeMultibodyManipulatorDynamics() (thread-safe, pooled
/// workspaces). Every SemiQuad dynamics without a context is this one (the walker plant's
/// manipulator_dynamics(), the gait check, the transverse study).
ManipulatorDynamics MakeSemiQuadDynamics(const MultibodyModel& model);
/// The same for a model made from `options`.
ManipulatorDynamics MakeSemiQuadDynamics(const SemiQuadOptions& options = {});

/// The two impacts whose relabellings (3.5) differ in their constant term.
enum class SemiQuadImpact {
  /// F^(2.3): end of phase 2 (front leg lands) to phase 3; adds +pi to theta.
  kPhase2To3,
  /// F^(4.1): end of phase 4 (back leg lands) to phase 1; adds -pi to theta.
  kPhase4To1,
};

/// The relabelling (3.5)-(3.6) at an impact: q+ = F q- + (+-pi, 0, 0, 0, 0) with
///   F = [1 1 1 1 1; 0 0 0 0 -1; 0 0 0 -1 0; 0 0 -1 0 0; 0 -1 0 0 0].
/// It describes the same pose from the other foot: theta+ is the absolute angle of the old
/// link 5 reversed (alpha_5 +- pi) and the relative angles are taken in reverse order with
/// opposite signs. F F = I, so the two maps undo each other.
void CalcSemiQuadRelabelling(const SemiQuadVector& q_minus, SemiQuadImpact impact,
                             SemiQuadVector* q_plus);

/// The velocity map (3.7): v+ = F v- (a relabelling of the coordinates only; the impact's
/// velocity jump is not part of it).
void CalcSemiQuadVelocityRelabelling(const SemiQuadVector& v_minus, SemiQuadVector* v_plus);

/// The matrix F of (3.5)-(3.7).
void CalcSemiQuadRelabellingMatrix(Eigen::Matrix<double, 5, 5>* F);

}  // namespace poincare::models
