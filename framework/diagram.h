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
    SubsystemIndex subsystem;
    int port = -1;  ///< An input or an output port of `subsystem`, as the container says.
  };
  /// Where an input of a direct subsystem gets its value: an output of a sibling, or an
  /// input port of this diagram (exported).
  struct InputSource {
    bool from_diagram_input = false;
    SubsystemIndex subsystem;  ///< The sibling, if !from_diagram_input.
    int port = -1;       ///< The sibling's output port, or this diagram's input port.
  };

  ~Diagram() override;

  int num_subsystems() const { return static_cast<int>(subsystems_.size()); }
  const System& get_subsystem(SubsystemIndex index) const { return *subsystems_.at(index); }
  /// @throws std::exception if there is no direct subsystem `name` (lists the names).
  const System& GetSubsystemByName(std::string_view name) const;
  bool HasSubsystemNamed(std::string_view name) const;

  int num_continuous_states() const final { return num_xc_; }
  bool HasDirectFeedthrough(InputPortIndex input_port, OutputPortIndex output_port) const final;
  void GetLeafSystems(std::vector<const LeafSystem*>* leaves) const final;

  /// The context of `subsystem` (a system anywhere inside this diagram) within
  /// `context`, a context of this diagram.
  /// @throws std::exception if `subsystem` is not inside this diagram.
  const Context& GetSubsystemContext(const System& subsystem, const Context& context) const;
  Context& GetMutableSubsystemContext(const System& subsystem, Context* context) const;

  // Topology, for DiagramContext, graph export and analysis.
  const InputSource& get_input_source(SubsystemIndex subsystem, InputPortIndex input_port) const {
    return input_sources_[subsystem][input_port];
  }
  /// The subsystem inputs that diagram input `input_port` feeds.
  const std::vector<PortLocator>& get_exported_input_destinations(
      InputPortIndex input_port) const {
    return exported_inputs_[input_port];
  }
  /// The subsystem output that diagram output `output_port` is.
  const PortLocator& get_exported_output_source(OutputPortIndex output_port) const {
    return exported_outputs_[output_port];
  }
  /// The subsystem inputs that output `port` of `subsystem` feeds.
  const std::vector<PortLocator>& get_output_destinations(SubsystemIndex subsystem,
                                                          OutputPortIndex port) const {
    return output_destinations_[subsystem][port];
  }
  /// The diagram outputs that output `port` of `subsystem` is exported as.
  const std::vector<OutputPortIndex>& get_output_exports(SubsystemIndex subsystem,
                                                         OutputPortIndex port) const {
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
  std::vector<std::vector<std::vector<OutputPortIndex>>> output_exports_;
  std::vector<std::vector<char>> feedthrough_;  // [input][output]
  std::vector<const LeafSystem*> leaves_;
  std::vector<int> leaf_xc_offsets_;
  int num_xc_ = 0;
};

}  // namespace poincare
