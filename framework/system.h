#pragma once
/// @file
/// System: the common interface of leaf systems and diagrams.
///
/// A System is immutable after construction (STYLE rule 3): its ports, state layout,
/// parameters and guards are declared in its constructor, and every value lives in a
/// Context made by CreateDefaultContext(). One System may be simulated from many threads
/// at once, one Context per thread.
///
/// Units: SI throughout (seconds for time).

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "poincare/framework/derivative_output.h"
#include "poincare/framework/port.h"
#include "poincare/framework/type_safe_index.h"

namespace poincare {

class Context;
class Diagram;
class LeafSystem;

/// The base class of LeafSystem and Diagram.
class System {
 public:
  System(const System&) = delete;
  System& operator=(const System&) = delete;
  System(System&&) = delete;
  System& operator=(System&&) = delete;
  virtual ~System();

  /// The system's name, unique among its siblings in a diagram.
  const std::string& get_name() const { return name_; }
  /// Sets the name. @throws std::exception once the system belongs to a diagram.
  void set_name(std::string name);
  /// The names from the root diagram down to this system, joined by '/'
  /// ("coupled_hoppers/hopper1"). Used by every message that says where.
  std::string GetPathName() const;
  /// The diagram that owns this system, or null for a root.
  const Diagram* get_parent() const { return parent_; }
  /// The index of this system among its parent's subsystems, or -1 for a root.
  SubsystemIndex get_index_in_parent() const { return index_in_parent_; }

  int num_input_ports() const { return static_cast<int>(input_ports_.size()); }
  int num_output_ports() const { return static_cast<int>(output_ports_.size()); }
  /// @throws std::exception if `index` is out of range.
  const InputPort& get_input_port(InputPortIndex index) const {
    if (index < 0 || index >= num_input_ports()) ThrowPortOutOfRange(index, true);
    return *input_ports_[index];
  }
  /// @throws std::exception if `index` is out of range.
  const OutputPort& get_output_port(OutputPortIndex index) const {
    if (index < 0 || index >= num_output_ports()) ThrowPortOutOfRange(index, false);
    return *output_ports_[index];
  }
  /// Finds a port by name, O(number of ports).
  /// @throws std::exception if there is none; the message lists the valid names.
  const InputPort& GetInputPort(std::string_view name) const;
  const OutputPort& GetOutputPort(std::string_view name) const;
  bool HasInputPort(std::string_view name) const;
  bool HasOutputPort(std::string_view name) const;

  /// Makes a Context for this system with every value at its default (model) value.
  std::unique_ptr<Context> CreateDefaultContext() const;
  /// Resets every state and parameter of `context` to its default, keeping fixed inputs.
  void SetDefaultContext(Context* context) const;

  /// The size of the continuous state (for a diagram: the sum over its leaves, in the
  /// order of its leaves).
  virtual int num_continuous_states() const = 0;
  /// Computes the time derivatives of the continuous state.
  /// @param[in] context a context of this system.
  /// @param[out] derivatives resized to num_continuous_states().
  /// @throws std::exception if `context` does not belong to this system.
  void CalcTimeDerivatives(const Context& context, Eigen::VectorXd* derivatives) const;
  /// Computes the time derivatives into a view of num_continuous_states() elements (as a
  /// leaf that wraps a system writes them into its own derivatives).
  /// @throws std::exception if `derivatives` has another size.
  void CalcTimeDerivatives(const Context& context, DerivativeOutput* derivatives) const;

  /// True if output `output_port` may depend directly (without passing through state) on
  /// input `input_port`. Decided from the declared prerequisites.
  virtual bool HasDirectFeedthrough(InputPortIndex input_port,
                                    OutputPortIndex output_port) const = 0;
  /// True if any output depends directly on any input.
  bool HasAnyDirectFeedthrough() const;

  /// The leaf systems of this system in depth-first order (for a leaf: itself). Leaf
  /// contexts, continuous-state segments and guards follow this order.
  virtual void GetLeafSystems(std::vector<const LeafSystem*>* leaves) const = 0;

  /// This system's context within `root`, a context of this system or of a diagram that
  /// contains it at any depth. O(depth).
  /// @throws std::exception if `root` is neither; the message names both systems.
  const Context& GetMyContextFromRoot(const Context& root) const;
  Context& GetMyMutableContextFromRoot(Context* root) const;

  /// @throws std::exception naming `function` if `context` is not a context of this
  /// system.
  void ValidateContext(const Context& context, const char* function) const;

 protected:
  System() = default;
  InputPort& AddInputPort(std::string name, PortDataType data_type, int size,
                          std::vector<std::string> element_names,
                          std::unique_ptr<AbstractValue> model_value);
  OutputPort& AddOutputPort(std::string name, PortDataType data_type, int size,
                            std::vector<std::string> element_names,
                            std::unique_ptr<AbstractValue> model_value);

  virtual std::unique_ptr<Context> DispatchCreateDefaultContext() const = 0;
  virtual void DispatchSetDefaultContext(Context* context) const = 0;
  /// `derivatives` has num_continuous_states() elements and names this system.
  virtual void DispatchCalcTimeDerivatives(const Context& context,
                                           DerivativeOutput* derivatives) const = 0;

 private:
  friend class Diagram;
  friend class DiagramBuilder;
  void CheckPortName(const std::string& name, bool is_input) const;
  [[noreturn]] void ThrowPortOutOfRange(int index, bool is_input) const;

  std::string name_;
  const Diagram* parent_ = nullptr;
  SubsystemIndex index_in_parent_;
  bool is_owned_by_builder_ = false;
  std::vector<std::unique_ptr<InputPort>> input_ports_;
  std::vector<std::unique_ptr<OutputPort>> output_ports_;
};

}  // namespace poincare
