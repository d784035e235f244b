#include "poincare/framework/leaf_context.h"

#include <bit>

#include "poincare/framework/diagram_context.h"
#include "poincare/framework/evaluation_plan.h"

namespace poincare {

namespace internal {
void ComputeCacheSlot(const LeafContext& owner, CacheEntryIndex cache_index) {
  owner.ComputeEntry(cache_index);
}
}  // namespace internal

LeafContext::LeafContext(const LeafSystem* system)
    : Context(system),
      leaf_system_(system),
      dependents_(&system->GetDependents()),
      xd_(system->default_discrete_state()),
      params_(system->default_numeric_parameters()),
      cache_(system->num_cache_entries()) {
  num_xc_ = system->num_continuous_states();
  reaches_derivatives_ = num_xc_ > 0 || system->num_output_ports() > 0;
  for (const auto& value : system->default_abstract_state()) xa_.push_back(value->Clone());
  for (int c = 0; c < system->num_cache_entries(); ++c) {
    const CacheEntryDeclaration& entry = system->get_cache_entry(c);
    if (entry.data_type == PortDataType::kVector) {
      cache_[c].vector = Eigen::VectorXd::Zero(entry.size);
    } else {
      cache_[c].abstract = entry.model_value->Clone();
    }
  }
  for (int s = 0; s < system->num_scratch_entries(); ++s)
    scratch_.push_back(system->get_scratch_model_value(s).Clone());
  input_slots_.resize(system->num_input_ports());
  SetLeaves({this}, {0});
  BecomeRoot();
  xc_ = system->default_continuous_state();
}

LeafContext::~LeafContext() = default;

void LeafContext::AttachToRoot(internal::ContextRoot* root, int xc_offset) {
  root_ = root;
  xc_offset_ = xc_offset;
  owned_root_.reset();
  new (&xc_) StateView(root->xc.data() + xc_offset, num_xc_);
  for (internal::CacheSlot& slot : cache_) {
    slot.valid = false;
    slot.stamp = 0;
    slot.mask_state = 0;
  }
}

LeafContext::StateView& LeafContext::GetMutableContinuousState() {
  if (is_root()) {
    root_data().Bump(internal::kEpochContinuous);
    ++root_data().reaching_changes;
  } else {
    InvalidateSource(Source::kContinuousState);
  }
  return xc_;
}

void LeafContext::SetContinuousState(const Eigen::Ref<const Eigen::VectorXd>& x) {
  POINCARE_THROW_UNLESS(x.size() == xc_.size(), "LeafContext::SetContinuousState(): system '",
                        leaf_system_->GetPathName(), "' has ", xc_.size(),
                        " continuous states but the value has size ", x.size(), ".");
  xc_ = x;
  if (is_root()) {
    root_data().Bump(internal::kEpochContinuous);
    ++root_data().reaching_changes;
  } else {
    InvalidateSource(Source::kContinuousState);
  }
}

void LeafContext::ThrowNoDiscreteGroup(DiscreteStateIndex group) const {
  internal::ThrowLogicError(internal::StrCat(
      "LeafContext::get_discrete_state(): system '", leaf_system_->GetPathName(), "' has ",
      num_discrete_state_groups(), " discrete-state groups; group ", group, " does not exist."));
}

void LeafContext::ThrowNoAbstractState(AbstractStateIndex index) const {
  internal::ThrowLogicError(internal::StrCat(
      "LeafContext::get_abstract_state(): system '", leaf_system_->GetPathName(), "' has ",
      num_abstract_states(), " abstract states; index ", index, " does not exist."));
}

void LeafContext::ThrowNoParameter(NumericParameterIndex index) const {
  internal::ThrowLogicError(internal::StrCat(
      "LeafContext::get_numeric_parameter(): system '", leaf_system_->GetPathName(), "' has ",
      num_numeric_parameters(), " numeric parameters; index ", index, " does not exist."));
}

Eigen::VectorXd& LeafContext::GetMutableDiscreteState(DiscreteStateIndex group) {
  get_discrete_state(group);
  InvalidateSource(Source::kDiscreteState);
  return xd_[group];
}

void LeafContext::SetDiscreteState(DiscreteStateIndex group,
                                   const Eigen::Ref<const Eigen::VectorXd>& value) {
  const Eigen::VectorXd& current = get_discrete_state(group);
  POINCARE_THROW_UNLESS(value.size() == current.size(), "LeafContext::SetDiscreteState(): ",
                        "discrete group ", group, " of system '", leaf_system_->GetPathName(),
                        "' has size ", current.size(), " but the value has size ", value.size(),
                        ".");
  xd_[group] = value;
  InvalidateSource(Source::kDiscreteState);
}

AbstractValue& LeafContext::GetMutableAbstractStateValue(AbstractStateIndex index) {
  get_abstract_state_value(index);
  InvalidateSource(Source::kAbstractState);
  return *xa_[index];
}

Eigen::VectorXd& LeafContext::GetMutableNumericParameter(NumericParameterIndex index) {
  get_numeric_parameter(index);
  InvalidateSource(Source::kParameters);
  return params_[index];
}

void LeafContext::SetNumericParameter(NumericParameterIndex index,
                                      const Eigen::Ref<const Eigen::VectorXd>& value) {
  const Eigen::VectorXd& current = get_numeric_parameter(index);
  POINCARE_THROW_UNLESS(value.size() == current.size(), "LeafContext::SetNumericParameter(): ",
                        "parameter '", leaf_system_->get_numeric_parameter_name(index),
                        "' of system '", leaf_system_->GetPathName(), "' has size ",
                        current.size(), " but the value has size ", value.size(), ".");
  params_[index] = value;
  InvalidateSource(Source::kParameters);
}

void LeafContext::DoSetFrom(const Context& other) {
  leaf_system_->ValidateContext(other, "LeafContext::SetFrom()");
  const auto& source = static_cast<const LeafContext&>(other);
  xc_ = source.xc_;
  xd_ = source.xd_;
  for (int i = 0; i < num_abstract_states(); ++i) xa_[i]->SetFrom(*source.xa_[i]);
  params_ = source.params_;
  CopyFixedInputsFrom(source);
  InvalidateAllCacheEntries();
}

void LeafContext::InvalidateAllCacheEntries() const {
  if (reaches_derivatives_) ++root_data().reaching_changes;
  for (int c = 0; c < static_cast<int>(cache_.size()); ++c) InvalidateEntry(c);
  // Entries that were already invalid did not notify downstream; do it for the outputs.
  if (parent_context() != nullptr)
    for (int j = 0; j < leaf_system_->num_output_ports(); ++j)
      parent_context()->OnSubsystemOutputInvalidated(index_in_parent(), j);
}

// The callers test `valid` before the call: most entries a walk reaches are invalid
// already (the walk stops there), and the test is cheaper than the call.
void LeafContext::InvalidateSource(Source source) const {
  if (reaches_derivatives_) ++root_data().reaching_changes;
  const int bit = std::countr_zero(static_cast<std::uint32_t>(source));
  for (int c : dependents_->of_source[bit])
    if (cache_[c].valid) InvalidateEntry(c);
  // The evaluation plan never computes a state output's slot (the kernels that read it read
  // the state in place), so the walk may have stopped there, before entries downstream that
  // the plan computed: tell the readers of every state output.
  if (source == Source::kContinuousState && parent_context() != nullptr)
    for (int j = 0; j < leaf_system_->num_output_ports(); ++j)
      if (leaf_system_->get_cache_entry(leaf_system_->output_cache_index(j)).state_start >= 0)
        parent_context()->OnSubsystemOutputInvalidated(index_in_parent(), j);
}

void LeafContext::InvalidateInput(InputPortIndex index) const {
  for (int c : dependents_->of_input[index])
    if (cache_[c].valid) InvalidateEntry(c);
}

void LeafContext::InvalidateEntry(CacheEntryIndex cache_index) const {
  internal::CacheSlot& value = cache_[cache_index];
  if (!value.valid) return;
  value.valid = false;
  for (int d : dependents_->of_cache[cache_index])
    if (cache_[d].valid) InvalidateEntry(d);
  const int port = leaf_system_->get_cache_entry(cache_index).output_port_index;
  if (port >= 0 && parent_context() != nullptr)
    parent_context()->OnSubsystemOutputInvalidated(index_in_parent(), port);
}

void LeafContext::ComputeEntry(CacheEntryIndex cache_index) const {
  const CacheEntryDeclaration& entry = leaf_system_->get_cache_entry(cache_index);
  internal::CacheSlot& value = cache_[cache_index];
  // Stamped before the calculation: a source changed during it leaves the entry stale.
  const std::uint64_t stamp = root_data().clock;
  if (entry.kernel != nullptr) {
    internal::KernelInputs inputs(*this, &entry.prerequisites);
    entry.kernel(*leaf_system_, *this, inputs.data(), value.vector.data());
  } else if (entry.data_type == PortDataType::kVector) {
    entry.calc_vector(*this, &value.vector);
    if (value.vector.size() != entry.size) {
      const Eigen::Index written = value.vector.size();
      // The entry keeps its size, so that the next evaluation computes afresh instead of
      // failing on what this one left.
      value.vector = Eigen::VectorXd::Zero(entry.size);
      internal::ThrowLogicError(internal::StrCat(
          "LeafSystem: the calc function of ", entry.name, " of system '",
          leaf_system_->GetPathName(), "' resized its value to ", written, "; expected ",
          entry.size, "."));
    }
  } else {
    entry.calc_abstract(*this, value.abstract.get());
  }
  ++value.computations;
  value.stamp = stamp;
  value.valid = true;
}

const Eigen::VectorXd& LeafContext::EvalCacheVector(CacheEntryIndex cache_index) const {
  POINCARE_THROW_UNLESS(cache_index >= 0 && cache_index < static_cast<int>(cache_.size()) &&
                            cache_[cache_index].abstract == nullptr,
                        "LeafContext::EvalCacheVector(): system '", leaf_system_->GetPathName(),
                        "' has no vector cache entry ", cache_index, ".");
  return EvalVectorEntry(cache_index);
}

const AbstractValue& LeafContext::EvalCacheAbstract(CacheEntryIndex cache_index) const {
  POINCARE_THROW_UNLESS(cache_index >= 0 && cache_index < static_cast<int>(cache_.size()) &&
                            cache_[cache_index].abstract != nullptr,
                        "LeafContext::EvalCacheEntry(): system '", leaf_system_->GetPathName(),
                        "' has no typed cache entry ", cache_index, ".");
  return EvalAbstractEntry(cache_index);
}

void LeafContext::ResolveOutput(OutputPortIndex port, internal::InputSlot* slot) const {
  const int c = leaf_system_->output_cache_index(port);
  slot->entry = &cache_[c];
  slot->owner = this;
  slot->cache_index = c;
}

void LeafContext::ResolveInput(InputPortIndex index) {
  root_data().plan.reset();  // it holds what the slots held
  input_slots_[index] = {};
  Context::ResolveInput(index, true, &input_slots_[index]);
}

void LeafContext::ResolveInputs() {
  for (int i = 0; i < static_cast<int>(input_slots_.size()); ++i) ResolveInput(i);
}

// The epoch kinds entry `cache_index` depends on: its own time and continuous-state
// prerequisites, those of the entries it lists, and those of whatever feeds the inputs it
// reads (connections only: a fixed value has no epoch; fixing one walks the dependents).
std::uint32_t LeafContext::ComputeMask(CacheEntryIndex cache_index) const {
  internal::CacheSlot& slot = cache_[cache_index];
  if (slot.mask_state == 2) return slot.mask;
  if (slot.mask_state == 1) return ~0u;  // a cycle (rejected by Build()): be conservative
  slot.mask_state = 1;
  const Prerequisites& p = leaf_system_->get_cache_entry(cache_index).prerequisites;
  std::uint32_t mask = 1u << internal::kEpochEverything;
  if (p.depends_on(Source::kTime)) mask |= 1u << internal::kEpochTime;
  if (p.depends_on(Source::kContinuousState)) mask |= 1u << internal::kEpochContinuous;
  for (int d : p.cache_entries()) mask |= ComputeMask(d);
  for (int i = 0; i < leaf_system_->num_input_ports(); ++i) {
    if (!p.depends_on_input(i)) continue;
    internal::InputSlot upstream;
    Context::ResolveInput(i, false, &upstream);
    if (upstream.entry != nullptr) mask |= upstream.owner->ComputeMask(upstream.cache_index);
  }
  slot.mask = mask;
  slot.mask_state = 2;
  return mask;
}

void LeafContext::ComputeMasks() const {
  for (int c = 0; c < static_cast<int>(cache_.size()); ++c) ComputeMask(c);
}

}  // namespace poincare
