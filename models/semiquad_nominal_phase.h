#pragma once
/// @file
/// SemiQuadNominalPhase: a nominal solution theta*(t) of one phase of the SemiQuad's gait,
/// sampled, for controllers that follow references in time (the walker's
/// kPidOnTimeReference). studies/semiquad_walk.h computes them from the reduced dynamics.
///
/// Units: SI (rad, rad/s, s, N m).

#include <vector>

#include <Eigen/Core>

namespace poincare::models {

/// A nominal solution theta*(t) of one phase's reduced dynamics (2.5), sampled, for
/// references in time. Between samples it is the cubic Hermite interpolant of (theta,
/// theta'), with theta'' from (2.5) for the slopes of theta' (error ~ h^4 for samples h
/// apart); before the start it is the start, after the end it holds the end at rest (a
/// swing phase whose foot has not landed yet keeps the landing pose until it does).
class SemiQuadNominalPhase {
 public:
  SemiQuadNominalPhase() = default;
  /// @throws std::exception unless the four vectors have the same size >= 2 and the times
  ///         increase, and `torque` is empty or has one vector per sample.
  SemiQuadNominalPhase(int phase, std::vector<double> time_sec, std::vector<double> theta,
                       std::vector<double> theta_dot, std::vector<double> theta_ddot,
                       std::vector<Eigen::VectorXd> torque = {});
  int phase() const { return phase_; }
  double duration_sec() const { return time_.empty() ? 0.0 : time_.back(); }
  double theta_start() const { return theta_.front(); }
  double theta_end() const { return theta_.back(); }
  double theta_dot_end() const { return theta_dot_.back(); }
  const std::vector<double>& time_sec() const { return time_; }
  const std::vector<double>& theta() const { return theta_; }
  const std::vector<double>& theta_dot() const { return theta_dot_; }
  /// theta*(t), theta*'(t) at t [s] after the phase began.
  void Evaluate(double t_sec, double* theta, double* theta_dot) const;
  /// The joint torques u*(t) (4) [N m] the nominal motion takes, interpolated linearly
  /// (held beyond the ends); zero if none were given.
  void EvaluateTorque(double t_sec, Eigen::VectorXd* u) const;

 private:
  int phase_ = 0;
  std::vector<double> time_, theta_, theta_dot_, theta_ddot_;
  std::vector<Eigen::VectorXd> torque_;
};

}  // namespace poincare::models
