#pragma once
/// @file
/// Diagram: a System composed of subsystems (leaves or diagrams) whose ports are
/// connected. Made only by DiagramBuilder::Build(), which has checked the topology. A
/// Diagram owns its subsystems; a diagram can be a subsystem of another (they nest).
///
/// The continuous state of a diagram is the concatenation of its leaves' states in
/// GetLeafSystems() order. Units: SI.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "poincare/framework/system.h"

namespace poincare {

class DiagramBuilder;
class DiagramContext;

class Diagram final : public System {
 public:
  /// A port of a direct subsystem.
  struct PortLocator {
    int subsystem = -1;
    int port = -1;
  };
  /// Where an input of a direct subsystem gets its value: an output of a sibling, or an
  /// input port of this diagram (exported).
  struct InputSource {
    bool from_diagram_input = false;
    int subsystem = -1;  ///< The sibling, if !from_diagram_input.
    int port = -1;       ///< The sibling's output port, or this diagram's input port.
  };

  ~Diagram() override;

  int num_subsystems() const { return static_cast<int>(subsystems_.size()); }
  const System& get_subsystem(int index) const { return *subsystems_.at(index); }
  /// @throws std::exception if there is no direct subsystem `name` (lists the names).
  const System& GetSubsystemByName(std::string_view name) const;
  bool HasSubsystemNamed(std::string_view name) const;

  int num_continuous_states() const final { return num_xc_; }
  bool HasDirectFeedthrough(int input_port, int output_port) const final;
  void GetLeafSystems(std::vector<const LeafSystem*>* leaves) const final;

  /// The context of `subsystem` (a system anywhere inside this diagram) within
  /// `context`, a context of this diagram.
  /// @throws std::exception if `subsystem` is not inside this diagram.
  const Context& GetSubsystemContext(const System& subsystem, const Context& context) const;
  Context& GetMutableSubsystemContext(const System& subsystem, Context* context) const;

  // Topology, for DiagramContext, graph export and analysis.
  const InputSource& get_input_source(int subsystem, int input_port) const {
    return input_sources_[subsystem][input_port];
  }
  const std::vector<PortLocator>& get_exported_input_destinations(int input_port) const {
    return exported_inputs_[input_port];
  }
  const PortLocator& get_exported_output_source(int output_port) const {
    return exported_outputs_[output_port];
  }
  const std::vector<PortLocator>& get_output_destinations(int subsystem, int port) const {
    return output_destinations_[subsystem][port];
  }
  const std::vector<int>& get_output_exports(int subsystem, int port) const {
    return output_exports_[subsystem][port];
  }
  const std::vector<int>& leaf_continuous_state_offsets() const { return leaf_xc_offsets_; }

 private:
  friend class DiagramBuilder;
  struct Connection {
    PortLocator source;       // output of a subsystem
    PortLocator destination;  // input of a subsystem
  };
  struct ExportedInput {
    std::string name;
    std::vector<PortLocator> destinations;
  };
  struct ExportedOutput {
    std::string name;
    PortLocator source;
  };
  Diagram(std::vector<std::unique_ptr<System>> subsystems,
          const std::vector<Connection>& connections,
          const std::vector<ExportedInput>& exported_inputs,
          const std::vector<ExportedOutput>& exported_outputs);
  std::unique_ptr<Context> DispatchCreateDefaultContext() const final;
  void DispatchSetDefaultContext(Context* context) const final;
  void DispatchCalcTimeDerivatives(const Context& context,
                                   DerivativeOutput* derivatives) const final;
  std::vector<int> PathTo(const System& subsystem) const;

  std::vector<std::unique_ptr<System>> subsystems_;
  std::vector<std::vector<InputSource>> input_sources_;
  std::vector<std::vector<PortLocator>> exported_inputs_;
  std::vector<PortLocator> exported_outputs_;
  std::vector<std::vector<std::vector<PortLocator>>> output_destinations_;
  std::vector<std::vector<std::vector<int>>> output_exports_;
  std::vector<std::vector<char>> feedthrough_;  // [input][output]
  std::vector<const LeafSystem*> leaves_;
  std::vector<int> leaf_xc_offsets_;
  int num_xc_ = 0;
};

}  // namespace poincare
