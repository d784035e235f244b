#include "poincare/models/semiquad_walker_plant.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "poincare/framework/error.h"
#include "poincare/models/semiquad_double_support_dynamics.h"
#include "poincare/models/semiquad_gait.h"
#include "poincare/systems/context_lookup.h"
#include "poincare/systems/virtual_constraint.h"

namespace poincare::models {
namespace {

constexpr int kDoubleSupportGroup = 1;  // start time, start pose (5), rear-foot anchor (2)
constexpr int kModeStartGroup = 2;

constexpr const char* kModeNames[5] = {"phase1", "phase2", "phase3", "phase4",
                                       "double_support"};

SemiQuadVector ToSemiQuad(const Eigen::Ref<const Eigen::VectorXd>& x) { return x.head<5>(); }

Eigen::Vector2d SwingFoot(const Eigen::VectorXd& q) {
  Eigen::Matrix<double, 2, 6> P;
  CalcSemiQuadJointPositions(ToSemiQuad(q), &P);
  return P.col(5);
}

double Smooth(double tau) { return tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau); }

// The double-support record for a landing at `time` in pose `q`.
Eigen::VectorXd DoubleSupportRecord(double time, const Eigen::VectorXd& q) {
  Eigen::Vector2d p;
  CalcSemiQuadSwingFootKinematics(q, Eigen::VectorXd::Zero(5), &p, nullptr, nullptr);
  Eigen::VectorXd ds(8);
  ds << time, q, p;
  return ds;
}

// Every transition starts its target mode now (the mode itself is HybridSystem's to set).
void StartMode(LeafContext* context) {
  context->SetDiscreteState(kModeStartGroup, Eigen::VectorXd::Constant(1, context->get_time()));
}

// The phase-2 landing (3.5): the relabelled pose, at rest.
Eigen::VectorXd LandOnBothFeet(const LeafContext& context) {
  SemiQuadVector q_plus;
  CalcSemiQuadRelabelling(ToSemiQuad(context.get_continuous_state()),
                          SemiQuadImpact::kPhase2To3, &q_plus);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(10);
  x.head(5) = q_plus;  // v+ = 0: a plastic landing on both feet
  return x;
}

}  // namespace

SemiQuadWalkerPlantOptions MakeSemiQuadDynamicDoubleSupportOptions(double duration_sec) {
  SemiQuadWalkerPlantOptions o;
  o.double_support = SemiQuadDoubleSupport::kDynamic;
  o.rear_contact = SemiQuadRearContact::kBilateral;
  o.double_support_duration_sec = duration_sec;
  return o;
}

double CalcSemiQuadPhase3GroundTheta() {
  const VirtualConstraint phase3 = MakeSemiQuadPhaseConstraint(GetSemiQuadGaitPhase(3));
  const auto foot_height = [&](double theta) {
    Eigen::VectorXd q;
    phase3.CalcConfiguration(theta, &q, nullptr, nullptr);
    return CalcSemiQuadSwingFootHeight(ToSemiQuad(q));
  };
  // The foot is 2.8 mm up at 0.35 and below the ground at 0.36 (it falls as theta grows).
  double above = 0.35, below = 0.36;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (above + below);
    (foot_height(mid) > 0.0 ? above : below) = mid;
  }
  return 0.5 * (above + below);
}

SemiQuadWalkerPlant::~SemiQuadWalkerPlant() = default;

SemiQuadWalkerPlant::SemiQuadWalkerPlant(const SemiQuadOptions& model_options,
                                         SemiQuadWalkerPlantOptions options)
    : model_(MakeSemiQuadDescription(model_options)),
      dynamics_(MakeSemiQuadDynamics(model_)),
      options_(options) {
  const char* fn = "SemiQuadWalkerPlant::SemiQuadWalkerPlant()";
  POINCARE_THROW_UNLESS(options_.double_support_duration_sec > 0.0, fn,
                        ": double_support_duration_sec = ", options_.double_support_duration_sec,
                        "; expected > 0 [s].");
  POINCARE_THROW_UNLESS(options_.contact_stabilization_rate_per_sec >= 0.0, fn,
                        ": contact_stabilization_rate_per_sec = ",
                        options_.contact_stabilization_rate_per_sec, "; expected >= 0 [1/s].");
  POINCARE_THROW_UNLESS(options_.double_support_displacement.allFinite(), fn,
                        ": double_support_displacement = (",
                        options_.double_support_displacement.transpose(),
                        "); expected finite [rad].");
  phase3_start_theta_ = options_.double_support == SemiQuadDoubleSupport::kDynamic
                            ? CalcSemiQuadPhase3GroundTheta()
                            : GetSemiQuadGaitPhase(3).theta_begin_rad;
  MakeSemiQuadPhaseConstraint(GetSemiQuadGaitPhase(3))
      .CalcConfiguration(phase3_start_theta_, &phase3_start_, nullptr, nullptr);

  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(10);
  x0.head(5) = phase3_start_;
  DeclareContinuousState(x0, {"q1", "q2", "q3", "q4", "q5", "v1", "v2", "v3", "v4", "v5"});
  for (int k = 0; k < 5; ++k) {
    const bool kinematic = k == static_cast<int>(SemiQuadWalkerMode::kDoubleSupport) &&
                           options_.double_support == SemiQuadDoubleSupport::kKinematic;
    DeclareMode(kModeNames[k], kinematic ? &CalcKinematicDoubleSupportFlow : &CalcMechanicalFlow);
  }
  set_default_mode(kModeNames[static_cast<int>(SemiQuadWalkerMode::kPhase3)]);
  DeclareDiscreteState(Eigen::VectorXd::Zero(8));  // group 1
  DeclareDiscreteState(Eigen::VectorXd::Zero(1));  // group 2
  DeclareVectorInputPort("torque", 4, {"tau2", "tau3", "tau4", "tau5"});

  const Prerequisites state_only = Prerequisites::Of({Source::kContinuousState});
  state_port_ = DeclareStateOutputPort("state").get_index();
  workspace_ = DeclareScratchEntry(
      "multibody_workspace", ContextWorkspace<MultibodyWorkspace>([this] {
        return model_.MakeWorkspace();
      }));
  vdot_cache_ = DeclareVectorCacheEntry(
      "vdot_and_contact_force", 7,
      [this](const LeafContext& context, Eigen::VectorXd* out) { CalcAcceleration(context, out); },
      // It also reads the manipulator_terms output (declared last, to keep the port
      // numbers), whose one source, the continuous state, is among these.
      Prerequisites::Of({Source::kContinuousState, Source::kDiscreteState, Source::kTime})
          .AndInput(0));
  DeclareVectorOutputPort(
      "ground_reaction", 2,
      [this](const LeafContext& context, Eigen::VectorXd* f) {
        f->resize(2);
        const Eigen::VectorXd& a = EvalCacheVector(context, vdot_cache_);
        if (!a.tail(2).allFinite()) {  // the kinematic double support
          f->setConstant(std::numeric_limits<double>::quiet_NaN());
          return;
        }
        const auto& x = context.get_continuous_state();
        Eigen::Vector3d f_W;
        model_.CalcBaseReactionForce(&Workspace(context), x.head(5), x.tail(5), a.head(5), &f_W);
        *f = Eigen::Vector2d(f_W.x(), f_W.z()) - a.tail(2);  // m (a_cm - g) less the rear foot's
      },
      Prerequisites::Of({Source::kContinuousState, Source::kDiscreteState, Source::kTime})
          .AndInput(0)
          .AndCacheEntry(vdot_cache_));
  DeclareVectorOutputPort(
      "swing_foot_height", 1,
      [](const LeafContext& context, Eigen::VectorXd* h) {
        *h = Eigen::VectorXd::Constant(
            1, CalcSemiQuadSwingFootHeight(ToSemiQuad(context.get_continuous_state())));
      },
      state_only);
  DeclareVectorOutputPort(
      "mode_time", 1,
      [](const LeafContext& context, Eigen::VectorXd* t) {
        *t = Eigen::VectorXd::Constant(
            1, context.get_time() - context.get_discrete_state(kModeStartGroup)[0]);
      },
      Prerequisites::Of({Source::kTime, Source::kDiscreteState}));
  DeclareVectorOutputPort(
      "rear_ground_reaction", 2,
      [this](const LeafContext& context, Eigen::VectorXd* f) {
        *f = EvalCacheVector(context, vdot_cache_).tail(2);
      },
      Prerequisites::Of({Source::kContinuousState, Source::kDiscreteState, Source::kTime})
          .AndInput(0)
          .AndCacheEntry(vdot_cache_));
  DeclareVectorOutputPort(
      "double_support_start", 5,
      [](const LeafContext& context, Eigen::VectorXd* q) {
        *q = context.get_discrete_state(kDoubleSupportGroup).segment(1, 5);
      },
      Prerequisites::Of({Source::kDiscreteState}));
  const OutputPort& terms_port = DeclareAbstractOutputPort<ManipulatorTerms>(
      "manipulator_terms", ManipulatorTerms{},
      [this](const LeafContext& context, ManipulatorTerms* terms) {
        const auto& x = context.get_continuous_state();
        CalcManipulatorTerms(model_, &Workspace(context), x.head(5), x.tail(5), nullptr, terms);
      },
      state_only);
  terms_cache_ = CacheIndex<ManipulatorTerms>(output_cache_index(terms_port.get_index()));
  DeclareTransitions();
}

void SemiQuadWalkerPlant::DeclareTransitions() {
  const auto theta_dot = [](const LeafContext& c) { return c.get_continuous_state()[5]; };
  const auto foot_height = [](const LeafContext& c) {
    return CalcSemiQuadSwingFootHeight(ToSemiQuad(c.get_continuous_state()));
  };
  DeclareTransition("phase1_to_phase2", "phase1", "phase2", CrossingDirection::kFalling,
                    theta_dot, StartMode);
  if (options_.double_support == SemiQuadDoubleSupport::kJump) {
    DeclareTransition("phase2_to_phase3", "phase2", "phase3", CrossingDirection::kFalling,
                      foot_height, [this](LeafContext* c) {
                        Eigen::VectorXd x = LandOnBothFeet(*c);
                        x.head(5) += options_.double_support_displacement;
                        c->SetContinuousState(x);
                        StartMode(c);
                      });
  } else {
    DeclareTransition("phase2_to_double_support", "phase2", "double_support",
                      CrossingDirection::kFalling, foot_height, [](LeafContext* c) {
                        const Eigen::VectorXd x = LandOnBothFeet(*c);
                        c->SetContinuousState(x);
                        c->SetDiscreteState(kDoubleSupportGroup,
                                            DoubleSupportRecord(c->get_time(), x.head(5)));
                        StartMode(c);
                      });
    // Double support ends when its path time has passed, or (dynamic, unilateral contact)
    // when the rear foot's normal force falls through zero first: the rear foot lifts off.
    DeclareTransition(
        "double_support_to_phase3", "double_support", "phase3", CrossingDirection::kFalling,
        [this](const LeafContext& c) {
          const double remaining = options_.double_support_duration_sec -
                                   (c.get_time() - c.get_discrete_state(kDoubleSupportGroup)[0]);
          if (options_.double_support == SemiQuadDoubleSupport::kKinematic ||
              options_.rear_contact == SemiQuadRearContact::kBilateral)
            return remaining;
          return std::min(remaining, EvalCacheVector(c, vdot_cache_)[6]);
        },
        [this](LeafContext* c) {
          if (options_.double_support == SemiQuadDoubleSupport::kKinematic) {
            Eigen::VectorXd x = Eigen::VectorXd::Zero(10);
            x.head(5) = phase3_start_;
            c->SetContinuousState(x);
          }
          StartMode(c);
        });
  }
  DeclareTransition("phase3_to_phase4", "phase3", "phase4", CrossingDirection::kRising,
                    theta_dot, StartMode);
  DeclareTransition("phase4_to_phase1", "phase4", "phase1", CrossingDirection::kFalling,
                    foot_height, [this](LeafContext* c) {
                      const auto& x = c->get_continuous_state();
                      SemiQuadVector q_plus, v_plus;
                      CalcSemiQuadRelabelling(ToSemiQuad(x.head(5)), SemiQuadImpact::kPhase4To1,
                                              &q_plus);
                      CalcSemiQuadVelocityRelabelling(ToSemiQuad(x.tail(5)), &v_plus);
                      Eigen::VectorXd next(10);
                      next.head(5) = q_plus;
                      next.tail(5) = options_.landing == SemiQuadLandingVelocity::kStop
                                         ? Eigen::VectorXd::Zero(5)
                                         : Eigen::VectorXd(v_plus);
                      c->SetContinuousState(next);
                      StartMode(c);
                    });
}

void SemiQuadWalkerPlant::CalcAcceleration(const LeafContext& context,
                                           Eigen::VectorXd* out) const {
  const auto& x = context.get_continuous_state();
  out->resize(7);
  out->tail(2).setZero();
  if (InDynamicDoubleSupport(context)) {
    const Eigen::VectorXd& ds = context.get_discrete_state(kDoubleSupportGroup);
    const Eigen::VectorXd& u = get_input_port(0).Eval(context);
    SemiQuadDoubleSupportAffineMap map;
    CalcSemiQuadDoubleSupportAffineMap(EvalCacheEntry(context, terms_cache_),
                                       dynamics_.actuation_matrix, x.head(5), x.tail(5),
                                       ds.tail(2), options_.contact_stabilization_rate_per_sec,
                                       &map);
    *out << map.vdot0 + map.vdot_per_u * u, map.lambda0 + map.lambda_per_u * u;
    return;
  }
  auto vdot = out->head(5);
  if (GetMode(context) == SemiQuadWalkerMode::kDoubleSupport) {
    // The kinematic path's acceleration by central differences of its velocity.
    const Eigen::VectorXd& ds = context.get_discrete_state(kDoubleSupportGroup);
    const double t = context.get_time() - ds[0];
    const double h = 1e-5 * options_.double_support_duration_sec;
    Eigen::VectorXd q, qd_plus, qd_minus;
    CalcDoubleSupportPath(ds.segment(1, 5), t + h, &q, &qd_plus);
    CalcDoubleSupportPath(ds.segment(1, 5), t - h, &q, &qd_minus);
    vdot = (qd_plus - qd_minus) / (2 * h);
    out->tail(2).setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  const Eigen::VectorXd& u = get_input_port(0).Eval(context);
  const Eigen::VectorXd tau = dynamics_.actuation_matrix * u;
  const ManipulatorTerms& terms = EvalCacheEntry(context, terms_cache_);
  vdot = terms.mass_matrix_ldlt.solve(tau - terms.bias_term - terms.gravity_term);
}

void SemiQuadWalkerPlant::CalcMechanicalFlow(const HybridSystem& system,
                                             const LeafContext& context, DerivativeOutput* xdot) {
  const auto& plant = static_cast<const SemiQuadWalkerPlant&>(system);
  xdot->head(5) = context.get_continuous_state().tail(5);
  xdot->tail(5) = plant.EvalCacheVector(context, plant.vdot_cache_).head(5);
}

void SemiQuadWalkerPlant::CalcKinematicDoubleSupportFlow(const HybridSystem& system,
                                                         const LeafContext& context,
                                                         DerivativeOutput* xdot) {
  const auto& plant = static_cast<const SemiQuadWalkerPlant&>(system);
  const Eigen::VectorXd& ds = context.get_discrete_state(kDoubleSupportGroup);
  Eigen::VectorXd qdot;
  plant.CalcDoubleSupportPath(ds.segment(1, 5), context.get_time() - ds[0], nullptr, &qdot);
  xdot->head(5) = qdot;
  xdot->tail(5) = plant.EvalCacheVector(context, plant.vdot_cache_).head(5);
}

MultibodyWorkspace& SemiQuadWalkerPlant::Workspace(const LeafContext& context) const {
  return GetMutableScratch(context, workspace_).get();
}

bool SemiQuadWalkerPlant::InDynamicDoubleSupport(const LeafContext& context) const {
  return options_.double_support == SemiQuadDoubleSupport::kDynamic &&
         GetMode(context) == SemiQuadWalkerMode::kDoubleSupport;
}

SemiQuadWalkerMode SemiQuadWalkerPlant::GetMode(const Context& context) const {
  return static_cast<SemiQuadWalkerMode>(HybridSystem::GetMode(context));
}

void SemiQuadWalkerPlant::SetState(Context* context, SemiQuadWalkerMode mode,
                                   const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  const char* fn = "SemiQuadWalkerPlant::SetState()";
  POINCARE_THROW_UNLESS(q.size() == 5 && v.size() == 5, fn, ": q has dim ", q.size(),
                        " and v dim ", v.size(), "; expected 5 each.");
  const bool double_support = mode == SemiQuadWalkerMode::kDoubleSupport;
  POINCARE_THROW_UNLESS(!double_support || options_.double_support != SemiQuadDoubleSupport::kJump,
                        fn, ": system '", GetPathName(), "' has the double support as a jump "
                        "(SemiQuadDoubleSupport::kJump), which never enters the mode "
                        "kDoubleSupport; start it in a phase 1..4.");
  LeafContext& leaf = GetMyMutableLeafContext(context, fn);
  Eigen::VectorXd x(10);
  x << q, v;
  leaf.SetContinuousState(x);
  leaf.SetDiscreteState(mode_state_group(),
                        Eigen::VectorXd::Constant(1, static_cast<double>(mode)));
  StartMode(&leaf);
  if (double_support)
    leaf.SetDiscreteState(kDoubleSupportGroup, DoubleSupportRecord(leaf.get_time(), q));
}

void SemiQuadWalkerPlant::CalcDoubleSupportPath(const Eigen::VectorXd& q_start, double time_sec,
                                                Eigen::VectorXd* q, Eigen::VectorXd* qdot) const {
  const double T = options_.double_support_duration_sec;
  const Eigen::VectorXd& q_end = phase3_start_;
  const Eigen::Vector2d foot_start = SwingFoot(q_start), foot_end = SwingFoot(q_end);
  const double l4 = kSemiQuadTable31[3].length_m, l5 = kSemiQuadTable31[4].length_m;
  const double branch = q_start[4] >= 0.0 ? 1.0 : -1.0;
  auto pose = [&](double t) {
    const double s = Smooth(t / T);
    Eigen::VectorXd p(5);
    p.head(3) = q_start.head(3) + s * (q_end.head(3) - q_start.head(3));
    // Two-link inverse kinematics of the rear leg (links 4, 5) from the rear hip to the foot.
    double alpha = 0.0;
    Eigen::Vector2d hip = Eigen::Vector2d::Zero();
    for (int i = 0; i < 3; ++i) {
      alpha += p[i];
      hip += kSemiQuadTable31[i].length_m * Eigen::Vector2d(std::cos(alpha), std::sin(alpha));
    }
    const Eigen::Vector2d d = foot_start + s * (foot_end - foot_start) - hip;
    const double c5 = std::clamp((d.squaredNorm() - l4 * l4 - l5 * l5) / (2 * l4 * l5), -1.0, 1.0);
    p[4] = branch * std::acos(c5);
    const double alpha4 =
        std::atan2(d.y(), d.x()) - std::atan2(l5 * std::sin(p[4]), l4 + l5 * std::cos(p[4]));
    const double reference = q_start[3] + s * (q_end[3] - q_start[3]);
    p[3] = reference + std::remainder(alpha4 - alpha - reference, 2 * std::numbers::pi);
    return p;
  };
  if (q != nullptr) *q = pose(time_sec);
  if (qdot != nullptr) {
    const double h = 1e-4 * T;  // five-point rule: error ~ h^4 |q^(5)|, below 1e-12 here
    *qdot = (-pose(time_sec + 2 * h) + 8 * pose(time_sec + h) - 8 * pose(time_sec - h) +
             pose(time_sec - 2 * h)) /
            (12 * h);
  }
}

}  // namespace poincare::models
