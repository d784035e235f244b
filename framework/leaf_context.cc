#include "poincare/framework/leaf_context.h"

#include <bit>

#include "poincare/framework/diagram_context.h"

namespace poincare {

LeafContext::LeafContext(const LeafSystem* system)
    : Context(system),
      leaf_system_(system),
      dependents_(&system->GetDependents()),
      xc_(system->default_continuous_state()),
      xd_(system->default_discrete_state()),
      params_(system->default_numeric_parameters()),
      cache_(system->num_cache_entries()) {
  for (const auto& value : system->default_abstract_state()) xa_.push_back(value->Clone());
  for (int c = 0; c < system->num_cache_entries(); ++c) {
    const CacheEntryDeclaration& entry = system->get_cache_entry(c);
    if (entry.data_type == PortDataType::kVector) {
      cache_[c].vector = Eigen::VectorXd::Zero(entry.size);
    } else {
      cache_[c].abstract = entry.model_value->Clone();
    }
  }
  SetLeaves({this}, {0});
}

LeafContext::~LeafContext() = default;

void LeafContext::SetTime(double time_sec) {
  time_sec_ = time_sec;
  InvalidateSource(Source::kTime);
}

Eigen::VectorXd& LeafContext::GetMutableContinuousState() {
  InvalidateSource(Source::kContinuousState);
  return xc_;
}

void LeafContext::SetContinuousState(const Eigen::Ref<const Eigen::VectorXd>& x) {
  POINCARE_THROW_UNLESS(x.size() == xc_.size(), "LeafContext::SetContinuousState(): system '",
                        leaf_system_->GetPathName(), "' has ", xc_.size(),
                        " continuous states but the value has size ", x.size(), ".");
  xc_ = x;
  InvalidateSource(Source::kContinuousState);
}

const Eigen::VectorXd& LeafContext::get_discrete_state(int group) const {
  POINCARE_THROW_UNLESS(group >= 0 && group < num_discrete_state_groups(),
                        "LeafContext::get_discrete_state(): system '",
                        leaf_system_->GetPathName(), "' has ", num_discrete_state_groups(),
                        " discrete-state groups; group ", group, " does not exist.");
  return xd_[group];
}

Eigen::VectorXd& LeafContext::GetMutableDiscreteState(int group) {
  get_discrete_state(group);
  InvalidateSource(Source::kDiscreteState);
  return xd_[group];
}

void LeafContext::SetDiscreteState(int group, const Eigen::Ref<const Eigen::VectorXd>& value) {
  const Eigen::VectorXd& current = get_discrete_state(group);
  POINCARE_THROW_UNLESS(value.size() == current.size(), "LeafContext::SetDiscreteState(): ",
                        "discrete group ", group, " of system '", leaf_system_->GetPathName(),
                        "' has size ", current.size(), " but the value has size ", value.size(),
                        ".");
  xd_[group] = value;
  InvalidateSource(Source::kDiscreteState);
}

const AbstractValue& LeafContext::get_abstract_state_value(int index) const {
  POINCARE_THROW_UNLESS(index >= 0 && index < num_abstract_states(),
                        "LeafContext::get_abstract_state(): system '", leaf_system_->GetPathName(),
                        "' has ", num_abstract_states(), " abstract states; index ", index,
                        " does not exist.");
  return *xa_[index];
}

AbstractValue& LeafContext::GetMutableAbstractStateValue(int index) {
  get_abstract_state_value(index);
  InvalidateSource(Source::kAbstractState);
  return *xa_[index];
}

const Eigen::VectorXd& LeafContext::get_numeric_parameter(int index) const {
  POINCARE_THROW_UNLESS(index >= 0 && index < num_numeric_parameters(),
                        "LeafContext::get_numeric_parameter(): system '",
                        leaf_system_->GetPathName(), "' has ", num_numeric_parameters(),
                        " numeric parameters; index ", index, " does not exist.");
  return params_[index];
}

Eigen::VectorXd& LeafContext::GetMutableNumericParameter(int index) {
  get_numeric_parameter(index);
  InvalidateSource(Source::kParameters);
  return params_[index];
}

void LeafContext::SetNumericParameter(int index, const Eigen::Ref<const Eigen::VectorXd>& value) {
  const Eigen::VectorXd& current = get_numeric_parameter(index);
  POINCARE_THROW_UNLESS(value.size() == current.size(), "LeafContext::SetNumericParameter(): ",
                        "parameter '", leaf_system_->get_numeric_parameter_name(index),
                        "' of system '", leaf_system_->GetPathName(), "' has size ",
                        current.size(), " but the value has size ", value.size(), ".");
  params_[index] = value;
  InvalidateSource(Source::kParameters);
}

void LeafContext::SetFrom(const Context& other) {
  leaf_system_->ValidateContext(other, "LeafContext::SetFrom()");
  const auto& source = static_cast<const LeafContext&>(other);
  time_sec_ = source.time_sec_;
  xc_ = source.xc_;
  xd_ = source.xd_;
  for (int i = 0; i < num_abstract_states(); ++i) xa_[i]->SetFrom(*source.xa_[i]);
  params_ = source.params_;
  CopyFixedInputsFrom(source);
  InvalidateAllCacheEntries();
}

void LeafContext::InvalidateAllCacheEntries() const {
  for (int c = 0; c < static_cast<int>(cache_.size()); ++c) InvalidateEntry(c);
  // Entries that were already invalid did not notify downstream; do it for the outputs.
  if (parent_context() != nullptr)
    for (int j = 0; j < leaf_system_->num_output_ports(); ++j)
      parent_context()->OnSubsystemOutputInvalidated(index_in_parent(), j);
}

// The callers test `valid` before the call: most entries a walk reaches are invalid
// already (the walk stops there), and the test is cheaper than the call.
void LeafContext::InvalidateSource(Source source) const {
  const int bit = std::countr_zero(static_cast<std::uint32_t>(source));
  for (int c : dependents_->of_source[bit])
    if (cache_[c].valid) InvalidateEntry(c);
}

void LeafContext::InvalidateInput(int index) const {
  for (int c : dependents_->of_input[index])
    if (cache_[c].valid) InvalidateEntry(c);
}

void LeafContext::InvalidateEntry(int cache_index) const {
  CacheValue& value = cache_[cache_index];
  if (!value.valid) return;
  value.valid = false;
  for (int d : dependents_->of_cache[cache_index])
    if (cache_[d].valid) InvalidateEntry(d);
  const int port = leaf_system_->get_cache_entry(cache_index).output_port_index;
  if (port >= 0 && parent_context() != nullptr)
    parent_context()->OnSubsystemOutputInvalidated(index_in_parent(), port);
}

void LeafContext::ComputeEntry(int cache_index) const {
  const CacheEntryDeclaration& entry = leaf_system_->get_cache_entry(cache_index);
  CacheValue& value = cache_[cache_index];
  if (entry.data_type == PortDataType::kVector) {
    entry.calc_vector(*this, &value.vector);
    POINCARE_THROW_UNLESS(value.vector.size() == entry.size, "LeafSystem: the calc function of ",
                          entry.name, " of system '", leaf_system_->GetPathName(),
                          "' resized its value to ", value.vector.size(), "; expected ",
                          entry.size, ".");
  } else {
    entry.calc_abstract(*this, value.abstract.get());
  }
  ++value.computations;
  value.valid = true;
}

const Eigen::VectorXd& LeafContext::EvalVectorOutput(int index) const {
  const int c = leaf_system_->output_cache_index(index);
  if (!cache_[c].valid) ComputeEntry(c);
  return cache_[c].vector;
}

const AbstractValue& LeafContext::EvalAbstractOutput(int index) const {
  const int c = leaf_system_->output_cache_index(index);
  if (!cache_[c].valid) ComputeEntry(c);
  return *cache_[c].abstract;
}

const Eigen::VectorXd& LeafContext::EvalCacheVector(int cache_index) const {
  POINCARE_THROW_UNLESS(cache_index >= 0 && cache_index < static_cast<int>(cache_.size()) &&
                            cache_[cache_index].abstract == nullptr,
                        "LeafContext::EvalCacheVector(): system '", leaf_system_->GetPathName(),
                        "' has no vector cache entry ", cache_index, ".");
  if (!cache_[cache_index].valid) ComputeEntry(cache_index);
  return cache_[cache_index].vector;
}

}  // namespace poincare
