#include "poincare/testing/system_harness.h"

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/framework/system_names.h"
#include "poincare/testing/internal/missing_inputs.h"
#include "poincare/testing/internal/named_items.h"
#include "poincare/testing/internal/report_format.h"

namespace poincare::testing {

using internal::FindItem;
using internal::ItemKind;
using poincare::internal::StrCat;
using poincare::internal::ThrowLogicError;

namespace {
template <typename GetPort>
std::string ListPorts(int count, GetPort get) {
  std::vector<std::string> names;
  for (int i = 0; i < count; ++i) names.push_back(get(i).get_name());
  return QuoteNames(names);
}
}  // namespace

SystemHarness::SystemHarness(const System& system)
    : system_(&system), context_(system.CreateDefaultContext()) {}

SystemHarness::SystemHarness(const System& system, const Context& context) : system_(&system) {
  system.ValidateContext(context, "SystemHarness::SystemHarness()");
  context_ = context.Clone();
}

SystemHarness::~SystemHarness() = default;

SystemHarness& SystemHarness::SetDefaults() {
  system_->SetDefaultContext(context_.get());
  return *this;
}

int SystemHarness::FindInput(std::string_view port, const char* function) const {
  for (int i = 0; i < system_->num_input_ports(); ++i)
    if (system_->get_input_port(i).get_name() == port) return i;
  ThrowLogicError(StrCat(function, ": system '", system_->GetPathName(),
                         "' has no input port named '", port, "'; its input ports are ",
                         ListPorts(system_->num_input_ports(),
                                   [this](int i) -> const PortBase& {
                                     return system_->get_input_port(i);
                                   }),
                         "."));
}

int SystemHarness::FindOutput(std::string_view port, const char* function) const {
  for (int i = 0; i < system_->num_output_ports(); ++i)
    if (system_->get_output_port(i).get_name() == port) return i;
  ThrowLogicError(StrCat(function, ": system '", system_->GetPathName(),
                         "' has no output port named '", port, "'; its output ports are ",
                         ListPorts(system_->num_output_ports(),
                                   [this](int i) -> const PortBase& {
                                     return system_->get_output_port(i);
                                   }),
                         "."));
}

int SystemHarness::FindAbstractInput(std::string_view port, const char* function,
                                     const std::type_info& type) const {
  const int index = FindInput(port, function);
  const InputPort& input = system_->get_input_port(index);
  POINCARE_THROW_UNLESS(input.get_data_type() == PortDataType::kAbstract, function, ": ",
                        input.GetDescription(), " is a vector port of size ", input.size(),
                        "; fix it with FixInput(\"", port, "\", value).");
  POINCARE_THROW_UNLESS(input.value_type() == type, function, ": ", input.GetDescription(),
                        " carries '", input.value_type_name(), "' but the value is '",
                        poincare::internal::DemangleTypeName(type), "'.");
  return index;
}

SystemHarness& SystemHarness::FixInput(std::string_view port,
                                       const Eigen::Ref<const Eigen::VectorXd>& value) {
  const char* function = "SystemHarness::FixInput()";
  const int index = FindInput(port, function);
  const InputPort& input = system_->get_input_port(index);
  POINCARE_THROW_UNLESS(input.get_data_type() == PortDataType::kVector, function, ": ",
                        input.GetDescription(), " is abstract (it carries '",
                        input.value_type_name(), "'); fix it with FixAbstractInput<",
                        input.value_type_name(), ">(\"", port, "\", value).");
  POINCARE_THROW_UNLESS(value.size() == input.size(), function, ": ", input.GetDescription(),
                        " has size ", input.size(), " but the value ",
                        internal::FormatVector(value), " has size ", value.size(), ".");
  context_->FixInputPortValue(index, value);
  return *this;
}

SystemHarness& SystemHarness::FixInput(std::string_view port, double value) {
  return FixInput(port, Eigen::VectorXd::Constant(1, value));
}

SystemHarness& SystemHarness::FixRemainingInputsToZero() {
  internal::FixMissingInputsToZero(*system_, context_.get());
  return *this;
}

SystemHarness& SystemHarness::SetTime(double time_sec) {
  context_->SetTime(time_sec);
  return *this;
}

SystemHarness& SystemHarness::SetContinuousState(const Eigen::Ref<const Eigen::VectorXd>& x) {
  POINCARE_THROW_UNLESS(x.size() == system_->num_continuous_states(),
                        "SystemHarness::SetContinuousState(): system '", system_->GetPathName(),
                        "' has ", system_->num_continuous_states(),
                        " continuous states but the value ", internal::FormatVector(x),
                        " has size ", x.size(), "; its elements are ",
                        QuoteNames(internal::ContinuousStateNames(*system_)), ".");
  context_->SetContinuousStateVector(x);
  return *this;
}

SystemHarness& SystemHarness::SetContinuousState(std::string_view element, double value) {
  const internal::NamedItem item =
      FindItem(*system_, ItemKind::kStateElement, element, "SystemHarness::SetContinuousState()");
  context_->GetMutableLeafContext(item.leaf).GetMutableContinuousState()[item.index] = value;
  return *this;
}

double SystemHarness::GetContinuousState(std::string_view element) const {
  const internal::NamedItem item =
      FindItem(*system_, ItemKind::kStateElement, element, "SystemHarness::GetContinuousState()");
  return context_->get_leaf_context(item.leaf).get_continuous_state()[item.index];
}

int SystemHarness::FindLeafWithDiscreteState(std::string_view leaf, const char* function) const {
  if (!leaf.empty()) {
    const int k = FindItem(*system_, ItemKind::kLeaf, leaf, function).leaf;
    return k;
  }
  std::vector<std::string> with_state;
  int found = -1;
  for (int k = 0; k < context_->num_leaf_contexts(); ++k)
    if (context_->get_leaf_context(k).num_discrete_state_groups() > 0) {
      with_state.push_back(context_->get_leaf_context(k).get_leaf_system().GetPathName());
      found = k;
    }
  POINCARE_THROW_UNLESS(with_state.size() == 1, function, ": ",
                        with_state.empty() ? "no leaf of system '" : "several leaves of system '",
                        system_->GetPathName(), "' have discrete state",
                        with_state.empty() ? "" : " (" + QuoteNames(with_state) + ")",
                        with_state.empty() ? "." : "; name the leaf in the last argument.");
  return found;
}

SystemHarness& SystemHarness::SetDiscreteState(int group,
                                               const Eigen::Ref<const Eigen::VectorXd>& value,
                                               std::string_view leaf) {
  const char* function = "SystemHarness::SetDiscreteState()";
  LeafContext& leaf_context =
      context_->GetMutableLeafContext(FindLeafWithDiscreteState(leaf, function));
  const int groups = leaf_context.num_discrete_state_groups();
  POINCARE_THROW_UNLESS(group >= 0 && group < groups, function, ": system '",
                        leaf_context.get_leaf_system().GetPathName(), "' has ", groups,
                        " discrete-state groups, so group ", group, " is out of range.");
  const int size = static_cast<int>(leaf_context.get_discrete_state(group).size());
  POINCARE_THROW_UNLESS(value.size() == size, function, ": discrete-state group ", group,
                        " of system '", leaf_context.get_leaf_system().GetPathName(),
                        "' has size ", size, " but the value ", internal::FormatVector(value),
                        " has size ", value.size(), ".");
  leaf_context.SetDiscreteState(group, value);
  return *this;
}

const Eigen::VectorXd& SystemHarness::GetDiscreteState(int group, std::string_view leaf) const {
  const char* function = "SystemHarness::GetDiscreteState()";
  const LeafContext& leaf_context =
      context_->get_leaf_context(FindLeafWithDiscreteState(leaf, function));
  const int groups = leaf_context.num_discrete_state_groups();
  POINCARE_THROW_UNLESS(group >= 0 && group < groups, function, ": system '",
                        leaf_context.get_leaf_system().GetPathName(), "' has ", groups,
                        " discrete-state groups, so group ", group, " is out of range.");
  return leaf_context.get_discrete_state(group);
}

SystemHarness& SystemHarness::SetParameter(std::string_view name,
                                           const Eigen::Ref<const Eigen::VectorXd>& value) {
  const char* function = "SystemHarness::SetParameter()";
  const internal::NamedItem item = FindItem(*system_, ItemKind::kParameter, name, function);
  LeafContext& leaf_context = context_->GetMutableLeafContext(item.leaf);
  const int size = static_cast<int>(leaf_context.get_numeric_parameter(item.index).size());
  POINCARE_THROW_UNLESS(value.size() == size, function, ": numeric parameter '",
                        item.full_name, "' has size ", size, " but the value ",
                        internal::FormatVector(value), " has size ", value.size(), ".");
  leaf_context.SetNumericParameter(item.index, value);
  return *this;
}

SystemHarness& SystemHarness::SetParameter(std::string_view name, double value) {
  return SetParameter(name, Eigen::VectorXd::Constant(1, value));
}

const Eigen::VectorXd& SystemHarness::GetParameter(std::string_view name) const {
  const internal::NamedItem item =
      FindItem(*system_, ItemKind::kParameter, name, "SystemHarness::GetParameter()");
  return context_->get_leaf_context(item.leaf).get_numeric_parameter(item.index);
}

void SystemHarness::ThrowIfDirectInputsMissing(int output, const char* function) const {
  for (int i = 0; i < system_->num_input_ports(); ++i) {
    const InputPort& input = system_->get_input_port(i);
    if (!system_->HasDirectFeedthrough(i, output) || input.HasValue(*context_)) continue;
    ThrowLogicError(StrCat(
        function, ": ", system_->get_output_port(output).GetDescription(),
        " depends directly on ", input.GetDescription(), ", which has no value; fix it first ",
        input.get_data_type() == PortDataType::kVector
            ? StrCat("with FixInput(\"", input.get_name(), "\", value) (size ", input.size(), ")")
            : StrCat("with FixAbstractInput<", input.value_type_name(), ">(\"", input.get_name(),
                     "\", value)"),
        ", or call FixRemainingInputsToZero()."));
  }
}

const Eigen::VectorXd& SystemHarness::EvalOutput(std::string_view port) const {
  const char* function = "SystemHarness::EvalOutput()";
  const int index = FindOutput(port, function);
  const OutputPort& output = system_->get_output_port(index);
  POINCARE_THROW_UNLESS(output.get_data_type() == PortDataType::kVector, function, ": ",
                        output.GetDescription(), " is abstract (it carries '",
                        output.value_type_name(), "'); use EvalAbstractOutput<",
                        output.value_type_name(), ">(\"", port, "\").");
  ThrowIfDirectInputsMissing(index, function);
  return output.Eval(*context_);
}

const AbstractValue& SystemHarness::EvalAbstractOutputValue(std::string_view port) const {
  const char* function = "SystemHarness::EvalAbstractOutput()";
  const int index = FindOutput(port, function);
  const OutputPort& output = system_->get_output_port(index);
  POINCARE_THROW_UNLESS(output.get_data_type() == PortDataType::kAbstract, function, ": ",
                        output.GetDescription(), " is a vector port of size ", output.size(),
                        "; use EvalOutput(\"", port, "\").");
  ThrowIfDirectInputsMissing(index, function);
  return output.EvalAbstract(*context_);
}

Eigen::VectorXd SystemHarness::CalcTimeDerivatives() const {
  Eigen::VectorXd xdot;
  system_->CalcTimeDerivatives(*context_, &xdot);
  return xdot;
}

SystemHarness& SystemHarness::StepDiscreteUpdates(int times) {
  const char* function = "SystemHarness::StepDiscreteUpdates()";
  int num_updates = 0;
  for (int k = 0; k < context_->num_leaf_contexts(); ++k)
    num_updates += static_cast<int>(
        context_->get_leaf_context(k).get_leaf_system().periodic_discrete_updates().size());
  POINCARE_THROW_UNLESS(num_updates > 0, function, ": system '", system_->GetPathName(),
                        "' declares no periodic discrete updates, so there is nothing to step.");
  POINCARE_THROW_UNLESS(times >= 0, function, ": times must be >= 0; it is ", times, ".");
  for (int n = 0; n < times; ++n) {
    std::vector<std::pair<int, std::vector<Eigen::VectorXd>>> pending;
    for (int k = 0; k < context_->num_leaf_contexts(); ++k) {
      const LeafContext& leaf = context_->get_leaf_context(k);
      for (const PeriodicDiscreteUpdate& update : leaf.get_leaf_system().periodic_discrete_updates()) {
        std::vector<Eigen::VectorXd> next = leaf.get_discrete_state_groups();
        update.update(leaf, &next);
        pending.emplace_back(k, std::move(next));
      }
    }
    for (auto& [k, groups] : pending) {
      LeafContext& leaf = context_->GetMutableLeafContext(k);
      for (int g = 0; g < static_cast<int>(groups.size()); ++g) leaf.SetDiscreteState(g, groups[g]);
    }
  }
  return *this;
}

const Guard& SystemHarness::GetGuard(std::string_view guard) const {
  const internal::NamedItem item =
      FindItem(*system_, ItemKind::kGuard, guard, "SystemHarness::GetGuard()");
  return context_->get_leaf_context(item.leaf).get_leaf_system().get_guard(item.index);
}

double SystemHarness::EvaluateGuard(std::string_view guard) const {
  const internal::NamedItem item =
      FindItem(*system_, ItemKind::kGuard, guard, "SystemHarness::EvaluateGuard()");
  const LeafContext& leaf = context_->get_leaf_context(item.leaf);
  return leaf.get_leaf_system().get_guard(item.index).Evaluate(leaf);
}

SystemHarness& SystemHarness::ApplyGuardReset(std::string_view guard) {
  const char* function = "SystemHarness::ApplyGuardReset()";
  const internal::NamedItem item = FindItem(*system_, ItemKind::kGuard, guard, function);
  LeafContext& leaf = context_->GetMutableLeafContext(item.leaf);
  const Guard& g = leaf.get_leaf_system().get_guard(item.index);
  POINCARE_THROW_UNLESS(g.has_reset(), function, ": ", g.GetDescription(),
                        " has no reset (it is a witness), so firing it changes nothing; "
                        "evaluate it with EvaluateGuard() instead.");
  g.ApplyReset(&leaf);
  return *this;
}

std::vector<std::string> SystemHarness::GetGuardNames() const {
  std::vector<std::string> names;
  for (const auto& item : internal::ListItems(*system_, ItemKind::kGuard))
    names.push_back(item.full_name);
  return names;
}

std::vector<std::string> SystemHarness::GetContinuousStateNames() const {
  return internal::ContinuousStateNames(*system_);
}

std::vector<std::string> SystemHarness::GetParameterNames() const {
  std::vector<std::string> names;
  for (const auto& item : internal::ListItems(*system_, ItemKind::kParameter))
    names.push_back(item.full_name);
  return names;
}

LeafContext& SystemHarness::GetMutableLeafContext(std::string_view leaf) {
  return context_->GetMutableLeafContext(
      FindItem(*system_, ItemKind::kLeaf, leaf, "SystemHarness::GetMutableLeafContext()").leaf);
}

const LeafContext& SystemHarness::GetLeafContext(std::string_view leaf) const {
  return context_->get_leaf_context(
      FindItem(*system_, ItemKind::kLeaf, leaf, "SystemHarness::GetLeafContext()").leaf);
}

}  // namespace poincare::testing
