#include "poincare/models/semiquad_double_support_dynamics.h"

#include <Eigen/Dense>

#include "poincare/framework/error.h"
#include "poincare/models/semiquad_model.h"

namespace poincare::models {

void CalcSemiQuadDoubleSupportAffineMap(const ManipulatorDynamics& dynamics,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& v,
                                        const Eigen::Vector2d& anchor, double rate_per_sec,
                                        SemiQuadDoubleSupportAffineMap* map) {
  ManipulatorTerms terms;  // the factorization stays empty: the map does not use it
  dynamics.calc_mass_matrix(q, &terms.mass_matrix);
  dynamics.calc_bias_term(q, v, &terms.bias_term);
  dynamics.calc_gravity_term(q, &terms.gravity_term);
  CalcSemiQuadDoubleSupportAffineMap(terms, dynamics.actuation_matrix, q, v, anchor, rate_per_sec,
                                     map);
}

void CalcSemiQuadDoubleSupportAffineMap(const ManipulatorTerms& terms,
                                        const Eigen::MatrixXd& actuation_matrix,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& v,
                                        const Eigen::Vector2d& anchor, double rate_per_sec,
                                        SemiQuadDoubleSupportAffineMap* map) {
  POINCARE_THROW_UNLESS(terms.num_positions() == 5 && terms.bias_term.size() == 5 &&
                            terms.gravity_term.size() == 5 && actuation_matrix.rows() == 5 &&
                            actuation_matrix.cols() == 4,
                        "CalcSemiQuadDoubleSupportAffineMap(): M is ", terms.mass_matrix.rows(),
                        " x ", terms.mass_matrix.cols(), ", C v and G have dims ",
                        terms.bias_term.size(), " and ", terms.gravity_term.size(),
                        ", B is ", actuation_matrix.rows(), " x ", actuation_matrix.cols(),
                        "; expected the SemiQuad's 5 x 5, 5, 5 and 5 x 4.");
  const Eigen::MatrixXd& M = terms.mass_matrix;
  const Eigen::VectorXd& Cv = terms.bias_term;
  const Eigen::VectorXd& G = terms.gravity_term;
  Eigen::Vector2d p, Jdv;
  Eigen::Matrix<double, 2, 5> J;
  CalcSemiQuadSwingFootKinematics(q, v, &p, &J, &Jdv);
  const double a = rate_per_sec;
  Eigen::Matrix<double, 7, 7> K = Eigen::Matrix<double, 7, 7>::Zero();
  K.topLeftCorner(5, 5) = M;
  K.topRightCorner(5, 2) = -J.transpose();
  K.bottomLeftCorner(2, 5) = J;
  // Column 0: the drift (u = 0); columns 1..4: the response to each torque.
  Eigen::Matrix<double, 7, 5> rhs = Eigen::Matrix<double, 7, 5>::Zero();
  rhs.block<5, 1>(0, 0) = -Cv - G;
  rhs.block<2, 1>(5, 0) = -Jdv - 2.0 * a * (J * v) - a * a * (p - anchor);
  rhs.block<5, 4>(0, 1) = actuation_matrix;
  const Eigen::Matrix<double, 7, 5> x = K.partialPivLu().solve(rhs);
  map->vdot0 = x.block<5, 1>(0, 0);
  map->vdot_per_u = x.block<5, 4>(0, 1);
  map->lambda0 = x.block<2, 1>(5, 0);
  map->lambda_per_u = x.block<2, 4>(5, 1);
}

void CalcSemiQuadDoubleSupportDynamics(const ManipulatorDynamics& dynamics,
                                       const Eigen::Ref<const Eigen::VectorXd>& q,
                                       const Eigen::Ref<const Eigen::VectorXd>& v,
                                       const Eigen::Ref<const Eigen::VectorXd>& u,
                                       const Eigen::Vector2d& anchor, double rate_per_sec,
                                       Eigen::VectorXd* vdot, Eigen::Vector2d* lambda) {
  SemiQuadDoubleSupportAffineMap map;
  CalcSemiQuadDoubleSupportAffineMap(dynamics, q, v, anchor, rate_per_sec, &map);
  *vdot = map.vdot0 + map.vdot_per_u * u;
  if (lambda != nullptr) *lambda = map.lambda0 + map.lambda_per_u * u;
}

}  // namespace poincare::models
