#pragma once
/// @file
/// DiagramBuilder: adds systems, connects their ports, exports diagram ports, and builds
/// a Diagram after checking the topology.
///
/// Checks and their errors (each names the systems and ports involved):
///  - Connect(): both ports belong to systems of this builder; kinds agree (vector or
///    abstract); vector sizes or abstract types agree; the input is not yet connected.
///  - Build(): system names are unique; every input is connected or exported; there is
///    no algebraic loop (a cycle of direct-feedthrough paths).
/// A builder is single-use: every call after Build() throws.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "poincare/framework/diagram.h"

namespace poincare {

class DiagramBuilder {
 public:
  DiagramBuilder();
  DiagramBuilder(const DiagramBuilder&) = delete;
  DiagramBuilder& operator=(const DiagramBuilder&) = delete;
  ~DiagramBuilder();

  /// Takes ownership of `system` and returns a non-owning pointer to it, valid for the
  /// life of the built diagram. An unnamed system is named "<index>_unnamed".
  template <class S>
  S* AddSystem(std::unique_ptr<S> system) {
    S* raw = system.get();
    AddSystemImpl(std::unique_ptr<System>(std::move(system)));
    return raw;
  }
  /// As AddSystem(), setting the name first.
  template <class S>
  S* AddNamedSystem(std::string name, std::unique_ptr<S> system) {
    POINCARE_THROW_UNLESS(system != nullptr, "DiagramBuilder::AddNamedSystem(): the system '",
                          name, "' is null.");
    system->set_name(std::move(name));
    return AddSystem(std::move(system));
  }

  /// Connects an output to an input.
  /// @throws std::exception on any mismatch (see the file comment).
  void Connect(const OutputPort& source, const InputPort& destination);
  /// Exports `input` as an input port of the diagram; returns the diagram port index.
  /// The name defaults to the input's name; it must be unique among exported inputs.
  InputPortIndex ExportInput(const InputPort& input, std::string name = "");
  /// Feeds one more subsystem input from an already exported diagram input.
  void ConnectInput(std::string_view diagram_input_name, const InputPort& input);
  /// Exports `output` as an output port of the diagram; returns the diagram port index.
  OutputPortIndex ExportOutput(const OutputPort& output, std::string name = "");

  /// True if `input` is connected or exported.
  bool IsConnectedOrExported(const InputPort& input) const;
  /// The systems added so far.
  std::vector<const System*> GetSystems() const;
  bool already_built() const { return built_; }

  /// Builds the diagram (named `name`). Ownership of the systems moves to it.
  /// @throws std::exception on duplicate names, unconnected inputs or algebraic loops.
  std::unique_ptr<Diagram> Build(std::string name = "diagram");

 private:
  void AddSystemImpl(std::unique_ptr<System> system);
  void ThrowIfBuilt(const char* function) const;
  SubsystemIndex IndexOf(const System& system, const char* function, const PortBase& port) const;
  void CheckPortsCompatible(const char* function, const PortBase& a, const PortBase& b) const;
  void ThrowIfAlgebraicLoop() const;

  bool built_ = false;
  std::vector<std::unique_ptr<System>> systems_;
  std::vector<Diagram::Connection> connections_;
  std::vector<Diagram::ExportedInput> exported_inputs_;
  std::vector<Diagram::ExportedOutput> exported_outputs_;
};

}  // namespace poincare
