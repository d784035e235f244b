#include "poincare/framework/system.h"

#include "poincare/framework/context.h"
#include "poincare/framework/diagram.h"
#include "poincare/framework/diagram_context.h"
#include "poincare/framework/system_names.h"

namespace poincare {

namespace {
template <typename Ports>
std::string ListPortNames(const Ports& ports) {
  std::vector<std::string> names;
  for (const auto& port : ports) names.push_back(port->get_name());
  return QuoteNames(names);
}
}  // namespace

System::~System() = default;

void System::set_name(std::string name) {
  POINCARE_THROW_UNLESS(!is_owned_by_builder_, "System::set_name(): system '", name_,
                        "' already belongs to a DiagramBuilder or Diagram; name it before "
                        "adding it (or use AddNamedSystem()).");
  POINCARE_THROW_UNLESS(name.find('/') == std::string::npos, "System::set_name(): the name '",
                        name, "' contains '/', which separates names in system paths.");
  name_ = std::move(name);
}

std::string System::GetPathName() const {
  const std::string own = name_.empty() ? std::string("(unnamed)") : name_;
  return parent_ ? JoinSystemPath(parent_->GetPathName(), own) : own;
}

void System::ThrowPortOutOfRange(int index, bool is_input) const {
  if (is_input)
    internal::ThrowLogicError(internal::StrCat(
        "System::get_input_port(): system '", GetPathName(), "' has ", num_input_ports(),
        " input ports, so index ", index, " is out of range; its inputs are ",
        ListPortNames(input_ports_), "."));
  internal::ThrowLogicError(internal::StrCat(
      "System::get_output_port(): system '", GetPathName(), "' has ", num_output_ports(),
      " output ports, so index ", index, " is out of range; its outputs are ",
      ListPortNames(output_ports_), "."));
}

const InputPort& System::GetInputPort(std::string_view name) const {
  for (const auto& port : input_ports_)
    if (port->get_name() == name) return *port;
  internal::ThrowLogicError(internal::StrCat(
      "System::GetInputPort(): system '", GetPathName(), "' has no input port named '", name,
      "'; valid names are ", ListPortNames(input_ports_), "."));
}

const OutputPort& System::GetOutputPort(std::string_view name) const {
  for (const auto& port : output_ports_)
    if (port->get_name() == name) return *port;
  internal::ThrowLogicError(internal::StrCat(
      "System::GetOutputPort(): system '", GetPathName(), "' has no output port named '", name,
      "'; valid names are ", ListPortNames(output_ports_), "."));
}

bool System::HasInputPort(std::string_view name) const {
  for (const auto& port : input_ports_)
    if (port->get_name() == name) return true;
  return false;
}

bool System::HasOutputPort(std::string_view name) const {
  for (const auto& port : output_ports_)
    if (port->get_name() == name) return true;
  return false;
}

std::unique_ptr<Context> System::CreateDefaultContext() const {
  std::unique_ptr<Context> context = DispatchCreateDefaultContext();
  DispatchSetDefaultContext(context.get());
  return context;
}

void System::SetDefaultContext(Context* context) const {
  POINCARE_THROW_UNLESS(context != nullptr, "System::SetDefaultContext(): context is null.");
  ValidateContext(*context, "System::SetDefaultContext()");
  DispatchSetDefaultContext(context);
}

void System::CalcTimeDerivatives(const Context& context, Eigen::VectorXd* derivatives) const {
  ValidateContext(context, "System::CalcTimeDerivatives()");
  POINCARE_THROW_UNLESS(derivatives != nullptr,
                        "System::CalcTimeDerivatives(): derivatives is null.");
  const int n = num_continuous_states();
  if (derivatives->size() != n) derivatives->resize(n);
  DerivativeOutput output(derivatives, *this);
  DispatchCalcTimeDerivatives(context, &output);
}

void System::CalcTimeDerivatives(const Context& context, DerivativeOutput* derivatives) const {
  ValidateContext(context, "System::CalcTimeDerivatives()");
  POINCARE_THROW_UNLESS(derivatives != nullptr,
                        "System::CalcTimeDerivatives(): derivatives is null.");
  const int n = num_continuous_states();
  POINCARE_THROW_UNLESS(derivatives->size() == n, "System::CalcTimeDerivatives(): system '",
                        GetPathName(), "' has ", n, " continuous states but the output has ",
                        derivatives->size(), " elements.");
  DerivativeOutput output(derivatives->data(), n, *this);
  DispatchCalcTimeDerivatives(context, &output);
}

bool System::HasAnyDirectFeedthrough() const {
  for (int i = 0; i < num_input_ports(); ++i)
    for (int j = 0; j < num_output_ports(); ++j)
      if (HasDirectFeedthrough(i, j)) return true;
  return false;
}

const Context& System::GetMyContextFromRoot(const Context& root) const {
  return GetMyMutableContextFromRoot(const_cast<Context*>(&root));
}

Context& System::GetMyMutableContextFromRoot(Context* root) const {
  POINCARE_THROW_UNLESS(root != nullptr, "System::GetMyContextFromRoot(): the context is null.");
  if (&root->get_system() == this) return *root;
  // The chain of subsystem indices from the root's system down to this one.
  std::vector<int> path;
  const System* s = this;
  while (s != nullptr && s != &root->get_system()) {
    path.push_back(s->index_in_parent_);
    s = s->parent_;
  }
  POINCARE_THROW_UNLESS(s != nullptr, "System::GetMyContextFromRoot(): the context belongs to "
                        "system '", root->get_system().GetPathName(), "', which does not "
                        "contain system '", GetPathName(), "'.");
  Context* current = root;
  for (auto it = path.rbegin(); it != path.rend(); ++it)
    current = &static_cast<DiagramContext*>(current)->GetMutableSubcontext(*it);
  return *current;
}

void System::ValidateContext(const Context& context, const char* function) const {
  if (&context.get_system() == this) return;
  const std::string theirs = context.get_system().GetPathName(), mine = GetPathName();
  // Two systems can have the same path (two diagrams both named 'world'): say they differ.
  const std::string same_name =
      theirs == mine ? " (another system of the same path: two different systems are both "
                       "named '" + mine + "'; give them different names to tell them apart)"
                     : "";
  internal::ThrowLogicError(internal::StrCat(
      function, ": the context belongs to system '", theirs, "', not to system '", mine, "'",
      same_name, ". For a subsystem of a diagram, get its context with "
      "Diagram::GetSubsystemContext()."));
}

void System::CheckPortName(const std::string& name, bool is_input) const {
  POINCARE_THROW_UNLESS(!name.empty(), "System: system '", GetPathName(), "' declares an ",
                        is_input ? "input" : "output", " port with an empty name.");
  POINCARE_THROW_UNLESS(is_input ? !HasInputPort(name) : !HasOutputPort(name), "System: system '",
                        GetPathName(), "' declares two ", is_input ? "input" : "output",
                        " ports named '", name, "'; port names must be unique.");
}

InputPort& System::AddInputPort(std::string name, PortDataType data_type, int size,
                                std::vector<std::string> element_names,
                                std::unique_ptr<AbstractValue> model_value) {
  CheckPortName(name, true);
  POINCARE_THROW_UNLESS(size >= 0, "System: input port '", name, "' of system '", GetPathName(),
                        "' has negative size ", size, ".");
  POINCARE_THROW_UNLESS(element_names.empty() || static_cast<int>(element_names.size()) == size,
                        "System: input port '", name, "' of system '", GetPathName(), "' has ",
                        size, " elements but ", element_names.size(), " element names.");
  input_ports_.push_back(std::make_unique<InputPort>(this, num_input_ports(), std::move(name),
                                                     data_type, size, std::move(element_names),
                                                     std::move(model_value)));
  return *input_ports_.back();
}

OutputPort& System::AddOutputPort(std::string name, PortDataType data_type, int size,
                                  std::vector<std::string> element_names,
                                  std::unique_ptr<AbstractValue> model_value) {
  CheckPortName(name, false);
  POINCARE_THROW_UNLESS(size >= 0, "System: output port '", name, "' of system '",
                        GetPathName(), "' has negative size ", size, ".");
  POINCARE_THROW_UNLESS(element_names.empty() || static_cast<int>(element_names.size()) == size,
                        "System: output port '", name, "' of system '", GetPathName(),
                        "' has ", size, " elements but ", element_names.size(),
                        " element names.");
  output_ports_.push_back(std::make_unique<OutputPort>(
      this, num_output_ports(), std::move(name), data_type, size, std::move(element_names),
      std::move(model_value)));
  return *output_ports_.back();
}

}  // namespace poincare
