#pragma once
/// @file
/// The SemiQuad's forward dynamics on both feet: the 5-coordinate model of
/// models/semiquad_model.h with the rear (swing) foot held on the ground by a holonomic
/// contact constraint, as SemiQuadWalkerPlant's dynamic double support and
/// SemiQuadDoubleSupportController use it.
///
/// Units: SI (rad, rad/s, m, N m, N).

#include <Eigen/Core>

#include "poincare/systems/manipulator_dynamics.h"
#include "poincare/systems/manipulator_terms.h"

namespace poincare::models {

/// The double support's dynamics as the affine map of the torques u (4) that they are:
/// v' = vdot0 + vdot_per_u u, lambda = lambda0 + lambda_per_u u
/// (CalcSemiQuadDoubleSupportDynamics() for one u).
struct SemiQuadDoubleSupportAffineMap {
  Eigen::Matrix<double, 5, 1> vdot0;
  Eigen::Matrix<double, 5, 4> vdot_per_u;
  Eigen::Vector2d lambda0;
  Eigen::Matrix<double, 2, 4> lambda_per_u;
};

/// The forward dynamics of the SemiQuad in double support (rear foot held):
///     M v' + C v + G = B u + J^T lambda,   J v' = -J' v - 2 a J v - a^2 (p - p0),
/// solved as one linear system for v' (5) and lambda (2, the ground's force on the rear foot
/// in the x-z plane [N]), with p the rear foot (CalcSemiQuadSwingFootKinematics()), p0 =
/// `anchor` [m] and a = `rate_per_sec` [1/s]. With u = 0 gives the drift terms; the map from
/// u is linear.
void CalcSemiQuadDoubleSupportDynamics(const ManipulatorDynamics& dynamics,
                                       const Eigen::Ref<const Eigen::VectorXd>& q,
                                       const Eigen::Ref<const Eigen::VectorXd>& v,
                                       const Eigen::Ref<const Eigen::VectorXd>& u,
                                       const Eigen::Vector2d& anchor, double rate_per_sec,
                                       Eigen::VectorXd* vdot, Eigen::Vector2d* lambda);

/// The same dynamics at (q, v) for every u at once: one evaluation of M, C v, G and one
/// factorization (what a controller choosing u needs).
void CalcSemiQuadDoubleSupportAffineMap(const ManipulatorDynamics& dynamics,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& v,
                                        const Eigen::Vector2d& anchor, double rate_per_sec,
                                        SemiQuadDoubleSupportAffineMap* map);
/// The same from M, C v and G already evaluated at (q, v) (`terms`, e.g. the plant's
/// `manipulator_terms` output; its factorization is not used: the map solves the 7 x 7
/// system of M and the contact Jacobian), with B = `actuation_matrix` (5 x 4).
/// @throws std::exception if the terms or B do not have the SemiQuad's dimensions.
void CalcSemiQuadDoubleSupportAffineMap(const ManipulatorTerms& terms,
                                        const Eigen::MatrixXd& actuation_matrix,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& v,
                                        const Eigen::Vector2d& anchor, double rate_per_sec,
                                        SemiQuadDoubleSupportAffineMap* map);

}  // namespace poincare::models
