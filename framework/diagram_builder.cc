#include "poincare/framework/diagram_builder.h"

#include <functional>
#include <map>
#include <set>

namespace poincare {

namespace {
const char* KindName(PortDataType type) {
  return type == PortDataType::kVector ? "a vector port" : "an abstract port";
}
}  // namespace

DiagramBuilder::DiagramBuilder() = default;
DiagramBuilder::~DiagramBuilder() = default;

void DiagramBuilder::ThrowIfBuilt(const char* function) const {
  POINCARE_THROW_UNLESS(!built_, "DiagramBuilder::", function,
                        ": this builder has already built its diagram; a DiagramBuilder is "
                        "single-use. Make a new DiagramBuilder for another diagram.");
}

void DiagramBuilder::AddSystemImpl(std::unique_ptr<System> system) {
  ThrowIfBuilt("AddSystem()");
  POINCARE_THROW_UNLESS(system != nullptr, "DiagramBuilder::AddSystem(): the system is null.");
  POINCARE_THROW_UNLESS(!system->is_owned_by_builder_, "DiagramBuilder::AddSystem(): system '",
                        system->GetPathName(), "' already belongs to a builder or diagram.");
  if (system->get_name().empty())
    system->set_name(internal::StrCat(systems_.size(), "_unnamed"));
  system->is_owned_by_builder_ = true;
  systems_.push_back(std::move(system));
}

std::vector<const System*> DiagramBuilder::GetSystems() const {
  std::vector<const System*> result;
  for (const auto& s : systems_) result.push_back(s.get());
  return result;
}

SubsystemIndex DiagramBuilder::IndexOf(const System& system, const char* function,
                                       const PortBase& port) const {
  for (int i = 0; i < static_cast<int>(systems_.size()); ++i)
    if (systems_[i].get() == &system) return i;
  internal::ThrowLogicError(internal::StrCat(
      "DiagramBuilder::", function, ": ", port.GetDescription(),
      " belongs to a system that has not been added to this builder; add the system with "
      "AddSystem() or AddNamedSystem() first."));
}

void DiagramBuilder::CheckPortsCompatible(const char* function, const PortBase& source,
                                          const PortBase& destination) const {
  POINCARE_THROW_UNLESS(source.get_data_type() == destination.get_data_type(), "DiagramBuilder::",
                        function, ": kind mismatch: ", source.GetDescription(), " is ",
                        KindName(source.get_data_type()), " but ", destination.GetDescription(),
                        " is ", KindName(destination.get_data_type()), ".");
  if (source.get_data_type() == PortDataType::kVector) {
    POINCARE_THROW_UNLESS(source.size() == destination.size(), "DiagramBuilder::", function,
                          ": size mismatch: ", source.GetDescription(), " has size ",
                          source.size(), " but ", destination.GetDescription(), " has size ",
                          destination.size(), ".");
  } else {
    POINCARE_THROW_UNLESS(source.value_type() == destination.value_type(), "DiagramBuilder::",
                          function, ": type mismatch: ", source.GetDescription(), " carries '",
                          source.value_type_name(), "' but ", destination.GetDescription(),
                          " expects '", destination.value_type_name(), "'.");
  }
}

bool DiagramBuilder::IsConnectedOrExported(const InputPort& input) const {
  for (const auto& c : connections_)
    if (systems_[c.destination.subsystem].get() == &input.get_system() &&
        c.destination.port == input.get_index())
      return true;
  for (const auto& e : exported_inputs_)
    for (const auto& d : e.destinations)
      if (systems_[d.subsystem].get() == &input.get_system() && d.port == input.get_index())
        return true;
  return false;
}

void DiagramBuilder::Connect(const OutputPort& source, const InputPort& destination) {
  ThrowIfBuilt("Connect()");
  const int from = IndexOf(source.get_system(), "Connect()", source);
  const int to = IndexOf(destination.get_system(), "Connect()", destination);
  CheckPortsCompatible("Connect()", source, destination);
  POINCARE_THROW_UNLESS(!IsConnectedOrExported(destination), "DiagramBuilder::Connect(): ",
                        destination.GetDescription(),
                        " is already connected or exported; an input has exactly one source.");
  connections_.push_back({{from, source.get_index()}, {to, destination.get_index()}});
}

InputPortIndex DiagramBuilder::ExportInput(const InputPort& input, std::string name) {
  ThrowIfBuilt("ExportInput()");
  const int index = IndexOf(input.get_system(), "ExportInput()", input);
  if (name.empty()) name = input.get_name();
  for (const auto& e : exported_inputs_)
    POINCARE_THROW_UNLESS(e.name != name, "DiagramBuilder::ExportInput(): the diagram already "
                          "has an input named '", name, "'; pass another name, or use "
                          "ConnectInput() to feed ", input.GetDescription(), " from it.");
  POINCARE_THROW_UNLESS(!IsConnectedOrExported(input), "DiagramBuilder::ExportInput(): ",
                        input.GetDescription(), " is already connected or exported.");
  exported_inputs_.push_back({std::move(name), {{index, input.get_index()}}});
  return static_cast<int>(exported_inputs_.size()) - 1;
}

void DiagramBuilder::ConnectInput(std::string_view diagram_input_name, const InputPort& input) {
  ThrowIfBuilt("ConnectInput()");
  const int index = IndexOf(input.get_system(), "ConnectInput()", input);
  for (auto& e : exported_inputs_) {
    if (e.name != diagram_input_name) continue;
    const auto& first = systems_[e.destinations[0].subsystem]->get_input_port(e.destinations[0].port);
    CheckPortsCompatible("ConnectInput()", first, input);
    POINCARE_THROW_UNLESS(!IsConnectedOrExported(input), "DiagramBuilder::ConnectInput(): ",
                          input.GetDescription(), " is already connected or exported.");
    e.destinations.push_back({index, input.get_index()});
    return;
  }
  internal::ThrowLogicError(internal::StrCat("DiagramBuilder::ConnectInput(): the diagram has no "
                                             "exported input named '", diagram_input_name,
                                             "'; export one first with ExportInput()."));
}

OutputPortIndex DiagramBuilder::ExportOutput(const OutputPort& output, std::string name) {
  ThrowIfBuilt("ExportOutput()");
  const int index = IndexOf(output.get_system(), "ExportOutput()", output);
  if (name.empty()) name = output.get_name();
  for (const auto& e : exported_outputs_)
    POINCARE_THROW_UNLESS(e.name != name, "DiagramBuilder::ExportOutput(): the diagram already "
                          "has an output named '", name, "'; pass another name.");
  exported_outputs_.push_back({std::move(name), {index, output.get_index()}});
  return static_cast<int>(exported_outputs_.size()) - 1;
}

void DiagramBuilder::ThrowIfAlgebraicLoop() const {
  // Nodes are input ports (s, i) and output ports (s, j). Edges: output -> each connected
  // input; input -> each output of the same system with direct feedthrough from it.
  // A cycle is an algebraic loop.
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> fed_by_output;
  for (const auto& c : connections_)
    fed_by_output[{c.source.subsystem, c.source.port}].push_back(
        {c.destination.subsystem, c.destination.port});
  enum Mark { kNew, kActive, kDone };
  std::map<std::pair<int, int>, Mark> marks;  // keyed by input port
  std::vector<std::pair<int, int>> stack;     // inputs on the current path
  std::vector<int> via_output;                // output taken after each input on the path
  std::function<void(std::pair<int, int>)> visit = [&](std::pair<int, int> input) {
    marks[input] = kActive;
    stack.push_back(input);
    const System& sys = *systems_[input.first];
    for (int j = 0; j < sys.num_output_ports(); ++j) {
      if (!sys.HasDirectFeedthrough(input.second, j)) continue;
      via_output.push_back(j);
      for (const auto& next : fed_by_output[{input.first, j}]) {
        const Mark mark = marks.count(next) ? marks[next] : kNew;
        if (mark == kActive) {
          // Report the loop from `next` around to itself.
          size_t start = 0;
          while (stack[start] != next) ++start;
          std::string loop;
          for (size_t k = start; k < stack.size(); ++k) {
            const System& s = *systems_[stack[k].first];
            loop += internal::StrCat("system '", s.GetPathName(), "' input '",
                                     s.get_input_port(stack[k].second).get_name(),
                                     "' -> output '",
                                     s.get_output_port(via_output[k]).get_name(), "' -> ");
          }
          loop += internal::StrCat("back to system '", systems_[next.first]->GetPathName(),
                                   "' input '",
                                   systems_[next.first]->get_input_port(next.second).get_name(),
                                   "'");
          internal::ThrowLogicError(internal::StrCat(
              "DiagramBuilder::Build(): algebraic loop: ", loop,
              ". Every output on the loop depends directly on the input before it. Break the "
              "loop with a state (an Integrator, a ZeroOrderHold), or declare the outputs' "
              "prerequisites so that they do not read those inputs."));
        }
        if (mark == kNew) visit(next);
      }
      via_output.pop_back();
    }
    stack.pop_back();
    marks[input] = kDone;
  };
  for (int s = 0; s < static_cast<int>(systems_.size()); ++s)
    for (int i = 0; i < systems_[s]->num_input_ports(); ++i)
      if (!marks.count({s, i})) visit({s, i});
}

std::unique_ptr<Diagram> DiagramBuilder::Build(std::string name) {
  ThrowIfBuilt("Build()");
  std::set<std::string> names;
  for (const auto& s : systems_)
    POINCARE_THROW_UNLESS(names.insert(s->get_name()).second,
                          "DiagramBuilder::Build(): two systems are named '", s->get_name(),
                          "'; names must be unique within a diagram. Give each a distinct name "
                          "with AddNamedSystem().");
  std::string unconnected;
  for (const auto& s : systems_)
    for (int i = 0; i < s->num_input_ports(); ++i)
      if (!IsConnectedOrExported(s->get_input_port(i))) {
        if (!unconnected.empty()) unconnected += "; ";
        unconnected += s->get_input_port(i).GetDescription();
      }
  POINCARE_THROW_UNLESS(unconnected.empty(), "DiagramBuilder::Build(): unconnected input: ",
                        unconnected,
                        ". Connect each input to an output with Connect(), or export it as an "
                        "input of the diagram with ExportInput().");
  ThrowIfAlgebraicLoop();
  built_ = true;
  std::unique_ptr<Diagram> diagram(
      new Diagram(std::move(systems_), connections_, exported_inputs_, exported_outputs_));
  diagram->set_name(std::move(name));
  return diagram;
}

}  // namespace poincare
