#pragma once
/// @file
/// LeafContext: the values of one LeafSystem — its view of the continuous state x (a
/// segment of the root's vector), discrete-state groups, abstract states, numeric
/// parameters, fixed inputs, its cache and its scratch entries.
///
/// Accessors named get_* are O(1) and change nothing. Anything that writes (Set*,
/// GetMutable*) invalidates exactly the cache entries that depend on what it changes
/// (and, through the diagram, everything downstream of them). Units: SI.

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "poincare/framework/context.h"
#include "poincare/framework/leaf_system.h"

namespace poincare {

class LeafContext final : public Context {
 public:
  /// A view of this leaf's segment of the root's continuous state.
  using StateView = Eigen::Map<Eigen::VectorXd>;

  explicit LeafContext(const LeafSystem* system);
  ~LeafContext() override;

  const LeafSystem& get_leaf_system() const { return *leaf_system_; }

  // Continuous state.
  /// The continuous state: a read-only view into the root's vector (no copy). Bind it
  /// with `const auto& x = context.get_continuous_state();` (binding it to a
  /// `const Eigen::VectorXd&` would copy it into a temporary).
  const StateView& get_continuous_state() const { return xc_; }
  /// Invalidates what depends on the continuous state, then returns it for writing.
  StateView& GetMutableContinuousState();
  /// @throws std::exception on a size mismatch.
  void SetContinuousState(const Eigen::Ref<const Eigen::VectorXd>& x);

  // Discrete state.
  int num_discrete_state_groups() const { return static_cast<int>(xd_.size()); }
  const Eigen::VectorXd& get_discrete_state(DiscreteStateIndex group = 0) const {
    if (group < 0 || group >= num_discrete_state_groups()) ThrowNoDiscreteGroup(group);
    return xd_[group];
  }
  Eigen::VectorXd& GetMutableDiscreteState(DiscreteStateIndex group = 0);
  void SetDiscreteState(DiscreteStateIndex group, const Eigen::Ref<const Eigen::VectorXd>& value);
  const std::vector<Eigen::VectorXd>& get_discrete_state_groups() const { return xd_; }

  // Abstract state.
  int num_abstract_states() const { return static_cast<int>(xa_.size()); }
  const AbstractValue& get_abstract_state_value(AbstractStateIndex index) const {
    if (index < 0 || index >= num_abstract_states()) ThrowNoAbstractState(index);
    return *xa_[index];
  }
  template <typename T>
  const T& get_abstract_state(AbstractStateIndex index) const {
    return get_abstract_state_value(index).get_value<T>();
  }
  template <typename T>
  T& GetMutableAbstractState(AbstractStateIndex index) {
    return GetMutableAbstractStateValue(index).get_mutable_value<T>();
  }
  AbstractValue& GetMutableAbstractStateValue(AbstractStateIndex index);

  // Numeric parameters.
  int num_numeric_parameters() const { return static_cast<int>(params_.size()); }
  const Eigen::VectorXd& get_numeric_parameter(NumericParameterIndex index) const {
    if (index < 0 || index >= num_numeric_parameters()) ThrowNoParameter(index);
    return params_[index];
  }
  Eigen::VectorXd& GetMutableNumericParameter(NumericParameterIndex index);
  void SetNumericParameter(NumericParameterIndex index,
                           const Eigen::Ref<const Eigen::VectorXd>& value);

  const Eigen::VectorXd& EvalVectorOutput(OutputPortIndex index) const final {
    CheckOutputKind(index, /*vector=*/true);
    return EvalVectorEntry(leaf_system_->output_cache_index(index));
  }
  const AbstractValue& EvalAbstractOutput(OutputPortIndex index) const final {
    CheckOutputKind(index, /*vector=*/false);
    return EvalAbstractEntry(leaf_system_->output_cache_index(index));
  }
  const Eigen::VectorXd& EvalCacheVector(CacheEntryIndex cache_index) const;
  /// Evaluates an abstract (typed) cache entry; see LeafSystem::EvalCacheEntry().
  const AbstractValue& EvalCacheAbstract(CacheEntryIndex cache_index) const;
  /// Invalidates every cache entry (after a change the dependency tracking cannot see).
  void InvalidateAllCacheEntries() const;

  /// Number of times cache entry `cache_index` has been computed in this context; for
  /// tests of the caching and for profiling.
  long long cache_entry_computation_count(CacheEntryIndex cache_index) const {
    return cache_[cache_index].computations;
  }

 private:
  friend class LeafSystem;  // LeafSystem::GetMutableScratch() reads the scratch entries
  // Scratch entry `index` (see LeafSystem::DeclareScratchEntry()): a per-context workspace,
  // writable from a const context, never validated or copied.
  AbstractValue& GetMutableScratchValue(int index) const { return *scratch_[index]; }
  friend void internal::ComputeCacheSlot(const LeafContext& owner, CacheEntryIndex cache_index);
  const Eigen::VectorXd& EvalVectorEntry(CacheEntryIndex c) const {
    const internal::CacheSlot& slot = cache_[c];
    if (!slot.IsValid(root_data())) ComputeEntry(c);
    return slot.vector;
  }
  const AbstractValue& EvalAbstractEntry(CacheEntryIndex c) const {
    const internal::CacheSlot& slot = cache_[c];
    if (!slot.IsValid(root_data())) ComputeEntry(c);
    return *slot.abstract;
  }
  void InvalidateInput(InputPortIndex index) const final;
  void DoSetFrom(const Context& other) final;
  void SetContinuousStateThroughLeaves(const Eigen::Ref<const Eigen::VectorXd>& x) final {
    SetContinuousState(x);
  }
  void ResolveOutput(OutputPortIndex port, internal::InputSlot* slot) const final;
  void AttachToRoot(internal::ContextRoot* root, int xc_offset) final;
  void ResolveInputs();
  void ResolveInput(InputPortIndex index);
  std::uint32_t ComputeMask(CacheEntryIndex cache_index) const;
  void ComputeMasks() const;
  void InvalidateSource(Source source) const;
  void InvalidateEntry(CacheEntryIndex cache_index) const;
  void ComputeEntry(CacheEntryIndex cache_index) const;
  [[noreturn]] void ThrowNoDiscreteGroup(DiscreteStateIndex group) const;
  [[noreturn]] void ThrowNoAbstractState(AbstractStateIndex index) const;
  [[noreturn]] void ThrowNoParameter(NumericParameterIndex index) const;

  friend class Context;
  friend class internal::DerivativePlan;
  const LeafSystem* leaf_system_;
  const LeafSystem::Dependents* dependents_;
  bool reaches_derivatives_ = false;  // it has continuous states or outputs
  StateView xc_{nullptr, 0};
  std::vector<Eigen::VectorXd> xd_;
  std::vector<std::unique_ptr<AbstractValue>> xa_;
  std::vector<Eigen::VectorXd> params_;
  mutable std::vector<internal::CacheSlot> cache_;
  std::vector<std::unique_ptr<AbstractValue>> scratch_;
};

namespace internal {
// The input values a VectorKernel receives: for each input port of the context's system,
// the elements of the vector input if `prerequisites` lists it (every vector input when
// null), else null. Evaluating them is what a calc function's Eval() calls would do.
class KernelInputs {
 public:
  KernelInputs(const LeafContext& context, const Prerequisites* prerequisites) {
    const LeafSystem& system = context.get_leaf_system();
    const int n = system.num_input_ports();
    if (n > kInline) {
      heap_.resize(n);
      values_ = heap_.data();
    }
    for (InputPortIndex i = 0; i < n; ++i) {
      const bool reads = system.get_input_port(i).get_data_type() == PortDataType::kVector &&
                         (prerequisites == nullptr || prerequisites->depends_on_input(i));
      values_[i] = reads ? context.EvalVectorInput(i).data() : nullptr;
    }
  }
  KernelInputs(const KernelInputs&) = delete;
  KernelInputs& operator=(const KernelInputs&) = delete;
  const double* const* data() const { return values_; }

 private:
  static constexpr int kInline = 8;
  const double* inline_[kInline] = {};
  std::vector<const double*> heap_;
  const double** values_ = inline_;
};
}  // namespace internal

}  // namespace poincare
