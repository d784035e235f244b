#include "poincare/models/semiquad_gait.h"

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace poincare::models {

const SemiQuadGaitPhase& GetSemiQuadGaitPhase(int number) {
  if (number < 1 || number > 4) {
    throw std::invalid_argument("GetSemiQuadGaitPhase(): phase " + std::to_string(number) +
                                " does not exist; the Appendix B gait has phases 1, 2, 3, 4.");
  }
  return kSemiQuadAppendixBGait[number - 1];
}

void CalcSemiQuadGaitConstraintDerivative(const SemiQuadGaitPhase& phase, Eigen::Vector4d* dphi) {
  const double dtheta = phase.theta_end_rad - phase.theta_begin_rad;
  for (int i = 0; i < 4; ++i) {
    (*dphi)[i] = (phase.phi_end_rad[i] - phase.phi_begin_rad[i]) / dtheta;
  }
}

void CalcSemiQuadGaitConstraint(const SemiQuadGaitPhase& phase, double theta,
                                Eigen::Vector4d* phi) {
  // Interpolate from the nearer end, so that both ends reproduce the data exactly.
  const double s = (theta - phase.theta_begin_rad) / (phase.theta_end_rad - phase.theta_begin_rad);
  for (int i = 0; i < 4; ++i) {
    const double b = phase.phi_begin_rad[i];
    const double e = phase.phi_end_rad[i];
    (*phi)[i] = s <= 0.5 ? b + s * (e - b) : e + (s - 1.0) * (e - b);
  }
}

void CalcSemiQuadGaitConstraintSecondDerivative(const SemiQuadGaitPhase& /*phase*/,
                                                Eigen::Vector4d* ddphi) {
  ddphi->setZero();
}

void CalcSemiQuadGaitConfiguration(const SemiQuadGaitPhase& phase, double theta,
                                   SemiQuadVector* q) {
  Eigen::Vector4d phi;
  CalcSemiQuadGaitConstraint(phase, theta, &phi);
  (*q)[0] = theta;
  q->tail<4>() = phi;
}

VirtualConstraint MakeSemiQuadPhaseConstraint(const SemiQuadGaitPhase& phase) {
  std::vector<ConstraintCurve> curves;
  for (int i = 0; i < 4; ++i) {
    curves.push_back(ConstraintCurve::Linear(phase.theta_begin_rad, phase.theta_end_rad,
                                             phase.phi_begin_rad[i], phase.phi_end_rad[i]));
  }
  return VirtualConstraint::MakeWithThetaCoordinate(5, 0, std::move(curves));
}

}  // namespace poincare::models
