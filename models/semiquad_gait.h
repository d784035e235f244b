#pragma once

/// @file
/// The SemiQuad gait of Breivik's thesis, section 3.6 and Appendix B ("Path Coefficients"):
/// four phases, each with virtual constraints q_i = phi_i(theta), i = 2..5, that are linear
/// in theta = q1 between the phase's end values. Angles in rad, in the coordinates of
/// semiquad_model.h (theta absolute, q2..q5 relative, counter-clockwise positive).
///
/// Phases (section 3.1.2, with the switching surfaces (3.4)):
///   1: the front leg lifts off and the robot leans back; ends when theta' = 0 (Gamma 1.2).
///   2: the robot falls forward; ends when the swing (front) foot touches the ground
///      (Gamma 2.3), followed by the relabelling F^(2.3).
///   3: the back leg lifts off; ends when theta' = 0 (Gamma 3.4).
///   4: the back leg swings to the ground (Gamma 4.1), followed by F^(4.1).
/// Phases 1-2 use the coordinates of Figure 3.1 (q2..q5 negative), 3-4 those of Figure 3.2
/// (positive). The gait has a double-support reconfiguration between phases 2 and 3
/// (section 3.6), so the phase-3 start is not the relabelled phase-2 end.
///
/// The data have the digits of Appendix B (3 or 4 decimals). Phases 1 and 3 end on
/// theta' = 0, not at their tabulated theta_end: phase 1's line, extrapolated to
/// theta = 2.9369 (where the reduced dynamics from rest at 2.79 turn back), gives phase 2's
/// first point (B.4), (B.6) to the data's digits; phase 3's line at 0.2374 gives phase 4's
/// (B.10), (B.12). So the constraints are continuous, and theta_end of phases 1 and 3 (2.9,
/// 0.25) only fixes the slope. See docs/semiquad_model.md.

#include <array>

#include <Eigen/Core>

#include "poincare/models/semiquad_model.h"
#include "poincare/systems/virtual_constraint.h"

namespace poincare::models {

/// One phase of the gait: phi(theta) is linear between (theta_begin, phi_begin) and
/// (theta_end, phi_end).
struct SemiQuadGaitPhase {
  int number;                          ///< 1..4
  double theta_begin_rad;              ///< theta at the start of the phase
  double theta_end_rad;                ///< theta at its end
  std::array<double, 4> phi_begin_rad; ///< phi_2..phi_5 at theta_begin
  std::array<double, 4> phi_end_rad;   ///< phi_2..phi_5 at theta_end
};

/// Appendix B of the thesis; equation numbers of each value in the comments.
inline constexpr std::array<SemiQuadGaitPhase, 4> kSemiQuadAppendixBGait = {{
    // Phase 1: theta (B.1), (B.2); phi (B.3), first column at theta_begin, second at end.
    {1, 2.7900, 2.9000, {-0.100, -2.400, -1.400, -1.194}, {-0.350, -2.250, -1.000, -1.400}},
    // Phase 2: (B.4), (B.5); (B.6).
    {2, 2.9369, 2.7000, {-0.4338, -2.1997, -0.8659, -1.4691}, {-0.4000, -2.2000, -1.3000, -1.3705}},
    // Phase 3: (B.7), (B.8); (B.9).
    {3, 0.3500, 0.2500, {0.100, 2.400, 1.300, 1.245}, {0.400, 2.150, 1.000, 2.000}},
    // Phase 4: (B.10), (B.11); (B.12).
    {4, 0.2374, 0.8376, {0.4378, 2.1185, 0.9622, 2.0951}, {1.1940, 1.4000, 2.4000, 0.1000}},
}};

/// The phase with this number (1..4) of kSemiQuadAppendixBGait.
/// @throws std::logic_error if number is not 1..4.
const SemiQuadGaitPhase& GetSemiQuadGaitPhase(int number);

/// phi(theta) = (phi_2, ..., phi_5) [rad]. theta outside [theta_begin, theta_end] is
/// extrapolated linearly (a switching surface may be crossed slightly beyond the data).
void CalcSemiQuadGaitConstraint(const SemiQuadGaitPhase& phase, double theta,
                                Eigen::Vector4d* phi);

/// d phi / d theta [-], constant within a phase.
void CalcSemiQuadGaitConstraintDerivative(const SemiQuadGaitPhase& phase, Eigen::Vector4d* dphi);

/// d^2 phi / d theta^2 [1/rad], zero (linear constraints).
void CalcSemiQuadGaitConstraintSecondDerivative(const SemiQuadGaitPhase& phase,
                                                Eigen::Vector4d* ddphi);

/// The configuration on the constraint, q = (theta, phi(theta)).
void CalcSemiQuadGaitConfiguration(const SemiQuadGaitPhase& phase, double theta,
                                   SemiQuadVector* q);

/// The phase's constraint as a VirtualConstraint (theta = q1; q2..q5 on the phase's lines,
/// extended linearly), the form the controllers and the reduced dynamics take.
VirtualConstraint MakeSemiQuadPhaseConstraint(const SemiQuadGaitPhase& phase);

}  // namespace poincare::models
