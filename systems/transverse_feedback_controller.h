#pragma once
/// @file
/// TransverseFeedbackController: orbital stabilization of a periodic motion of a mechanical
/// system with one degree of underactuation under virtual holonomic constraints, by
/// feedback on the transverse coordinates (the second seed's sections 2.6.2-2.7; Shiriaev,
/// Freidovich and Gusev, "Transverse linearization for controlled mechanical systems with
/// several passive degrees of freedom", IEEE TAC 55(4), 2010).
///
/// The law. For the plant M(q) v' + C(q, v) v + G(q) = B u under the constraint of the
/// current phase, theta = c^T q, y = S q - phi(theta) (2.17), the transverse coordinates are
///     x_perp = (I, y, y')                                                      (2.33)
/// with I = theta'^2 - Y*(theta) the integral of motion (2.34) of the phase's nominal arc
/// (Y*(theta) = theta*'^2 along it, see IntegralOfMotionTable). The controller
///  1. projects the current (theta, theta') onto the nominal arc: tau is the time along the
///     arc of the nearest point in the metric ((theta - theta*) / s_theta)^2 +
///     ((theta' - theta*') / s_theta')^2 (tau comes from the state, not from the clock);
///  2. sets v = K(tau) x_perp (2.47), with K interpolated linearly between the samples of
///     the schedule;
///  3. applies u = N^-1 (v - R) (2.23), with y'' = N u + R the output dynamics:
///     J = S - phi'(theta) c^T, N = J M^-1 B, R = -J M^-1 (C v + G) - phi''(theta) theta'^2
///     (the seed's (2.21)-(2.22) written in q, without the change of coordinates (2.19)).
///     Then y'' = v exactly. For m > n - 1 actuators the minimum-norm u is used.
/// On the nominal orbit x_perp = 0, so v = 0 and u is the nominal torque.
///
/// The schedule (TransverseFeedbackSchedule) carries, per phase, the constraint, the table
/// of Y*, samples of the nominal arc and the gains. analysis/transverse_linearization.h makes
/// it from a TransverseLinearization and a gain (e.g. PeriodicRiccati's K(t)); a schedule
/// whose gains are all [0, -Kp, -Kd] is PD on y alone.
///
/// Units: SI (rad, rad/s, N m or N, s). I [rad^2/s^2] when theta is an angle.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/framework/leaf_system.h"
#include "poincare/systems/manipulator_dynamics.h"
#include "poincare/systems/virtual_constraint.h"

namespace poincare {

/// Y*(theta) = theta*'^2 of a nominal arc, tabulated on a uniform grid of theta with its
/// slope dY*/dtheta, and the integral of motion I(theta, theta') = theta'^2 - Y*(theta)
/// (the seed's (2.34): I vanishes on the arc). A value type.
///
/// Between grid points Y* is the cubic Hermite interpolant of the values and slopes
/// (error O(h^4)); beyond the end points it is extended linearly with the end slope (the
/// arc's data stop there; a state that far off is outside the controller's region).
class IntegralOfMotionTable {
 public:
  /// An empty table (CalcSpeedSquared() throws).
  IntegralOfMotionTable() = default;
  /// @param theta_first [rad] the first grid point.
  /// @param theta_step [rad] the grid spacing, > 0.
  /// @param speed_squared Y* at theta_first + k theta_step (dim K >= 2) [rad^2/s^2].
  /// @param slopes dY*/dtheta at the same points (dim K) [rad/s^2].
  /// @throws std::exception if the sizes differ, K < 2, theta_step <= 0 or a number is not
  ///         finite.
  IntegralOfMotionTable(double theta_first, double theta_step, Eigen::VectorXd speed_squared,
                        Eigen::VectorXd slopes);

  bool empty() const { return values_.size() == 0; }
  int size() const { return static_cast<int>(values_.size()); }
  double theta_min() const { return theta_first_; }
  double theta_max() const { return theta_first_ + theta_step_ * (size() - 1); }
  double theta_step() const { return theta_step_; }
  const Eigen::VectorXd& speed_squared() const { return values_; }
  const Eigen::VectorXd& slopes() const { return slopes_; }

  /// Y*(theta) [rad^2/s^2], and its slope if `slope` is not null. O(1).
  /// @throws std::exception if the table is empty.
  double CalcSpeedSquared(double theta, double* slope = nullptr) const;
  /// I = theta'^2 - Y*(theta) [rad^2/s^2]. O(1).
  double CalcIntegral(double theta, double theta_dot) const {
    return theta_dot * theta_dot - CalcSpeedSquared(theta);
  }

 private:
  double theta_first_ = 0.0;
  double theta_step_ = 0.0;
  Eigen::VectorXd values_;
  Eigen::VectorXd slopes_;
};

/// One phase of a TransverseFeedbackSchedule: a continuous arc of the nominal motion under
/// one constraint family.
struct TransverseOrbitPhase {
  /// The phase's constraint (y, theta; n coordinates).
  VirtualConstraint constraint;
  /// Y* of the phase's arc, for I.
  IntegralOfMotionTable integral{};
  /// The arc's duration [s], > 0.
  double duration_sec{};
  /// theta*, theta*', theta*'' at t_k = k duration_sec / (K - 1), k = 0 .. K-1 (K >= 3),
  /// the time measured from the start of the arc.
  Eigen::VectorXd theta{};
  Eigen::VectorXd theta_dot{};
  Eigen::VectorXd theta_ddot{};
  /// The gain K(t_k) (m x (2n - 1)) at the same times: v = K x_perp.
  std::vector<Eigen::MatrixXd> gains{};
};

/// What a TransverseFeedbackController follows: the phases of the nominal motion.
struct TransverseFeedbackSchedule {
  std::vector<TransverseOrbitPhase> phases;
  /// True for a smooth orbit (one phase whose arc closes on itself, last sample = first):
  /// tau wraps around the period. False: each arc is an open segment between jumps and tau
  /// is clamped to [0, duration].
  bool periodic = true;

  /// True if the schedule is usable for a plant with n coordinates and m actuators;
  /// otherwise says why in `why` (if not null).
  bool IsValid(int n, int m, std::string* why) const;
};

/// Settings of a TransverseFeedbackController.
struct TransverseFeedbackControllerOptions {
  /// The scales s_theta [rad] and s_theta' [rad/s] of the projection metric (file comment);
  /// 0 (the default) takes, per phase, half the range of theta* and of theta*' along the arc.
  double theta_scale = 0.0;
  double theta_dot_scale = 0.0;
};

/// The controller's computation at one state.
struct TransverseControlPoint {
  int phase = 0;
  /// tau: the time [s] along the phase's arc of the projection of (theta, theta').
  double orbit_time_sec{};
  /// x_perp = (I, y, y') (dim 2n - 1).
  Eigen::VectorXd transverse_coordinates;
  /// v = K(tau) x_perp (dim n - 1).
  Eigen::VectorXd virtual_input;
  /// u = N^-1 (v - R) (dim m).
  Eigen::VectorXd torque;
};

/// Transverse feedback for a plant with n coordinates and m >= n - 1 actuators (file
/// comment).
///
/// @system
/// name: TransverseFeedbackController
/// input_ports:
/// - state
/// - phase (only with more than one phase)
/// output_ports:
/// - torque
/// - transverse_coordinates
/// - orbit_time
/// @endsystem
///
/// - Ports: `state` (2n: q then v) from the plant. `phase` (1): the current phase index as
///   a double (rounded to the nearest integer), declared only when the schedule has more
///   than one phase (e.g. the plant's own mode). `torque` (m) [N m or N], u.
///   `transverse_coordinates` (2n - 1), x_perp. `orbit_time` (2): (phase, tau [s]). Every
///   output depends directly on the inputs.
/// - State: none (tau comes from the state by projection).
/// - Parameters: none; the schedule is fixed at construction.
/// - Guards: none.
///
/// Cost per evaluation: one M, one C v, one G of the plant, an (n-1) x (n-1) solve, and
/// O(K) for the projection (K samples per phase).
class TransverseFeedbackController final : public LeafSystem {
 public:
  /// @throws std::exception if the plant is invalid, has fewer than n - 1 actuators, or the
  ///         schedule is invalid for it (TransverseFeedbackSchedule::IsValid()), or a
  ///         scale in `options` is negative or not finite.
  TransverseFeedbackController(ManipulatorDynamics plant, TransverseFeedbackSchedule schedule,
                               TransverseFeedbackControllerOptions options = {});
  TransverseFeedbackController(const TransverseFeedbackController&) = delete;
  TransverseFeedbackController& operator=(const TransverseFeedbackController&) = delete;

  int num_phases() const { return static_cast<int>(schedule_.phases.size()); }
  const TransverseFeedbackSchedule& schedule() const { return schedule_; }

  const InputPort& state_input_port() const { return get_input_port(0); }
  /// @throws std::exception if the schedule has one phase (there is no such port).
  const InputPort& phase_input_port() const;
  const OutputPort& torque_output_port() const { return get_output_port(0); }
  const OutputPort& transverse_coordinates_output_port() const { return get_output_port(1); }
  const OutputPort& orbit_time_output_port() const { return get_output_port(2); }

  /// Everything the controller computes at plant state (q, v) in `phase`, without a
  /// context: what the output ports give.
  /// @throws std::exception if the phase does not exist or q, v do not have dim n.
  TransverseControlPoint CalcControl(int phase, const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& v) const;

  /// tau [s]: the projection of (theta, theta') onto the arc of `phase` (file comment).
  double CalcOrbitTime(int phase, double theta, double theta_dot) const;

 private:
  struct PhaseData {
    double sample_step_sec = 0.0;
    double theta_scale = 1.0;
    double theta_dot_scale = 1.0;
  };
  int ReadPhase(const LeafContext& context) const;
  // theta*, theta*' at time t of the arc (cubic Hermite between samples).
  void CalcNominal(int phase, double t, double* theta, double* theta_dot) const;

  ManipulatorDynamics plant_;
  TransverseFeedbackSchedule schedule_;
  std::vector<PhaseData> data_;
  int n_ = 0;
  int m_ = 0;
  // Cache entry: (phase, tau, x_perp (2n - 1), v (n - 1), u (m)).
  CacheEntryIndex control_cache_;
};

}  // namespace poincare
