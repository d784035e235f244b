#include "poincare/systems/manipulator_terms.h"

namespace poincare {

void CalcManipulatorTerms(const MultibodyModel& model, MultibodyWorkspace* workspace,
                          const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& v,
                          const Eigen::VectorXd* added_mass_diagonal, ManipulatorTerms* terms) {
  model.CalcMassMatrix(workspace, q, &terms->mass_matrix);
  if (added_mass_diagonal != nullptr) terms->mass_matrix.diagonal() += *added_mass_diagonal;
  model.CalcBiasTerm(workspace, q, v, &terms->bias_term);
  model.CalcGravityTerm(workspace, q, &terms->gravity_term);
  terms->mass_matrix_ldlt.compute(terms->mass_matrix);
}

}  // namespace poincare
