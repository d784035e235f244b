#include "poincare/models/semiquad_double_support_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/models/semiquad_double_support_dynamics.h"
#include "poincare/systems/manipulator_terms.h"

namespace poincare::models {

SemiQuadDoubleSupportController::SemiQuadDoubleSupportController(const SemiQuadWalkerPlant& plant,
                                                                 double kp, double kd)
    : model_(plant.model()),
      actuation_matrix_(plant.manipulator_dynamics().actuation_matrix),
      duration_sec_(plant.options().double_support_duration_sec),
      rate_per_sec_(plant.options().contact_stabilization_rate_per_sec),
      target_(plant.phase3_start().head(3)),
      kp_(kp),
      kd_(kd) {
  POINCARE_THROW_UNLESS(std::isfinite(kp) && std::isfinite(kd) && kp > 0 && kd > 0,
                        "SemiQuadDoubleSupportController: kp = ", kp, " and kd = ", kd,
                        "; expected both finite and > 0 [1/s^2], [1/s].");
  const bool dynamic = plant.options().double_support == SemiQuadDoubleSupport::kDynamic;
  DeclareVectorInputPort("state", 10);
  DeclareVectorInputPort("mode", 1);
  DeclareVectorInputPort("mode_time", 1);
  DeclareVectorInputPort("double_support_start", 5);
  DeclareVectorInputPort("single_support_torque", 4);
  DeclareAbstractInputPort("manipulator_terms", ManipulatorTerms{});
  workspace_ = DeclareScratchEntry(
      "multibody_workspace", ContextWorkspace<MultibodyWorkspace>([this] {
        return model_.MakeWorkspace();
      }));
  DeclareVectorOutputPort(
      "torque", 4,
      [this, dynamic](const LeafContext& context, Eigen::VectorXd* u) {
        if (!dynamic || !InDoubleSupport(context)) {
          *u = get_input_port(4).Eval(context);
          return;
        }
        CalcDoubleSupportTorque(context, u);
      },
      Prerequisites().AndInput(0).AndInput(1).AndInput(2).AndInput(3).AndInput(4).AndInput(5));
  DeclareVectorOutputPort(
      "reference", 6,
      [this](const LeafContext& context, Eigen::VectorXd* r) {
        r->resize(6);
        if (!InDoubleSupport(context)) {
          r->setConstant(std::numeric_limits<double>::quiet_NaN());
          return;
        }
        Eigen::Vector3d q_ref, qd_ref;
        CalcPath(get_input_port(3).Eval(context), get_input_port(2).Eval(context)[0], &q_ref,
                 &qd_ref, nullptr);
        *r << q_ref, qd_ref;
      },
      Prerequisites().AndInput(1).AndInput(2).AndInput(3));
}

bool SemiQuadDoubleSupportController::InDoubleSupport(const LeafContext& context) const {
  // The plant's mode output holds the mode index exactly.
  return get_input_port(1).Eval(context)[0] ==
         static_cast<double>(SemiQuadWalkerMode::kDoubleSupport);
}

void SemiQuadDoubleSupportController::CalcDoubleSupportTorque(const LeafContext& context,
                                                              Eigen::VectorXd* u) const {
  const Eigen::VectorXd& x = get_input_port(0).Eval(context);
  const Eigen::VectorXd& q_start = get_input_port(3).Eval(context);
  Eigen::Vector3d q_ref, qd_ref, qdd_ref;
  CalcPath(q_start, get_input_port(2).Eval(context)[0], &q_ref, &qd_ref, &qdd_ref);
  const Eigen::Vector3d w =
      qdd_ref + kd_ * (qd_ref - x.segment(5, 3)) + kp_ * (q_ref - x.head(3));
  Eigen::Vector2d anchor;  // where the rear foot landed
  CalcSemiQuadSwingFootKinematics(q_start, Eigen::VectorXd::Zero(5), &anchor, nullptr, nullptr);
  SemiQuadDoubleSupportAffineMap map;  // v' = a0 + A u, lambda = l0 + L u
  CalcSemiQuadDoubleSupportAffineMap(get_input_port(5).Eval<ManipulatorTerms>(context),
                                     actuation_matrix_, x.head(5), x.tail(5), anchor,
                                     rate_per_sec_, &map);
  const Eigen::Vector3d a0 = map.vdot0.head(3);
  const Eigen::Vector2d& l0 = map.lambda0;
  const Eigen::Matrix<double, 2, 4>& L = map.lambda_per_u;
  Eigen::Matrix4d K;  // rows: q1'', q2'', q3'' (the motion), the squeeze
  K.topRows(3) = map.vdot_per_u.topRows(3);
  // The motion alone fixes v' and so the total ground force m (a_cm - g); its
  // friction ratio r is the rear foot's target: lambda_x - r lambda_z = 0.
  const Eigen::Vector4d u_motion =
      K.topRows(3).completeOrthogonalDecomposition().solve(Eigen::Vector3d(w - a0));
  const Eigen::VectorXd vdot = map.vdot0 + map.vdot_per_u * u_motion;
  Eigen::Vector3d f_W;
  model_.CalcBaseReactionForce(&GetMutableScratch(context, workspace_).get(), x.head(5),
                               x.tail(5), vdot, &f_W);
  const Eigen::Vector2d f_total(f_W.x(), f_W.z());
  // (With no vertical load there is no friction to share: leave the rear foot none.)
  const double r = std::abs(f_total.y()) > 1e-9 ? f_total.x() / f_total.y() : 0.0;
  K.row(3) = L.row(0) - r * L.row(1);
  Eigen::Vector4d rhs;
  rhs << w - a0, r * l0.y() - l0.x();
  *u = K.partialPivLu().solve(rhs);
}

void SemiQuadDoubleSupportController::CalcPath(const Eigen::Ref<const Eigen::VectorXd>& q_start,
                                               double time_sec, Eigen::Vector3d* q,
                                               Eigen::Vector3d* qdot,
                                               Eigen::Vector3d* qddot) const {
  // Rest to rest along the straight line from the landing pose to the phase-3 start.
  const double tau = std::clamp(time_sec / duration_sec_, 0.0, 1.0);
  const double s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
  const double ds = 30.0 * tau * tau * (1 - tau) * (1 - tau) / duration_sec_;  // s' [1/s]
  const double dds =
      60.0 * tau * (1 - tau) * (1 - 2 * tau) / (duration_sec_ * duration_sec_);  // s'' [1/s^2]
  const Eigen::Vector3d from = q_start.head(3), delta = target_ - from;
  if (q != nullptr) *q = from + s * delta;
  if (qdot != nullptr) *qdot = ds * delta;
  if (qddot != nullptr) *qddot = dds * delta;
}

}  // namespace poincare::models
