#include "poincare/systems/guard_reset_wrapper.h"

#include <utility>

#include "poincare/framework/error.h"

namespace poincare {

GuardResetWrapper::GuardResetWrapper(std::unique_ptr<LeafSystem> wrapped,
                                     std::vector<GuardSpec> guards)
    : wrapped_(std::move(wrapped)) {
  const char* function = "GuardResetWrapper::GuardResetWrapper()";
  POINCARE_THROW_UNLESS(wrapped_ != nullptr, function, ": the wrapped system is null.");
  const std::string name = wrapped_->GetPathName();
  POINCARE_THROW_UNLESS(
      wrapped_->num_discrete_state_groups() == 0 && wrapped_->num_abstract_states() == 0 &&
          wrapped_->num_guards() == 0 && wrapped_->periodic_discrete_updates().empty() &&
          wrapped_->per_step_updates().empty(),
      function, ": system '", name, "' has ", wrapped_->num_discrete_state_groups(),
      " discrete-state groups, ", wrapped_->num_abstract_states(), " abstract states, ",
      wrapped_->num_guards(), " guards and ",
      wrapped_->periodic_discrete_updates().size() + wrapped_->per_step_updates().size(),
      " updates; only a purely continuous system (continuous state, numeric parameters, "
      "vector ports) can be wrapped. Write it as a HybridSystem instead.");
  DeclareContinuousState(wrapped_->default_continuous_state(), wrapped_->continuous_state_names());
  for (int i = 0; i < wrapped_->num_numeric_parameters(); ++i)
    DeclareNumericParameter(wrapped_->get_numeric_parameter_name(i),
                            wrapped_->default_numeric_parameters()[i]);
  for (int i = 0; i < wrapped_->num_input_ports(); ++i) {
    const InputPort& port = wrapped_->get_input_port(i);
    POINCARE_THROW_UNLESS(port.get_data_type() == PortDataType::kVector, function, ": ",
                          port.GetDescription(), " is abstract; only vector ports are forwarded.");
    DeclareVectorInputPort(port.get_name(), port.size(), port.element_names());
    all_inputs_.push_back(i);
  }
  inner_ = DeclareScratchEntry("wrapped_context", ContextWorkspace<Context>([this] {
                                 return wrapped_->CreateDefaultContext();
                               }));
  for (int j = 0; j < wrapped_->num_output_ports(); ++j) {
    const OutputPort& port = wrapped_->get_output_port(j);
    POINCARE_THROW_UNLESS(port.get_data_type() == PortDataType::kVector, function, ": ",
                          port.GetDescription(), " is abstract; only vector ports are forwarded.");
    Prerequisites prerequisites = Prerequisites::AllButInputs();
    std::vector<int> feedthrough;
    for (int i = 0; i < wrapped_->num_input_ports(); ++i)
      if (wrapped_->HasDirectFeedthrough(i, j)) {
        prerequisites.AndInput(i);
        feedthrough.push_back(i);
      }
    DeclareVectorOutputPort(
        port.get_name(), port.size(),
        [this, j, feedthrough](const LeafContext& c, Eigen::VectorXd* y) {
          *y = wrapped_->get_output_port(j).Eval(Sync(c, feedthrough));
        },
        std::move(prerequisites), port.element_names());
  }
  for (GuardSpec& g : guards) {
    POINCARE_THROW_UNLESS(static_cast<bool>(g.function), function, ": guard '", g.name,
                          "' added to system '", name, "' has no function.");
    DeclareGuard(std::move(g.name), g.direction, std::move(g.function), std::move(g.reset),
                 g.options);
  }
}

GuardResetWrapper::~GuardResetWrapper() = default;

LeafContext& GuardResetWrapper::Sync(const LeafContext& c, const std::vector<int>& inputs) const {
  Context& inner = GetMutableScratch(c, inner_).get();
  auto& leaf = static_cast<LeafContext&>(inner);
  if (leaf.get_time() != c.get_time()) leaf.SetTime(c.get_time());
  leaf.SetContinuousState(c.get_continuous_state());
  for (int i = 0; i < c.num_numeric_parameters(); ++i)
    if (leaf.get_numeric_parameter(i) != c.get_numeric_parameter(i))
      leaf.SetNumericParameter(i, c.get_numeric_parameter(i));
  for (int i : inputs) leaf.FixInputPortValue(i, get_input_port(i).Eval(c));
  return leaf;
}

void GuardResetWrapper::DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const {
  wrapped_->CalcTimeDerivatives(Sync(c, all_inputs_), xdot);
}

}  // namespace poincare
