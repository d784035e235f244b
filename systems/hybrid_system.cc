#include "poincare/systems/hybrid_system.h"

#include <cmath>
#include <utility>

#include "poincare/framework/error.h"
#include "poincare/framework/system_names.h"
#include "poincare/systems/context_lookup.h"

namespace poincare {

HybridSystem::HybridSystem() {
  DeclareDiscreteState(Eigen::VectorXd::Zero(1));  // group 0: the mode index
  mode_output_port_ = DeclareVectorOutputPort(
                          "mode", 1,
                          [](const LeafContext& c, Eigen::VectorXd* y) {
                            (*y)[0] = c.get_discrete_state(0)[0];
                          },
                          Prerequisites::Of({Source::kDiscreteState}), {"mode"})
                          .get_index();
}

HybridSystem::~HybridSystem() = default;

const std::string& HybridSystem::get_mode_name(int mode) const {
  POINCARE_THROW_UNLESS(mode >= 0 && mode < num_modes(), "HybridSystem::get_mode_name(): system '",
                        GetPathName(), "' has modes 0 .. ", num_modes() - 1, "; ", mode,
                        " is out of range.");
  return modes_[mode].name;
}

int HybridSystem::GetModeIndex(std::string_view name) const {
  std::vector<std::string> names;
  for (int q = 0; q < num_modes(); ++q) {
    if (modes_[q].name == name) return q;
    names.push_back(modes_[q].name);
  }
  internal::ThrowLogicError(internal::StrCat("HybridSystem::GetModeIndex(): system '",
                                             GetPathName(), "' has no mode '", name,
                                             "'; its modes are ", QuoteNames(names), "."));
}

const LeafContext& HybridSystem::GetMyLeafContext(const Context& context,
                                                  const char* function) const {
  return internal::FindLeafContext(*this, context, function);
}

LeafContext& HybridSystem::GetMyMutableLeafContext(Context* context, const char* function) const {
  return internal::FindMutableLeafContext(*this, context, function);
}

int HybridSystem::ReadMode(const LeafContext& context, const char* function) const {
  const double value = context.get_discrete_state(0)[0];
  // The range check first makes the cast defined (and cheaper than rounding).
  const bool in_range = value >= 0.0 && value < static_cast<double>(num_modes());
  const int mode = in_range ? static_cast<int>(value) : -1;
  POINCARE_THROW_UNLESS(in_range && value == mode,
                        function, ": system '", GetPathName(), "' holds mode value ", value,
                        " in discrete-state group 0, which is not a mode index 0 .. ",
                        num_modes() - 1, ". Set it with HybridSystem::SetMode().");
  return mode;
}

int HybridSystem::GetMode(const Context& context) const {
  return ReadMode(GetMyLeafContext(context, "HybridSystem::GetMode()"), "HybridSystem::GetMode()");
}

const std::string& HybridSystem::GetModeName(const Context& context) const {
  return modes_[ReadMode(GetMyLeafContext(context, "HybridSystem::GetModeName()"),
                         "HybridSystem::GetModeName()")]
      .name;
}

void HybridSystem::SetMode(Context* context, std::string_view mode_name) const {
  const int mode = GetModeIndex(mode_name);
  LeafContext& leaf = GetMyMutableLeafContext(context, "HybridSystem::SetMode()");
  leaf.SetDiscreteState(0, Eigen::VectorXd::Constant(1, mode));
}

void HybridSystem::set_default_mode(std::string_view mode_name) {
  set_default_discrete_state(0, Eigen::VectorXd::Constant(1, GetModeIndex(mode_name)));
}

const HybridSystem::Transition& HybridSystem::GetTransition(std::string_view name) const {
  std::vector<std::string> names;
  for (const Transition& t : transitions_) {
    if (t.name == name) return t;
    names.push_back(t.name);
  }
  internal::ThrowLogicError(internal::StrCat("HybridSystem::GetTransition(): system '",
                                             GetPathName(), "' has no transition '", name,
                                             "'; its transitions are ", QuoteNames(names), "."));
}

std::vector<const HybridSystem::Transition*> HybridSystem::GetTransitionsFrom(int mode) const {
  get_mode_name(mode);  // range check
  std::vector<const Transition*> out;
  for (const Transition& t : transitions_)
    if (t.from_mode == mode) out.push_back(&t);
  return out;
}

std::vector<const HybridSystem::Transition*> HybridSystem::GetActiveTransitions(
    const Context& context) const {
  return GetTransitionsFrom(GetMode(context));
}

int HybridSystem::DeclareMode(std::string name, ModeFlow flow) {
  return AddMode(std::move(name), std::move(flow), nullptr);
}

int HybridSystem::DeclareMode(std::string name, ModeFlowFunction flow) {
  POINCARE_THROW_UNLESS(flow != nullptr, "HybridSystem::DeclareMode(): mode '", name,
                        "' of system '", GetPathName(), "': the flow function is null.");
  return AddMode(std::move(name), ModeFlow(), flow);
}

int HybridSystem::AddMode(std::string name, ModeFlow flow, ModeFlowFunction function) {
  POINCARE_THROW_UNLESS(!name.empty(), "HybridSystem::DeclareMode(): system '", GetPathName(),
                        "': a mode needs a name.");
  for (const Mode& m : modes_)
    POINCARE_THROW_UNLESS(m.name != name, "HybridSystem::DeclareMode(): system '", GetPathName(),
                          "' already has a mode '", name, "'; mode names must be unique.");
  POINCARE_THROW_UNLESS(static_cast<bool>(flow) || function != nullptr ||
                            num_continuous_states() == 0,
                        "HybridSystem::DeclareMode(): mode '", name, "' of system '",
                        GetPathName(), "' has no flow but the system has ",
                        num_continuous_states(), " continuous states.");
  modes_.push_back({std::move(name), std::move(flow), function});
  return num_modes() - 1;
}

const HybridSystem::Transition& HybridSystem::DeclareTransition(
    std::string name, std::string_view from, std::string_view to, CrossingDirection direction,
    Guard::Function guard, Guard::Reset reset, GuardOptions options) {
  POINCARE_THROW_UNLESS(static_cast<bool>(guard), "HybridSystem::DeclareTransition(): transition '",
                        name, "' of system '", GetPathName(), "' has no guard function.");
  const int q_from = GetModeIndex(from);
  const int q_to = GetModeIndex(to);
  // Active in its source mode only (and where the caller's own condition holds): outside
  // it the simulator does not evaluate the guard, which reads as its pre-crossing constant.
  if (options.active_when) {
    options.active_when_prerequisites.And(Source::kDiscreteState);
  } else {
    options.active_when_prerequisites = Prerequisites::Of({Source::kDiscreteState});
  }
  options.active_when = [q_from, also = std::move(options.active_when)](const LeafContext& c) {
    return c.get_discrete_state(0)[0] == q_from && (!also || also(c));
  };
  const bool has_reset = static_cast<bool>(reset);
  Guard::Reset switching = [q_to, reset = std::move(reset)](LeafContext* c) {
    if (reset) reset(c);
    c->GetMutableDiscreteState(0)[0] = q_to;
  };
  const Guard& declared =
      DeclareGuard(name, direction, std::move(guard), std::move(switching), std::move(options));
  transitions_.push_back({std::move(name), q_from, q_to, direction, &declared, has_reset});
  return transitions_.back();
}

void HybridSystem::DoCalcTimeDerivatives(const LeafContext& context, DerivativeOutput* xdot) const {
  // This runs for every derivative: the mode read inline and a flow given as a function
  // called directly, everything else in CalcFlow() (a tail call), so that this path needs
  // no stack frame. The range check first makes the cast defined.
  const double value = context.get_discrete_state_groups()[0][0];  // group 0 always exists
  if (value >= 0.0 && value < static_cast<int>(modes_.size())) {
    const int mode = static_cast<int>(value);
    if (value == mode) {
      const ModeFlowFunction function = modes_[mode].function;
      if (function != nullptr) return function(*this, context, xdot);
      return CalcFlow(mode, context, xdot);
    }
  }
  CalcFlow(-1, context, xdot);
}

void HybridSystem::CalcFlow(int mode, const LeafContext& context, DerivativeOutput* xdot) const {
  if (mode < 0) mode = ReadMode(context, "HybridSystem::CalcTimeDerivatives()");
  const Mode& m = modes_[mode];
  if (m.function != nullptr) {
    m.function(*this, context, xdot);
  } else if (m.flow) {
    m.flow(context, xdot);
  } else {
    xdot->setZero();
  }
}

}  // namespace poincare
