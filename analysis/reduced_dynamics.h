#pragma once
/// @file
/// ReducedDynamics: the dynamics of a mechanical system with one degree of underactuation
/// whose motion obeys virtual holonomic constraints q = Phi(theta) (the second seed's
/// eqs. (2.4)-(2.9), Shiriaev et al.):
///
///     alpha(theta) theta'' + beta(theta) theta'^2 + gamma(theta) = 0,            (2.5)
///
/// its integral of motion I (2.8) with psi (2.9), the joint torques and the ground reaction
/// that a motion on the constraint needs (section 3.2), and the reduced system as a
/// LeafSystem (ReducedDynamicsSystem) simulated with poincare's Simulator.
///
/// Derivation of alpha, beta, gamma (done here, not taken from the seed, which only names
/// them). On the constraint, q = Phi(theta), q' = Phi'(theta) theta',
/// q'' = Phi'(theta) theta'' + Phi''(theta) theta'^2 (eq. 2.4). Substituted into
/// M(q) q'' + C(q, q') q' + G(q) = B u and multiplied by a row B_perp with B_perp B = 0 (the
/// unactuated combination of the equations), the inputs drop out:
///
///     B_perp M(Phi) Phi' theta'' + B_perp [M(Phi) Phi'' + C(Phi, Phi') Phi'] theta'^2
///         + B_perp G(Phi) = 0,
///
/// where C(q, Phi' theta') Phi' theta' = theta'^2 C(q, Phi') Phi' because the Coriolis term
/// is quadratic in the velocity. Hence
///
///     alpha = B_perp M(Phi) Phi',  beta = B_perp [M(Phi) Phi'' + C(Phi, Phi') Phi'],
///     gamma = B_perp G(Phi),
///
/// computed with the plant's bias term evaluated at the velocity v = Phi'(theta). For the
/// SemiQuad, B = [0; I_4] and B_perp = e_1^T: the stance-ankle row of (3.3).
///
/// The integral of motion. With Y = theta'^2, (2.5) is the linear equation
/// dY/dtheta = -2 (beta/alpha) Y - 2 gamma/alpha, whose solution from (theta0, theta0') is
/// Y(theta) = psi(theta0, theta) [theta0'^2 - int_{theta0}^{theta} psi(s, theta0)
/// 2 gamma(s)/alpha(s) ds] with psi(a, b) = exp(-2 int_a^b beta/alpha): the printed (2.8)
/// and (2.9) are this solution (checked, not assumed: tests/analysis/reduced_dynamics_test.cc
/// keeps I at zero along simulated solutions). I = theta'^2 - Y(theta) vanishes on the
/// solution through (theta0, theta0').
///
/// Units: SI (rad, s, N m, N). alpha [kg m^2], beta [kg m^2], gamma [N m] when theta is an
/// angle and the plant's coordinates are angles.

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/framework/leaf_system.h"
#include "poincare/framework/simulator.h"
#include "poincare/systems/manipulator_dynamics.h"
#include "poincare/systems/virtual_constraint.h"

namespace poincare {

/// alpha, beta, gamma of (2.5) at one theta.
struct ReducedCoefficients {
  double alpha{};  ///< B_perp M(Phi) Phi'
  double beta{};   ///< B_perp [M(Phi) Phi'' + C(Phi, Phi') Phi']
  double gamma{};  ///< B_perp G(Phi)
};

/// Tolerances of the quadrature in ReducedDynamics::CalcPsi() and CalcIntegralOfMotion().
struct QuadratureOptions {
  /// The integrals are accumulated along theta by the adaptive Dormand-Prince 5(4) rule with
  /// these tolerances on (A, J), A = int 2 beta/alpha, J = int e^A 2 gamma/alpha (see
  /// ReducedDynamics::CalcIntegralOfMotion()).
  double relative_tolerance = 1e-13;
  double absolute_tolerance = 1e-13;
};

/// The motion on the constraint at one (theta, theta'): what a controller that keeps the
/// constraint invariant must produce (inverse dynamics).
struct ConstrainedMotion {
  double theta{};
  double theta_dot{};
  double theta_ddot{};          ///< From (2.5).
  Eigen::VectorXd q;            ///< Phi(theta), dim n.
  Eigen::VectorXd v;            ///< Phi'(theta) theta', dim n.
  Eigen::VectorXd vdot;         ///< Phi' theta'' + Phi'' theta'^2, dim n.
  Eigen::VectorXd generalized_force;  ///< tau = M vdot + C v + G, dim n.
  Eigen::VectorXd actuator_input;     ///< u, the least-squares solution of B u = tau, dim m.
  /// |tau - B u|: zero up to rounding when theta'' is that of (2.5) (a check).
  double unactuated_residual{};
};

/// The reduced dynamics of a plant under a virtual-constraint family (see the file
/// comment). Immutable; every method is const and may be called from several threads if
/// the plant's functions may.
///
/// Cost: one evaluation of the coefficients is one M, one C v and one G of the plant.
class ReducedDynamics {
 public:
  /// @param plant M, C v, G and B of the plant (n coordinates, n - 1 actuators for a
  ///        system with one degree of underactuation; more actuators are accepted).
  /// @param constraint q = Phi(theta), on the same n coordinates.
  /// @param annihilator B_perp (1 x n, B_perp B = 0). If empty, the unit row spanning the
  ///        left null space of B, with its largest-magnitude entry positive (e_1^T for
  ///        B = [0; I]).
  /// @throws std::exception if the plant is invalid (ManipulatorDynamics::IsValid()), the
  ///         sizes disagree, B does not leave exactly one unactuated direction (when no
  ///         annihilator is given), or the given annihilator does not annihilate B.
  ReducedDynamics(ManipulatorDynamics plant, VirtualConstraint constraint,
                  Eigen::RowVectorXd annihilator = {});

  const ManipulatorDynamics& plant() const { return plant_; }
  const VirtualConstraint& constraint() const { return constraint_; }
  const Eigen::RowVectorXd& annihilator() const { return annihilator_; }

  /// alpha, beta, gamma at theta.
  ReducedCoefficients CalcCoefficients(double theta) const;

  /// theta'' = -(beta theta'^2 + gamma) / alpha. Not finite where alpha = 0 (a singular
  /// point of the reduced dynamics).
  double CalcThetaDDot(double theta, double theta_dot) const;

  /// psi(theta_a, theta_b) = exp(-2 int_{theta_a}^{theta_b} beta/alpha) of (2.9), by
  /// quadrature. Either order of the limits.
  double CalcPsi(double theta_a, double theta_b, const QuadratureOptions& options = {}) const;

  /// I(theta, theta', theta0, theta0') of (2.8):
  ///     I = theta'^2 - psi(theta0, theta) [theta0'^2 - int_{theta0}^{theta} psi(s, theta0)
  ///         2 gamma(s)/alpha(s) ds].
  /// Computed as theta'^2 - e^(-A(theta)) [theta0'^2 - J(theta)] with A(theta) =
  /// int_{theta0}^{theta} 2 beta/alpha and J(theta) = int_{theta0}^{theta} e^(A(s)) 2 gamma/alpha
  /// ds (e^(-A(theta)) = psi(theta0, theta), e^(A(s)) = psi(s, theta0)), both accumulated in one
  /// pass along theta (see QuadratureOptions). Zero along the solution of (2.5) through
  /// (theta0, theta0'); [rad^2/s^2]. Not finite if alpha vanishes between theta0 and theta.
  double CalcIntegralOfMotion(double theta, double theta_dot, double theta0, double theta_dot0,
                              const QuadratureOptions& options = {}) const;

  /// I at each (thetas[k], theta_dots[k]) in one pass (thetas monotone, moving away from
  /// theta0, as along a motion between two rests).
  /// @throws std::exception if the sizes differ or thetas is not monotone away from theta0.
  Eigen::VectorXd CalcIntegralOfMotionAlong(const std::vector<double>& thetas,
                                            const std::vector<double>& theta_dots, double theta0,
                                            double theta_dot0,
                                            const QuadratureOptions& options = {}) const;

  /// The motion on the constraint at (theta, theta') with theta'' from (2.5), and the
  /// generalized forces and actuator inputs it takes (inverse dynamics).
  ConstrainedMotion CalcConstrainedMotion(double theta, double theta_dot) const;

  /// The ground reaction (f_x, f_z) [N] on the pinned contact for the motion on the
  /// constraint at (theta, theta') (section 3.2 of the seed).
  /// @throws std::exception if the plant has no calc_ground_reaction.
  Eigen::Vector2d CalcGroundReaction(double theta, double theta_dot) const;

 private:
  ManipulatorDynamics plant_;
  VirtualConstraint constraint_;
  Eigen::RowVectorXd annihilator_;
};

/// Which guards ReducedDynamicsSystem declares.
struct ReducedDynamicsSystemOptions {
  /// Declare the "rest" guard.
  bool rest_guard = true;
  /// Declare the "theta_reached" guard at this theta [rad].
  std::optional<double> theta_target{};
  /// Declare the "switching_surface" guard on h(q), q = Phi(theta).
  std::function<double(const Eigen::VectorXd& q)> switching_function{};
};

/// The reduced dynamics (2.5) as a LeafSystem, for the Simulator.
///
/// @system
/// name: ReducedDynamicsSystem
/// output_ports:
/// - state
/// @endsystem
///
/// - Ports: `state` = (theta, theta') (size 2), from the continuous state (no inputs).
/// - State: continuous x = (theta, theta'), named "theta", "theta_dot"; x' = (theta',
///   -(beta theta'^2 + gamma)/alpha).
/// - Guards (witnesses, no reset; declared only when asked for in
///   ReducedDynamicsSystemOptions):
///   - "rest": theta' = 0, either direction (the switching surfaces Gamma^(1.2), Gamma^(3.4)
///     of (3.4)). A start at rest does not fire it (guard.h: it must leave zero first).
///   - "theta_reached": theta - theta_target = 0, either direction.
///   - "switching_surface": h(Phi(theta)) = 0 falling (from h > 0), for a function h of the
///     configuration, e.g. the swing-foot height of (3.4).
/// - Units: rad, rad/s.
class ReducedDynamicsSystem final : public LeafSystem {
 public:
  /// Keeps a reference to `dynamics`, which must outlive the system.
  explicit ReducedDynamicsSystem(const ReducedDynamics& dynamics,
                                 ReducedDynamicsSystemOptions options = {});
  ReducedDynamicsSystem(const ReducedDynamicsSystem&) = delete;
  ReducedDynamicsSystem& operator=(const ReducedDynamicsSystem&) = delete;

  const ReducedDynamics& dynamics() const { return *dynamics_; }
  const OutputPort& state_output_port() const { return get_output_port(0); }
  /// Sets (theta, theta') in `context` (this system's or a diagram's containing it).
  void SetThetaAndThetaDot(Context* context, double theta, double theta_dot) const;

 private:
  void DoCalcTimeDerivatives(const LeafContext& context, DerivativeOutput* derivatives) const final;

  const ReducedDynamics* dynamics_;
};

/// How SimulateReducedDynamics() stops and what it records.
struct ReducedSimulationOptions {
  /// Stop when theta' returns to zero.
  bool stop_at_rest = true;
  /// Stop when theta reaches this value [rad].
  std::optional<double> stop_at_theta{};
  /// Stop when h(Phi(theta)) crosses zero from above.
  std::function<double(const Eigen::VectorXd& q)> switching_function{};
  /// Give up (kMaxDuration) after this long [s].
  double max_duration_sec = 10.0;
  /// Samples are taken at multiples of this period [s] (through the dense output) and at
  /// the start and the end; 0 samples every integration step.
  double sample_period_sec = 1e-3;
  /// The simulator's settings (tolerances; the defaults are 1e-10).
  SimulatorOptions simulator{.integrator = {.relative_tolerance = 1e-12,
                                            .absolute_tolerance = 1e-12}};
};

/// A solution of the reduced dynamics, sampled.
struct ReducedTrajectory {
  enum class Ending {
    kRest,              ///< theta' returned to zero ("rest").
    kThetaReached,      ///< theta reached stop_at_theta ("theta_reached").
    kSwitchingSurface,  ///< h crossed zero ("switching_surface").
    kMaxDuration,       ///< No stop condition within max_duration_sec.
    kFailed,            ///< The simulator failed (alpha = 0 gives a non-finite theta'').
  };
  Ending ending = Ending::kFailed;
  /// One line: how the run ended, where and when.
  std::string message = "SimulateReducedDynamics() was not called.";
  std::vector<double> time_sec;
  std::vector<double> theta;
  std::vector<double> theta_dot;
  double theta_start{}, theta_dot_start{};
  double theta_end{}, theta_dot_end{};
  /// Time from the start to the end [s].
  double duration_sec = -1.0;
};

/// "rest", "theta reached", "switching surface", "max duration", "failed".
const char* to_string(ReducedTrajectory::Ending ending);

/// Integrates (2.5) from (theta0, theta0') with ReducedDynamicsSystem and the Simulator
/// until the first stop condition. Failures are reported in the result, not thrown.
/// @throws std::exception if no stop condition is set at all or options are invalid.
ReducedTrajectory SimulateReducedDynamics(const ReducedDynamics& dynamics, double theta0,
                                          double theta_dot0,
                                          const ReducedSimulationOptions& options = {});

/// The ground reaction along a reduced trajectory and whether the pinned-contact model
/// holds (section 3.2 of the seed: the normal force must stay positive, and the friction
/// ratio |f_x / f_z| below the friction coefficient mu).
struct GroundReactionReport {
  bool feasible = false;           ///< normal_force_positive && within_friction_cone.
  bool normal_force_positive = false;
  bool within_friction_cone = false;
  double friction_coefficient{};   ///< mu, as asked.
  double min_normal_force_N = std::numeric_limits<double>::quiet_NaN();
  double theta_at_min_normal_force = std::numeric_limits<double>::quiet_NaN();
  double time_at_min_normal_force_sec = std::numeric_limits<double>::quiet_NaN();
  double max_abs_friction_ratio = std::numeric_limits<double>::quiet_NaN();
  double theta_at_max_friction_ratio = std::numeric_limits<double>::quiet_NaN();
  /// Per sample of the trajectory: f_z [N] and f_x / f_z [-].
  std::vector<double> normal_force_N;
  std::vector<double> friction_ratio;
  /// One line: the verdict with the extreme values.
  std::string message = "CalcGroundReactionReport() was not called.";
};

/// Evaluates the ground reaction at every sample of `trajectory` (a solution of
/// `dynamics`). @throws std::exception if the plant has no calc_ground_reaction, mu < 0, or
/// the trajectory has no sample.
GroundReactionReport CalcGroundReactionReport(const ReducedDynamics& dynamics,
                                              const ReducedTrajectory& trajectory,
                                              double friction_coefficient);

}  // namespace poincare
