#include "poincare/diagrams/semiquad_walker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/models/semiquad_motors.h"
#include "poincare/systems/context_lookup.h"
#include "poincare/systems/dc_motor.h"
#include "poincare/systems/demux.h"
#include "poincare/systems/mux.h"

namespace poincare::diagrams {
namespace {

using models::SemiQuadVector;

// Workspaces for concurrent calls (one per call in flight, reused).
class WorkspacePool {
 public:
  explicit WorkspacePool(MultibodyModel model) : model_(std::move(model)) {}
  std::unique_ptr<MultibodyWorkspace> Take() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        auto ws = std::move(free_.back());
        free_.pop_back();
        return ws;
      }
    }
    return model_.MakeWorkspace();
  }
  void Give(std::unique_ptr<MultibodyWorkspace> ws) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(ws));
  }
  const MultibodyModel& model() const { return model_; }

 private:
  MultibodyModel model_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<MultibodyWorkspace>> free_;
};

// Runs f(model, workspace) with a pooled workspace.
template <typename F>
void WithWorkspace(WorkspacePool* pool, F f) {
  auto ws = pool->Take();
  f(pool->model(), ws.get());
  pool->Give(std::move(ws));
}

SemiQuadVector ToSemiQuad(const Eigen::Ref<const Eigen::VectorXd>& x) {
  SemiQuadVector v;
  for (int i = 0; i < 5; ++i) v[i] = x[i];
  return v;
}

Eigen::Vector2d SwingFoot(const Eigen::VectorXd& q) {
  Eigen::Matrix<double, 2, 6> P;
  models::CalcSemiQuadJointPositions(ToSemiQuad(q), &P);
  return P.col(5);
}

double Smooth(double tau) { return tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau); }

constexpr int kModeGroup = 0;
constexpr int kDoubleSupportGroup = 1;  // start time, start pose (5), rear-foot anchor (2)
constexpr int kModeStartGroup = 2;

// The double-support record for a landing at `time` in pose `q`.
Eigen::VectorXd DoubleSupportRecord(double time, const Eigen::VectorXd& q) {
  Eigen::Vector2d p;
  CalcSemiQuadSwingFootKinematics(q, Eigen::VectorXd::Zero(5), &p, nullptr, nullptr);
  Eigen::VectorXd ds(8);
  ds << time, q, p;
  return ds;
}

}  // namespace

void CalcSemiQuadSwingFootKinematics(const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& v,
                                     Eigen::Vector2d* p, Eigen::Matrix<double, 2, 5>* J,
                                     Eigen::Vector2d* Jdot_v) {
  // p = sum_j l_j (cos a_j, sin a_j), a_j = q1 + ... + qj; dp/dq_i = sum_{j >= i} l_j
  // (-sin a_j, cos a_j); J' v = -sum_j l_j (cos a_j, sin a_j) (a_j')^2.
  double a = 0.0, a_dot = 0.0;
  Eigen::Matrix<double, 2, 5> dp_da;  // column j: l_j (-sin a_j, cos a_j)
  Eigen::Vector2d pos = Eigen::Vector2d::Zero(), jdv = Eigen::Vector2d::Zero();
  for (int j = 0; j < 5; ++j) {
    a += q[j];
    a_dot += v[j];
    const double l = models::kSemiQuadTable31[j].length_m;
    const Eigen::Vector2d r(l * std::cos(a), l * std::sin(a));
    pos += r;
    jdv -= r * a_dot * a_dot;
    dp_da.col(j) << -r.y(), r.x();
  }
  if (p != nullptr) *p = pos;
  if (Jdot_v != nullptr) *Jdot_v = jdv;
  if (J != nullptr) {
    for (int i = 0; i < 5; ++i) J->col(i) = dp_da.rightCols(5 - i).rowwise().sum();
  }
}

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

SemiQuadWalkerPlantOptions MakeSemiQuadDynamicDoubleSupportOptions(double duration_sec) {
  SemiQuadWalkerPlantOptions o;
  o.double_support = SemiQuadDoubleSupport::kDynamic;
  o.rear_contact = SemiQuadRearContact::kBilateral;
  o.double_support_duration_sec = duration_sec;
  return o;
}

double CalcSemiQuadPhase3GroundTheta() {
  const VirtualConstraint phase3 = MakeSemiQuadPhaseConstraint(models::GetSemiQuadGaitPhase(3));
  const auto foot_height = [&](double theta) {
    Eigen::VectorXd q;
    phase3.CalcConfiguration(theta, &q, nullptr, nullptr);
    return models::CalcSemiQuadSwingFootHeight(ToSemiQuad(q));
  };
  // The foot is 2.8 mm up at 0.35 and below the ground at 0.36 (it falls as theta grows).
  double above = 0.35, below = 0.36;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (above + below);
    (foot_height(mid) > 0.0 ? above : below) = mid;
  }
  return 0.5 * (above + below);
}

VirtualConstraint MakeSemiQuadPhaseConstraint(const models::SemiQuadGaitPhase& phase) {
  std::vector<ConstraintCurve> curves;
  for (int i = 0; i < 4; ++i) {
    curves.push_back(ConstraintCurve::Linear(phase.theta_begin_rad, phase.theta_end_rad,
                                             phase.phi_begin_rad[i], phase.phi_end_rad[i]));
  }
  return VirtualConstraint::MakeWithThetaCoordinate(5, 0, std::move(curves));
}

SemiQuadWalkerPlant::~SemiQuadWalkerPlant() = default;

SemiQuadWalkerPlant::SemiQuadWalkerPlant(const models::SemiQuadOptions& model_options,
                                         SemiQuadWalkerPlantOptions options)
    : model_(models::MakeSemiQuadDescription(model_options)), options_(options) {
  POINCARE_THROW_UNLESS(options_.double_support_duration_sec > 0.0,
                        "SemiQuadWalkerPlant::SemiQuadWalkerPlant(): "
                        "double_support_duration_sec = ",
                        options_.double_support_duration_sec, "; expected > 0 [s].");
  auto pool = std::make_shared<WorkspacePool>(model_);
  dynamics_.num_positions = 5;
  std::vector<std::string> actuated;
  for (const char* name : models::kSemiQuadActuatedJoints) actuated.emplace_back(name);
  model_.CalcActuationMatrix(actuated, &dynamics_.actuation_matrix);
  dynamics_.calc_mass_matrix = [pool](const Eigen::Ref<const Eigen::VectorXd>& q,
                                      Eigen::MatrixXd* M) {
    WithWorkspace(pool.get(), [&](const MultibodyModel& m, MultibodyWorkspace* ws) {
      m.CalcMassMatrix(ws, q, M);
    });
  };
  dynamics_.calc_bias_term = [pool](const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Ref<const Eigen::VectorXd>& v,
                                    Eigen::VectorXd* Cv) {
    WithWorkspace(pool.get(), [&](const MultibodyModel& m, MultibodyWorkspace* ws) {
      m.CalcBiasTerm(ws, q, v, Cv);
    });
  };
  dynamics_.calc_gravity_term = [pool](const Eigen::Ref<const Eigen::VectorXd>& q,
                                       Eigen::VectorXd* G) {
    WithWorkspace(pool.get(), [&](const MultibodyModel& m, MultibodyWorkspace* ws) {
      m.CalcGravityTerm(ws, q, G);
    });
  };
  dynamics_.calc_ground_reaction = [pool](const Eigen::Ref<const Eigen::VectorXd>& q,
                                          const Eigen::Ref<const Eigen::VectorXd>& v,
                                          const Eigen::Ref<const Eigen::VectorXd>& vdot,
                                          Eigen::Vector2d* f) {
    WithWorkspace(pool.get(), [&](const MultibodyModel& m, MultibodyWorkspace* ws) {
      Eigen::Vector3d f_W;
      m.CalcBaseReactionForce(ws, q, v, vdot, &f_W);
      *f = Eigen::Vector2d(f_W.x(), f_W.z());
    });
  };
  phase3_start_theta_ = options_.double_support == SemiQuadDoubleSupport::kDynamic
                            ? CalcSemiQuadPhase3GroundTheta()
                            : models::GetSemiQuadGaitPhase(3).theta_begin_rad;
  MakeSemiQuadPhaseConstraint(models::GetSemiQuadGaitPhase(3))
      .CalcConfiguration(phase3_start_theta_, &phase3_start_, nullptr, nullptr);

  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(10);
  x0.head(5) = phase3_start_;
  DeclareContinuousState(x0, {"q1", "q2", "q3", "q4", "q5", "v1", "v2", "v3", "v4", "v5"});
  DeclareDiscreteState(Eigen::VectorXd::Constant(1, static_cast<double>(SemiQuadWalkerMode::kPhase3)));
  POINCARE_THROW_UNLESS(options_.contact_stabilization_rate_per_sec >= 0.0,
                        "SemiQuadWalkerPlant::SemiQuadWalkerPlant(): "
                        "contact_stabilization_rate_per_sec = ",
                        options_.contact_stabilization_rate_per_sec, "; expected >= 0 [1/s].");
  DeclareDiscreteState(Eigen::VectorXd::Zero(8));
  DeclareDiscreteState(Eigen::VectorXd::Zero(1));
  DeclareVectorInputPort("torque", 4, {"tau2", "tau3", "tau4", "tau5"});

  const Prerequisites state_only = Prerequisites::Of({Source::kContinuousState});
  DeclareStateOutputPort("state");
  DeclareVectorOutputPort(
      "mode", 1,
      [](const LeafContext& context, Eigen::VectorXd* m) {
        *m = context.get_discrete_state(kModeGroup);
      },
      Prerequisites::Of({Source::kDiscreteState}));
  workspace_ = DeclareScratchEntry(
      "multibody_workspace", ContextWorkspace<MultibodyWorkspace>([this] {
        return model_.MakeWorkspace();
      }));
  vdot_cache_ = DeclareVectorCacheEntry(
      "vdot_and_contact_force", 7,
      [this](const LeafContext& context, Eigen::VectorXd* out) {
        const auto& x = context.get_continuous_state();
        out->resize(7);
        out->tail(2).setZero();
        if (InDynamicDoubleSupport(context)) {
          const Eigen::VectorXd& ds = context.get_discrete_state(kDoubleSupportGroup);
          const Eigen::VectorXd& u = get_input_port(0).Eval(context);
          SemiQuadDoubleSupportAffineMap map;
          CalcSemiQuadDoubleSupportAffineMap(EvalCacheEntry(context, terms_cache_),
                                             dynamics_.actuation_matrix, x.head(5), x.tail(5),
                                             ds.tail(2),
                                             options_.contact_stabilization_rate_per_sec, &map);
          *out << map.vdot0 + map.vdot_per_u * u, map.lambda0 + map.lambda_per_u * u;
          return;
        }
        auto vdot = out->head(5);
        if (ReadMode(context) == static_cast<int>(SemiQuadWalkerMode::kDoubleSupport)) {
          // The path's acceleration by central differences of its velocity (see DoCalc...).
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
      },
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
            1, models::CalcSemiQuadSwingFootHeight(ToSemiQuad(context.get_continuous_state())));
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

  // Guards, each active in one mode only: the simulator evaluates none of the others.
  auto in_mode = [this](SemiQuadWalkerMode mode) {
    GuardOptions options;
    options.active_when = [this, mode](const LeafContext& context) {
      return ReadMode(context) == static_cast<int>(mode);
    };
    options.active_when_prerequisites = Prerequisites::Of({Source::kDiscreteState});
    return options;
  };
  auto set_mode = [](LeafContext* context, SemiQuadWalkerMode mode) {
    context->SetDiscreteState(kModeGroup,
                              Eigen::VectorXd::Constant(1, static_cast<double>(mode)));
    context->SetDiscreteState(kModeStartGroup, Eigen::VectorXd::Constant(1, context->get_time()));
  };
  const auto theta_dot = [](const LeafContext& c) { return c.get_continuous_state()[5]; };
  const auto foot_height = [](const LeafContext& c) {
    return models::CalcSemiQuadSwingFootHeight(ToSemiQuad(c.get_continuous_state()));
  };
  DeclareGuard("phase1_to_phase2", CrossingDirection::kFalling,
               theta_dot,
               [set_mode](LeafContext* c) { set_mode(c, SemiQuadWalkerMode::kPhase2); },
               in_mode(SemiQuadWalkerMode::kPhase1));
  DeclareGuard("phase2_to_double_support", CrossingDirection::kFalling,
               foot_height,
               [set_mode](LeafContext* c) {
                 SemiQuadVector q_plus;
                 models::CalcSemiQuadRelabelling(ToSemiQuad(c->get_continuous_state()),
                                                 models::SemiQuadImpact::kPhase2To3, &q_plus);
                 Eigen::VectorXd x = Eigen::VectorXd::Zero(10);
                 x.head(5) = q_plus;  // v+ = 0: a plastic landing on both feet
                 c->SetContinuousState(x);
                 c->SetDiscreteState(kDoubleSupportGroup,
                                     DoubleSupportRecord(c->get_time(), x.head(5)));
                 set_mode(c, SemiQuadWalkerMode::kDoubleSupport);
               },
               in_mode(SemiQuadWalkerMode::kPhase2));
  // Double support ends when its path time has passed, or (dynamic, unilateral contact)
  // when the rear foot's normal force falls through zero first: the rear foot lifts off.
  DeclareGuard("double_support_to_phase3", CrossingDirection::kFalling,
               [this](const LeafContext& c) {
                 const double remaining =
                     options_.double_support_duration_sec -
                     (c.get_time() - c.get_discrete_state(kDoubleSupportGroup)[0]);
                 if (options_.double_support == SemiQuadDoubleSupport::kKinematic ||
                     options_.rear_contact == SemiQuadRearContact::kBilateral)
                   return remaining;
                 return std::min(remaining, EvalCacheVector(c, vdot_cache_)[6]);
               },
               [this, set_mode](LeafContext* c) {
                 if (options_.double_support == SemiQuadDoubleSupport::kKinematic) {
                   Eigen::VectorXd x = Eigen::VectorXd::Zero(10);
                   x.head(5) = phase3_start_;
                   c->SetContinuousState(x);
                 }
                 set_mode(c, SemiQuadWalkerMode::kPhase3);
               },
               in_mode(SemiQuadWalkerMode::kDoubleSupport));
  DeclareGuard("phase3_to_phase4", CrossingDirection::kRising,
               theta_dot,
               [set_mode](LeafContext* c) { set_mode(c, SemiQuadWalkerMode::kPhase4); },
               in_mode(SemiQuadWalkerMode::kPhase3));
  DeclareGuard("phase4_to_phase1", CrossingDirection::kFalling,
               foot_height,
               [this, set_mode](LeafContext* c) {
                 const auto& x = c->get_continuous_state();
                 SemiQuadVector q_plus, v_plus;
                 models::CalcSemiQuadRelabelling(ToSemiQuad(x.head(5)),
                                                 models::SemiQuadImpact::kPhase4To1, &q_plus);
                 models::CalcSemiQuadVelocityRelabelling(ToSemiQuad(x.tail(5)), &v_plus);
                 Eigen::VectorXd next(10);
                 next.head(5) = q_plus;
                 next.tail(5) = options_.landing == SemiQuadLandingVelocity::kStop
                                    ? Eigen::VectorXd::Zero(5)
                                    : Eigen::VectorXd(v_plus);
                 c->SetContinuousState(next);
                 set_mode(c, SemiQuadWalkerMode::kPhase1);
               },
               in_mode(SemiQuadWalkerMode::kPhase4));
}

int SemiQuadWalkerPlant::ReadMode(const LeafContext& context) const {
  return static_cast<int>(std::lround(context.get_discrete_state(kModeGroup)[0]));
}

MultibodyWorkspace& SemiQuadWalkerPlant::Workspace(const LeafContext& context) const {
  return GetMutableScratch(context, workspace_).get();
}

bool SemiQuadWalkerPlant::InDynamicDoubleSupport(const LeafContext& context) const {
  return options_.double_support == SemiQuadDoubleSupport::kDynamic &&
         ReadMode(context) == static_cast<int>(SemiQuadWalkerMode::kDoubleSupport);
}

SemiQuadWalkerMode SemiQuadWalkerPlant::GetMode(const Context& context) const {
  return static_cast<SemiQuadWalkerMode>(ReadMode(
      internal::FindLeafContext(*this, context, "SemiQuadWalkerPlant::GetMode()")));
}

void SemiQuadWalkerPlant::SetState(Context* context, SemiQuadWalkerMode mode,
                                   const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  const char* fn = "SemiQuadWalkerPlant::SetState()";
  POINCARE_THROW_UNLESS(q.size() == 5 && v.size() == 5, fn, ": q has dim ", q.size(),
                        " and v dim ", v.size(), "; expected 5 each.");
  LeafContext& leaf = internal::FindMutableLeafContext(*this, context, fn);
  Eigen::VectorXd x(10);
  x << q, v;
  leaf.SetContinuousState(x);
  leaf.SetDiscreteState(kModeGroup, Eigen::VectorXd::Constant(1, static_cast<double>(mode)));
  leaf.SetDiscreteState(kModeStartGroup, Eigen::VectorXd::Constant(1, leaf.get_time()));
  if (mode == SemiQuadWalkerMode::kDoubleSupport)
    leaf.SetDiscreteState(kDoubleSupportGroup, DoubleSupportRecord(leaf.get_time(), q));
}

void SemiQuadWalkerPlant::CalcDoubleSupportPath(const Eigen::VectorXd& q_start, double time_sec,
                                                Eigen::VectorXd* q, Eigen::VectorXd* qdot) const {
  const double T = options_.double_support_duration_sec;
  const Eigen::VectorXd& q_end = phase3_start_;
  const Eigen::Vector2d foot_start = SwingFoot(q_start), foot_end = SwingFoot(q_end);
  const double l4 = models::kSemiQuadTable31[3].length_m, l5 = models::kSemiQuadTable31[4].length_m;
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
      hip += models::kSemiQuadTable31[i].length_m * Eigen::Vector2d(std::cos(alpha), std::sin(alpha));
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

void SemiQuadWalkerPlant::DoCalcTimeDerivatives(const LeafContext& context,
                                                DerivativeOutput* derivatives) const {
  const auto& x = context.get_continuous_state();
  if (ReadMode(context) == static_cast<int>(SemiQuadWalkerMode::kDoubleSupport) &&
      options_.double_support == SemiQuadDoubleSupport::kKinematic) {
    const Eigen::VectorXd& ds = context.get_discrete_state(kDoubleSupportGroup);
    Eigen::VectorXd qdot;
    CalcDoubleSupportPath(ds.segment(1, 5), context.get_time() - ds[0], nullptr, &qdot);
    derivatives->head(5) = qdot;
  } else {
    derivatives->head(5) = x.tail(5);
  }
  derivatives->tail(5) = EvalCacheVector(context, vdot_cache_).head(5);
}

// ---------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------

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
  const auto in_double_support = [](const LeafContext& context, const InputPort& mode) {
    return std::lround(mode.Eval(context)[0]) ==
           static_cast<long>(SemiQuadWalkerMode::kDoubleSupport);
  };
  DeclareVectorOutputPort(
      "torque", 4,
      [this, dynamic, in_double_support](const LeafContext& context, Eigen::VectorXd* u) {
        if (!dynamic || !in_double_support(context, get_input_port(1))) {
          *u = get_input_port(4).Eval(context);
          return;
        }
        const Eigen::VectorXd& x = get_input_port(0).Eval(context);
        Eigen::Vector3d q_ref, qd_ref, qdd_ref;
        CalcPath(get_input_port(3).Eval(context), get_input_port(2).Eval(context)[0], &q_ref,
                 &qd_ref, &qdd_ref);
        const Eigen::Vector3d w =
            qdd_ref + kd_ * (qd_ref - x.segment(5, 3)) + kp_ * (q_ref - x.head(3));
        // v' = a0 + A u: the drift and the columns of the linear map from u.
        const Eigen::Vector2d anchor = [&] {
          Eigen::Vector2d p;
          CalcSemiQuadSwingFootKinematics(get_input_port(3).Eval(context), Eigen::VectorXd::Zero(5),
                                          &p, nullptr, nullptr);
          return p;
        }();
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
      },
      Prerequisites().AndInput(0).AndInput(1).AndInput(2).AndInput(3).AndInput(4).AndInput(5));
  DeclareVectorOutputPort(
      "reference", 6,
      [this, in_double_support](const LeafContext& context, Eigen::VectorXd* r) {
        r->resize(6);
        if (!in_double_support(context, get_input_port(1))) {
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

void SemiQuadDoubleSupportController::CalcPath(const Eigen::Ref<const Eigen::VectorXd>& q_start,
                                               double time_sec, Eigen::Vector3d* q,
                                               Eigen::Vector3d* qdot,
                                               Eigen::Vector3d* qddot) const {
  // Rest to rest along the straight line from the landing pose to the phase-3 start.
  const double tau = std::clamp(time_sec / duration_sec_, 0.0, 1.0);
  const double s = Smooth(tau);
  const double ds = 30.0 * tau * tau * (1 - tau) * (1 - tau) / duration_sec_;  // s' [1/s]
  const double dds =
      60.0 * tau * (1 - tau) * (1 - 2 * tau) / (duration_sec_ * duration_sec_);  // s'' [1/s^2]
  const Eigen::Vector3d from = q_start.head(3), delta = target_ - from;
  if (q != nullptr) *q = from + s * delta;
  if (qdot != nullptr) *qdot = ds * delta;
  if (qddot != nullptr) *qddot = dds * delta;
}

// ---------------------------------------------------------------------------------------

SemiQuadWalkerOptions MakeSemiQuadWalkerOptions(VirtualConstraintControlLaw law, bool motors) {
  SemiQuadWalkerOptions o;
  o.law = law;
  o.motors = motors;
  if (law == VirtualConstraintControlLaw::kComputedTorque) {
    o.kp = 400.0;  // y'' + 40 y' + 400 y = 0 [1/s^2, 1/s]
    o.ki = 0.0;
    o.kd = 40.0;
  } else {
    o.kp = 800.0;  // Appendix A.3 [N m/rad]
    o.ki = 0.1;    // [N m/(rad s)]
    o.kd = 10.0;   // [N m s/rad]
  }
  return o;
}

SemiQuadWalker::~SemiQuadWalker() = default;

SemiQuadWalker::SemiQuadWalker(const SemiQuadWalkerOptions& options) : options_(options) {
  DiagramBuilder builder;
  plant_ = builder.AddNamedSystem("semiquad",
                                  std::make_unique<SemiQuadWalkerPlant>(options.model, options.plant));
  const std::vector<SemiQuadNominalPhase>& nominal_phases = options_.nominal_phases;
  if (options.law == VirtualConstraintControlLaw::kPidOnTimeReference) {
    bool phases_1_to_4 = nominal_phases.size() == 4;
    for (std::size_t k = 0; phases_1_to_4 && k < 4; ++k)
      phases_1_to_4 = nominal_phases[k].phase() == static_cast<int>(k) + 1;
    POINCARE_THROW_UNLESS(phases_1_to_4, "SemiQuadWalker::SemiQuadWalker(): the law "
                          "kPidOnTimeReference follows references in time and needs "
                          "SemiQuadWalkerOptions::nominal_phases = phases 1..4 (", nominal_phases.size(),
                          " given); MakeSemiQuadNominalPhases() (the analysis layer, semiquad_walk.h) "
                          "computes them.");
  }
  std::vector<VirtualConstraint> phases;
  for (int k = 1; k <= 4; ++k) phases.push_back(MakeSemiQuadPhaseConstraint(models::GetSemiQuadGaitPhase(k)));
  phases.push_back(MakeSemiQuadPhaseConstraint(models::GetSemiQuadGaitPhase(3)));  // double support
  VirtualConstraintControllerOptions c;
  c.law = options.law;
  c.kp_default = options.kp;
  c.ki_default = options.ki;
  c.kd_default = options.kd;
  c.phase_source = VirtualConstraintPhaseSource::kInputPort;
  c.manipulator_terms_input = options.law == VirtualConstraintControlLaw::kComputedTorque;
  if (options.law == VirtualConstraintControlLaw::kPidOnTimeReference) {
    for (int k = 0; k < 4; ++k) {
      const SemiQuadNominalPhase* nominal = &nominal_phases[k];
      c.theta_references.push_back([nominal](double t, double* theta, double* theta_dot) {
        nominal->Evaluate(t, theta, theta_dot);
      });
    }
    // The double support's slot: hold the phase-3 start (its torque is not used there).
    const double theta3 = nominal_phases[2].theta_start();
    c.theta_references.push_back([theta3](double, double* theta, double* theta_dot) {
      *theta = theta3;
      *theta_dot = 0.0;
    });
    if (options.feedforward) {
      for (int k = 0; k < 5; ++k) {
        const SemiQuadNominalPhase* nominal = &nominal_phases[k == 4 ? 2 : k];
        c.feedforward.push_back(
            [nominal](double t, Eigen::VectorXd* u) { nominal->EvaluateTorque(t, u); });
      }
    }
  }
  controller_ = builder.AddNamedSystem(
      "controller", std::make_unique<VirtualConstraintController>(
                        std::move(phases), plant_->manipulator_dynamics(), c));
  double_support_ = builder.AddNamedSystem(
      "double_support", std::make_unique<SemiQuadDoubleSupportController>(
                            *plant_, options.double_support_kp, options.double_support_kd));
  builder.Connect(plant_->state_output_port(), controller_->state_input_port());
  builder.Connect(plant_->mode_output_port(), controller_->phase_input_port());
  if (options.law == VirtualConstraintControlLaw::kPidOnTimeReference)
    builder.Connect(plant_->mode_time_output_port(), controller_->phase_time_input_port());
  builder.Connect(plant_->state_output_port(), double_support_->state_input_port());
  builder.Connect(plant_->mode_output_port(), double_support_->mode_input_port());
  builder.Connect(plant_->mode_time_output_port(), double_support_->mode_time_input_port());
  builder.Connect(plant_->double_support_start_output_port(),
                  double_support_->double_support_start_input_port());
  builder.Connect(controller_->torque_output_port(), double_support_->single_support_torque_input_port());
  builder.Connect(plant_->manipulator_terms_output_port(),
                  double_support_->manipulator_terms_input_port());
  if (options.law == VirtualConstraintControlLaw::kComputedTorque)
    builder.Connect(plant_->manipulator_terms_output_port(),
                    controller_->manipulator_terms_input_port());
  if (!options.motors) {
    builder.Connect(double_support_->torque_output_port(), plant_->torque_input_port());
  } else {
    auto* split = builder.AddNamedSystem("torque_split",
                                         std::make_unique<Demux>(std::vector<int>{1, 1, 1, 1}));
    auto* join = builder.AddNamedSystem("motor_torques",
                                        std::make_unique<Mux>(std::vector<int>{1, 1, 1, 1}));
    builder.Connect(double_support_->torque_output_port(), split->input_port());
    for (int i = 0; i < 4; ++i) {
      const models::SemiQuadMotorSlot& slot = models::kSemiQuadMotorSlots[i];
      DcMotorParams params = models::MakeSemiQuadMotorParams(slot.kind);
      if (options.motor_torque_limit == SemiQuadMotorTorqueLimit::kNone)
        params.motor_torque_limit_N_m = std::numeric_limits<double>::infinity();
      auto* motor = builder.AddNamedSystem(std::string("motor_") + slot.joint,
                                           std::make_unique<DcMotor>(DcMotorCommand::kTorque, params));
      builder.Connect(split->output_port(i), motor->command_input_port());
      builder.Connect(motor->joint_torque_output_port(), join->input_port(i));
    }
    builder.Connect(join->output_port(), plant_->torque_input_port());
  }
  diagram_ = builder.Build("semiquad_walker");
}

void SemiQuadWalker::SetStateOnConstraint(Context* root, int phase, double theta,
                                          double theta_dot) const {
  const models::SemiQuadGaitPhase& data = models::GetSemiQuadGaitPhase(phase);  // throws
  Eigen::VectorXd q, dq;
  MakeSemiQuadPhaseConstraint(data).CalcConfiguration(theta, &q, &dq, nullptr);
  plant_->SetState(root, static_cast<SemiQuadWalkerMode>(phase - 1), q, dq * theta_dot);
}

}  // namespace poincare::diagrams
