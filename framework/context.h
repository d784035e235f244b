#pragma once
/// @file
/// Context: every value of a System — time, state, parameters, fixed input values and
/// the cache of computed outputs. LeafContext and DiagramContext are its two kinds.
///
/// Storage. The root of a context tree (the context the Simulator or the user holds; a
/// subcontext's root is the context of the outermost diagram) owns the time and the
/// continuous state of every leaf as one contiguous vector, leaves in GetLeafSystems()
/// order; each LeafContext views its segment. Setting the whole state is one copy.
///
/// Caching. Outputs and cache entries are computed on demand and kept in the leaf
/// contexts. An entry is valid when two things hold:
///  - its valid flag is set. Changes made through a leaf (its own state, discrete and
///    abstract state, parameters, a fixed input) clear the flags of exactly the entries
///    whose declared prerequisites include what changed, and of everything downstream of
///    them through the diagram's connections (a walk that stops at an entry already
///    invalid: a valid entry always has valid prerequisites);
///  - its stamp is not older than the root's epochs of the whole-tree sources it depends
///    on, transitively through its prerequisites and the connections that feed its
///    inputs: the time, the continuous state (and "everything", bumped by SetFrom()).
///    Root-level SetTime() and SetContinuousStateVector() only bump one counter: O(1)
///    beyond the copy, and an entry that does not depend on the time (or on any
///    continuous state) is not recomputed when only the time (the state) changes.
/// Evaluating a valid entry costs O(1); an input is evaluated through a pointer to the
/// cache slot that feeds it, resolved when the context tree is made (and again when an
/// input is fixed), so there is no walk through the diagram per evaluation.
///
/// Debugging: set_caching_enabled(false) on any context of a tree (or the process default,
/// set_default_caching_enabled(), or the environment variable POINCARE_DISABLE_CACHING=1
/// read once per process) makes every evaluation recompute. A diagram that simulates to
/// the same bits with and without caching has complete prerequisites
/// (testing::ExpectSameResultsWithoutCaching()).
///
/// A Context is used by one thread at a time. Units: SI (time in seconds).

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "poincare/framework/abstract_value.h"
#include "poincare/framework/type_safe_index.h"

namespace poincare {

class System;
class LeafContext;
class DiagramContext;

namespace internal {

class DerivativePlan;

// Whole-tree sources with an epoch in the root (bit positions in a CacheSlot's mask).
enum EpochKind : int { kEpochTime = 0, kEpochContinuous = 1, kEpochEverything = 2, kNumEpochs = 3 };

// What the root of a context tree owns for all its contexts.
struct ContextRoot {
  ContextRoot();
  ~ContextRoot();
  double time_sec = 0.0;
  Eigen::VectorXd xc;  // the continuous state of every leaf, in leaf order
  std::uint64_t clock = 1;
  std::uint64_t epoch[kNumEpochs] = {1, 1, 1};
  // Counts leaf-level changes (a leaf's own state, discrete and abstract state, parameters,
  // SetFrom()) of leaves whose changes can reach the time derivatives (those with
  // continuous states or outputs), so that a caller can tell whether a callback changed any.
  std::uint64_t reaching_changes = 0;
  bool caching = true;
  bool use_plan = true;  // Diagram::CalcTimeDerivatives() runs `plan` on this root
  // Made on first use; dropped when inputs are re-resolved (it holds their slots).
  std::unique_ptr<DerivativePlan> plan;
  void Bump(int kind) { epoch[kind] = ++clock; }
  std::uint64_t Latest(std::uint32_t mask) const {
    std::uint64_t latest = 0;
    for (int k = 0; k < kNumEpochs; ++k)
      if ((mask >> k) & 1u) latest = latest > epoch[k] ? latest : epoch[k];
    return latest;
  }
};

// One cached value of a leaf context.
struct CacheSlot {
  bool valid = false;            // cleared by invalidation walks (leaf-level changes)
  std::int8_t mask_state = 0;    // while the plan is made: 0 new, 1 in progress, 2 done
  std::uint32_t mask = ~0u;      // the EpochKinds it depends on, transitively
  std::uint64_t stamp = 0;       // the root's clock when it was computed
  long long computations = 0;
  Eigen::VectorXd vector;
  std::unique_ptr<AbstractValue> abstract;
  bool IsValid(const ContextRoot& root) const {
    return valid && root.caching && stamp >= root.Latest(mask);
  }
};

// Where a leaf's input gets its value, resolved once per context tree.
struct InputSlot {
  CacheSlot* entry = nullptr;           // an output of a leaf (possibly through diagrams)
  const LeafContext* owner = nullptr;   // the leaf that owns `entry`
  CacheEntryIndex cache_index;
  const Eigen::VectorXd* fixed_vector = nullptr;  // or a fixed value
  const AbstractValue* fixed_abstract = nullptr;
};

// Computes `slot` (cache entry `cache_index` of `owner`); defined in leaf_context.cc.
void ComputeCacheSlot(const LeafContext& owner, CacheEntryIndex cache_index);

}  // namespace internal

/// The base class of LeafContext and DiagramContext.
class Context {
 public:
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  virtual ~Context();

  /// The system this context belongs to.
  const System& get_system() const { return *system_; }

  /// The time [s] (one time for the whole context tree).
  double get_time() const { return root_->time_sec; }
  /// Sets the time [s] of the whole context tree. O(1): entries that depend on the time
  /// become stale by one counter (none if the time is unchanged).
  void SetTime(double time_sec) {
    if (time_sec == root_->time_sec) return;
    root_->time_sec = time_sec;
    root_->Bump(internal::kEpochTime);
  }

  /// The size of the continuous state (for a diagram, the concatenation over its leaves).
  int num_continuous_states() const { return num_xc_; }
  /// The continuous state (leaves in GetLeafSystems() order), a view of the root's vector.
  Eigen::VectorBlock<const Eigen::VectorXd> get_continuous_state_vector() const {
    return static_cast<const Eigen::VectorXd&>(root_->xc).segment(xc_offset_, num_xc_);
  }
  /// Copies the continuous state into one vector (leaves in GetLeafSystems() order).
  Eigen::VectorXd CopyContinuousStateVector() const { return get_continuous_state_vector(); }
  /// Sets the continuous state from one vector: one copy. On the root, O(1) beyond it.
  /// @throws std::exception on a size mismatch.
  void SetContinuousStateVector(const Eigen::Ref<const Eigen::VectorXd>& x);

  /// Copies time, all state, parameters and fixed input values from `other`, a context
  /// of the same system. The cache is invalidated; scratch entries are not copied.
  /// @throws std::exception if `other` belongs to another system.
  void SetFrom(const Context& other);
  /// A deep copy with the same values (and the same caching setting), an empty cache and
  /// scratch entries at their model values.
  std::unique_ptr<Context> Clone() const;

  /// Fixes the value of vector input port `index`, overriding any connection.
  /// @throws std::exception if the port is abstract or the size differs.
  void FixInputPortValue(InputPortIndex index, const Eigen::Ref<const Eigen::VectorXd>& value);
  /// Fixes the value of abstract input port `index`.
  /// @throws std::exception if the port is a vector port or the type differs.
  void FixInputPortAbstractValue(InputPortIndex index, std::unique_ptr<AbstractValue> value);
  template <typename T>
  void FixInputPortAbstractValue(InputPortIndex index, T value) {
    FixInputPortAbstractValue(index, AbstractValue::Make<T>(std::move(value)));
  }
  /// True if input `index` has a fixed value in this context.
  bool has_fixed_input(InputPortIndex index) const;

  /// Caching on (the default) or off for the whole context tree: with caching off every
  /// evaluation recomputes (for debugging prerequisites; results must not change).
  void set_caching_enabled(bool enabled) { root_->caching = enabled; }
  bool is_caching_enabled() const { return root_->caching; }
  /// The setting new context trees start with (true unless the environment variable
  /// POINCARE_DISABLE_CACHING is set to a value other than 0). Thread-safe.
  static void set_default_caching_enabled(bool enabled);
  static bool default_caching_enabled();

  /// On (the default) or off for the whole context tree: with it on, a diagram's time
  /// derivatives run the root's flattened evaluation plan (docs/architecture.md,
  /// "Diagrams"); off, each leaf's derivatives evaluate their inputs on demand. Results are
  /// the same to the bit either way (the switch is for tests and measurements).
  void set_evaluation_plan_enabled(bool enabled) { root_->use_plan = enabled; }
  bool is_evaluation_plan_enabled() const { return root_->use_plan; }
  /// The flattened plan for all time derivatives of this root context (made on first use),
  /// or null if this is not a root or the plan is off.
  const internal::DerivativePlan* GetDerivativePlan() const {
    if (parent_ == nullptr && root_->use_plan && root_->plan != nullptr) return root_->plan.get();
    return MakeDerivativePlan();  // once per tree (or null: a subcontext, or the plan off)
  }

  /// The leaf contexts under this context, in GetLeafSystems() order (a leaf: itself).
  int num_leaf_contexts() const { return static_cast<int>(leaves_.size()); }
  const LeafContext& get_leaf_context(int k) const { return *leaves_[k]; }
  LeafContext& GetMutableLeafContext(int k) { return *leaves_[k]; }
  /// The offset of leaf k's continuous state in CopyContinuousStateVector().
  int leaf_continuous_state_offset(int k) const { return leaf_xc_offsets_[k]; }

  /// The enclosing diagram context, or null for a root context.
  const DiagramContext* get_parent() const { return parent_; }
  /// The root of the context tree.
  const Context& GetRootContext() const;
  bool is_root() const { return parent_ == nullptr; }

  // Evaluation machinery. Prefer InputPort::Eval() and OutputPort::Eval().
  const Eigen::VectorXd& EvalVectorInput(InputPortIndex index) const {
    if (!input_slots_.empty()) {
      const internal::InputSlot& s = input_slots_[index];
      if (s.entry != nullptr) {
        if (!s.entry->IsValid(*root_)) internal::ComputeCacheSlot(*s.owner, s.cache_index);
        return s.entry->vector;
      }
      if (s.fixed_vector != nullptr) return *s.fixed_vector;
    }
    return EvalVectorInputSlow(index);
  }
  const AbstractValue& EvalAbstractInput(InputPortIndex index) const;
  bool HasInputValue(InputPortIndex index) const;
  virtual const Eigen::VectorXd& EvalVectorOutput(OutputPortIndex index) const = 0;
  virtual const AbstractValue& EvalAbstractOutput(OutputPortIndex index) const = 0;

 protected:
  explicit Context(const System* system);
  void CopyFixedInputsFrom(const Context& other);
  // The value of input `index` changed (a fixed value, or an upstream output).
  virtual void InvalidateInput(InputPortIndex index) const = 0;
  // Copies the values of `other` (same system) without re-resolving inputs.
  virtual void DoSetFrom(const Context& other) = 0;
  // Sets the state of a non-root context through its leaves (invalidation walks).
  virtual void SetContinuousStateThroughLeaves(const Eigen::Ref<const Eigen::VectorXd>& x) = 0;
  // Points `slot` at output `port` of this context (through exported outputs).
  virtual void ResolveOutput(OutputPortIndex port, internal::InputSlot* slot) const = 0;
  // Points `slot` at whatever feeds input `index` of this context; honours fixed values
  // (overriding connections) when `honor_fixed`.
  void ResolveInput(InputPortIndex index, bool honor_fixed, internal::InputSlot* slot) const;
  // Registers the flattened leaves; called by constructors.
  void SetLeaves(std::vector<LeafContext*> leaves, std::vector<int> offsets) {
    leaves_ = std::move(leaves);
    leaf_xc_offsets_ = std::move(offsets);
  }
  // Makes this context the root of its tree: one storage for every leaf's state, the
  // input slots and the entries' epoch masks.
  void BecomeRoot();
  // Re-resolves the input slots of every leaf under this context.
  void ResolveLeafInputs();
  // Points this context (and its subcontexts) at `root`, its state at `xc_offset` there.
  virtual void AttachToRoot(internal::ContextRoot* root, int xc_offset) = 0;

  const DiagramContext* parent_context() const { return parent_; }
  SubsystemIndex index_in_parent() const { return index_in_parent_; }
  internal::ContextRoot& root_data() const { return *root_; }
  int xc_offset() const { return xc_offset_; }

  int num_xc_ = 0;
  std::vector<internal::InputSlot> input_slots_;  // leaves only: one per input port

 private:
  friend class DiagramContext;
  friend class LeafContext;
  friend class internal::DerivativePlan;
  friend class Simulator;  // sets the state for every derivative through SetRootState()
  // On a root: the continuous state from `x` (num_continuous_states() doubles), inline, as
  // SetContinuousStateVector() does on the root without the call and the Eigen::Ref.
  void SetRootState(const double* x) {
    double* to = root_->xc.data();
    for (int i = 0; i < num_xc_; ++i) to[i] = x[i];
    root_->Bump(internal::kEpochContinuous);
  }
  [[noreturn]] void ThrowUnconnectedInput(InputPortIndex index) const;
  const internal::DerivativePlan* MakeDerivativePlan() const;
  // Throws unless output `index` exists and holds vectors (`vector`) or abstract values
  // (EvalVectorOutput(), EvalAbstractOutput()).
  void CheckOutputKind(OutputPortIndex index, bool vector) const;
  const Eigen::VectorXd& EvalVectorInputSlow(InputPortIndex index) const;

  const System* system_;
  const DiagramContext* parent_ = nullptr;
  SubsystemIndex index_in_parent_;
  internal::ContextRoot* root_ = nullptr;
  std::unique_ptr<internal::ContextRoot> owned_root_;  // set on a root
  int xc_offset_ = 0;  // of this context's state in the root's vector
  std::vector<char> has_fixed_input_;
  std::vector<Eigen::VectorXd> fixed_vector_inputs_;
  std::vector<std::unique_ptr<AbstractValue>> fixed_abstract_inputs_;
  std::vector<LeafContext*> leaves_;
  std::vector<int> leaf_xc_offsets_;
};

}  // namespace poincare
