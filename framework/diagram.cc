#include "poincare/framework/diagram.h"

#include <functional>

#include "poincare/framework/diagram_context.h"
#include "poincare/framework/evaluation_plan.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/framework/system_names.h"

namespace poincare {

Diagram::Diagram(std::vector<std::unique_ptr<System>> subsystems,
                 const std::vector<Connection>& connections,
                 const std::vector<ExportedInput>& exported_inputs,
                 const std::vector<ExportedOutput>& exported_outputs)
    : subsystems_(std::move(subsystems)) {
  const int n = num_subsystems();
  input_sources_.resize(n);
  output_destinations_.resize(n);
  output_exports_.resize(n);
  for (int s = 0; s < n; ++s) {
    System& sub = *subsystems_[s];
    sub.parent_ = this;
    sub.index_in_parent_ = s;
    input_sources_[s].resize(sub.num_input_ports());
    output_destinations_[s].resize(sub.num_output_ports());
    output_exports_[s].resize(sub.num_output_ports());
  }
  for (const Connection& c : connections) {
    input_sources_[c.destination.subsystem][c.destination.port] = {false, c.source.subsystem,
                                                                  c.source.port};
    output_destinations_[c.source.subsystem][c.source.port].push_back(c.destination);
  }
  for (int e = 0; e < static_cast<int>(exported_inputs.size()); ++e) {
    const ExportedInput& in = exported_inputs[e];
    const InputPort& first =
        subsystems_[in.destinations[0].subsystem]->get_input_port(in.destinations[0].port);
    AddInputPort(in.name, first.get_data_type(), first.size(), first.element_names(),
                 first.abstract_model_value() ? first.abstract_model_value()->Clone() : nullptr);
    exported_inputs_.push_back(in.destinations);
    for (const PortLocator& d : in.destinations)
      input_sources_[d.subsystem][d.port] = {true, -1, e};
  }
  for (int e = 0; e < static_cast<int>(exported_outputs.size()); ++e) {
    const ExportedOutput& out = exported_outputs[e];
    const OutputPort& source =
        subsystems_[out.source.subsystem]->get_output_port(out.source.port);
    AddOutputPort(out.name, source.get_data_type(), source.size(), source.element_names(),
                  source.abstract_model_value() ? source.abstract_model_value()->Clone()
                                                : nullptr);
    exported_outputs_.push_back(out.source);
    output_exports_[out.source.subsystem][out.source.port].push_back(e);
  }
  GetLeafSystems(&leaves_);
  for (const LeafSystem* leaf : leaves_) {
    leaf_xc_offsets_.push_back(num_xc_);
    num_xc_ += leaf->num_continuous_states();
  }
  // Direct feedthrough of the diagram: does exported input i reach exported output j
  // through connections and the subsystems' own feedthrough?
  feedthrough_.assign(num_input_ports(), std::vector<char>(num_output_ports(), 0));
  for (int i = 0; i < num_input_ports(); ++i) {
    std::vector<std::vector<char>> reached(n);
    for (int s = 0; s < n; ++s) reached[s].assign(subsystems_[s]->num_output_ports(), 0);
    std::function<void(const PortLocator&)> visit_input = [&](const PortLocator& in) {
      const System& sub = *subsystems_[in.subsystem];
      for (int j = 0; j < sub.num_output_ports(); ++j) {
        if (reached[in.subsystem][j] || !sub.HasDirectFeedthrough(in.port, j)) continue;
        reached[in.subsystem][j] = 1;
        for (const PortLocator& next : output_destinations_[in.subsystem][j]) visit_input(next);
      }
    };
    for (const PortLocator& d : exported_inputs_[i]) visit_input(d);
    for (int j = 0; j < num_output_ports(); ++j)
      feedthrough_[i][j] = reached[exported_outputs_[j].subsystem][exported_outputs_[j].port];
  }
}

Diagram::~Diagram() = default;

const System& Diagram::GetSubsystemByName(std::string_view name) const {
  std::vector<std::string> names;
  for (const auto& sub : subsystems_) {
    if (sub->get_name() == name) return *sub;
    names.push_back(sub->get_name());
  }
  internal::ThrowLogicError(internal::StrCat("Diagram::GetSubsystemByName(): diagram '",
                                             GetPathName(), "' has no subsystem named '", name,
                                             "'; its subsystems are ", QuoteNames(names), "."));
}

bool Diagram::HasSubsystemNamed(std::string_view name) const {
  for (const auto& sub : subsystems_)
    if (sub->get_name() == name) return true;
  return false;
}

bool Diagram::HasDirectFeedthrough(InputPortIndex input_port, OutputPortIndex output_port) const {
  get_input_port(input_port);
  get_output_port(output_port);
  return feedthrough_[input_port][output_port] != 0;
}

void Diagram::GetLeafSystems(std::vector<const LeafSystem*>* leaves) const {
  for (const auto& sub : subsystems_) sub->GetLeafSystems(leaves);
}

std::vector<int> Diagram::PathTo(const System& subsystem) const {
  std::vector<int> reversed;
  const System* s = &subsystem;
  while (s != nullptr && s != this) {
    reversed.push_back(s->get_index_in_parent());
    s = s->get_parent();
  }
  POINCARE_THROW_UNLESS(s == this, "Diagram::GetSubsystemContext(): system '",
                        subsystem.GetPathName(), "' is not inside diagram '", GetPathName(),
                        "'.");
  return std::vector<int>(reversed.rbegin(), reversed.rend());
}

const Context& Diagram::GetSubsystemContext(const System& subsystem,
                                            const Context& context) const {
  ValidateContext(context, "Diagram::GetSubsystemContext()");
  const Context* current = &context;
  for (int index : PathTo(subsystem))
    current = &static_cast<const DiagramContext*>(current)->get_subcontext(index);
  return *current;
}

Context& Diagram::GetMutableSubsystemContext(const System& subsystem, Context* context) const {
  ValidateContext(*context, "Diagram::GetMutableSubsystemContext()");
  Context* current = context;
  for (int index : PathTo(subsystem))
    current = &static_cast<DiagramContext*>(current)->GetMutableSubcontext(index);
  return *current;
}

std::unique_ptr<Context> Diagram::DispatchCreateDefaultContext() const {
  std::vector<std::unique_ptr<Context>> subcontexts;
  for (const auto& sub : subsystems_) subcontexts.push_back(sub->CreateDefaultContext());
  return std::make_unique<DiagramContext>(this, std::move(subcontexts));
}

void Diagram::DispatchSetDefaultContext(Context* context) const {
  auto* diagram_context = static_cast<DiagramContext*>(context);
  for (int s = 0; s < num_subsystems(); ++s)
    subsystems_[s]->SetDefaultContext(&diagram_context->GetMutableSubcontext(s));
}

void Diagram::DispatchCalcTimeDerivatives(const Context& context,
                                          DerivativeOutput* derivatives) const {
  if (const internal::DerivativePlan* plan = context.GetDerivativePlan()) {
    plan->Run(derivatives->data());
    return;
  }
  int k = 0;
  try {  // one handler for the loop: a handler per leaf costs inlining in the hot path
    for (; k < static_cast<int>(leaves_.size()); ++k) {
      const int n = leaves_[k]->num_continuous_states();
      if (n == 0) continue;
      // The leaf writes straight into its segment of the root's derivative.
      DerivativeOutput leaf_derivatives(derivatives->data() + leaf_xc_offsets_[k], n,
                                        *leaves_[k]);
      // A declared kernel is the leaf's derivatives, as in the plan (leaf_system.h).
      const LeafSystem& leaf = *leaves_[k];
      if (leaf.derivative_kernel() != nullptr) {
        leaf.LeafSystem::DoCalcTimeDerivatives(context.get_leaf_context(k), &leaf_derivatives);
      } else {
        leaf.DoCalcTimeDerivatives(context.get_leaf_context(k), &leaf_derivatives);
      }
    }
  } catch (...) {
    internal::RethrowWithContext(internal::StrCat(
        "the time derivatives of system '", leaves_[k]->GetPathName(), "'"));
  }
}

}  // namespace poincare
