#pragma once
/// @file
/// ManipulatorDynamics: the equations of motion of a mechanical system, given as functions,
/// so that controllers (VirtualConstraintController) and analysis (ReducedDynamics) work
/// with any plant that can evaluate them: a MultibodyModel (systems/multibody_manipulator.h),
/// a SimbodyPlant, or a model written by hand.
///
/// Convention (the manipulator form of the second seed's eq. (2.3)):
///
///     M(q) v̇ + C(q, v) v + G(q) = B u,        v = q̇,
///
/// with q the n generalized coordinates, M the n x n mass matrix, C(q, v) v the Coriolis and
/// centrifugal term (quadratic in v), G the gravity term (G = dV/dq, so that B u = G holds
/// the system still), B the n x m actuation matrix and u the m actuator inputs.
///
/// Units: SI (rad, m, s, N m, N).

#include <functional>
#include <string>

#include <Eigen/Core>

namespace poincare {

/// The equations of motion M(q) v̇ + C(q, v) v + G(q) = B u as functions (see the file
/// comment). A plain aggregate: fill the members and check it with IsValid().
///
/// Thread safety: the functions are called from const methods of the systems and analysis
/// objects that hold them, possibly from several threads at once; they must be safe for
/// that (a lambda over an immutable model, or an adapter that keeps one workspace per call
/// or per thread, as MakeMultibodyManipulatorDynamics() does).
struct ManipulatorDynamics {
  /// Writes M(q) (n x n, symmetric positive definite). q has dim n.
  using MassMatrixFunction =
      std::function<void(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::MatrixXd* M)>;
  /// Writes C(q, v) v (dim n). q, v have dim n.
  using BiasTermFunction = std::function<void(const Eigen::Ref<const Eigen::VectorXd>& q,
                                              const Eigen::Ref<const Eigen::VectorXd>& v,
                                              Eigen::VectorXd* Cv)>;
  /// Writes G(q) (dim n).
  using GravityTermFunction =
      std::function<void(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::VectorXd* G)>;
  /// Writes the force f = (f_x, f_z) [N] that the ground exerts on the mechanism at the
  /// point where it is pinned (a walker's stance foot), for the motion (q, v, v̇):
  /// f_z is the normal force (positive pushes up), f_x the tangential (friction) force.
  using GroundReactionFunction = std::function<void(
      const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
      const Eigen::Ref<const Eigen::VectorXd>& vdot, Eigen::Vector2d* f)>;

  /// n, the number of generalized coordinates (= velocities).
  int num_positions{0};
  /// B (n x m): the generalized forces of the actuator inputs, tau = B u.
  Eigen::MatrixXd actuation_matrix;
  /// Required.
  MassMatrixFunction calc_mass_matrix;
  /// Required.
  BiasTermFunction calc_bias_term;
  /// Required.
  GravityTermFunction calc_gravity_term;
  /// Optional: only the ground-reaction and feasibility analyses need it.
  GroundReactionFunction calc_ground_reaction;

  /// m, the number of actuator inputs (columns of B).
  int num_actuators() const { return static_cast<int>(actuation_matrix.cols()); }

  /// True if the required members are set and the sizes agree (B has n rows, n >= 1);
  /// otherwise says what is wrong in `why` (if not null).
  bool IsValid(std::string* why) const;
};

}  // namespace poincare
