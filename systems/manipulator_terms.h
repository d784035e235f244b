#pragma once
/// @file
/// ManipulatorTerms: the terms of M(q) v̇ + C(q, v) v + G(q) = B u (the convention of
/// manipulator_dynamics.h) at one state, with the factorization of M, as a value. A plant
/// computes them once per state and offers them on an abstract output port
/// (SemiQuadWalkerPlant, SimbodyPlant: `manipulator_terms`); a controller reads them from
/// an input (VirtualConstraintController with manipulator_terms_input) instead of
/// evaluating M, C v and G a second time.
///
/// Units: SI (M in kg m^2 or kg, C v and G in N m or N).

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "poincare/systems/multibody/multibody_model.h"

namespace poincare {

/// M(q), C(q, v) v and G(q) at one (q, v), and the LDLT factorization of M that the plant
/// uses for its own forward dynamics (so v̇ = mass_matrix_ldlt.solve(B u - C v - G) is the
/// plant's own v̇ to the bit). Empty (0 x 0) until computed.
struct ManipulatorTerms {
  Eigen::MatrixXd mass_matrix;  ///< M (n x n), symmetric positive definite.
  Eigen::VectorXd bias_term;    ///< C(q, v) v (n).
  Eigen::VectorXd gravity_term;  ///< G(q) (n).
  /// The factorization of mass_matrix (of the empty matrix until computed, so that every
  /// member is initialized and the value can be copied).
  Eigen::LDLT<Eigen::MatrixXd> mass_matrix_ldlt{Eigen::MatrixXd()};

  /// n, the number of generalized coordinates (0 if not computed).
  int num_positions() const { return static_cast<int>(mass_matrix.rows()); }
};

/// Evaluates `terms` of `model` at (q, v) with `workspace` (one of the model's): M, then
/// C v, then G, then the factorization of M + diag(added_mass_diagonal) (the diagonal, dim
/// n, is added to M first; null adds nothing). Reuses the storage of `terms`.
void CalcManipulatorTerms(const MultibodyModel& model, MultibodyWorkspace* workspace,
                          const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& v,
                          const Eigen::VectorXd* added_mass_diagonal, ManipulatorTerms* terms);

}  // namespace poincare
