#include "poincare/framework/diagram_context.h"

#include "poincare/framework/diagram.h"
#include "poincare/framework/leaf_context.h"

namespace poincare {

DiagramContext::DiagramContext(const Diagram* diagram,
                               std::vector<std::unique_ptr<Context>> subcontexts)
    : Context(diagram), diagram_(diagram), subcontexts_(std::move(subcontexts)) {
  std::vector<LeafContext*> leaves;
  std::vector<int> offsets;
  for (int s = 0; s < num_subcontexts(); ++s) {
    Context& sub = *subcontexts_[s];
    sub.parent_ = this;
    sub.index_in_parent_ = s;
    sub_xc_offsets_.push_back(num_xc_);
    for (int k = 0; k < sub.num_leaf_contexts(); ++k) {
      leaves.push_back(&sub.GetMutableLeafContext(k));
      offsets.push_back(num_xc_ + sub.leaf_continuous_state_offset(k));
    }
    num_xc_ += sub.num_continuous_states();
  }
  SetLeaves(std::move(leaves), std::move(offsets));
  BecomeRoot();
}

DiagramContext::~DiagramContext() = default;

void DiagramContext::AttachToRoot(internal::ContextRoot* root, int xc_offset) {
  root_ = root;
  xc_offset_ = xc_offset;
  owned_root_.reset();
  for (int s = 0; s < num_subcontexts(); ++s)
    subcontexts_[s]->AttachToRoot(root, xc_offset + sub_xc_offsets_[s]);
}

void DiagramContext::SetContinuousStateThroughLeaves(const Eigen::Ref<const Eigen::VectorXd>& x) {
  for (int k = 0; k < num_leaf_contexts(); ++k) {
    LeafContext& leaf = GetMutableLeafContext(k);
    const int n = leaf.num_continuous_states();
    if (n > 0) leaf.SetContinuousState(x.segment(leaf_continuous_state_offset(k), n));
  }
}

void DiagramContext::DoSetFrom(const Context& other) {
  diagram_->ValidateContext(other, "DiagramContext::SetFrom()");
  const auto& source = static_cast<const DiagramContext&>(other);
  CopyFixedInputsFrom(source);
  for (int s = 0; s < num_subcontexts(); ++s) subcontexts_[s]->DoSetFrom(*source.subcontexts_[s]);
  for (int i = 0; i < diagram_->num_input_ports(); ++i) InvalidateInput(i);
}

void DiagramContext::ResolveOutput(OutputPortIndex port, internal::InputSlot* slot) const {
  const Diagram::PortLocator& source = diagram_->get_exported_output_source(port);
  subcontexts_[source.subsystem]->ResolveOutput(source.port, slot);
}

void DiagramContext::ResolveSubsystemInput(SubsystemIndex subsystem, InputPortIndex port,
                                           bool honor_fixed, internal::InputSlot* slot) const {
  const Diagram::InputSource& source = diagram_->get_input_source(subsystem, port);
  if (source.from_diagram_input) {
    ResolveInput(source.port, honor_fixed, slot);
  } else if (source.subsystem >= 0) {
    subcontexts_[source.subsystem]->ResolveOutput(source.port, slot);
  }
}

const Eigen::VectorXd& DiagramContext::EvalVectorOutput(OutputPortIndex index) const {
  CheckOutputKind(index, /*vector=*/true);
  const Diagram::PortLocator& source = diagram_->get_exported_output_source(index);
  return subcontexts_[source.subsystem]->EvalVectorOutput(source.port);
}

const AbstractValue& DiagramContext::EvalAbstractOutput(OutputPortIndex index) const {
  CheckOutputKind(index, /*vector=*/false);
  const Diagram::PortLocator& source = diagram_->get_exported_output_source(index);
  return subcontexts_[source.subsystem]->EvalAbstractOutput(source.port);
}

const Eigen::VectorXd& DiagramContext::EvalSubsystemVectorInput(SubsystemIndex subsystem,
                                                                InputPortIndex port) const {
  const Diagram::InputSource& source = diagram_->get_input_source(subsystem, port);
  if (source.from_diagram_input) return EvalVectorInput(source.port);
  return subcontexts_[source.subsystem]->EvalVectorOutput(source.port);
}

const AbstractValue& DiagramContext::EvalSubsystemAbstractInput(SubsystemIndex subsystem,
                                                                InputPortIndex port) const {
  const Diagram::InputSource& source = diagram_->get_input_source(subsystem, port);
  if (source.from_diagram_input) return EvalAbstractInput(source.port);
  return subcontexts_[source.subsystem]->EvalAbstractOutput(source.port);
}

bool DiagramContext::SubsystemInputHasValue(SubsystemIndex subsystem, InputPortIndex port) const {
  const Diagram::InputSource& source = diagram_->get_input_source(subsystem, port);
  if (source.from_diagram_input) return HasInputValue(source.port);
  return source.subsystem >= 0;
}

void DiagramContext::OnSubsystemOutputInvalidated(SubsystemIndex subsystem,
                                                  OutputPortIndex port) const {
  for (const Diagram::PortLocator& d : diagram_->get_output_destinations(subsystem, port))
    subcontexts_[d.subsystem]->InvalidateInput(d.port);
  if (parent_context() != nullptr)
    for (int e : diagram_->get_output_exports(subsystem, port))
      parent_context()->OnSubsystemOutputInvalidated(index_in_parent(), e);
}

void DiagramContext::InvalidateInput(InputPortIndex index) const {
  for (const Diagram::PortLocator& d : diagram_->get_exported_input_destinations(index))
    subcontexts_[d.subsystem]->InvalidateInput(d.port);
}

}  // namespace poincare
