#include "poincare/framework/port.h"

#include "poincare/framework/context.h"
#include "poincare/framework/system.h"

namespace poincare {

PortBase::PortBase(const System* system, int index, std::string name, bool is_input,
                   PortDataType data_type, int size, std::vector<std::string> element_names,
                   std::unique_ptr<AbstractValue> model_value)
    : system_(system),
      index_(index),
      name_(std::move(name)),
      is_input_(is_input),
      data_type_(data_type),
      size_(size),
      element_names_(std::move(element_names)),
      model_value_(std::move(model_value)) {}

const std::type_info& PortBase::value_type() const {
  return model_value_ ? model_value_->type_info() : typeid(Eigen::VectorXd);
}

std::string PortBase::GetDescription() const {
  return internal::StrCat(is_input_ ? "input" : "output", " port '", name_, "' of system '",
                          system_->GetPathName(), "'");
}

namespace {
void CheckContextAndKind(const PortBase& port, const Context& context, PortDataType wanted,
                         const char* function) {
  port.get_system().ValidateContext(context, function);
  POINCARE_THROW_UNLESS(port.get_data_type() == wanted, function, ": ", port.GetDescription(),
                        " is ", wanted == PortDataType::kVector ? "abstract" : "a vector port",
                        "; use ",
                        wanted == PortDataType::kVector ? "Eval<T>() with its value type '" +
                                                              port.value_type_name() + "'"
                                                        : std::string("Eval() for vectors"),
                        ".");
}
}  // namespace

void InputPort::ThrowCannotEval(const Context& context) const {
  CheckContextAndKind(*this, context, PortDataType::kVector, "InputPort::Eval()");
  internal::ThrowLogicError("InputPort::Eval(): unreachable");
}

const AbstractValue& InputPort::EvalAbstract(const Context& context) const {
  CheckContextAndKind(*this, context, PortDataType::kAbstract, "InputPort::Eval<T>()");
  return context.EvalAbstractInput(get_index());
}

bool InputPort::HasValue(const Context& context) const {
  get_system().ValidateContext(context, "InputPort::HasValue()");
  return context.HasInputValue(get_index());
}

const Eigen::VectorXd& OutputPort::Eval(const Context& context) const {
  CheckContextAndKind(*this, context, PortDataType::kVector, "OutputPort::Eval()");
  return context.EvalVectorOutput(get_index());
}

const AbstractValue& OutputPort::EvalAbstract(const Context& context) const {
  CheckContextAndKind(*this, context, PortDataType::kAbstract, "OutputPort::Eval<T>()");
  return context.EvalAbstractOutput(get_index());
}

}  // namespace poincare
