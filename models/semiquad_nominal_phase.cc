#include "poincare/models/semiquad_nominal_phase.h"

#include <algorithm>
#include <cstddef>
#include <utility>

#include "poincare/framework/error.h"

namespace poincare::models {

SemiQuadNominalPhase::SemiQuadNominalPhase(int phase, std::vector<double> time_sec,
                                           std::vector<double> theta,
                                           std::vector<double> theta_dot,
                                           std::vector<double> theta_ddot,
                                           std::vector<Eigen::VectorXd> torque)
    : phase_(phase),
      time_(std::move(time_sec)),
      theta_(std::move(theta)),
      theta_dot_(std::move(theta_dot)),
      theta_ddot_(std::move(theta_ddot)),
      torque_(std::move(torque)) {
  const std::size_t n = time_.size();
  POINCARE_THROW_UNLESS(torque_.empty() || torque_.size() == n, "SemiQuadNominalPhase: phase ",
                        phase, " has ", torque_.size(), " torques for ", n, " samples.");
  POINCARE_THROW_UNLESS(n >= 2 && theta_.size() == n && theta_dot_.size() == n &&
                            theta_ddot_.size() == n,
                        "SemiQuadNominalPhase: phase ", phase, " has ", n, " times, ",
                        theta_.size(), " thetas, ", theta_dot_.size(), " rates and ",
                        theta_ddot_.size(), " accelerations; expected the same number >= 2.");
  for (std::size_t k = 1; k < n; ++k)
    POINCARE_THROW_UNLESS(time_[k] > time_[k - 1], "SemiQuadNominalPhase: phase ", phase,
                          ": the times do not increase at sample ", k, ".");
}

void SemiQuadNominalPhase::Evaluate(double t, double* theta, double* theta_dot) const {
  if (t <= time_.front()) {
    *theta = theta_.front();
    *theta_dot = theta_dot_.front();
    return;
  }
  if (t >= time_.back()) {  // hold the end
    *theta = theta_.back();
    *theta_dot = 0.0;
    return;
  }
  const std::size_t k =
      static_cast<std::size_t>(std::upper_bound(time_.begin(), time_.end(), t) - time_.begin()) - 1;
  const double h = time_[k + 1] - time_[k], s = (t - time_[k]) / h;
  const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
  const double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
  *theta = h00 * theta_[k] + h * h10 * theta_dot_[k] + h01 * theta_[k + 1] +
           h * h11 * theta_dot_[k + 1];
  *theta_dot = h00 * theta_dot_[k] + h * h10 * theta_ddot_[k] + h01 * theta_dot_[k + 1] +
               h * h11 * theta_ddot_[k + 1];
}

void SemiQuadNominalPhase::EvaluateTorque(double t, Eigen::VectorXd* u) const {
  if (torque_.empty()) {
    *u = Eigen::VectorXd::Zero(4);
    return;
  }
  if (t <= time_.front()) {
    *u = torque_.front();
    return;
  }
  if (t >= time_.back()) {
    *u = torque_.back();
    return;
  }
  const std::size_t k =
      static_cast<std::size_t>(std::upper_bound(time_.begin(), time_.end(), t) - time_.begin()) - 1;
  const double s = (t - time_[k]) / (time_[k + 1] - time_[k]);
  *u = (1 - s) * torque_[k] + s * torque_[k + 1];
}

}  // namespace poincare::models
