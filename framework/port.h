#pragma once
/// @file
/// Typed input and output ports. A vector port carries an Eigen::VectorXd of fixed size
/// (with optional element names); an abstract port carries a value of one C++ type.
/// Ports belong to a System and live as long as it; DiagramBuilder::Connect() checks that
/// the two ends agree in kind, size and type.

#include <memory>
#include <string>
#include <typeinfo>
#include <vector>

#include <Eigen/Core>

#include "poincare/framework/abstract_value.h"
#include "poincare/framework/context.h"
#include "poincare/framework/prerequisites.h"
#include "poincare/framework/type_safe_index.h"

namespace poincare {

class System;
class Context;
class Guard;
class LeafSystem;

/// Whether a port carries a numeric vector or an arbitrary C++ value.
enum class PortDataType { kVector, kAbstract };

/// What an input and an output port have in common.
class PortBase {
 public:
  PortBase(const PortBase&) = delete;
  PortBase& operator=(const PortBase&) = delete;
  virtual ~PortBase() = default;

  const System& get_system() const { return *system_; }
  /// The port's index among its system's inputs or outputs (as the kind's index type from
  /// InputPort::get_index() and OutputPort::get_index()).
  int get_index() const { return index_; }
  const std::string& get_name() const { return name_; }
  PortDataType get_data_type() const { return data_type_; }
  /// The vector size; 0 for an abstract port.
  int size() const { return size_; }
  /// Optional names of the vector elements (empty if none were declared).
  const std::vector<std::string>& element_names() const { return element_names_; }
  /// For an abstract port, the type of its value; for a vector port, Eigen::VectorXd.
  const std::type_info& value_type() const;
  /// The demangled name of value_type(), for messages.
  std::string value_type_name() const { return internal::DemangleTypeName(value_type()); }
  /// For an abstract port, a value of its type (the model value); null for vector ports.
  const AbstractValue* abstract_model_value() const { return model_value_.get(); }
  /// "input port 'u' of system 'diagram/gain'" or "output port ...", for messages.
  std::string GetDescription() const;

 protected:
  PortBase(const System* system, int index, std::string name, bool is_input,
           PortDataType data_type, int size, std::vector<std::string> element_names,
           std::unique_ptr<AbstractValue> model_value);

 private:
  const System* system_;
  int index_;
  std::string name_;
  bool is_input_;
  PortDataType data_type_;
  int size_;
  std::vector<std::string> element_names_;
  std::unique_ptr<AbstractValue> model_value_;
};

/// An input port. Its value comes from the output it is connected to in a Diagram, or
/// from a value fixed in the Context (Context::FixInputPortValue()).
class InputPort final : public PortBase {
 public:
  InputPort(const System* system, InputPortIndex index, std::string name,
            PortDataType data_type, int size, std::vector<std::string> element_names,
            std::unique_ptr<AbstractValue> model_value)
      : PortBase(system, index, std::move(name), true, data_type, size,
                 std::move(element_names), std::move(model_value)) {}

  InputPortIndex get_index() const { return PortBase::get_index(); }

  /// Evaluates a vector input in `context` (a context of this port's system). O(1): the
  /// context holds a pointer to the value that feeds it.
  /// @throws std::exception if the port is abstract, or is neither connected nor fixed.
  const Eigen::VectorXd& Eval(const Context& context) const {
    if (&context.get_system() != &get_system() || get_data_type() != PortDataType::kVector)
      ThrowCannotEval(context);
    return context.EvalVectorInput(get_index());
  }
  /// Evaluates an abstract input as a T. @throws std::exception on a type mismatch.
  template <typename T>
  const T& Eval(const Context& context) const {
    return EvalAbstract(context).get_value<T>();
  }
  const AbstractValue& EvalAbstract(const Context& context) const;
  /// True if a value is available: connected in a diagram, or fixed in the context.
  bool HasValue(const Context& context) const;

 private:
  [[noreturn]] void ThrowCannotEval(const Context& context) const;
};

/// An output port, computed on demand from its system's Context and cached there.
class OutputPort final : public PortBase {
 public:
  OutputPort(const System* system, OutputPortIndex index, std::string name,
             PortDataType data_type, int size, std::vector<std::string> element_names,
             std::unique_ptr<AbstractValue> model_value)
      : PortBase(system, index, std::move(name), false, data_type, size,
                 std::move(element_names), std::move(model_value)) {}

  OutputPortIndex get_index() const { return PortBase::get_index(); }

  /// Evaluates (cached) a vector output in `context`, a context of this port's system.
  const Eigen::VectorXd& Eval(const Context& context) const;
  /// Evaluates (cached) an abstract output as a T.
  template <typename T>
  const T& Eval(const Context& context) const {
    return EvalAbstract(context).get_value<T>();
  }
  const AbstractValue& EvalAbstract(const Context& context) const;

  /// The guard whose value this port carries (LeafSystem::DeclareGuardOutputPort()), or
  /// null. A guard declared on an input fed by such a port (LeafSystem::DeclareInputGuard())
  /// has the same value wherever it is evaluated: the Simulator evaluates the two once.
  const Guard* get_guard_value() const { return guard_value_; }

 private:
  friend class LeafSystem;
  const Guard* guard_value_ = nullptr;
};

}  // namespace poincare
