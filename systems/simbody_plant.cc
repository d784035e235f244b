#include "poincare/systems/simbody_plant.h"

#include <cmath>
#include <memory>
#include <utility>

#include <Eigen/Cholesky>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/system_names.h"
#include "poincare/systems/context_lookup.h"

namespace poincare {

namespace {

bool Contains(const std::vector<std::string>& names, const std::string& name) {
  for (const std::string& n : names)
    if (n == name) return true;
  return false;
}

std::vector<std::string> StateNames(const MultibodyModel& model) {
  std::vector<std::string> names = model.position_names();
  for (const std::string& v : model.velocity_names())
    names.push_back(Contains(model.position_names(), v) ? v + "_dot" : v);
  return names;
}

const std::vector<std::string> kXyz = {"x", "y", "z"};

}  // namespace

// The per-context scratch of a SimbodyPlant (in a ContextWorkspace: made on first use, never
// copied): the model's workspace and the buffers of the forward dynamics. It holds no value
// of the context.
struct SimbodyPlant::Scratch {
  explicit Scratch(const MultibodyModel& model)
      : workspace(model.MakeWorkspace()),
        tau(model.num_velocities()),
        bias(model.num_velocities()),
        zero(Eigen::VectorXd::Zero(model.num_velocities())) {}
  std::unique_ptr<MultibodyWorkspace> workspace;
  Eigen::VectorXd tau;
  Eigen::VectorXd bias;
  Eigen::VectorXd zero;
  Eigen::MatrixXd M;
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
};

SimbodyPlant::SimbodyPlant(MultibodyModel model, SimbodyPlantOptions options)
    : model_(std::move(model)), nq_(model_.num_positions()), nv_(model_.num_velocities()) {
  const char* fn = "SimbodyPlant::SimbodyPlant()";
  // Actuation: validate here so that the message names the plant's option.
  for (size_t k = 0; k < options.actuated_joints.size(); ++k) {
    const std::string& joint = options.actuated_joints[k];
    FindJointVelocityIndex(joint, fn, "actuated joint");
    for (size_t j = 0; j < k; ++j)
      POINCARE_THROW_UNLESS(options.actuated_joints[j] != joint, fn, ": the actuated joint '",
                            joint, "' of model '", model_.name(), "' is listed twice (elements ",
                            j, " and ", k, " of actuated_joints); list each joint once.");
  }
  actuated_joints_ = options.actuated_joints;
  for (const std::string& joint : actuated_joints_)
    actuated_v_index_.push_back(model_.GetJointVelocityIndex(joint));
  B_ = Eigen::MatrixXd::Zero(nv_, num_actuators());
  for (int k = 0; k < num_actuators(); ++k) B_(actuated_v_index_[k], k) = 1.0;

  DeclareContinuousState(Eigen::VectorXd::Zero(nq_ + nv_), StateNames(model_));
  scratch_ = DeclareScratchEntry(
      "simbody_workspace",
      ContextWorkspace<Scratch>([this] { return std::make_unique<Scratch>(model_); }));
  DeclareNumericParameter("reflected_rotor_inertia", Eigen::VectorXd::Zero(nv_));

  if (num_actuators() > 0)
    actuation_port_ =
        DeclareVectorInputPort("actuation", num_actuators(), actuated_joints_).get_index();
  if (options.declare_applied_generalized_force_input)
    applied_port_ = DeclareVectorInputPort("applied_generalized_force", nv_,
                                           model_.velocity_names())
                        .get_index();

  Prerequisites dynamics_prerequisites =
      Prerequisites::Of({Source::kContinuousState, Source::kParameters});
  if (actuation_port_ >= 0) dynamics_prerequisites.AndInput(actuation_port_);
  if (applied_port_ >= 0) dynamics_prerequisites.AndInput(applied_port_);
  forward_dynamics_cache_ = DeclareVectorCacheEntry(
      "forward_dynamics", nv_,
      [this](const LeafContext& context, Eigen::VectorXd* vdot) {
        CalcForwardDynamicsValue(context, vdot);
      },
      dynamics_prerequisites);

  DeclareStateOutputPort("state", 0, nq_ + nv_, StateNames(model_));
  DeclareStateOutputPort("q", 0, nq_, model_.position_names());
  DeclareStateOutputPort("v", nq_, nv_, model_.velocity_names());
  DeclareVectorOutputPort(
      "generalized_acceleration", nv_,
      [this](const LeafContext& context, Eigen::VectorXd* vdot) {
        *vdot = EvalCacheVector(context, forward_dynamics_cache_);
      },
      Prerequisites().AndCacheEntry(forward_dynamics_cache_), model_.velocity_names());
  DeclareVectorOutputPort(
      "base_reaction_force", 3,
      [this](const LeafContext& context, Eigen::VectorXd* f) {
        Eigen::Vector3d f_W;
        CalcBaseReactionForce(context, &f_W);
        *f = f_W;
      },
      Prerequisites::Of({Source::kContinuousState}).AndCacheEntry(forward_dynamics_cache_), kXyz);
  DeclareAbstractOutputPort<ManipulatorTerms>(
      "manipulator_terms", ManipulatorTerms{},
      [this](const LeafContext& context, ManipulatorTerms* terms) {
        POINCARE_THROW_UNLESS(nq_ == nv_, "SimbodyPlant: the manipulator_terms output of plant '",
                              GetPathName(), "': the model has ", nq_, " positions and ", nv_,
                              " velocities; M, C v, G in the form M v' + C v + G = tau need "
                              "nq = nv (no 3-D floating base).");
        const auto& x = context.get_continuous_state();
        const Eigen::VectorXd& r =
            context.get_numeric_parameter(reflected_rotor_inertia_parameter_index());
        CalcManipulatorTerms(model_, GetWorkspace(context), x.head(nq_), x.tail(nv_), &r, terms);
      },
      Prerequisites::Of({Source::kContinuousState, Source::kParameters}));

  for (const SimbodyPlantPoint& point : options.points)
    AddPointOutput(point.name, point.link, point.p_LoP_L);
  for (const SimbodyPlantReflectedInertia& r : options.reflected_rotor_inertias)
    AddReflectedRotorInertia(r.joint, r.reflected_inertia);
}

SimbodyPlant::~SimbodyPlant() = default;

// ---------------------------------------------------------------------------------------
// Declarations.

void SimbodyPlant::ThrowIfContextMade(const char* function) const {
  POINCARE_THROW_UNLESS(!context_made_.load(), function, ": plant '", GetPathName(),
                        "' already made a context; declare points, reflected inertias and "
                        "defaults before the first context (and before adding the plant to a "
                        "DiagramBuilder).");
}

int SimbodyPlant::FindJointVelocityIndex(const std::string& joint, const char* function,
                                         const char* what) const {
  POINCARE_THROW_UNLESS(Contains(model_.joint_names(), joint), function, ": ", what, " '", joint,
                        "': model '", model_.name(),
                        "' has no joint with a coordinate of this name; its joints with a "
                        "coordinate are ",
                        QuoteNames(model_.joint_names()), ".");
  return model_.GetJointVelocityIndex(joint);
}

int SimbodyPlant::AddPointOutput(const std::string& name, const std::string& link,
                                 const Eigen::Vector3d& p_LoP_L) {
  const char* fn = "SimbodyPlant::AddPointOutput()";
  ThrowIfContextMade(fn);
  POINCARE_THROW_UNLESS(!name.empty(), fn, ": plant '", GetPathName(), "': the point on link '",
                        link, "' has an empty name; give it a name for its output ports.");
  for (const SimbodyPlantPoint& p : points_)
    POINCARE_THROW_UNLESS(p.name != name, fn, ": plant '", GetPathName(), "' already has a point '",
                          name, "' (on link '", p.link, "'); give each point its own name.");
  POINCARE_THROW_UNLESS(Contains(model_.link_names(), link), fn, ": point '", name,
                        "': model '", model_.name(), "' has no link '", link, "'; its links are ",
                        QuoteNames(model_.link_names()), ".");
  POINCARE_THROW_UNLESS(p_LoP_L.allFinite(), fn, ": point '", name, "' on link '", link,
                        "' has the offset (", p_LoP_L.x(), ", ", p_LoP_L.y(), ", ", p_LoP_L.z(),
                        ") m; expected finite numbers.");
  points_.push_back({name, link, p_LoP_L});
  const SimbodyPlantPoint& point = points_.back();
  const int position_port =
      DeclareVectorOutputPort(
          name + "_position", 3,
          [this, point](const LeafContext& context, Eigen::VectorXd* p) {
            Eigen::Vector3d p_WoP_W;
            model_.CalcPointPositionInWorld(GetWorkspace(context),
                                            context.get_continuous_state().head(nq_), point.link,
                                            point.p_LoP_L, &p_WoP_W);
            *p = p_WoP_W;
          },
          Prerequisites::Of({Source::kContinuousState}), kXyz)
          .get_index();
  DeclareVectorOutputPort(
      name + "_velocity", 3,
      [this, point](const LeafContext& context, Eigen::VectorXd* v) {
        const auto& x = context.get_continuous_state();
        Eigen::Vector3d v_WP_W;
        model_.CalcPointVelocityInWorld(GetWorkspace(context), x.head(nq_), x.tail(nv_),
                                        point.link, point.p_LoP_L, &v_WP_W);
        *v = v_WP_W;
      },
      Prerequisites::Of({Source::kContinuousState}), kXyz);
  point_output_.push_back(position_port);
  return position_port;
}

void SimbodyPlant::AddReflectedRotorInertia(const std::string& joint, double reflected_inertia) {
  const char* fn = "SimbodyPlant::AddReflectedRotorInertia()";
  ThrowIfContextMade(fn);
  const int i = FindJointVelocityIndex(joint, fn, "joint");
  POINCARE_THROW_UNLESS(std::isfinite(reflected_inertia) && reflected_inertia >= 0.0, fn,
                        ": joint '", joint, "' of plant '", GetPathName(),
                        "': the reflected inertia is ", reflected_inertia,
                        "; expected a finite n^2 J_m >= 0 [kg m^2].");
  Eigen::VectorXd r = default_reflected_rotor_inertia();
  r[i] += reflected_inertia;
  set_default_numeric_parameter(reflected_rotor_inertia_parameter_index(), r);
}

void SimbodyPlant::set_default_positions(const Eigen::Ref<const Eigen::VectorXd>& q) {
  const char* fn = "SimbodyPlant::set_default_positions()";
  ThrowIfContextMade(fn);
  POINCARE_THROW_UNLESS(q.size() == nq_ && q.allFinite(), fn, ": plant '", GetPathName(),
                        "': q has size ", q.size(), (q.allFinite() ? "" : " and is not finite"),
                        "; expected ", nq_, " finite elements (", QuoteNames(model_.position_names()),
                        ").");
  Eigen::VectorXd x = default_continuous_state();
  x.head(nq_) = q;
  set_default_continuous_state(x);
}

void SimbodyPlant::set_default_velocities(const Eigen::Ref<const Eigen::VectorXd>& v) {
  const char* fn = "SimbodyPlant::set_default_velocities()";
  ThrowIfContextMade(fn);
  POINCARE_THROW_UNLESS(v.size() == nv_ && v.allFinite(), fn, ": plant '", GetPathName(),
                        "': v has size ", v.size(), (v.allFinite() ? "" : " and is not finite"),
                        "; expected ", nv_, " finite elements (",
                        QuoteNames(model_.velocity_names()), ").");
  Eigen::VectorXd x = default_continuous_state();
  x.tail(nv_) = v;
  set_default_continuous_state(x);
}

void SimbodyPlant::AdjustDefaultContext(LeafContext*) const { context_made_.store(true); }

const Eigen::VectorXd& SimbodyPlant::default_reflected_rotor_inertia() const {
  return default_numeric_parameters()[reflected_rotor_inertia_parameter_index()];
}

// ---------------------------------------------------------------------------------------
// Ports.

const InputPort& SimbodyPlant::actuation_input_port() const {
  POINCARE_THROW_UNLESS(actuation_port_ >= 0, "SimbodyPlant::actuation_input_port(): plant '",
                        GetPathName(),
                        "' has no actuation input because it has no actuated joints; list them "
                        "in SimbodyPlantOptions::actuated_joints.");
  return get_input_port(actuation_port_);
}

const InputPort& SimbodyPlant::applied_generalized_force_input_port() const {
  POINCARE_THROW_UNLESS(applied_port_ >= 0,
                        "SimbodyPlant::applied_generalized_force_input_port(): plant '",
                        GetPathName(),
                        "' has no applied_generalized_force input; set "
                        "SimbodyPlantOptions::declare_applied_generalized_force_input.");
  return get_input_port(applied_port_);
}

const OutputPort& SimbodyPlant::GetPointPositionOutputPort(const std::string& point) const {
  std::vector<std::string> names;
  for (size_t k = 0; k < points_.size(); ++k) {
    if (points_[k].name == point) return get_output_port(point_output_[k]);
    names.push_back(points_[k].name);
  }
  internal::ThrowLogicError(internal::StrCat("SimbodyPlant::GetPoint...OutputPort(): plant '",
                                             GetPathName(), "' has no point '", point,
                                             "'; its points are ", QuoteNames(names),
                                             ". Declare it with AddPointOutput()."));
}

const OutputPort& SimbodyPlant::GetPointVelocityOutputPort(const std::string& point) const {
  return get_output_port(GetPointPositionOutputPort(point).get_index() + 1);
}

// ---------------------------------------------------------------------------------------
// State.

const LeafContext& SimbodyPlant::GetMyContext(const Context& context, const char* function) const {
  return internal::FindLeafContext(*this, context, function);
}

MultibodyWorkspace* SimbodyPlant::GetWorkspace(const LeafContext& context) const {
  return GetMutableScratch(context, scratch_).get().workspace.get();
}

Eigen::VectorXd SimbodyPlant::GetPositions(const Context& context) const {
  return GetMyContext(context, "SimbodyPlant::GetPositions()").get_continuous_state().head(nq_);
}

Eigen::VectorXd SimbodyPlant::GetVelocities(const Context& context) const {
  return GetMyContext(context, "SimbodyPlant::GetVelocities()").get_continuous_state().tail(nv_);
}

void SimbodyPlant::SetPositions(Context* context, const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const char* fn = "SimbodyPlant::SetPositions()";
  LeafContext& leaf = internal::FindMutableLeafContext(*this, context, fn);
  POINCARE_THROW_UNLESS(q.size() == nq_, fn, ": plant '", GetPathName(), "': q has size ",
                        q.size(), "; expected num_positions() = ", nq_, " (",
                        QuoteNames(model_.position_names()), ").");
  leaf.GetMutableContinuousState().head(nq_) = q;
}

void SimbodyPlant::SetVelocities(Context* context, const Eigen::Ref<const Eigen::VectorXd>& v) const {
  const char* fn = "SimbodyPlant::SetVelocities()";
  LeafContext& leaf = internal::FindMutableLeafContext(*this, context, fn);
  POINCARE_THROW_UNLESS(v.size() == nv_, fn, ": plant '", GetPathName(), "': v has size ",
                        v.size(), "; expected num_velocities() = ", nv_, " (",
                        QuoteNames(model_.velocity_names()), ").");
  leaf.GetMutableContinuousState().tail(nv_) = v;
}

// ---------------------------------------------------------------------------------------
// Dynamics.

void SimbodyPlant::CalcInputForce(const LeafContext& context, Eigen::VectorXd* tau) const {
  tau->setZero(nv_);
  if (actuation_port_ >= 0) {
    const Eigen::VectorXd& u = get_input_port(actuation_port_).Eval(context);
    for (int k = 0; k < num_actuators(); ++k) (*tau)[actuated_v_index_[k]] += u[k];
  }
  if (applied_port_ >= 0) {
    const InputPort& port = get_input_port(applied_port_);
    if (port.HasValue(context)) *tau += port.Eval(context);
  }
}

void SimbodyPlant::CalcForwardDynamicsValue(const LeafContext& context,
                                            Eigen::VectorXd* vdot) const {
  Scratch& b = GetMutableScratch(context, scratch_).get();
  CalcInputForce(context, &b.tau);
  const auto& x = context.get_continuous_state();
  const Eigen::VectorXd& r = context.get_numeric_parameter(reflected_rotor_inertia_parameter_index());
  if ((r.array() == 0.0).all()) {
    model_.CalcForwardDynamics(b.workspace.get(), x.head(nq_), x.tail(nv_), b.tau, vdot);
    return;
  }
  for (int i = 0; i < nv_; ++i)
    POINCARE_THROW_UNLESS(std::isfinite(r[i]) && r[i] >= 0.0,
                          "SimbodyPlant::EvalForwardDynamics(): plant '", GetPathName(),
                          "': element ", i, " ('", model_.velocity_names()[i],
                          "') of the parameter reflected_rotor_inertia is ", r[i],
                          "; expected a finite value >= 0 [kg m^2].");
  // (M + diag(r)) vdot = tau - (C v + G); the model's inverse dynamics at vdot = 0 is C v + G.
  model_.CalcMassMatrix(b.workspace.get(), x.head(nq_), &b.M);
  b.M.diagonal() += r;
  model_.CalcInverseDynamics(b.workspace.get(), x.head(nq_), x.tail(nv_), b.zero, &b.bias);
  b.ldlt.compute(b.M);
  b.tau -= b.bias;
  *vdot = b.ldlt.solve(b.tau);
}

void SimbodyPlant::DoCalcTimeDerivatives(const LeafContext& context,
                                         DerivativeOutput* derivatives) const {
  const Eigen::VectorXd& vdot = EvalCacheVector(context, forward_dynamics_cache_);
  const auto& x = context.get_continuous_state();
  if (nq_ == nv_) {
    derivatives->head(nq_) = x.tail(nv_);
  } else {
    Eigen::VectorXd qdot;
    model_.MapVelocityToQDot(GetWorkspace(context), x.head(nq_), x.tail(nv_), &qdot);
    derivatives->head(nq_) = qdot;
  }
  derivatives->tail(nv_) = vdot;
}

const Eigen::VectorXd& SimbodyPlant::EvalForwardDynamics(const Context& context) const {
  return EvalCacheVector(GetMyContext(context, "SimbodyPlant::EvalForwardDynamics()"),
                         forward_dynamics_cache_);
}

void SimbodyPlant::CalcGeneralizedForce(const Context& context, Eigen::VectorXd* tau) const {
  const char* fn = "SimbodyPlant::CalcGeneralizedForce()";
  CalcInputForce(GetMyContext(context, fn), tau);
}

void SimbodyPlant::CalcMassMatrix(const Context& context, Eigen::MatrixXd* M) const {
  const LeafContext& leaf = GetMyContext(context, "SimbodyPlant::CalcMassMatrix()");
  model_.CalcMassMatrix(GetWorkspace(leaf), leaf.get_continuous_state().head(nq_), M);
  M->diagonal() += leaf.get_numeric_parameter(reflected_rotor_inertia_parameter_index());
}

void SimbodyPlant::CalcBiasTerm(const Context& context, Eigen::VectorXd* Cv) const {
  const LeafContext& leaf = GetMyContext(context, "SimbodyPlant::CalcBiasTerm()");
  const auto& x = leaf.get_continuous_state();
  model_.CalcBiasTerm(GetWorkspace(leaf), x.head(nq_), x.tail(nv_), Cv);
}

void SimbodyPlant::CalcGravityTerm(const Context& context, Eigen::VectorXd* G) const {
  const LeafContext& leaf = GetMyContext(context, "SimbodyPlant::CalcGravityTerm()");
  model_.CalcGravityTerm(GetWorkspace(leaf), leaf.get_continuous_state().head(nq_), G);
}

double SimbodyPlant::CalcKineticEnergy(const Context& context) const {
  const LeafContext& leaf = GetMyContext(context, "SimbodyPlant::CalcKineticEnergy()");
  const auto& x = leaf.get_continuous_state();
  const Eigen::VectorXd& r = leaf.get_numeric_parameter(reflected_rotor_inertia_parameter_index());
  const auto v = x.tail(nv_);
  return model_.CalcKineticEnergy(GetWorkspace(leaf), x.head(nq_), v) +
         0.5 * v.dot(r.cwiseProduct(v));
}

double SimbodyPlant::CalcPotentialEnergy(const Context& context) const {
  const LeafContext& leaf = GetMyContext(context, "SimbodyPlant::CalcPotentialEnergy()");
  return model_.CalcPotentialEnergy(GetWorkspace(leaf), leaf.get_continuous_state().head(nq_));
}

void SimbodyPlant::CalcPointPositionInWorld(const Context& context, const std::string& link,
                                            const Eigen::Vector3d& p_LoP_L,
                                            Eigen::Vector3d* p_WoP_W) const {
  const LeafContext& leaf = GetMyContext(context, "SimbodyPlant::CalcPointPositionInWorld()");
  model_.CalcPointPositionInWorld(GetWorkspace(leaf), leaf.get_continuous_state().head(nq_), link,
                                  p_LoP_L, p_WoP_W);
}

void SimbodyPlant::CalcPointVelocityInWorld(const Context& context, const std::string& link,
                                            const Eigen::Vector3d& p_LoP_L,
                                            Eigen::Vector3d* v_WP_W) const {
  const LeafContext& leaf = GetMyContext(context, "SimbodyPlant::CalcPointVelocityInWorld()");
  const auto& x = leaf.get_continuous_state();
  model_.CalcPointVelocityInWorld(GetWorkspace(leaf), x.head(nq_), x.tail(nv_), link, p_LoP_L,
                                  v_WP_W);
}

void SimbodyPlant::CalcPointJacobian(const Context& context, const std::string& link,
                                     const Eigen::Vector3d& p_LoP_L, Eigen::MatrixXd* J_WP) const {
  const LeafContext& leaf = GetMyContext(context, "SimbodyPlant::CalcPointJacobian()");
  model_.CalcPointJacobian(GetWorkspace(leaf), leaf.get_continuous_state().head(nq_), link,
                           p_LoP_L, J_WP);
}

void SimbodyPlant::CalcCenterOfMassPositionInWorld(const Context& context,
                                                   Eigen::Vector3d* p_WoScm_W) const {
  const LeafContext& leaf =
      GetMyContext(context, "SimbodyPlant::CalcCenterOfMassPositionInWorld()");
  model_.CalcCenterOfMassPositionInWorld(GetWorkspace(leaf), leaf.get_continuous_state().head(nq_),
                                         p_WoScm_W);
}

void SimbodyPlant::CalcCenterOfMassVelocityInWorld(const Context& context,
                                                   Eigen::Vector3d* v_WScm_W) const {
  const LeafContext& leaf =
      GetMyContext(context, "SimbodyPlant::CalcCenterOfMassVelocityInWorld()");
  const auto& x = leaf.get_continuous_state();
  model_.CalcCenterOfMassVelocityInWorld(GetWorkspace(leaf), x.head(nq_), x.tail(nv_), v_WScm_W);
}

void SimbodyPlant::CalcBaseReactionForce(const Context& context, Eigen::Vector3d* f_W) const {
  const LeafContext& leaf = GetMyContext(context, "SimbodyPlant::CalcBaseReactionForce()");
  const Eigen::VectorXd& vdot = EvalCacheVector(leaf, forward_dynamics_cache_);
  const auto& x = leaf.get_continuous_state();
  model_.CalcBaseReactionForce(GetWorkspace(leaf), x.head(nq_), x.tail(nv_), vdot, f_W);
}

}  // namespace poincare
