#pragma once
/// @file
/// DiagramContext: the context of a Diagram — one subcontext per subsystem, in the
/// diagram's order, plus the diagram's own fixed input values. As a root it owns the time
/// and the contiguous continuous state of every leaf below it (context.h). Inputs of a
/// leaf are resolved through the diagram's connections once, when the tree is made;
/// invalidation of an output (by a leaf-level change) travels to the inputs it feeds.
/// Units: SI.

#include <memory>
#include <vector>

#include "poincare/framework/context.h"

namespace poincare {

class Diagram;

class DiagramContext final : public Context {
 public:
  DiagramContext(const Diagram* diagram, std::vector<std::unique_ptr<Context>> subcontexts);
  ~DiagramContext() override;

  const Diagram& get_diagram() const { return *diagram_; }
  int num_subcontexts() const { return static_cast<int>(subcontexts_.size()); }
  const Context& get_subcontext(SubsystemIndex index) const { return *subcontexts_.at(index); }
  Context& GetMutableSubcontext(SubsystemIndex index) { return *subcontexts_.at(index); }

  const Eigen::VectorXd& EvalVectorOutput(OutputPortIndex index) const final;
  const AbstractValue& EvalAbstractOutput(OutputPortIndex index) const final;

 private:
  friend class Context;      // a subcontext's inputs are resolved and evaluated through here
  friend class LeafContext;  // and its outputs' invalidations reported
  const Eigen::VectorXd& EvalSubsystemVectorInput(SubsystemIndex subsystem,
                                                  InputPortIndex port) const;
  const AbstractValue& EvalSubsystemAbstractInput(SubsystemIndex subsystem,
                                                  InputPortIndex port) const;
  bool SubsystemInputHasValue(SubsystemIndex subsystem, InputPortIndex port) const;
  void OnSubsystemOutputInvalidated(SubsystemIndex subsystem, OutputPortIndex port) const;
  void ResolveSubsystemInput(SubsystemIndex subsystem, InputPortIndex port, bool honor_fixed,
                             internal::InputSlot* slot) const;
  void InvalidateInput(InputPortIndex index) const final;
  void DoSetFrom(const Context& other) final;
  void SetContinuousStateThroughLeaves(const Eigen::Ref<const Eigen::VectorXd>& x) final;
  void ResolveOutput(OutputPortIndex port, internal::InputSlot* slot) const final;
  void AttachToRoot(internal::ContextRoot* root, int xc_offset) final;

  const Diagram* diagram_;
  std::vector<std::unique_ptr<Context>> subcontexts_;
  std::vector<int> sub_xc_offsets_;  // of each subcontext's state within this context's
};

}  // namespace poincare
