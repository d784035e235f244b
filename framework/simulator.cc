#include "poincare/framework/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "poincare/framework/diagram.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"

namespace poincare {

const char* to_string(SimulatorStatus::Reason reason) {
  switch (reason) {
    case SimulatorStatus::Reason::kReachedEndTime:
      return "reached end time";
    case SimulatorStatus::Reason::kReachedGuard:
      return "reached guard";
    case SimulatorStatus::Reason::kPredicateSatisfied:
      return "predicate satisfied";
    case SimulatorStatus::Reason::kZeno:
      return "zeno";
    case SimulatorStatus::Reason::kNonFiniteState:
      return "non-finite state";
    case SimulatorStatus::Reason::kStepSizeTooSmall:
      return "step size too small";
    case SimulatorStatus::Reason::kMaxStepsExceeded:
      return "max steps exceeded";
  }
  return "unknown";
}

bool SimulatorOptions::IsValid(std::string* why) const {
  auto fail = [why](std::string message) {
    if (why != nullptr) *why = std::move(message);
    return false;
  };
  if (!(event_time_tolerance_sec > 0.0))
    return fail(internal::StrCat("SimulatorOptions::event_time_tolerance_sec must be > 0; it is ",
                                 event_time_tolerance_sec, "."));
  if (guard_samples_per_step < 0)
    return fail(internal::StrCat("SimulatorOptions::guard_samples_per_step must be >= 0; it is ",
                                 guard_samples_per_step, "."));
  if (!(guard_rearm_band >= 0.0))
    return fail(internal::StrCat("SimulatorOptions::guard_rearm_band must be >= 0; it is ",
                                 guard_rearm_band, "."));
  if (zeno_max_events < 2 || !(zeno_window_sec > 0.0))
    return fail(internal::StrCat("SimulatorOptions: need zeno_max_events >= 2 and "
                                 "zeno_window_sec > 0; they are ", zeno_max_events, " and ",
                                 zeno_window_sec, "."));
  if (max_steps < 1)
    return fail(internal::StrCat("SimulatorOptions::max_steps must be >= 1; it is ", max_steps,
                                 "."));
  if (!(log_period_sec >= 0.0))
    return fail(internal::StrCat("SimulatorOptions::log_period_sec must be >= 0; it is ",
                                 log_period_sec, "."));
  if (scheme == IntegrationScheme::kRungeKutta4 && !(integrator.fixed_step_sec > 0.0))
    return fail(internal::StrCat("SimulatorOptions::integrator.fixed_step_sec must be > 0 for "
                                 "RK4; it is ", integrator.fixed_step_sec, "."));
  if (scheme == IntegrationScheme::kDormandPrince &&
      !(integrator.relative_tolerance >= 0 && integrator.absolute_tolerance >= 0 &&
        integrator.relative_tolerance + integrator.absolute_tolerance > 0))
    return fail("SimulatorOptions::integrator tolerances must be >= 0 and not both zero.");
  return true;
}

Simulator::Simulator(const System& system, SimulatorOptions options)
    : Simulator(system, system.CreateDefaultContext(), options) {}

Simulator::Simulator(const System& system, std::unique_ptr<Context> context,
                     SimulatorOptions options)
    : system_(&system), context_(std::move(context)) {
  POINCARE_THROW_UNLESS(context_ != nullptr, "Simulator: the context is null.");
  system.ValidateContext(*context_, "Simulator::Simulator()");
  set_options(options);
  BuildSlots();
}

Simulator::~Simulator() = default;

void Simulator::set_options(const SimulatorOptions& options) {
  std::string why;
  POINCARE_THROW_UNLESS(options.IsValid(&why), "Simulator::set_options(): ", why);
  options_ = options;
  needs_initialize_ = true;
}

void Simulator::BuildSlots() {
  std::vector<const LeafSystem*> leaves;
  system_->GetLeafSystems(&leaves);
  for (int k = 0; k < static_cast<int>(leaves.size()); ++k) {
    for (int g = 0; g < leaves[k]->num_guards(); ++g) {
      const Guard& guard = leaves[k]->get_guard(g);
      GuardSlot slot;
      slot.guard = &guard;
      slot.leaf = k;
      slot.name = leaves[k]->GetPathName() + "/" + guard.get_name();
      slot.direction = guard.get_direction();
      slots_.push_back(std::move(slot));
    }
    for (int u = 0; u < static_cast<int>(leaves[k]->periodic_discrete_updates().size()); ++u)
      updates_.push_back({k, u, 0, 0.0});
  }
  num_system_slots_ = static_cast<int>(slots_.size());
}

int Simulator::AddWitness(std::string name, CrossingDirection direction,
                          std::function<double(const Context&)> function) {
  POINCARE_THROW_UNLESS(static_cast<bool>(function), "Simulator::AddWitness(): witness '", name,
                        "' has no function.");
  POINCARE_THROW_UNLESS(FindGuardSlot(name) < 0, "Simulator::AddWitness(): a guard or witness "
                        "named '", name, "' exists already.");
  GuardSlot slot;
  slot.name = std::move(name);
  slot.direction = direction;
  slot.witness = std::move(function);
  slots_.push_back(std::move(slot));
  needs_initialize_ = true;
  return static_cast<int>(slots_.size()) - 1;
}

int Simulator::FindGuardSlot(std::string_view guard) const {
  int found = -1;
  for (int k = 0; k < static_cast<int>(slots_.size()); ++k) {
    const std::string& full = slots_[k].name;
    const bool exact = full == guard;
    const bool suffix = full.size() > guard.size() &&
                        full.compare(full.size() - guard.size(), guard.size(), guard) == 0 &&
                        full[full.size() - guard.size() - 1] == '/';
    if (exact) return k;
    if (suffix) {
      if (found >= 0) return -2;  // ambiguous
      found = k;
    }
  }
  return found;
}

std::vector<std::string> Simulator::GetGuardNames() const {
  std::vector<std::string> names;
  for (const auto& slot : slots_) names.push_back(slot.name);
  return names;
}

void Simulator::StopAtGuard(std::string_view guard, int count, bool apply_reset) {
  const int slot = FindGuardSlot(guard);
  if (slot < 0) {
    std::string names;
    for (const auto& n : GetGuardNames()) names += (names.empty() ? "'" : ", '") + n + "'";
    internal::ThrowLogicError(internal::StrCat(
        "Simulator::StopAtGuard(): ", slot == -2 ? "more than one guard matches '" : "no guard matches '",
        guard, "'", slot == -2 ? "; give its system path too" : "", ". The guards are ",
        names.empty() ? std::string("(none)") : names, "."));
  }
  POINCARE_THROW_UNLESS(count >= 1, "Simulator::StopAtGuard(): count must be >= 1; it is ",
                        count, ".");
  stop_slot_ = slot;
  stop_target_ = slots_[slot].fired + count;
  stop_apply_reset_ = apply_reset;
}

void Simulator::ClearStopConditions() {
  stop_slot_ = -1;
  predicate_ = nullptr;
}

void Simulator::EnableStateLogging() {
  std::vector<const LeafSystem*> leaves;
  system_->GetLeafSystems(&leaves);
  std::vector<std::string> names;
  for (const LeafSystem* leaf : leaves)
    for (int i = 0; i < leaf->num_continuous_states(); ++i) {
      const std::string& n = leaf->continuous_state_names()[i];
      names.push_back(n.empty() ? internal::StrCat(leaf->GetPathName(), "/x", i)
                                : internal::StrCat(leaf->GetPathName(), "/", n));
    }
  state_log_ = SignalLog(std::move(names));
  log_state_ = true;
}

int Simulator::AddLoggedPort(const OutputPort& port) {
  const System& owner = port.get_system();
  const Context* context = nullptr;
  if (&owner == system_) {
    context = context_.get();
  } else {
    const auto* diagram = dynamic_cast<const Diagram*>(system_);
    POINCARE_THROW_UNLESS(diagram != nullptr, "Simulator::AddLoggedPort(): ",
                          port.GetDescription(), " is not a port of the simulated system '",
                          system_->GetPathName(), "'.");
    context = &diagram->GetSubsystemContext(owner, *context_);
  }
  std::vector<std::string> names;
  const std::string prefix = owner.GetPathName() + "/" + port.get_name();
  POINCARE_THROW_UNLESS(port.get_data_type() == PortDataType::kVector,
                        "Simulator::AddLoggedPort(): ", port.GetDescription(),
                        " is abstract; only vector ports can be logged.");
  for (int i = 0; i < port.size(); ++i)
    names.push_back(port.element_names().empty() ? prefix + "[" + std::to_string(i) + "]"
                                                 : prefix + "/" + port.element_names()[i]);
  port_logs_.push_back({&port, context, SignalLog(std::move(names))});
  return static_cast<int>(port_logs_.size()) - 1;
}

void Simulator::ClearLogs() {
  state_log_.Clear();
  for (auto& p : port_logs_) p.log.Clear();
  event_log_.Clear();
}

Simulator::Statistics Simulator::get_statistics() const {
  Statistics s = stats_;
  s.steps = base_steps_ + (integrator_ ? integrator_->num_steps() : 0);
  s.rejected_steps = base_rejected_ + (integrator_ ? integrator_->num_rejected_steps() : 0);
  s.derivative_evaluations =
      base_f_evals_ + (integrator_ ? integrator_->num_derivative_evaluations() : 0);
  return s;
}

double Simulator::EvaluateSlot(int k) {
  ++stats_.guard_evaluations;
  const GuardSlot& slot = slots_[k];
  if (slot.guard != nullptr) return slot.guard->Evaluate(context_->get_leaf_context(slot.leaf));
  return slot.witness(*context_);
}

void Simulator::EvaluateAllSlots(Eigen::VectorXd* values) {
  values->resize(static_cast<int>(slots_.size()));
  for (int k = 0; k < static_cast<int>(slots_.size()); ++k) (*values)[k] = EvaluateSlot(k);
}

bool Simulator::IsTriggered(int k, double before, double after) const {
  const bool falling = before > 0.0 && after <= 0.0;
  const bool rising = before < 0.0 && after >= 0.0;
  switch (slots_[k].direction) {
    case CrossingDirection::kRising:
      return rising;
    case CrossingDirection::kFalling:
      return falling;
    case CrossingDirection::kBoth:
      return rising || falling;
  }
  return false;
}

void Simulator::SetContextToDense(double t) {
  integrator_->Interpolate(t, &x_work_);
  context_->SetTime(t);
  context_->SetContinuousStateVector(x_work_);
}

void Simulator::Initialize() {
  if (integrator_) {
    base_steps_ += integrator_->num_steps();
    base_rejected_ += integrator_->num_rejected_steps();
    base_f_evals_ += integrator_->num_derivative_evaluations();
  }
  OdeFunction f = [this](double t, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
    context_->SetTime(t);
    context_->SetContinuousStateVector(x);
    system_->CalcTimeDerivatives(*context_, xdot);
  };
  integrator_ = Integrator::Make(options_.scheme, std::move(f), options_.integrator);
  const double t0 = context_->get_time();
  integrator_->Reset(t0, context_->CopyContinuousStateVector());
  std::vector<const LeafSystem*> leaves;
  system_->GetLeafSystems(&leaves);
  for (UpdateSlot& u : updates_) {
    const PeriodicDiscreteUpdate& p = leaves[u.leaf]->periodic_discrete_updates()[u.index];
    u.k = t0 <= p.offset_sec ? 0
                             : static_cast<long long>(std::ceil((t0 - p.offset_sec) / p.period_sec -
                                                                1e-12));
    u.next_time = p.offset_sec + u.k * p.period_sec;
    // An update already applied at this time (a re-initialization at the same instant)
    // is not applied again.
    if (std::abs(u.next_time - u.last_applied_time) <= 1e-12 * std::max(1.0, std::abs(t0))) {
      ++u.k;
      u.next_time = p.offset_sec + u.k * p.period_sec;
    }
  }
  EvaluateAllSlots(&g_prev_);
  for (auto& slot : slots_) slot.armed = true;
  recent_event_times_.clear();
  next_log_time_ = t0;
  needs_initialize_ = false;
  // Per-step updates (logging sinks) see the initial state once.
  if (t0 != last_per_step_time_) RunPerStepUpdates();
}

double Simulator::NextUpdateTime() const {
  double next = std::numeric_limits<double>::infinity();
  for (const UpdateSlot& u : updates_) next = std::min(next, u.next_time);
  return next;
}

bool Simulator::ApplyDueDiscreteUpdates(double t) {
  const double slack = 1e-12 * std::max(1.0, std::abs(t));
  std::vector<const LeafSystem*> leaves;
  system_->GetLeafSystems(&leaves);
  std::vector<std::pair<int, std::vector<Eigen::VectorXd>>> pending;
  for (UpdateSlot& u : updates_) {
    if (u.next_time > t + slack) continue;
    const LeafContext& leaf = context_->get_leaf_context(u.leaf);
    std::vector<Eigen::VectorXd> next = leaf.get_discrete_state_groups();
    leaves[u.leaf]->periodic_discrete_updates()[u.index].update(leaf, &next);
    pending.emplace_back(u.leaf, std::move(next));
    u.last_applied_time = u.next_time;
    const PeriodicDiscreteUpdate& p = leaves[u.leaf]->periodic_discrete_updates()[u.index];
    ++u.k;
    u.next_time = p.offset_sec + u.k * p.period_sec;
  }
  for (auto& [leaf_index, groups] : pending) {
    LeafContext& leaf = context_->GetMutableLeafContext(leaf_index);
    for (int g = 0; g < static_cast<int>(groups.size()); ++g) leaf.SetDiscreteState(g, groups[g]);
    ++stats_.discrete_updates;
  }
  return !pending.empty();
}

void Simulator::RunPerStepUpdates() {
  last_per_step_time_ = context_->get_time();
  for (int k = 0; k < context_->num_leaf_contexts(); ++k) {
    LeafContext& leaf = context_->GetMutableLeafContext(k);
    for (const auto& update : leaf.get_leaf_system().per_step_updates()) update(&leaf);
  }
}

void Simulator::SampleLogs(double t) {
  if (log_state_) state_log_.Add(t, context_->CopyContinuousStateVector());
  for (auto& p : port_logs_) p.log.Add(t, p.port->Eval(*p.context));
}

void Simulator::SampleLogsDense(double t0, double t1) {
  if (!log_state_ && port_logs_.empty()) return;
  if (options_.log_period_sec <= 0.0) {
    SampleLogs(t1);
    return;
  }
  const double period = options_.log_period_sec;
  bool moved = false;
  while (next_log_time_ <= t1) {
    if (next_log_time_ >= t0) {
      SetContextToDense(next_log_time_);
      SampleLogs(next_log_time_);
      moved = true;
    }
    next_log_time_ += period;
  }
  if (moved) {
    // Put the context back where the caller had it: at t1 (the step end, or an event
    // time inside the step).
    if (t1 == integrator_->time()) {
      context_->SetTime(t1);
      context_->SetContinuousStateVector(integrator_->state());
    } else {
      SetContextToDense(t1);
    }
  }
}

std::string Simulator::DescribeStateElement(int i) const {
  for (int k = context_->num_leaf_contexts() - 1; k >= 0; --k) {
    const int offset = context_->leaf_continuous_state_offset(k);
    const LeafContext& leaf = context_->get_leaf_context(k);
    if (i >= offset && i < offset + leaf.num_continuous_states()) {
      const std::string& name = leaf.get_leaf_system().continuous_state_names()[i - offset];
      return internal::StrCat("element ", i - offset, name.empty() ? "" : " ('" + name + "')",
                              " of the continuous state of system '",
                              leaf.get_leaf_system().GetPathName(), "'");
    }
  }
  return internal::StrCat("element ", i, " of the continuous state");
}

SimulatorStatus Simulator::MakeNonFiniteStatus(const char* what) {
  const Eigen::VectorXd x = context_->CopyContinuousStateVector();
  Eigen::VectorXd xdot(x.size());
  std::string where;
  int bad = -1;
  for (int i = 0; i < x.size() && bad < 0; ++i)
    if (!std::isfinite(x[i])) bad = i;
  if (bad >= 0) {
    where = internal::StrCat(DescribeStateElement(bad), " is ", x[bad]);
  } else {
    // Look for the non-finite derivative at the current time, then where the failed step
    // was heading (its stages reach up to its end time).
    const double t_now = context_->get_time();
    for (double t : {t_now, integrator_ ? integrator_->last_attempt_end_time() : t_now}) {
      context_->SetTime(t);
      system_->CalcTimeDerivatives(*context_, &xdot);
      for (int i = 0; i < xdot.size() && bad < 0; ++i)
        if (!std::isfinite(xdot[i])) bad = i;
      if (bad >= 0) {
        where = internal::StrCat("the time derivative of ", DescribeStateElement(bad), " is ",
                                 xdot[bad], " at t = ", FormatNumber(t), " s");
        break;
      }
    }
    context_->SetTime(t_now);
    if (bad < 0) where = "a stage of the integrator was not finite";
  }
  std::string system_path;
  if (bad >= 0)
    for (int k = 0; k < context_->num_leaf_contexts(); ++k) {
      const int offset = context_->leaf_continuous_state_offset(k);
      const LeafContext& leaf = context_->get_leaf_context(k);
      if (bad >= offset && bad < offset + leaf.num_continuous_states())
        system_path = leaf.get_leaf_system().GetPathName();
    }
  return SimulatorStatus(SimulatorStatus::Reason::kNonFiniteState, context_->get_time(),
                         internal::StrCat("Simulator::AdvanceTo(): ", what, " at t = ",
                                          FormatNumber(context_->get_time()), " s: ", where,
                                          ". The logs up to that time are kept."),
                         "", system_path);
}

SimulatorStatus Simulator::Finish(SimulatorStatus status) {
  // A run that stops early ends its periodic logs with the state where it stopped, so the
  // log always reaches the end of what was computed (a run that reaches its end time
  // keeps the period: the next AdvanceTo() continues it). A non-finite state is not
  // sampled: the ports' calculations may not accept it.
  using Reason = SimulatorStatus::Reason;
  if (options_.log_period_sec > 0.0 && status.reason() != Reason::kReachedEndTime &&
      status.reason() != Reason::kNonFiniteState) {
    const double t = context_->get_time();
    const auto ends_before = [t](const SignalLog& log) {
      return log.num_samples() == 0 || log.times().back() < t;
    };
    if (log_state_ && ends_before(state_log_))
      state_log_.Add(t, context_->CopyContinuousStateVector());
    for (auto& p : port_logs_)
      if (ends_before(p.log)) p.log.Add(t, p.port->Eval(*p.context));
  }
  last_status_ = status;
  return status;
}

double Simulator::IsolateCrossing(int k, double a, double b, double ga, double gb) {
  // Illinois (modified regula falsi) on g(t) along the dense output, keeping the
  // bracket: not crossed at a, crossed at b. Falls back to bisection when the bracket
  // stops halving.
  const double g_ref = ga;
  const double tol = options_.event_time_tolerance_sec;
  int side = 0;
  double fa = ga, fb = gb;
  double width_before = b - a;
  for (int iteration = 0; b - a > tol && iteration < 300; ++iteration) {
    double t = (fa != fb) ? b - fb * (b - a) / (fb - fa) : 0.5 * (a + b);
    if ((iteration % 4 == 3 && b - a > 0.5 * width_before) || !(t > a && t < b)) {
      t = 0.5 * (a + b);
    }
    if (iteration % 4 == 3) width_before = b - a;
    // Keep trial points off the ends so that the bracket can close to the tolerance.
    const double margin = 0.25 * std::min(tol, b - a);
    t = std::clamp(t, a + margin, b - margin);
    SetContextToDense(t);
    const double g = EvaluateSlot(k);
    if (IsTriggered(k, g_ref, g)) {
      b = t;
      fb = g;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = t;
      fa = g;
      if (side == +1) fb *= 0.5;
      side = +1;
    }
  }
  return b;
}

SimulatorStatus Simulator::AdvanceTo(double t_final_sec) {
  POINCARE_THROW_UNLESS(std::isfinite(t_final_sec), "Simulator::AdvanceTo(): the end time must "
                        "be finite; it is ", t_final_sec, ".");
  if (needs_initialize_) Initialize();
  POINCARE_THROW_UNLESS(t_final_sec >= context_->get_time(), "Simulator::AdvanceTo(): the end "
                        "time ", FormatNumber(t_final_sec), " s is before the current time ",
                        FormatNumber(context_->get_time()), " s.");
  if (!context_->CopyContinuousStateVector().allFinite())
    return Finish(MakeNonFiniteStatus("the initial state is not finite"));
  const int num_slots = static_cast<int>(slots_.size());
  const int samples = options_.guard_samples_per_step;
  long long steps_this_call = 0;
  if (log_state_ || !port_logs_.empty()) {
    if (options_.log_period_sec <= 0.0 || next_log_time_ <= context_->get_time()) {
      SampleLogs(context_->get_time());
      if (options_.log_period_sec > 0.0) next_log_time_ += options_.log_period_sec;
    }
  }
  for (;;) {
    const double t = context_->get_time();
    if (NextUpdateTime() <= t + 1e-12 * std::max(1.0, std::abs(t))) {
      ApplyDueDiscreteUpdates(t);
      integrator_->Reset(t, context_->CopyContinuousStateVector());
      EvaluateAllSlots(&g_prev_);
      RunPerStepUpdates();
      continue;
    }
    if (t >= t_final_sec) {
      return Finish(SimulatorStatus(
          SimulatorStatus::Reason::kReachedEndTime, t,
          internal::StrCat("Simulator::AdvanceTo(): reached the end time t = ", FormatNumber(t),
                           " s.")));
    }
    if (steps_this_call >= options_.max_steps) {
      return Finish(SimulatorStatus(
          SimulatorStatus::Reason::kMaxStepsExceeded, t,
          internal::StrCat("Simulator::AdvanceTo(): stopped after ", steps_this_call,
                           " steps (SimulatorOptions::max_steps) at t = ", FormatNumber(t),
                           " s; raise max_steps, or loosen the tolerances.")));
    }
    const double t_limit = std::min(t_final_sec, NextUpdateTime());
    const StepOutcome outcome = integrator_->Step(t_limit);
    ++steps_this_call;
    if (outcome != StepOutcome::kAccepted) {
      context_->SetTime(integrator_->time());
      context_->SetContinuousStateVector(integrator_->state());
      if (outcome == StepOutcome::kNonFiniteDerivative)
        return Finish(MakeNonFiniteStatus("the state or its derivative became non-finite"));
      return Finish(SimulatorStatus(
          SimulatorStatus::Reason::kStepSizeTooSmall, integrator_->time(),
          internal::StrCat("Simulator::AdvanceTo(): the integrator ", integrator_->name(),
                           " needed a step below min_step_sec = ",
                           FormatNumber(options_.integrator.min_step_sec), " s at t = ",
                           FormatNumber(integrator_->time()),
                           " s to meet its tolerance; the dynamics may be stiff or "
                           "discontinuous there (a missing guard?).")));
    }
    const double t0 = integrator_->previous_time();
    const double t1 = integrator_->time();

    // Scan the step for crossings.
    int triggered_interval = -1;
    double a = t0, b = t1;
    Eigen::VectorXd g_a = g_prev_;
    for (int m = 1; m <= samples + 1 && num_slots > 0; ++m) {
      const double s = m == samples + 1 ? t1 : t0 + (t1 - t0) * m / (samples + 1);
      if (m == samples + 1) {
        context_->SetTime(t1);
        context_->SetContinuousStateVector(integrator_->state());
      } else {
        SetContextToDense(s);
      }
      EvaluateAllSlots(&g_work_);
      bool any = false;
      for (int k = 0; k < num_slots; ++k)
        if (slots_[k].armed && IsTriggered(k, g_a[k], g_work_[k])) any = true;
      if (any) {
        triggered_interval = m;
        a = m == 1 ? t0 : t0 + (t1 - t0) * (m - 1) / (samples + 1);
        b = s;
        break;
      }
      for (int k = 0; k < num_slots; ++k)
        if (!slots_[k].armed && std::abs(g_work_[k]) > options_.guard_rearm_band)
          slots_[k].armed = true;
      g_a = g_work_;
    }

    if (triggered_interval < 0) {
      if (num_slots == 0) {
        context_->SetTime(t1);
        context_->SetContinuousStateVector(integrator_->state());
      }
      g_prev_ = g_work_;
      if (!integrator_->state().allFinite())
        return Finish(MakeNonFiniteStatus("the state became non-finite"));
      RunPerStepUpdates();
      SampleLogsDense(t0, t1);
      if (predicate_ && predicate_(*context_)) {
        return Finish(SimulatorStatus(
            SimulatorStatus::Reason::kPredicateSatisfied, t1,
            internal::StrCat("Simulator::AdvanceTo(): the stop predicate held at t = ",
                             FormatNumber(t1), " s.")));
      }
      continue;
    }

    // Isolate each crossing in [a, b]; fire the earliest group.
    std::vector<std::pair<double, int>> crossings;
    const Eigen::VectorXd g_b = g_work_;
    for (int k = 0; k < num_slots; ++k)
      if (slots_[k].armed && IsTriggered(k, g_a[k], g_b[k]))
        crossings.emplace_back(IsolateCrossing(k, a, b, g_a[k], g_b[k]), k);
    double t_min = std::numeric_limits<double>::infinity();
    for (const auto& c : crossings) t_min = std::min(t_min, c.first);
    double t_event = t_min;
    std::vector<int> firing;
    for (const auto& c : crossings)
      if (c.first <= t_min + options_.event_time_tolerance_sec) {
        firing.push_back(c.second);
        t_event = std::max(t_event, c.first);
      }
    std::sort(firing.begin(), firing.end());
    SetContextToDense(t_event);
    if (log_state_ || !port_logs_.empty()) {
      SampleLogsDense(t0, t_event);
      if (options_.log_period_sec <= 0.0) {
        // SampleLogsDense() sampled t_event; that is the "before" sample.
      }
    }
    bool stop = false;
    std::string stop_name;
    for (int k : firing) {
      GuardSlot& slot = slots_[k];
      EventRecord record;
      record.time_sec = t_event;
      record.state_before = context_->CopyContinuousStateVector();
      ++slot.fired;
      ++stats_.events;
      const bool is_stop = (k == stop_slot_ && slot.fired >= stop_target_);
      if (slot.guard != nullptr && !(is_stop && !stop_apply_reset_)) {
        slot.guard->ApplyReset(&context_->GetMutableLeafContext(slot.leaf));
      }
      record.state_after = context_->CopyContinuousStateVector();
      if (slot.guard != nullptr) {
        record.guard_name = slot.guard->get_name();
        record.system_path = slot.guard->get_system().GetPathName();
      } else {
        record.guard_name = slot.name;
      }
      if (options_.record_events) event_log_.Add(std::move(record));
      recent_event_times_.push_back(t_event);
      if (is_stop) {
        stop = true;
        stop_name = slot.name;
      }
    }
    integrator_->Reset(t_event, context_->CopyContinuousStateVector());
    EvaluateAllSlots(&g_prev_);
    // A reset that lands on the far side (or on the surface) cannot re-trigger the guard;
    // one that lands within the band on the pre-crossing side would fire it at once, so
    // the guard waits until it has left the band.
    for (int k : firing) {
      const double g = g_prev_[k];
      const bool pre_side = (g_a[k] > 0.0 && g > 0.0) || (g_a[k] < 0.0 && g < 0.0);
      if (slots_[k].guard != nullptr && pre_side && std::abs(g) <= options_.guard_rearm_band)
        slots_[k].armed = false;
    }
    RunPerStepUpdates();
    if (log_state_ || !port_logs_.empty()) {
      if (options_.log_period_sec <= 0.0) SampleLogs(t_event);
      next_log_time_ = std::max(next_log_time_, t_event);
    }
    while (!recent_event_times_.empty() &&
           recent_event_times_.front() < t_event - options_.zeno_window_sec)
      recent_event_times_.pop_front();
    // Events of one guard closer than a few time tolerances apart cannot be resolved.
    bool unresolvable = false;
    for (int k : firing) {
      if (slots_[k].fired >= 2 && t_event - slots_[k].last_fired_time <
                                      100.0 * options_.event_time_tolerance_sec)
        unresolvable = true;
      slots_[k].last_fired_time = t_event;
    }
    if (unresolvable ||
        static_cast<int>(recent_event_times_.size()) >= options_.zeno_max_events) {
      const GuardSlot& last = slots_[firing.back()];
      return Finish(SimulatorStatus(
          SimulatorStatus::Reason::kZeno, t_event,
          internal::StrCat("Simulator::AdvanceTo(): Zeno run stopped: ",
                           last.guard ? last.guard->GetDescription()
                                      : "witness '" + last.name + "'",
                           " and others fired ", recent_event_times_.size(), " events within ",
                           FormatNumber(options_.zeno_window_sec), " s, ending at t = ",
                           FormatNumber(t_event), " s; the logs up to that time are kept."),
          last.guard ? last.guard->get_name() : last.name,
          last.guard ? last.guard->get_system().GetPathName() : "",
          static_cast<long long>(recent_event_times_.size())));
    }
    if (stop) {
      return Finish(SimulatorStatus(
          SimulatorStatus::Reason::kReachedGuard, t_event,
          internal::StrCat("Simulator::AdvanceTo(): stopped at guard '", stop_name, "' at t = ",
                           FormatNumber(t_event), " s."),
          stop_name, "", slots_[stop_slot_].fired));
    }
    if (predicate_ && predicate_(*context_)) {
      return Finish(SimulatorStatus(
          SimulatorStatus::Reason::kPredicateSatisfied, t_event,
          internal::StrCat("Simulator::AdvanceTo(): the stop predicate held at t = ",
                           FormatNumber(t_event), " s.")));
    }
  }
}

}  // namespace poincare
