#include "poincare/framework/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "poincare/framework/crossing.h"
#include "poincare/framework/diagram.h"
#include "poincare/framework/evaluation_plan.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/framework/system_names.h"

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
  if (!(max_guard_sample_spacing_sec > 0.0))
    return fail(internal::StrCat("SimulatorOptions::max_guard_sample_spacing_sec must be > 0 "
                                 "(infinity for no bound); it is ", max_guard_sample_spacing_sec,
                                 "."));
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
  if (scheme != IntegrationScheme::kRungeKutta4 &&
      !(integrator.relative_tolerance >= 0 && integrator.absolute_tolerance >= 0 &&
        integrator.relative_tolerance + integrator.absolute_tolerance > 0))
    return fail("SimulatorOptions::integrator tolerances must be >= 0 and not both zero.");
  return true;
}

// Inline: it runs for every slot that can fire at every sample (only this file calls it).
inline bool Simulator::IsTriggered(int k, double before, double after) const {
  return internal::IsCrossing(slots_[k].direction, before, after);
}

Simulator::Simulator(const System& system, SimulatorOptions options)
    : Simulator(system, system.CreateDefaultContext(), options) {}

Simulator::Simulator(const System& system, std::unique_ptr<Context> context,
                     SimulatorOptions options)
    : system_(&system),
      context_(std::move(context)),
      system_is_diagram_(dynamic_cast<const Diagram*>(&system) != nullptr) {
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
      slot.name = JoinSystemPath(leaves[k]->GetPathName(), guard.get_name());
      slot.direction = guard.get_direction();
      slot.max_sampling_interval = guard.get_options().max_sampling_interval_sec;
      min_sampling_interval_ = std::min(min_sampling_interval_, slot.max_sampling_interval);
      slot.inactive_value = guard.inactive_value();
      if (guard.has_activity_condition()) {
        slot.activity = guard.activity_changes_only_at_events() ? Activity::kAtEvents
                                                                : Activity::kPerSample;
        ++num_activity_slots_;
      }
      slots_.push_back(std::move(slot));
    }
    for (int u = 0; u < static_cast<int>(leaves[k]->periodic_discrete_updates().size()); ++u)
      updates_.push_back({k, u, 0, 0.0});
    if (!leaves[k]->per_step_updates().empty()) {
      per_step_update_leaves_.push_back(k);
      if (leaves[k]->num_continuous_states() > 0 || leaves[k]->num_output_ports() > 0)
        has_reaching_per_step_update_ = true;
    }
  }
  num_system_slots_ = static_cast<int>(slots_.size());
  for (int k = 0; k < num_system_slots_; ++k)
    slots_[k].shareable_value_of = FindSharedValueSlot(k, &slots_[k].shareable_output_port);
}

// The diagram says which input guards could take another guard's value; the context decides:
// a value fixed on the input (in any context of the tree) overrides the connection, and then
// the guard reads the fixed value. So a slot shares only where its input resolves, now, to
// the very output that carries the source guard's value.
void Simulator::ResolveSharedSlots() {
  std::vector<int> source(num_system_slots_, -1);
  for (int k = 0; k < num_system_slots_; ++k) {
    GuardSlot& slot = slots_[k];
    slot.value_of = -1;
    if (slot.shareable_value_of < 0) continue;
    const Eigen::VectorXd& input =
        context_->get_leaf_context(slot.leaf).EvalVectorInput(slot.guard->get_value_input_port());
    const Eigen::VectorXd& output =
        context_->get_leaf_context(slots_[slot.shareable_value_of].leaf)
            .EvalVectorOutput(slot.shareable_output_port);
    if (&input == &output) source[k] = slot.shareable_value_of;
  }
  shared_slots_.clear();
  shared_values_.clear();
  for (int k = 0; k < num_system_slots_; ++k) {
    // Follow a chain (an input guard whose value is carried on to another input guard) to
    // the guard that is evaluated; a loop has none, and its guards are evaluated each.
    int j = source[k];
    for (int n = 0; j >= 0 && source[j] >= 0 && n < num_system_slots_; ++n) j = source[j];
    if (j < 0 || source[j] >= 0) continue;
    slots_[k].value_of = j;
    shared_slots_.push_back(k);
    shared_values_.push_back({k, j});
  }
}

int Simulator::FindSharedValueSlot(int k, int* output_port) const {
  const Guard& guard = *slots_[k].guard;
  // An activity condition of its own would make its value differ where it is inactive.
  if (guard.get_value_input_port() < 0 || guard.has_activity_condition()) return -1;
  // Up through the diagrams' inputs to the output that feeds the input, then down through
  // exported outputs to a leaf's port; an input fixed in a context, or fed from outside
  // the simulated system, shares nothing.
  const System* system = &guard.get_system();
  int port = guard.get_value_input_port();
  for (;;) {
    const Diagram* parent = system->get_parent();
    if (system == system_ || parent == nullptr) return -1;
    const Diagram::InputSource& source =
        parent->get_input_source(system->get_index_in_parent(), port);
    port = source.port;
    if (!source.from_diagram_input) {
      if (source.subsystem < 0) return -1;  // not connected
      system = &parent->get_subsystem(source.subsystem);
      break;
    }
    system = parent;
  }
  while (const auto* diagram = dynamic_cast<const Diagram*>(system)) {
    const Diagram::PortLocator& source = diagram->get_exported_output_source(port);
    system = &diagram->get_subsystem(source.subsystem);
    port = source.port;
  }
  const Guard* source_guard = system->get_output_port(port).get_guard_value();
  *output_port = port;
  for (int j = 0; j < num_system_slots_ && source_guard != nullptr; ++j)
    if (slots_[j].guard == source_guard) return j;
  return -1;
}

int Simulator::AddWitness(std::string name, CrossingDirection direction,
                          std::function<double(const Context&)> function, GuardOptions options) {
  POINCARE_THROW_UNLESS(static_cast<bool>(function), "Simulator::AddWitness(): witness '", name,
                        "' has no function.");
  POINCARE_THROW_UNLESS(FindGuardSlot(name) < 0, "Simulator::AddWitness(): a guard or witness "
                        "named '", name, "' exists already.");
  POINCARE_THROW_UNLESS(options.max_sampling_interval_sec > 0.0, "Simulator::AddWitness(): "
                        "witness '", name, "': GuardOptions::max_sampling_interval_sec must be "
                        "> 0 (infinity for no bound); it is ", options.max_sampling_interval_sec,
                        ".");
  GuardSlot slot;
  slot.name = std::move(name);
  slot.direction = direction;
  slot.witness = std::move(function);
  slot.max_sampling_interval = options.max_sampling_interval_sec;
  min_sampling_interval_ = std::min(min_sampling_interval_, slot.max_sampling_interval);
  slots_.push_back(std::move(slot));
  needs_initialize_ = true;
  return static_cast<int>(slots_.size()) - 1;
}

int Simulator::FindGuardSlot(std::string_view guard) const {
  return LookUpSystemName(GetGuardNames(), system_->GetPathName(), guard).index;
}

std::vector<std::string> Simulator::GetGuardNames() const {
  std::vector<std::string> names;
  for (const auto& slot : slots_) names.push_back(slot.name);
  return names;
}

void Simulator::StopAtGuard(std::string_view guard, int count, bool apply_reset) {
  const std::string root_path = system_->GetPathName();
  const int slot =
      ResolveSystemName(GetGuardNames(), {"Simulator::StopAtGuard()", root_path, "guard"}, guard);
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
      names.push_back(JoinSystemPath(leaf->GetPathName(), ContinuousStateElementName(*leaf, i)));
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
  const std::string prefix = JoinSystemPath(owner.GetPathName(), port.get_name());
  POINCARE_THROW_UNLESS(port.get_data_type() == PortDataType::kVector,
                        "Simulator::AddLoggedPort(): ", port.GetDescription(),
                        " is abstract; only vector ports can be logged.");
  for (int i = 0; i < port.size(); ++i)
    names.push_back(port.element_names().empty() ? prefix + "[" + std::to_string(i) + "]"
                                                 : JoinSystemPath(prefix, port.element_names()[i]));
  port_logs_.push_back({&port, context, SignalLog(std::move(names))});
  return static_cast<int>(port_logs_.size()) - 1;
}

void Simulator::ClearLogs() {
  state_log_.Clear();
  for (auto& p : port_logs_) p.log.Clear();
  event_log_.Clear();
  warnings_.clear();
}

Simulator::Statistics Simulator::get_statistics() const {
  Statistics s = stats_;
  s.steps = base_steps_ + (integrator_ ? integrator_->num_steps() : 0);
  s.rejected_steps = base_rejected_ + (integrator_ ? integrator_->num_rejected_steps() : 0);
  s.derivative_evaluations =
      base_f_evals_ + (integrator_ ? integrator_->num_derivative_evaluations() : 0);
  return s;
}

// Inline: it runs for every sampled slot at every sample (only this file calls it).
inline double Simulator::EvaluateSlot(int k) {
  GuardSlot& slot = slots_[k];
  // An exception leaves through AdvanceTo(), which names this slot (no handler here: one
  // in the hot path costs more than the evaluation's bookkeeping).
  // Every other call into user code sets it to -1 first.
  evaluating_slot_ = k;
  if (slot.guard == nullptr) {
    ++stats_.guard_evaluations;
    return slot.witness(*context_);
  }
  if (slot.value_of >= 0) {
    // The source guard's value, as its own sample would read it (its slot is not
    // touched: this may be a trial point of this slot's isolation).
    const GuardSlot& source = slots_[slot.value_of];
    const LeafContext& leaf = context_->get_leaf_context(source.leaf);
    evaluating_slot_ = slot.value_of;
    const bool active =
        source.activity == Activity::kPerSample ? source.guard->IsActive(leaf) : source.active;
    if (!active) return source.inactive_value;
    ++stats_.guard_evaluations;
    return source.guard->EvaluateFunction(leaf);
  }
  const LeafContext& leaf = context_->get_leaf_context(slot.leaf);
  if (slot.activity == Activity::kPerSample) slot.active = slot.guard->IsActive(leaf);
  if (!slot.active) return slot.inactive_value;
  ++stats_.guard_evaluations;
  return slot.guard->EvaluateFunction(leaf);
}

bool Simulator::EvaluateBaseline() {
  if (num_activity_slots_ > 0) {
    for (int k = 0; k < static_cast<int>(slots_.size()); ++k) {
      GuardSlot& slot = slots_[k];
      if (slot.activity != Activity::kAtEvents) continue;
      evaluating_slot_ = k;
      slot.active = slot.guard->IsActive(context_->get_leaf_context(slot.leaf));
    }
  }
  UpdateSampledSlots();
  const bool finite = EvaluateAllSlots(&g_prev_);
  MarkBaseline();
  return finite;
}

void Simulator::UpdateSampledSlots() {
  // The inactive slots read as their constant until this runs again: written here into the
  // baseline, and into the samples' buffers before the next step's first sample (not now:
  // an event's group still reads the samples it started from), not by each sample.
  g_prev_.resize(static_cast<int>(slots_.size()));
  constants_pending_ = true;
  sampled_slots_.clear();
  constant_slots_.clear();
  per_sample_activity_slots_.clear();
  for (int k = 0; k < static_cast<int>(slots_.size()); ++k) {
    const GuardSlot& slot = slots_[k];
    if (slot.activity == Activity::kPerSample) per_sample_activity_slots_.push_back(k);
    if (slot.value_of >= 0) continue;
    if (slot.activity == Activity::kAtEvents && !slot.active) {
      constant_slots_.push_back(k);
      g_prev_[k] = slot.inactive_value;
    } else {
      sampled_slots_.push_back(k);
    }
  }
  firing_candidates_ = sampled_slots_;
  firing_candidates_.insert(firing_candidates_.end(), shared_slots_.begin(), shared_slots_.end());
}

void Simulator::MarkBaseline() {
  if (num_activity_slots_ == 0) return;
  for (GuardSlot& slot : slots_) slot.active_before = slot.active;
}

bool Simulator::EvaluateAllSlots(Eigen::VectorXd* values) {
  // `values` is g_prev_ or a sample's buffer, sized and with the constant slots written
  // (UpdateSampledSlots()).
  double zero_if_finite = 0.0;  // g - g is 0 for a finite g and NaN otherwise
  for (int k : sampled_slots_) {
    const double g = EvaluateSlot(k);
    zero_if_finite += g - g;
    (*values)[k] = g;
  }
  for (const auto& [k, source] : shared_values_) (*values)[k] = (*values)[source];
  return zero_if_finite == 0.0;
}

bool Simulator::PredicateHolds() {
  if (!predicate_) return false;
  evaluating_slot_ = -1;
  try {
    return predicate_(*context_);
  } catch (...) {
    internal::RethrowWithContext(internal::StrCat("Simulator::AdvanceTo(): at t = ",
                                                  FormatNumber(context_->get_time()),
                                                  " s, the stop predicate"));
  }
}

std::string Simulator::DescribeSlot(int k) const {
  const GuardSlot& slot = slots_[k];
  return slot.guard != nullptr ? slot.guard->GetDescription() : "witness '" + slot.name + "'";
}

bool Simulator::IsFarSide(int k, double g) const {
  switch (slots_[k].direction) {
    case CrossingDirection::kRising:
      return g > 0.0;
    case CrossingDirection::kFalling:
      return g < 0.0;
    case CrossingDirection::kBoth:
      return false;  // either side is some crossing's pre-crossing side
  }
  return false;
}

std::optional<SimulatorStatus> Simulator::CheckGuardValues(const Eigen::VectorXd& values,
                                                           double last_finite_sec) {
  for (int k = 0; k < values.size(); ++k) {
    if (std::isfinite(values[k])) continue;
    const GuardSlot& slot = slots_[k];
    const double t = context_->get_time();
    return SimulatorStatus(
        SimulatorStatus::Reason::kNonFiniteState, t,
        internal::StrCat("Simulator::AdvanceTo(): ", DescribeSlot(k), " is ", values[k],
                         " at t = ", FormatNumber(t), " s",
                         std::isnan(last_finite_sec)
                             ? std::string()
                             : internal::StrCat(" (the previous sample, where every guard was "
                                                "finite, is at t = ",
                                                FormatNumber(last_finite_sec),
                                                " s; crossings between them are not searched)"),
                         "; a guard must be finite wherever the run goes, or its "
                         "crossings cannot be found. The logs up to that time are kept."),
        slot.guard != nullptr ? slot.guard->get_name() : slot.name,
        slot.guard != nullptr ? slot.guard->get_system().GetPathName() : "");
  }
  return std::nullopt;
}


// Inline: it runs for every derivative and guard sample (only this file calls it).
inline __attribute__((always_inline)) void Simulator::SetContextState(double t,
                                                                      const Eigen::VectorXd& x) {
  context_->SetTime(t);
  if (x.size() == context_->num_continuous_states() && context_->is_root()) {
    context_->SetRootState(x.data());
  } else {
    context_->SetContinuousStateVector(x);  // says what is wrong
  }
}

namespace {
// Called in a handler: the exception being handled, with the time of the derivative.
[[noreturn]] __attribute__((noinline)) void RethrowFromDerivatives(double t) {
  internal::RethrowWithContext(
      internal::StrCat("Simulator::AdvanceTo(): at t = ", FormatNumber(t), " s"));
}
}  // namespace

void Simulator::EvalDerivatives(void* simulator, double t, const Eigen::VectorXd& x,
                                Eigen::VectorXd* xdot) {
  Simulator& self = *static_cast<Simulator*>(simulator);
  Context& context = *self.context_;
  // Every derivative of a root diagram with a plan: what System::CalcTimeDerivatives()
  // does on its context, without re-validating the context (the constructor did) or
  // looking up the plan. Everything else is out of line, so that this path has a small
  // stack frame.
  if (self.plan_ != nullptr && x.size() == context.num_continuous_states() &&
      xdot->size() == x.size() && context.is_root()) {
    context.SetTime(t);
    context.SetRootState(x.data());
    self.evaluating_slot_ = -1;
    try {
      self.plan_->Run(xdot->data());
    } catch (...) {
      RethrowFromDerivatives(t);
    }
    return;
  }
  [&]() __attribute__((noinline)) {
    self.SetContextState(t, x);
    self.evaluating_slot_ = -1;
    try {
      if (self.plan_ != nullptr) {
        xdot->resize(x.size());
        self.plan_->Run(xdot->data());
      } else {
        self.system_->CalcTimeDerivatives(context, xdot);
      }
    } catch (...) {
      RethrowFromDerivatives(t);
    }
  }();
}

void Simulator::ResolveDerivativePlan() {
  plan_ = system_is_diagram_ ? context_->GetDerivativePlan() : nullptr;
}

void Simulator::SetContextToDense(double t) {
  integrator_->Interpolate(t, &x_work_);
  SetContextState(t, x_work_);
}

void Simulator::Initialize() {
  if (integrator_) {
    base_steps_ += integrator_->num_steps();
    base_rejected_ += integrator_->num_rejected_steps();
    base_f_evals_ += integrator_->num_derivative_evaluations();
  }
  integrator_ = Integrator::Make(options_.scheme, OdeFunctionPointer{&EvalDerivatives, this},
                                 options_.integrator);
  stiffness_reported_ = 0;
  ResolveSharedSlots();
  ResolveDerivativePlan();
  const double t0 = context_->get_time();
  integrator_->Reset(t0, context_->CopyContinuousStateVector());
  // (Update times are offset + k period, which can round a little past the time reached.)
  for (UpdateSlot& u : updates_)
    if (u.last_applied_time > t0 + 1e-12 * std::max(1.0, std::abs(t0)))
      u.last_applied_time = -1e300;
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
  // Time moved back (a rewound context): the history of earlier firings and updates is
  // of another run, not of this one.
  for (GuardSlot& slot : slots_)
    if (slot.last_fired_time > t0) slot.last_fired_time = -std::numeric_limits<double>::infinity();
  if (last_per_step_time_ > t0) last_per_step_time_ = -1e300;
  withheld_reset_slot_ = -1;  // the context was changed: its state is the caller's
  EvaluateBaseline();
  for (int k = 0; k < static_cast<int>(slots_.size()); ++k) {
    GuardSlot& slot = slots_[k];
    slot.arming = Arming::kArmed;
    // A guard starting exactly on its surface cannot fire until it has left it to its
    // pre-crossing side (guard.h); if it leaves to the far side, say so.
    slot.warn_on_pass = g_prev_[k] == 0.0 && slot.guard != nullptr && slot.guard->has_reset();
  }
  CountWaitingSlots();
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
    evaluating_slot_ = -1;
    try {
      leaves[u.leaf]->periodic_discrete_updates()[u.index].update(leaf, &next);
    } catch (...) {
      internal::RethrowWithContext(internal::StrCat(
          "Simulator::AdvanceTo(): at t = ", FormatNumber(t), " s, periodic discrete update ",
          u.index, " of system '", leaves[u.leaf]->GetPathName(), "'"));
    }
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
  bool ran = false;
  bool f_changed = false;
  const internal::ContextRoot& root = context_->root_data();
  // The last step's dense output (logs, a stop predicate's interpolation) is of the f it was
  // taken with: made now, before an update can change f (DOP853 makes it on demand).
  if (has_reaching_per_step_update_ && integrator_->CompleteDenseOutput())
    SetContextState(integrator_->time(), integrator_->state());
  for (std::size_t i = 0; i < per_step_update_leaves_.size(); ++i) {
    LeafContext& leaf = context_->GetMutableLeafContext(per_step_update_leaves_[i]);
    const std::uint64_t changes_before = root.reaching_changes;
    for (const auto& update : leaf.get_leaf_system().per_step_updates()) {
      ran = true;
      evaluating_slot_ = -1;
      try {
        update(&leaf);
      } catch (...) {
        internal::RethrowWithContext(internal::StrCat(
            "Simulator::AdvanceTo(): at t = ", FormatNumber(last_per_step_time_),
            " s, a per-step update of system '", leaf.get_leaf_system().GetPathName(), "'"));
      }
    }
    if (root.reaching_changes == changes_before) continue;
    // The integrator holds the state: a change of it here would be lost without a word.
    POINCARE_THROW_UNLESS(
        root.xc == integrator_->state(), "Simulator::AdvanceTo(): at t = ",
        FormatNumber(last_per_step_time_), " s, a per-step update of system '",
        leaf.get_leaf_system().GetPathName(), "' changed the continuous state; a per-step "
        "update may change discrete and abstract state only (a jump of the continuous state "
        "is a guard's reset).");
    f_changed = true;
  }
  if (!ran) return;
  ResolveDerivativePlan();  // an update may have fixed an input (which drops the plan)
  // The derivatives may read what changed: the next step must not reuse the last step's
  // final stage (computed before the change) as its first.
  if (f_changed) integrator_->RestartDerivative();
  // An update may change the discrete or abstract state that an activity condition reads:
  // a guard that became active starts from its value now (becoming active is no crossing).
  if (num_activity_slots_ == 0) return;
  bool changed = false;
  for (int k = 0; k < static_cast<int>(slots_.size()); ++k) {
    GuardSlot& slot = slots_[k];
    if (slot.activity != Activity::kAtEvents) continue;
    evaluating_slot_ = k;
    const bool active = slot.guard->IsActive(context_->get_leaf_context(slot.leaf));
    if (active == slot.active) continue;
    slot.active = slot.active_before = active;
    g_prev_[k] = active ? EvaluateSlot(k) : slot.inactive_value;
    changed = true;
  }
  evaluating_slot_ = -1;
  if (changed) UpdateSampledSlots();
}

void Simulator::SampleLogs(double t) {
  evaluating_slot_ = -1;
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
      SetContextState(t1, integrator_->state());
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
  evaluating_slot_ = -1;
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

SimulatorStatus Simulator::MakeStepTooSmallStatus() {
  const double t = integrator_->time();
  const double size = integrator_->state().lpNorm<Eigen::Infinity>();
  // A solution that blows up in finite time makes the step collapse too; it is told
  // apart by the size of the state against the size at the start of the call.
  const bool diverged = size > 1e8 * std::max(1.0, start_state_size_);
  return SimulatorStatus(
      SimulatorStatus::Reason::kStepSizeTooSmall, t,
      diverged
          ? internal::StrCat("Simulator::AdvanceTo(): the solution diverged: the largest "
                             "element of the state grew from ", FormatNumber(start_state_size_),
                             " to ", FormatNumber(size), " by t = ", FormatNumber(t),
                             " s, where the integrator ", integrator_->name(),
                             " needed a step below min_step_sec = ",
                             FormatNumber(options_.integrator.min_step_sec),
                             " s; the dynamics may blow up in finite time there.")
          : integrator_->num_stiffness_detections() > 0
                ? internal::StrCat("Simulator::AdvanceTo(): the integrator ", integrator_->name(),
                                   " needed a step below min_step_sec = ",
                                   FormatNumber(options_.integrator.min_step_sec), " s at t = ",
                                   FormatNumber(t), " s; the problem looks stiff (its steps "
                                   "were held at the method's stability limit, last at t = ",
                                   FormatNumber(integrator_->last_stiffness_detection_time()),
                                   " s): choose SimulatorOptions::scheme = "
                                   "IntegrationScheme::kRadau5, an implicit method.")
                : internal::StrCat("Simulator::AdvanceTo(): the integrator ", integrator_->name(),
                                   " needed a step below min_step_sec = ",
                                   FormatNumber(options_.integrator.min_step_sec), " s at t = ",
                                   FormatNumber(t), " s to meet its tolerance; the dynamics may "
                                   "be discontinuous there (a missing guard?), or stiff (then "
                                   "choose SimulatorOptions::scheme = IntegrationScheme::kRadau5)."));
}

SimulatorStatus Simulator::Finish(SimulatorStatus status) {
  evaluating_slot_ = -1;
  if (integrator_ != nullptr && integrator_->num_stiffness_detections() > stiffness_reported_) {
    stiffness_reported_ = integrator_->num_stiffness_detections();
    const double t_stiff = integrator_->last_stiffness_detection_time();
    warnings_.push_back(
        {t_stiff, "",
         internal::StrCat("Simulator::AdvanceTo(): the problem looks stiff: the explicit "
                          "integrator ", integrator_->name(), " had its steps held at its "
                          "stability limit rather than by its tolerance (Hairer's test, last at "
                          "t = ", FormatNumber(t_stiff), " s). An implicit method takes far "
                          "longer steps there: choose SimulatorOptions::scheme = "
                          "IntegrationScheme::kRadau5.")});
  }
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

Simulator::Crossing Simulator::IsolateCrossing(int k, double a, double b, double ga,
                                               double gb) {
  // Illinois (modified regula falsi) on g(t) along the dense output, keeping the
  // bracket: not crossed at a, crossed at b. Falls back to bisection when the bracket
  // stops halving. Where doubles near t are spaced more widely than the tolerance, the
  // bracket closes at that spacing instead.
  const double g_ref = ga;
  const double tol = options_.event_time_tolerance_sec;
  int side = 0;
  double fa = ga, fb = gb;
  double width_before = b - a;
  for (int iteration = 0; b - a > tol && iteration < 300; ++iteration) {
    const double spacing = std::nextafter(b, std::numeric_limits<double>::infinity()) - b;
    if (b - a <= 4.0 * spacing) break;
    double t = (fa != fb) ? b - fb * (b - a) / (fb - fa) : 0.5 * (a + b);
    if ((iteration % 4 == 3 && b - a > 0.5 * width_before) || !(t > a && t < b)) {
      t = 0.5 * (a + b);
    }
    if (iteration % 4 == 3) width_before = b - a;
    // Keep trial points off the ends so that the bracket can close to the tolerance.
    const double margin = 0.25 * std::min(tol, b - a);
    t = std::clamp(t, a + margin, b - margin);
    if (!(t > a && t < b)) break;  // no double strictly inside: at the resolution of t
    SetContextToDense(t);
    const double g = EvaluateSlot(k);
    if (slots_[k].active && IsTriggered(k, g_ref, g)) {  // inactive at t: not crossed there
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
  return {k, b, b - a};
}

void Simulator::UpdateArming(int k, double t, double g) {
  GuardSlot& slot = slots_[k];
  const bool leaves = slot.arming == Arming::kArmed
                          ? g != 0.0
                          : slot.arming == Arming::kHeld
                                ? t > slot.hold_until
                                : std::abs(g) > options_.guard_rearm_band;
  if (!leaves) return;
  if (slot.warn_on_pass && IsFarSide(k, g))
    warnings_.push_back(
        {t, slot.name,
         internal::StrCat(DescribeSlot(k), " passed through its surface to its far side "
                          "without firing, at about t = ", FormatNumber(t), " s: it ",
                          slot.arming == Arming::kInBand
                              ? "was left by its own reset within guard_rearm_band of the "
                                "surface, on the pre-crossing side, and re-armed only beyond it"
                              : "started exactly on its surface (a crossing needs the "
                                "pre-crossing side first)",
                          ". Start the run off the surface, or make the reset move the state "
                          "clearly away from it.")});
  slot.warn_on_pass = false;
  slot.arming = Arming::kArmed;
}

void Simulator::RearmAfterEvent(const std::vector<Crossing>& group,
                                const Eigen::VectorXd& g_before, double t_event) {
  // g_prev_ holds the values after the resets. A guard the resets left on its
  // pre-crossing side within the band would fire again at once: it waits until it has
  // left the band. Any other fired guard is on its far side or on the surface, within its
  // isolation margin of it: it is held for a few margins, so that a reset that reverses
  // the motion (a bounce) does not read the way back across the margin as a new crossing
  // of an either-direction guard; its side is read again at the first sample after that.
  const double tol = options_.event_time_tolerance_sec;
  for (const Crossing& c : group) {
    GuardSlot& slot = slots_[c.slot];
    const double g = g_prev_[c.slot];
    const double before = g_before[c.slot];
    const bool pre_side = (before > 0.0 && g > 0.0) || (before < 0.0 && g < 0.0);
    if (pre_side && std::abs(g) > options_.guard_rearm_band) {
      slot.arming = Arming::kArmed;  // moved clearly back: it can cross again
    } else if (pre_side) {
      slot.arming = Arming::kInBand;
      slot.warn_on_pass = slot.guard != nullptr && slot.guard->has_reset();
    } else {
      slot.arming = Arming::kHeld;
      slot.hold_until = t_event + 4.0 * std::max(tol, c.width);
    }
  }
  CountWaitingSlots();
}

void Simulator::CountWaitingSlots() {
  num_waiting_ = 0;
  for (const GuardSlot& slot : slots_)
    if (slot.arming != Arming::kArmed || slot.warn_on_pass) ++num_waiting_;
}

void Simulator::ApplyWithheldReset() {
  const int k = withheld_reset_slot_;
  withheld_reset_slot_ = -1;
  GuardSlot& slot = slots_[k];
  const double t = context_->get_time();
  evaluating_slot_ = -1;
  try {
    slot.guard->ApplyReset(&context_->GetMutableLeafContext(slot.leaf));
  } catch (...) {
    internal::RethrowWithContext(internal::StrCat(
        "Simulator::AdvanceTo(): at t = ", FormatNumber(t), " s, the withheld reset of ",
        DescribeSlot(k)));
  }
  ResolveDerivativePlan();  // the reset may have fixed an input (which drops the plan)
  // The stop recorded the event with the state before the reset on both sides.
  if (options_.record_events && event_log_.size() > 0)
    event_log_.mutable_last().state_after = context_->CopyContinuousStateVector();
  Eigen::VectorXd g_before = g_prev_;
  g_before[k] = withheld_pre_value_;
  integrator_->Reset(t, context_->CopyContinuousStateVector());
  EvaluateBaseline();
  RearmAfterEvent({{k, t, options_.event_time_tolerance_sec}}, g_before, t);
  RunPerStepUpdates();
  if ((log_state_ || !port_logs_.empty()) && options_.log_period_sec <= 0.0) SampleLogs(t);
}

std::optional<SimulatorStatus> Simulator::FireEarliestGroup(double t0, double a, double b,
                                                            const Eigen::VectorXd& g_a,
                                                            const Eigen::VectorXd& g_b) {
  const int num_slots = static_cast<int>(slots_.size());
  const double tol = options_.event_time_tolerance_sec;
  // Isolate each crossing in [a, b].
  std::vector<Crossing> crossings;
  for (int k = 0; k < num_slots; ++k)
    if (CanFire(k, g_a[k], g_b[k])) crossings.push_back(IsolateCrossing(k, a, b, g_a[k], g_b[k]));
  // The group's time: the latest crossing within the tolerance of the earliest one.
  double t_min = std::numeric_limits<double>::infinity();
  for (const Crossing& c : crossings) t_min = std::min(t_min, c.time);
  double t_event = t_min;
  for (const Crossing& c : crossings)
    if (c.time <= t_min + tol) t_event = std::max(t_event, c.time);
  // The group: every guard that has crossed by t_event. A guard whose own bracket ends
  // later than t_min + tol may have crossed by t_event all the same; its value there
  // decides, so that no crossing is left behind on the far side unfired.
  SetContextToDense(t_event);
  std::vector<Crossing> group;
  for (const Crossing& c : crossings) {
    if (c.time <= t_min + tol) {
      group.push_back(c);
      continue;
    }
    const double g = EvaluateSlot(c.slot);
    if (slots_[c.slot].active && IsTriggered(c.slot, g_a[c.slot], g)) group.push_back(c);
  }
  std::sort(group.begin(), group.end(),
            [](const Crossing& x, const Crossing& y) { return x.slot < y.slot; });
  if (log_state_ || !port_logs_.empty()) SampleLogsDense(t0, t_event);

  bool stop = false;
  std::string stop_name;
  for (const Crossing& c : group) {
    const int k = c.slot;
    GuardSlot& slot = slots_[k];
    EventRecord record;
    record.time_sec = t_event;
    record.isolation_width_sec = c.width;
    if (c.width > tol) ++stats_.events_at_time_resolution;
    record.state_before = context_->CopyContinuousStateVector();
    ++slot.fired;
    ++stats_.events;
    const bool is_stop = (k == stop_slot_ && slot.fired >= stop_target_);
    if (slot.guard != nullptr) {
      if (is_stop && !stop_apply_reset_) {
        if (slot.guard->has_reset()) {
          withheld_reset_slot_ = k;
          withheld_pre_value_ = g_a[k];
        }
      } else {
        const int n = context_->get_leaf_context(slot.leaf).num_continuous_states();
        evaluating_slot_ = -1;
        try {
          slot.guard->ApplyReset(&context_->GetMutableLeafContext(slot.leaf));
        } catch (...) {
          internal::RethrowWithContext(internal::StrCat("Simulator::AdvanceTo(): at t = ",
                                                        FormatNumber(t_event),
                                                        " s, the reset of ", DescribeSlot(k)));
        }
        const int n_after = context_->get_leaf_context(slot.leaf).num_continuous_states();
        POINCARE_THROW_UNLESS(n_after == n, "Simulator::AdvanceTo(): at t = ",
                              FormatNumber(t_event), " s, the reset of ", DescribeSlot(k),
                              " resized its system's continuous state from ", n, " to ",
                              n_after, " elements; a reset changes the values, not the size.");
      }
    }
    record.state_after = context_->CopyContinuousStateVector();
    if (slot.guard != nullptr) {
      record.guard_name = slot.guard->get_name();
      record.system_path = slot.guard->get_system().GetPathName();
    } else {
      record.guard_name = slot.name;
    }
    if (options_.record_events) event_log_.Add(std::move(record));
    if (is_stop) {
      stop = true;
      stop_name = slot.name;
    }
  }
  ResolveDerivativePlan();  // a reset may have fixed an input (which drops the plan)
  integrator_->Reset(t_event, context_->CopyContinuousStateVector());
  if (!EvaluateBaseline()) return CheckGuardValues(g_prev_);
  RearmAfterEvent(group, g_a, t_event);
  RunPerStepUpdates();
  if (log_state_ || !port_logs_.empty()) {
    if (options_.log_period_sec <= 0.0) SampleLogs(t_event);
    next_log_time_ = std::max(next_log_time_, t_event);
  }

  // Zeno: an instant with events counts once, however many guards fire at it.
  recent_event_times_.push_back(t_event);
  while (!recent_event_times_.empty() &&
         recent_event_times_.front() < t_event - options_.zeno_window_sec)
    recent_event_times_.pop_front();
  // One guard firing twice closer than a few time tolerances cannot be resolved.
  int unresolvable = -1;
  double gap = 0.0;
  for (const Crossing& c : group) {
    GuardSlot& slot = slots_[c.slot];
    if (slot.fired >= 2 && t_event - slot.last_fired_time < 100.0 * tol) {
      unresolvable = c.slot;
      gap = t_event - slot.last_fired_time;
    }
    slot.last_fired_time = t_event;
  }
  const bool too_many = static_cast<int>(recent_event_times_.size()) >= options_.zeno_max_events;
  if (unresolvable >= 0 || too_many) {
    const int k = unresolvable >= 0 ? unresolvable : group.back().slot;
    const GuardSlot& last = slots_[k];
    const std::string why =
        unresolvable >= 0
            ? internal::StrCat(DescribeSlot(k), " fired twice ", FormatNumber(gap),
                               " s apart, less than 100 event time tolerances (",
                               FormatNumber(100.0 * tol), " s): its crossings cannot be "
                               "resolved")
            : internal::StrCat(recent_event_times_.size(), " event instants (the last at ",
                               DescribeSlot(k), ") within ",
                               FormatNumber(options_.zeno_window_sec),
                               " s (SimulatorOptions::zeno_max_events = ",
                               options_.zeno_max_events, " within zeno_window_sec)");
    return SimulatorStatus(
        SimulatorStatus::Reason::kZeno, t_event,
        internal::StrCat("Simulator::AdvanceTo(): Zeno run stopped at t = ",
                         FormatNumber(t_event), " s: ", why,
                         "; the logs up to that time are kept."),
        last.guard ? last.guard->get_name() : last.name,
        last.guard ? last.guard->get_system().GetPathName() : "",
        static_cast<long long>(recent_event_times_.size()));
  }
  if (stop) {
    return SimulatorStatus(
        SimulatorStatus::Reason::kReachedGuard, t_event,
        internal::StrCat("Simulator::AdvanceTo(): stopped at guard '", stop_name, "' at t = ",
                         FormatNumber(t_event), " s."),
        stop_name, "", slots_[stop_slot_].fired);
  }
  if (PredicateHolds()) {
    return SimulatorStatus(
        SimulatorStatus::Reason::kPredicateSatisfied, t_event,
        internal::StrCat("Simulator::AdvanceTo(): the stop predicate held at t = ",
                         FormatNumber(t_event), " s."));
  }
  return std::nullopt;
}

SimulatorStatus Simulator::AdvanceTo(double t_final_sec) {
  evaluating_slot_ = -1;
  try {
    return AdvanceToWithoutContext(t_final_sec);
  } catch (...) {
    if (evaluating_slot_ < 0) throw;  // not from a guard: already said where
    const int k = evaluating_slot_;
    evaluating_slot_ = -1;
    internal::RethrowWithContext(internal::StrCat("Simulator::AdvanceTo(): at t = ",
                                                  FormatNumber(context_->get_time()), " s, ",
                                                  DescribeSlot(k)));
  }
}

SimulatorStatus Simulator::AdvanceToWithoutContext(double t_final_sec) {
  POINCARE_THROW_UNLESS(std::isfinite(t_final_sec), "Simulator::AdvanceTo(): the end time must "
                        "be finite; it is ", t_final_sec, ".");
  if (needs_initialize_) Initialize();
  // The context may have been changed through a reference kept from get_mutable_context().
  ResolveDerivativePlan();
  POINCARE_THROW_UNLESS(t_final_sec >= context_->get_time(), "Simulator::AdvanceTo(): the end "
                        "time ", FormatNumber(t_final_sec), " s is before the current time ",
                        FormatNumber(context_->get_time()), " s.");
  if (!context_->CopyContinuousStateVector().allFinite())
    return Finish(MakeNonFiniteStatus("the initial state is not finite"));
  start_state_size_ = context_->CopyContinuousStateVector().lpNorm<Eigen::Infinity>();
  if (auto failure = CheckGuardValues(g_prev_)) return Finish(*failure);
  if (withheld_reset_slot_ >= 0) ApplyWithheldReset();
  const int num_slots = static_cast<int>(slots_.size());
  const int samples = options_.guard_samples_per_step;
  const double spacing = std::min(min_sampling_interval_, options_.max_guard_sample_spacing_sec);
  long long steps_this_call = 0;
  if (log_state_ || !port_logs_.empty()) {
    if (options_.log_period_sec <= 0.0 || next_log_time_ <= context_->get_time()) {
      SampleLogs(context_->get_time());
      if (options_.log_period_sec > 0.0) next_log_time_ += options_.log_period_sec;
    }
  }
  for (;;) {
    const double t = context_->get_time();
    const double next_update = NextUpdateTime();
    if (next_update <= t + 1e-12 * std::max(1.0, std::abs(t))) {
      ApplyDueDiscreteUpdates(t);
      integrator_->Reset(t, context_->CopyContinuousStateVector());
      if (!EvaluateBaseline()) return Finish(*CheckGuardValues(g_prev_));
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
    const double t_limit = std::min(t_final_sec, next_update);
    const StepOutcome outcome = integrator_->Step(t_limit);
    ++steps_this_call;
    if (outcome != StepOutcome::kAccepted) {
      SetContextState(integrator_->time(), integrator_->state());
      if (outcome == StepOutcome::kNonFiniteDerivative)
        return Finish(MakeNonFiniteStatus("the state or its derivative became non-finite"));
      return Finish(MakeStepTooSmallStatus());
    }
    const double t0 = integrator_->previous_time();
    const double t1 = integrator_->time();

    // Scan the step for crossings: at guard_samples_per_step interior points and the step
    // end, or more densely where a guard bounds its sampling interval.
    int intervals = samples + 1;
    if (spacing < t1 - t0)
      intervals = std::max<long long>(intervals,
                                      static_cast<long long>(std::ceil((t1 - t0) / spacing)));
    bool triggered = false;
    double a = t0, b = t1;
    // The samples move through g_a_ (the one a crossing would start from) and g_work_
    // (the latest) by swapping, as every sample writes every slot's value; g_prev_ gets the
    // last one at the end of the step (an event makes a new baseline in it instead).
    g_a_ = g_prev_;
    if (constants_pending_) {
      g_work_.resize(num_slots);
      for (int k : constant_slots_) g_work_[k] = slots_[k].inactive_value;
      constants_pending_ = false;
    }
    for (int m = 1; m <= intervals && num_slots > 0; ++m) {
      const double s = m == intervals ? t1 : t0 + (t1 - t0) * m / intervals;
      if (m == intervals) {
        SetContextState(t1, integrator_->state());
      } else {
        SetContextToDense(s);
      }
      if (!EvaluateAllSlots(&g_work_))
        return Finish(*CheckGuardValues(
            g_work_, m == 1 ? t0 : t0 + (t1 - t0) * (m - 1) / intervals));
      // Only the slots evaluated or sharing a value can fire: the others are inactive. Two
      // values of one strict sign are no crossing in any direction (a product that
      // underflows to 0, or a NaN, goes through the full test).
      for (int k : firing_candidates_) {
        const double before = g_a_[k], after = g_work_[k];
        if (before * after > 0.0) continue;
        if (CanFire(k, before, after)) {
          triggered = true;
          break;
        }
      }
      if (triggered) {
        a = m == 1 ? t0 : t0 + (t1 - t0) * (m - 1) / intervals;
        b = s;
        break;
      }
      if (num_waiting_ > 0) {
        for (int k = 0; k < num_slots; ++k)
          if (slots_[k].arming != Arming::kArmed || slots_[k].warn_on_pass)
            UpdateArming(k, s, g_work_[k]);
        CountWaitingSlots();
      }
      g_a_.swap(g_work_);
      // Within a step only the conditions read at every sample change.
      for (int k : per_sample_activity_slots_) slots_[k].active_before = slots_[k].active;
    }

    if (!triggered) {
      if (num_slots == 0) {
        SetContextState(t1, integrator_->state());
      }
      g_prev_.swap(g_a_);  // the step end's sample
      if (!integrator_->state().allFinite())
        return Finish(MakeNonFiniteStatus("the state became non-finite"));
      RunPerStepUpdates();
      SampleLogsDense(t0, t1);
      if (PredicateHolds()) {
        return Finish(SimulatorStatus(
            SimulatorStatus::Reason::kPredicateSatisfied, t1,
            internal::StrCat("Simulator::AdvanceTo(): the stop predicate held at t = ",
                             FormatNumber(t1), " s.")));
      }
      continue;
    }
    if (auto stop = FireEarliestGroup(t0, a, b, g_a_, g_work_)) return Finish(*stop);
  }
}

}  // namespace poincare
