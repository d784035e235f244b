#include "poincare/systems/virtual_constraint_controller.h"

#include <cmath>
#include <string>
#include <utility>

#include <Eigen/Dense>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/systems/context_lookup.h"

namespace poincare {
namespace {

constexpr const char* kCtor = "VirtualConstraintController::VirtualConstraintController()";

Eigen::VectorXd GainVector(const char* name, const Eigen::VectorXd& given, double fallback,
                           int size) {
  Eigen::VectorXd gain = given.size() == 0 ? Eigen::VectorXd::Constant(size, fallback) : given;
  POINCARE_THROW_UNLESS(gain.size() == size, kCtor, ": ", name, " has dim ", gain.size(),
                        "; expected n - 1 = ", size, " (one gain per constrained coordinate) "
                        "or empty for the scalar default.");
  POINCARE_THROW_UNLESS(gain.allFinite(), kCtor, ": ", name, " is not finite.");
  return gain;
}

}  // namespace

VirtualConstraintController::VirtualConstraintController(std::vector<VirtualConstraint> phases,
                                                         ManipulatorDynamics plant,
                                                         VirtualConstraintControllerOptions options)
    : phases_(std::move(phases)),
      plant_(std::move(plant)),
      law_(options.law),
      phase_source_(options.phase_source),
      theta_references_(std::move(options.theta_references)),
      feedforward_(std::move(options.feedforward)) {
  POINCARE_THROW_UNLESS(!phases_.empty(), kCtor, ": no phase; give one VirtualConstraint per "
                        "phase.");
  n_ = plant_.num_positions;
  POINCARE_THROW_UNLESS(n_ >= 2 && plant_.actuation_matrix.rows() == n_, kCtor,
                        ": the plant has num_positions = ", n_, " and an actuation matrix with ",
                        plant_.actuation_matrix.rows(), " rows; expected n >= 2 rows.");
  m_ = plant_.num_actuators();
  POINCARE_THROW_UNLESS(m_ >= 1, kCtor, ": the plant has no actuator (B has no column).");
  if (law_ == VirtualConstraintControlLaw::kComputedTorque && !options.manipulator_terms_input) {
    std::string why;
    POINCARE_THROW_UNLESS(plant_.IsValid(&why), kCtor, ": computed torque needs M, C v and G: ",
                          why, " (or set manipulator_terms_input to read them from an input).");
  }
  for (std::size_t p = 0; p < phases_.size(); ++p) {
    POINCARE_THROW_UNLESS(phases_[p].num_positions() == n_, kCtor, ": phase ", p, " has ",
                          phases_[p].num_positions(), " coordinates; the plant has ", n_, ".");
    if (law_ != VirtualConstraintControlLaw::kComputedTorque) {
      const Eigen::MatrixXd SB = phases_[p].selection_matrix() * plant_.actuation_matrix;
      Eigen::FullPivLU<Eigen::MatrixXd> lu(SB);
      POINCARE_THROW_UNLESS(SB.rows() == SB.cols() && lu.isInvertible(), kCtor,
                            ": PID acts on each constrained coordinate with its own actuator, "
                            "but in phase ", p, " S B (", SB.rows(), " x ", SB.cols(),
                            ") is not invertible: some constrained coordinate has no actuator. "
                            "Use computed torque.");
      pid_maps_.push_back(lu.inverse());
    }
  }
  if (law_ == VirtualConstraintControlLaw::kPidOnTimeReference) {
    POINCARE_THROW_UNLESS(static_cast<int>(theta_references_.size()) == num_phases(), kCtor,
                          ": kPidOnTimeReference needs one theta reference per phase; got ",
                          theta_references_.size(), " for ", num_phases(), " phases.");
    for (std::size_t p = 0; p < theta_references_.size(); ++p)
      POINCARE_THROW_UNLESS(static_cast<bool>(theta_references_[p]), kCtor,
                            ": the theta reference of phase ", p, " is empty.");
    POINCARE_THROW_UNLESS(feedforward_.empty() || static_cast<int>(feedforward_.size()) == num_phases(),
                          kCtor, ": ", feedforward_.size(), " feedforward torques for ",
                          num_phases(), " phases; give one per phase or none.");
  }
  const int k = n_ - 1;
  const Eigen::VectorXd kp = GainVector("kp", options.kp, options.kp_default, k);
  const Eigen::VectorXd kd = GainVector("kd", options.kd, options.kd_default, k);
  const Eigen::VectorXd ki = GainVector("ki", options.ki, options.ki_default, k);

  std::vector<std::string> names;
  for (int i = 0; i < k; ++i) names.push_back("integral_y" + std::to_string(i));
  DeclareContinuousState(Eigen::VectorXd::Zero(k), std::move(names));
  DeclareNumericParameter("kp", kp);
  DeclareNumericParameter("kd", kd);
  DeclareNumericParameter("ki", ki);
  DeclareVectorInputPort("state", 2 * n_);
  Prerequisites depends = Prerequisites::Of({Source::kContinuousState, Source::kParameters})
                              .AndInput(0);
  if (phase_source_ == VirtualConstraintPhaseSource::kInputPort) {
    DeclareVectorInputPort("phase", 1);
    depends.AndInput(1);
    POINCARE_THROW_UNLESS(options.transitions.empty(), kCtor,
                          ": transitions were given but the phase comes from the input port; "
                          "use VirtualConstraintPhaseSource::kOwnLogic for own transitions.");
  } else {
    POINCARE_THROW_UNLESS(options.initial_phase >= 0 && options.initial_phase < num_phases(),
                          kCtor, ": initial_phase = ", options.initial_phase,
                          "; expected 0 .. ", num_phases() - 1, ".");
    DeclareDiscreteState(Eigen::VectorXd::Constant(1, options.initial_phase));
    depends.And(Source::kDiscreteState);
  }
  if (phase_source_ == VirtualConstraintPhaseSource::kInputPort &&
      options.restart_integral_on_input_phase_change) {
    integral_origin_group_ = DeclareDiscreteState(Eigen::VectorXd::Constant(1 + k, -1.0));
    depends.And(Source::kDiscreteState);
    DeclarePerStepUpdate([this, k](LeafContext* context) {
      const double phase = get_input_port(1).Eval(*context)[0];
      if (context->get_discrete_state(integral_origin_group_)[0] == phase) return;
      Eigen::VectorXd origin(1 + k);
      origin << phase, context->get_continuous_state();
      context->SetDiscreteState(integral_origin_group_, origin);
    });
  }
  if (law_ == VirtualConstraintControlLaw::kPidOnTimeReference) {
    phase_time_port_ = DeclareVectorInputPort("phase_time", 1).get_index();
    depends.AndInput(phase_time_port_);
  }
  Prerequisites torque_depends = depends;
  if (options.manipulator_terms_input) {
    POINCARE_THROW_UNLESS(law_ == VirtualConstraintControlLaw::kComputedTorque, kCtor,
                          ": manipulator_terms_input is set but only computed torque reads M, "
                          "C v and G; unset it for the PID laws.");
    terms_port_ = DeclareAbstractInputPort("manipulator_terms", ManipulatorTerms{}).get_index();
    torque_depends.AndInput(terms_port_);
  }

  DeclareVectorOutputPort(
      "torque", m_,
      [this](const LeafContext& context, Eigen::VectorXd* u) {
        const Eigen::VectorXd& x = get_input_port(0).Eval(context);
        const int phase = ReadPhase(context);
        const double phase_time = ReadPhaseTime(context);
        const Eigen::VectorXd integral = ReadIntegral(context);
        const Eigen::VectorXd& kp = context.get_numeric_parameter(0);
        const Eigen::VectorXd& kd = context.get_numeric_parameter(1);
        const Eigen::VectorXd& ki = context.get_numeric_parameter(2);
        if (terms_port_ < 0) {
          CalcTorque(phase, phase_time, x.head(n_), x.tail(n_), integral, kp, kd, ki, u);
          return;
        }
        const ManipulatorTerms& terms = get_input_port(terms_port_).Eval<ManipulatorTerms>(context);
        POINCARE_THROW_UNLESS(terms.num_positions() == n_ && terms.mass_matrix.cols() == n_ &&
                                  terms.bias_term.size() == n_ && terms.gravity_term.size() == n_,
                              "VirtualConstraintController: system '", GetPathName(),
                              "': the manipulator_terms input has M ", terms.mass_matrix.rows(),
                              " x ", terms.mass_matrix.cols(), ", C v of dim ",
                              terms.bias_term.size(), " and G of dim ", terms.gravity_term.size(),
                              "; expected n = ", n_, " (connect the plant's manipulator_terms "
                              "output).");
        CalcTorqueFromTerms(phase, phase_time, x.head(n_), x.tail(n_), integral, kp, kd, ki,
                            &terms, u);
      },
      torque_depends);
  DeclareVectorOutputPort(
      "output", 2 * k,
      [this, k](const LeafContext& context, Eigen::VectorXd* out) {
        const Eigen::VectorXd& x = get_input_port(0).Eval(context);
        Eigen::VectorXd y, ydot;
        phases_[ReadPhase(context)].CalcOutput(x.head(n_), x.tail(n_), &y, &ydot);
        out->resize(2 * k);
        out->head(k) = y;
        out->tail(k) = ydot;
      },
      depends);
  Prerequisites phase_depends = phase_source_ == VirtualConstraintPhaseSource::kInputPort
                                    ? Prerequisites().AndInput(1)
                                    : Prerequisites::Of({Source::kDiscreteState});
  DeclareVectorOutputPort(
      "phase", 1,
      [this](const LeafContext& context, Eigen::VectorXd* out) {
        *out = Eigen::VectorXd::Constant(1, ReadPhase(context));
      },
      phase_depends);
  DeclareVectorOutputPort(
      "reference", 2 * k,
      [this, k](const LeafContext& context, Eigen::VectorXd* out) {
        const Eigen::VectorXd& x = get_input_port(0).Eval(context);
        Eigen::VectorXd q_ref, v_ref;
        CalcReference(ReadPhase(context), ReadPhaseTime(context), x.head(n_), x.tail(n_), &q_ref,
                      &v_ref);
        out->resize(2 * k);
        *out << q_ref, v_ref;
      },
      depends);

  for (const VirtualConstraintTransition& t : options.transitions) {
    POINCARE_THROW_UNLESS(t.from_phase >= 0 && t.from_phase < num_phases() && t.to_phase >= 0 &&
                              t.to_phase < num_phases(),
                          kCtor, ": transition '", t.name, "' goes from phase ", t.from_phase,
                          " to phase ", t.to_phase, "; the phases are 0 .. ", num_phases() - 1,
                          ".");
    POINCARE_THROW_UNLESS(static_cast<bool>(t.switching_function), kCtor, ": transition '",
                          t.name, "' has no switching_function.");
    const double inactive = t.direction == CrossingDirection::kRising ? -1.0 : 1.0;
    DeclareGuard(
        t.name, t.direction,
        [this, t, inactive](const LeafContext& context) {
          if (ReadPhase(context) != t.from_phase) return inactive;
          const Eigen::VectorXd& x = get_input_port(0).Eval(context);
          return t.switching_function(x.head(n_), x.tail(n_));
        },
        [t](LeafContext* context) {
          context->SetDiscreteState(0, Eigen::VectorXd::Constant(1, t.to_phase));
          if (t.reset_integral) context->GetMutableContinuousState().setZero();
        });
  }
}

const InputPort& VirtualConstraintController::phase_input_port() const {
  POINCARE_THROW_UNLESS(phase_source_ == VirtualConstraintPhaseSource::kInputPort,
                        "VirtualConstraintController::phase_input_port(): system '",
                        GetPathName(), "' keeps its own phase (kOwnLogic) and has no 'phase' "
                        "input.");
  return get_input_port(1);
}

const InputPort& VirtualConstraintController::manipulator_terms_input_port() const {
  POINCARE_THROW_UNLESS(terms_port_ >= 0,
                        "VirtualConstraintController::manipulator_terms_input_port(): system '",
                        GetPathName(), "' calls the plant's M, C v and G functions and has no "
                        "'manipulator_terms' input (set "
                        "VirtualConstraintControllerOptions::manipulator_terms_input).");
  return get_input_port(terms_port_);
}

const InputPort& VirtualConstraintController::phase_time_input_port() const {
  POINCARE_THROW_UNLESS(phase_time_port_ >= 0,
                        "VirtualConstraintController::phase_time_input_port(): system '",
                        GetPathName(), "' does not track references in time and has no "
                        "'phase_time' input (only kPidOnTimeReference has).");
  return get_input_port(phase_time_port_);
}

Eigen::VectorXd VirtualConstraintController::ReadIntegral(const LeafContext& context) const {
  if (integral_origin_group_ < 0) return context.get_continuous_state();
  const Eigen::VectorXd& origin = context.get_discrete_state(integral_origin_group_);
  if (origin[0] < 0.0) return context.get_continuous_state();  // before the first update
  return context.get_continuous_state() - origin.tail(origin.size() - 1);
}

double VirtualConstraintController::ReadPhaseTime(const LeafContext& context) const {
  return phase_time_port_ >= 0 ? get_input_port(phase_time_port_).Eval(context)[0] : 0.0;
}

void VirtualConstraintController::CalcReference(int phase, double phase_time_sec,
                                                const Eigen::Ref<const Eigen::VectorXd>& q,
                                                const Eigen::Ref<const Eigen::VectorXd>& v,
                                                Eigen::VectorXd* q_ref,
                                                Eigen::VectorXd* v_ref) const {
  const VirtualConstraint& c = phases_.at(phase);
  double theta = 0.0, theta_dot = 0.0;
  if (law_ == VirtualConstraintControlLaw::kPidOnTimeReference) {
    theta_references_[phase](phase_time_sec, &theta, &theta_dot);
  } else {
    theta = c.theta_coefficients().dot(q);
    theta_dot = c.theta_coefficients().dot(v);
  }
  Eigen::VectorXd dphi;
  c.CalcConstraint(theta, q_ref, &dphi, nullptr);
  *v_ref = dphi * theta_dot;
}

int VirtualConstraintController::ReadPhase(const LeafContext& context) const {
  double value = 0.0;
  if (phase_source_ == VirtualConstraintPhaseSource::kInputPort) {
    value = get_input_port(1).Eval(context)[0];
  } else {
    value = context.get_discrete_state(0)[0];
  }
  const double rounded = std::round(value);
  POINCARE_THROW_UNLESS(std::isfinite(value) && rounded >= 0 && rounded < num_phases(),
                        "VirtualConstraintController: system '", GetPathName(),
                        "' has phase value ", value, "; expected an index 0 .. ",
                        num_phases() - 1, ".");
  return static_cast<int>(rounded);
}

int VirtualConstraintController::GetPhase(const Context& context) const {
  return ReadPhase(internal::FindLeafContext(*this, context,
                                             "VirtualConstraintController::GetPhase()"));
}

void VirtualConstraintController::SetPhase(Context* context, int phase) const {
  const char* fn = "VirtualConstraintController::SetPhase()";
  POINCARE_THROW_UNLESS(phase_source_ == VirtualConstraintPhaseSource::kOwnLogic, fn,
                        ": system '", GetPathName(),
                        "' reads its phase from its 'phase' input; set that instead.");
  POINCARE_THROW_UNLESS(phase >= 0 && phase < num_phases(), fn, ": phase ", phase,
                        " does not exist; expected 0 .. ", num_phases() - 1, ".");
  internal::FindMutableLeafContext(*this, context, fn)
      .SetDiscreteState(0, Eigen::VectorXd::Constant(1, phase));
}

void VirtualConstraintController::CalcTorque(int phase, double phase_time_sec,
                                             const Eigen::Ref<const Eigen::VectorXd>& q,
                                             const Eigen::Ref<const Eigen::VectorXd>& v,
                                             const Eigen::Ref<const Eigen::VectorXd>& integral,
                                             const Eigen::VectorXd& kp, const Eigen::VectorXd& kd,
                                             const Eigen::VectorXd& ki, Eigen::VectorXd* u) const {
  CalcTorqueFromTerms(phase, phase_time_sec, q, v, integral, kp, kd, ki, nullptr, u);
}

void VirtualConstraintController::CalcTorqueFromTerms(
    int phase, double phase_time_sec, const Eigen::Ref<const Eigen::VectorXd>& q,
    const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& integral,
    const Eigen::VectorXd& kp, const Eigen::VectorXd& kd, const Eigen::VectorXd& ki,
    const ManipulatorTerms* terms, Eigen::VectorXd* u) const {
  const VirtualConstraint& c = phases_.at(phase);
  if (law_ == VirtualConstraintControlLaw::kPidOnTimeReference) {
    Eigen::VectorXd q_ref, v_ref;
    CalcReference(phase, phase_time_sec, q, v, &q_ref, &v_ref);
    const Eigen::MatrixXd& S = c.selection_matrix();
    const Eigen::VectorXd e = S * q - q_ref;
    const Eigen::VectorXd edot = S * v - v_ref;
    *u = -(pid_maps_[phase] *
           (kp.cwiseProduct(e) + kd.cwiseProduct(edot) + ki.cwiseProduct(integral)));
    if (!feedforward_.empty() && feedforward_[phase]) {
      Eigen::VectorXd u_ff;
      feedforward_[phase](phase_time_sec, &u_ff);
      *u += u_ff;
    }
    return;
  }
  const Eigen::VectorXd& cv = c.theta_coefficients();
  const double theta = cv.dot(q);
  const double theta_dot = cv.dot(v);
  Eigen::VectorXd phi, dphi, ddphi;
  c.CalcConstraint(theta, &phi, &dphi, &ddphi);
  const Eigen::MatrixXd& S = c.selection_matrix();
  const Eigen::VectorXd y = S * q - phi;
  const Eigen::VectorXd ydot = S * v - dphi * theta_dot;
  const Eigen::VectorXd pid = kp.cwiseProduct(y) + kd.cwiseProduct(ydot) + ki.cwiseProduct(integral);
  if (law_ == VirtualConstraintControlLaw::kPid) {
    *u = -(pid_maps_[phase] * pid);
    return;
  }
  ManipulatorTerms own;  // from the plant's functions when no terms are given
  if (terms == nullptr) {
    std::string why;
    POINCARE_THROW_UNLESS(plant_.IsValid(&why), "VirtualConstraintController::CalcTorque(): "
                          "system '", GetPathName(), "' reads M, C v and G from its "
                          "manipulator_terms input, and its ManipulatorDynamics cannot compute "
                          "them without a context: ", why);
    plant_.calc_mass_matrix(q, &own.mass_matrix);
    plant_.calc_bias_term(q, v, &own.bias_term);
    plant_.calc_gravity_term(q, &own.gravity_term);
    own.mass_matrix_ldlt.compute(own.mass_matrix);
    terms = &own;
  }
  const Eigen::LDLT<Eigen::MatrixXd>& M_ldlt = terms->mass_matrix_ldlt;
  const Eigen::MatrixXd J = S - dphi * cv.transpose();
  const Eigen::MatrixXd N = J * M_ldlt.solve(plant_.actuation_matrix);
  const Eigen::VectorXd R =
      -J * M_ldlt.solve(terms->bias_term + terms->gravity_term) - ddphi * theta_dot * theta_dot;
  const Eigen::VectorXd w = -pid;  // the desired y''
  *u = N.completeOrthogonalDecomposition().solve(w - R);
}

void VirtualConstraintController::DoCalcTimeDerivatives(const LeafContext& context,
                                                        DerivativeOutput* derivatives) const {
  const Eigen::VectorXd& x = get_input_port(0).Eval(context);
  const int phase = ReadPhase(context);
  if (law_ == VirtualConstraintControlLaw::kPidOnTimeReference) {
    Eigen::VectorXd q_ref, v_ref;
    CalcReference(phase, ReadPhaseTime(context), x.head(n_), x.tail(n_), &q_ref, &v_ref);
    *derivatives = phases_[phase].selection_matrix() * x.head(n_) - q_ref;
    return;
  }
  Eigen::VectorXd y;
  phases_[phase].CalcOutput(x.head(n_), x.tail(n_), &y, nullptr);
  *derivatives = y;
}

}  // namespace poincare
