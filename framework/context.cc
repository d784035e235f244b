#include "poincare/framework/context.h"

#include <atomic>
#include <cstdlib>
#include <cstring>

#include "poincare/framework/diagram_context.h"
#include "poincare/framework/evaluation_plan.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/system.h"

namespace poincare {

namespace {
bool CachingEnabledByEnvironment() {
  const char* value = std::getenv("POINCARE_DISABLE_CACHING");
  return value == nullptr || value[0] == '\0' || std::strcmp(value, "0") == 0;
}
std::atomic<bool>& DefaultCaching() {
  static std::atomic<bool> enabled{CachingEnabledByEnvironment()};
  return enabled;
}
}  // namespace

namespace internal {
ContextRoot::ContextRoot() = default;
ContextRoot::~ContextRoot() = default;
}  // namespace internal

Context::Context(const System* system)
    : system_(system),
      has_fixed_input_(system->num_input_ports(), 0),
      fixed_vector_inputs_(system->num_input_ports()),
      fixed_abstract_inputs_(system->num_input_ports()) {}

Context::~Context() = default;

void Context::set_default_caching_enabled(bool enabled) { DefaultCaching().store(enabled); }
bool Context::default_caching_enabled() { return DefaultCaching().load(); }

void Context::BecomeRoot() {
  auto root = std::make_unique<internal::ContextRoot>();
  root->caching = default_caching_enabled();
  if (root_ != nullptr) {
    root->time_sec = root_->time_sec;
    root->caching = root_->caching;
    root->use_plan = root_->use_plan;
  } else if (!leaves_.empty() && leaves_[0] != this && leaves_[0]->root_ != nullptr) {
    root->time_sec = leaves_[0]->root_->time_sec;
  }
  root->xc = Eigen::VectorXd::Zero(num_xc_);
  for (size_t k = 0; k < leaves_.size(); ++k) {
    const LeafContext& leaf = *leaves_[k];
    if (leaf.xc_.data() != nullptr && leaf.xc_.size() == leaf.num_xc_)
      root->xc.segment(leaf_xc_offsets_[k], leaf.num_xc_) = leaf.xc_;
  }
  internal::ContextRoot* raw = root.get();
  AttachToRoot(raw, 0);  // releases the subcontexts' former roots
  owned_root_ = std::move(root);
  ResolveLeafInputs();
  for (LeafContext* leaf : leaves_) leaf->ComputeMasks();
}

void Context::ResolveLeafInputs() {
  for (LeafContext* leaf : leaves_) leaf->ResolveInputs();
}

const internal::DerivativePlan* Context::MakeDerivativePlan() const {
  if (parent_ != nullptr || !root_->use_plan) return nullptr;
  if (root_->plan == nullptr) root_->plan = std::make_unique<internal::DerivativePlan>(*this);
  return root_->plan.get();
}

void Context::ResolveInput(InputPortIndex index, bool honor_fixed,
                           internal::InputSlot* slot) const {
  if (honor_fixed && has_fixed_input_[index]) {
    slot->fixed_vector = &fixed_vector_inputs_[index];
    slot->fixed_abstract = fixed_abstract_inputs_[index].get();
    return;
  }
  if (parent_ != nullptr) parent_->ResolveSubsystemInput(index_in_parent_, index, honor_fixed, slot);
}

void Context::SetContinuousStateVector(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (parent_ == nullptr && x.size() == num_xc_) {
    // The root (what the Simulator sets for every derivative and guard sample): its
    // vector has this size from BecomeRoot() on, so an element-wise copy, with no resize
    // or aliasing check, and one counter. A view of the vector itself copies onto itself.
    const double* from = x.data();
    double* to = root_->xc.data();
    for (int i = 0; i < num_xc_; ++i) to[i] = from[i];
    root_->Bump(internal::kEpochContinuous);
    return;
  }
  // Out of line, so that the root's path above needs no stack frame.
  [this, &x]() __attribute__((noinline)) {
    POINCARE_THROW_UNLESS(x.size() == num_xc_, "Context::SetContinuousStateVector(): system '",
                          system_->GetPathName(), "' has ", num_xc_,
                          " continuous states but the value has size ", x.size(), ".");
    if (parent_ == nullptr) {
      root_->xc = x;
      root_->Bump(internal::kEpochContinuous);
    } else {
      SetContinuousStateThroughLeaves(x);
    }
  }();
}

void Context::SetFrom(const Context& other) {
  system_->ValidateContext(other, "Context::SetFrom()");
  root_->time_sec = other.root_->time_sec;
  DoSetFrom(other);
  root_->Bump(internal::kEpochEverything);
  ResolveLeafInputs();
}

std::unique_ptr<Context> Context::Clone() const {
  std::unique_ptr<Context> copy = system_->CreateDefaultContext();
  copy->SetFrom(*this);
  copy->set_caching_enabled(is_caching_enabled());
  copy->set_evaluation_plan_enabled(is_evaluation_plan_enabled());
  return copy;
}

const Context& Context::GetRootContext() const {
  const Context* context = this;
  while (context->parent_ != nullptr) context = context->parent_;
  return *context;
}

void Context::FixInputPortValue(InputPortIndex index,
                                const Eigen::Ref<const Eigen::VectorXd>& value) {
  const InputPort& port = system_->get_input_port(index);
  POINCARE_THROW_UNLESS(port.get_data_type() == PortDataType::kVector,
                        "Context::FixInputPortValue(): ", port.GetDescription(),
                        " is abstract (type '", port.value_type_name(),
                        "'); use FixInputPortAbstractValue().");
  POINCARE_THROW_UNLESS(value.size() == port.size(), "Context::FixInputPortValue(): ",
                        port.GetDescription(), " has size ", port.size(),
                        " but the value has size ", value.size(), ".");
  fixed_vector_inputs_[index] = value;
  const bool was_fixed = has_fixed_input_[index] != 0;
  has_fixed_input_[index] = 1;
  // The slots already point at this value when it was fixed before.
  if (!was_fixed) {
    if (!input_slots_.empty()) {
      static_cast<LeafContext*>(this)->ResolveInput(index);
    } else {
      ResolveLeafInputs();
    }
  }
  InvalidateInput(index);
}

void Context::FixInputPortAbstractValue(InputPortIndex index,
                                        std::unique_ptr<AbstractValue> value) {
  const InputPort& port = system_->get_input_port(index);
  POINCARE_THROW_UNLESS(value != nullptr, "Context::FixInputPortAbstractValue(): the value for ",
                        port.GetDescription(), " is null.");
  POINCARE_THROW_UNLESS(port.get_data_type() == PortDataType::kAbstract,
                        "Context::FixInputPortAbstractValue(): ", port.GetDescription(),
                        " is a vector port of size ", port.size(), "; use FixInputPortValue().");
  POINCARE_THROW_UNLESS(value->type_info() == port.value_type(),
                        "Context::FixInputPortAbstractValue(): ", port.GetDescription(),
                        " carries '", port.value_type_name(), "' but the value is '",
                        value->type_name(), "'.");
  fixed_abstract_inputs_[index] = std::move(value);
  has_fixed_input_[index] = 1;
  if (!input_slots_.empty()) {
    static_cast<LeafContext*>(this)->ResolveInput(index);
  } else {
    ResolveLeafInputs();
  }
  InvalidateInput(index);
}

bool Context::has_fixed_input(InputPortIndex index) const {
  return index >= 0 && index < static_cast<int>(has_fixed_input_.size()) &&
         has_fixed_input_[index] != 0;
}

void Context::CopyFixedInputsFrom(const Context& other) {
  for (int i = 0; i < static_cast<int>(has_fixed_input_.size()); ++i) {
    has_fixed_input_[i] = other.has_fixed_input_[i];
    fixed_vector_inputs_[i] = other.fixed_vector_inputs_[i];
    fixed_abstract_inputs_[i] =
        other.fixed_abstract_inputs_[i] ? other.fixed_abstract_inputs_[i]->Clone() : nullptr;
  }
}

const Eigen::VectorXd& Context::EvalVectorInputSlow(InputPortIndex index) const {
  if (has_fixed_input_[index]) return fixed_vector_inputs_[index];
  if (parent_ != nullptr) return parent_->EvalSubsystemVectorInput(index_in_parent_, index);
  ThrowUnconnectedInput(index);
}

const AbstractValue& Context::EvalAbstractInput(InputPortIndex index) const {
  if (!input_slots_.empty()) {
    const internal::InputSlot& s = input_slots_[index];
    if (s.entry != nullptr) {
      if (!s.entry->IsValid(*root_)) internal::ComputeCacheSlot(*s.owner, s.cache_index);
      return *s.entry->abstract;
    }
    if (s.fixed_abstract != nullptr) return *s.fixed_abstract;
  }
  if (has_fixed_input_[index]) return *fixed_abstract_inputs_[index];
  if (parent_ != nullptr) return parent_->EvalSubsystemAbstractInput(index_in_parent_, index);
  ThrowUnconnectedInput(index);
}

bool Context::HasInputValue(InputPortIndex index) const {
  if (has_fixed_input_[index]) return true;
  if (parent_ != nullptr) return parent_->SubsystemInputHasValue(index_in_parent_, index);
  return false;
}

void Context::CheckOutputKind(OutputPortIndex index, bool vector) const {
  const OutputPort& port = system_->get_output_port(index);  // throws if out of range
  if ((port.get_data_type() == PortDataType::kVector) == vector) return;
  internal::ThrowLogicError(internal::StrCat(
      "Context::", vector ? "EvalVectorOutput" : "EvalAbstractOutput", "(): ",
      port.GetDescription(), " (index ", index, ") holds ",
      vector ? "abstract values; use EvalAbstractOutput() or OutputPort::Eval<T>()"
             : "vectors; use EvalVectorOutput() or OutputPort::Eval()",
      "."));
}

void Context::ThrowUnconnectedInput(InputPortIndex index) const {
  const InputPort& port = system_->get_input_port(index);
  internal::ThrowLogicError(internal::StrCat(
      "Context: ", port.GetDescription(),
      " has no value: it is neither connected in a diagram nor fixed in this context. Fix it "
      "with context.FixInputPortValue(", index, ", value) or connect it in a DiagramBuilder."));
}

}  // namespace poincare
