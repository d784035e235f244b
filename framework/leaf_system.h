#pragma once
/// @file
/// LeafSystem: the base class of every block with its own dynamics or computation.
///
/// A subclass declares, in its constructor, everything it has (STYLE rule 4): vector and
/// abstract input ports; output ports with the function that computes them and their
/// prerequisites (which decide direct feedthrough); continuous, discrete and abstract
/// state with default values; numeric parameters; guards with resets; periodic discrete
/// updates; per-step updates. It overrides DoCalcTimeDerivatives() if it has continuous
/// state. After construction it is immutable; values live in a LeafContext.
///
/// Defaults, in one meaning: a system's *default* values are the ones every new context
/// starts from. The set_default_*() mutators (here, and a subclass's set_default_state(),
/// set_default_mode(), ...) change them in the system, before any context is made;
/// System::SetDefaultContext() writes them into a context; AdjustDefaultContext() is the
/// hook that runs right after that write, for values a subclass computes from the others.
///
/// Units: SI (seconds for time and periods).

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "poincare/framework/guard.h"
#include "poincare/framework/prerequisites.h"
#include "poincare/framework/system.h"

namespace poincare {

class LeafContext;
namespace internal {
class DerivativePlan;
}  // namespace internal

/// A periodic discrete update: at t = offset + k * period, the discrete state becomes
/// update(context) (all updates due at one time read the same pre-update context).
struct PeriodicDiscreteUpdate {
  double period_sec{};
  double offset_sec{};
  /// Writes the next value of every discrete-state group; `next` starts as a copy of the
  /// current groups.
  std::function<void(const LeafContext& context, std::vector<Eigen::VectorXd>* next)> update;
};

/// A plain function that computes a vector value of `system` in `context`: an output, a
/// cache entry or the time derivatives. `inputs[i]` points at the elements of vector input
/// i if the value reads it (its prerequisites list it; the derivatives read every vector
/// input) and is null otherwise; `out` has the value's declared size. Being a function
/// pointer rather than a std::function, it is what a diagram's evaluation plan calls
/// directly (docs/architecture.md, "Diagrams").
using VectorKernel = void (*)(const LeafSystem& system, const LeafContext& context,
                              const double* const* inputs, double* out);

/// A cached computation of a leaf system (outputs are cache entries too).
struct CacheEntryDeclaration {
  std::string name;
  Prerequisites prerequisites;
  PortDataType data_type = PortDataType::kVector;
  int size = 0;
  std::unique_ptr<AbstractValue> model_value;
  std::function<void(const LeafContext&, Eigen::VectorXd*)> calc_vector;
  std::function<void(const LeafContext&, AbstractValue*)> calc_abstract;
  VectorKernel kernel = nullptr;  ///< Computes the vector value instead of calc_vector.
  OutputPortIndex output_port_index;  ///< The output port this entry serves, or invalid.
  /// For an output declared with DeclareStateOutputPort(): the first of the continuous
  /// state's elements it is (its size is `size`); -1 for any other entry.
  int state_start = -1;
};

/// A typed handle to a cache entry declared with LeafSystem::DeclareCacheEntry<T>(): its
/// CacheEntryIndex and the type of its value. It converts to its CacheEntryIndex (for
/// Prerequisites::AndCacheEntry()), not to another type's handle or to a ScratchIndex.
template <typename T>
class CacheIndex {
 public:
  CacheIndex() = default;
  explicit CacheIndex(CacheEntryIndex index) : index_(index) {}
  CacheEntryIndex get() const { return index_; }
  operator CacheEntryIndex() const { return index_; }  // NOLINT(runtime/explicit)
  bool is_valid() const { return index_.is_valid(); }

 private:
  CacheEntryIndex index_;
};

/// A typed handle to a scratch entry declared with LeafSystem::DeclareScratchEntry<T>().
template <typename T>
class ScratchIndex {
 public:
  ScratchIndex() = default;
  explicit ScratchIndex(int index) : index_(index) {}
  int get() const { return index_; }
  bool is_valid() const { return index_ >= 0; }

 private:
  int index_ = -1;
};

class LeafSystem : public System {
 public:
  using VectorCalc = std::function<void(const LeafContext&, Eigen::VectorXd*)>;
  ~LeafSystem() override;

  int num_continuous_states() const final { return static_cast<int>(default_xc_.size()); }
  int num_discrete_state_groups() const { return static_cast<int>(default_xd_.size()); }
  int num_abstract_states() const { return static_cast<int>(default_xa_.size()); }
  int num_numeric_parameters() const { return static_cast<int>(default_params_.size()); }
  const std::string& get_numeric_parameter_name(NumericParameterIndex index) const;
  /// @throws std::exception if there is no parameter `name`; the message lists them.
  NumericParameterIndex GetNumericParameterIndex(std::string_view name) const;
  /// Names of the continuous-state elements (empty strings where none were given).
  const std::vector<std::string>& continuous_state_names() const { return xc_names_; }

  int num_guards() const { return static_cast<int>(guards_.size()); }
  const Guard& get_guard(GuardIndex index) const { return *guards_.at(index); }
  /// @throws std::exception if there is no guard `name`; the message lists them.
  const Guard& GetGuard(std::string_view name) const;
  bool HasGuard(std::string_view name) const;

  const std::vector<PeriodicDiscreteUpdate>& periodic_discrete_updates() const {
    return periodic_updates_;
  }
  const std::vector<std::function<void(LeafContext*)>>& per_step_updates() const {
    return per_step_updates_;
  }

  bool HasDirectFeedthrough(InputPortIndex input_port, OutputPortIndex output_port) const final;
  void GetLeafSystems(std::vector<const LeafSystem*>* leaves) const final;

  /// The kernel that computes the time derivatives (DeclareDerivativeKernel()), or null if
  /// DoCalcTimeDerivatives() does.
  VectorKernel derivative_kernel() const { return derivative_kernel_; }

  /// The index of the cache entry named `name` (DeclareVectorCacheEntry(),
  /// DeclareCacheEntry(); an output's entry is named "output <port name>"), for
  /// LeafContext::cache_entry_computation_count().
  /// @throws std::exception if there is none; the message lists the entries.
  CacheEntryIndex GetCacheEntryIndex(std::string_view name) const;

  /// The defaults that new contexts start from.
  const Eigen::VectorXd& default_continuous_state() const { return default_xc_; }
  const std::vector<Eigen::VectorXd>& default_discrete_state() const { return default_xd_; }
  const std::vector<std::unique_ptr<AbstractValue>>& default_abstract_state() const {
    return default_xa_;
  }
  const std::vector<Eigen::VectorXd>& default_numeric_parameters() const {
    return default_params_;
  }

 protected:
  LeafSystem();

  /// The cache index of output `output_port`'s value, for a CacheIndex<T> of an abstract
  /// output that the system also reads as a cache entry.
  CacheEntryIndex output_cache_index(OutputPortIndex output_port) const {
    return output_cache_index_.at(output_port);
  }

  InputPort& DeclareVectorInputPort(std::string name, int size,
                                    std::vector<std::string> element_names = {});
  template <typename T>
  InputPort& DeclareAbstractInputPort(std::string name, T model_value) {
    CheckNotFinalized("DeclareAbstractInputPort()");
    return AddInputPort(std::move(name), PortDataType::kAbstract, 0, {},
                        AbstractValue::Make<T>(std::move(model_value)));
  }

  /// Declares a vector output computed by `calc` and cached.
  /// @param prerequisites what the output reads; Prerequisites::All() (the default)
  ///        implies direct feedthrough from every input.
  OutputPort& DeclareVectorOutputPort(std::string name, int size, VectorCalc calc,
                                      Prerequisites prerequisites = Prerequisites::All(),
                                      std::vector<std::string> element_names = {});
  /// Declares a vector output computed by `kernel` (see VectorKernel), which receives the
  /// inputs `prerequisites` lists. Same caching as a calc function, without type erasure.
  OutputPort& DeclareVectorOutputPort(std::string name, int size, VectorKernel kernel,
                                      Prerequisites prerequisites = Prerequisites::All(),
                                      std::vector<std::string> element_names = {});
  /// Declares a vector output that is the continuous state's elements [start, start +
  /// size) (all of them by default), as an integrator's or a plant's state output is. Its
  /// value is that of an output computed by a copy, and a diagram's evaluation plan gives
  /// the kernels that read it the state's elements themselves: no computation, no cache
  /// entry to check. Declare the continuous state first (a state re-declared with another
  /// size afterwards is refused).
  /// @throws std::exception if there is no continuous state yet, or the range is not within
  ///         it.
  OutputPort& DeclareStateOutputPort(std::string name, int start = 0, int size = -1,
                                     std::vector<std::string> element_names = {});
  template <typename T>
  OutputPort& DeclareAbstractOutputPort(std::string name, T model_value,
                                        std::function<void(const LeafContext&, T*)> calc,
                                        Prerequisites prerequisites = Prerequisites::All()) {
    auto erased = [calc = std::move(calc)](const LeafContext& c, AbstractValue* v) {
      calc(c, &v->get_mutable_value<T>());
    };
    return DeclareAbstractOutputPortErased(std::move(name),
                                           AbstractValue::Make<T>(std::move(model_value)),
                                           std::move(erased), std::move(prerequisites));
  }
  /// Declares an internal cached vector value; returns its cache index for
  /// EvalCacheVector() and Prerequisites::AndCacheEntry().
  CacheEntryIndex DeclareVectorCacheEntry(std::string name, int size, VectorCalc calc,
                                          Prerequisites prerequisites = Prerequisites::All());

  /// Declares a cached value of any type T, computed by `calc` from the context when it is
  /// evaluated and its prerequisites changed (as outputs are). `model_value` is its
  /// initial value in every context (calc writes into a copy of it, so it can hold
  /// preallocated storage). Returns the handle for EvalCacheEntry() and
  /// Prerequisites::AndCacheEntry(handle.get()).
  template <typename T>
  CacheIndex<T> DeclareCacheEntry(std::string name, T model_value,
                                  std::function<void(const LeafContext&, T*)> calc,
                                  Prerequisites prerequisites = Prerequisites::All()) {
    auto erased = [calc = std::move(calc)](const LeafContext& c, AbstractValue* v) {
      calc(c, &v->get_mutable_value<T>());
    };
    return CacheIndex<T>(DeclareAbstractCacheEntryErased(
        std::move(name), AbstractValue::Make<T>(std::move(model_value)), std::move(erased),
        std::move(prerequisites)));
  }
  /// Declares a scratch entry: a per-context mutable workspace of type T (a solver's
  /// memory, a multibody workspace, an inner context), writable from a const context
  /// with GetMutableScratch(). It has no validity and no prerequisites; each context
  /// starts from a copy of `model_value`, and Context::SetFrom() does not copy it (a clone
  /// gets the model value). It must not carry information between evaluations that a
  /// result depends on. A context is used by one thread at a time, so no lock is needed.
  template <typename T>
  ScratchIndex<T> DeclareScratchEntry(std::string name, T model_value) {
    CheckNotFinalized("DeclareScratchEntry()");
    scratch_names_.push_back(std::move(name));
    scratch_models_.push_back(AbstractValue::Make<T>(std::move(model_value)));
    return ScratchIndex<T>(num_scratch_entries() - 1);
  }

  /// Declares the continuous state with its default value (and optional element names).
  void DeclareContinuousState(const Eigen::VectorXd& default_value,
                              std::vector<std::string> names = {});
  void DeclareContinuousState(int size) { DeclareContinuousState(Eigen::VectorXd::Zero(size)); }
  /// Declares a discrete-state group; returns its index.
  DiscreteStateIndex DeclareDiscreteState(const Eigen::VectorXd& default_value);
  /// Declares an abstract state (a mode, a time stamp, a log); returns its index.
  template <typename T>
  AbstractStateIndex DeclareAbstractState(T default_value) {
    CheckNotFinalized("DeclareAbstractState()");
    default_xa_.push_back(AbstractValue::Make<T>(std::move(default_value)));
    return num_abstract_states() - 1;
  }
  /// Declares a numeric parameter with its default; returns its index.
  NumericParameterIndex DeclareNumericParameter(std::string name,
                                                const Eigen::VectorXd& default_value);
  /// Declares a guard; see guard.h for the semantics. Names must be unique in the system.
  const Guard& DeclareGuard(std::string name, CrossingDirection direction,
                            Guard::Function function, Guard::Reset reset = {},
                            GuardOptions options = {});
  /// Declares a guard whose function is the value of `input_port` (a vector input of size
  /// 1): a section read from another system. If that input is fed by a guard's output port
  /// (DeclareGuardOutputPort()) and this guard has no activity condition, the Simulator
  /// evaluates the source guard once and gives both its value (guard.h, "Shared values"),
  /// unless a value is fixed on the input: then the guard reads that value.
  /// @throws std::exception if the port is not a vector input of size 1.
  const Guard& DeclareInputGuard(std::string name, CrossingDirection direction,
                                 InputPortIndex input_port, Guard::Reset reset = {},
                                 GuardOptions options = {});
  /// Declares an output of size 1 that carries `guard`'s value (Guard::Evaluate(): g where
  /// the guard is active, its pre-crossing constant elsewhere), so that systems downstream
  /// can declare guards on it (DeclareInputGuard()). `prerequisites`: what the guard's
  /// function and activity condition read.
  /// @throws std::exception if `guard` is not a guard of this system.
  OutputPort& DeclareGuardOutputPort(std::string name, const Guard& guard,
                                     Prerequisites prerequisites = Prerequisites::All(),
                                     std::vector<std::string> element_names = {});
  /// Declares a periodic discrete update at t = offset + k * period [s].
  void DeclarePeriodicDiscreteUpdate(double period_sec, double offset_sec,
                                     decltype(PeriodicDiscreteUpdate::update) update);
  /// Declares an update run after every accepted integration step and after each event
  /// (used by logging sinks); it may change the leaf's abstract and discrete state. When an
  /// update changes the state of a leaf that has continuous states or outputs, what the
  /// derivatives read may have changed: the integrator's next step evaluates them again
  /// instead of reusing its last stage (one derivative evaluation more for that step, and
  /// Radau5 forms a new Jacobian). A logging sink (no states, no outputs) costs nothing.
  void DeclarePerStepUpdate(std::function<void(LeafContext*)> update);

  /// Changes a default value (before any context is made from it).
  void set_default_continuous_state(const Eigen::VectorXd& value);
  void set_default_discrete_state(DiscreteStateIndex group, const Eigen::VectorXd& value);
  void set_default_numeric_parameter(NumericParameterIndex index, const Eigen::VectorXd& value);

  /// Declares that `kernel` computes the time derivatives from the context and every vector
  /// input (which it receives evaluated). The default DoCalcTimeDerivatives() calls it, and
  /// a diagram's evaluation plan calls it directly, so the kernel is the system's
  /// derivatives on every path: an override of DoCalcTimeDerivatives() in a system that
  /// declares a kernel is not called.
  void DeclareDerivativeKernel(VectorKernel kernel);

  /// Computes xdot. The default calls the derivative kernel if one was declared; otherwise
  /// the system must have no continuous state.
  /// @param[out] derivatives a view of num_continuous_states() elements, written in place
  ///        (see derivative_output.h); it cannot be resized.
  virtual void DoCalcTimeDerivatives(const LeafContext& context,
                                     DerivativeOutput* derivatives) const;
  /// Called on `context` right after its values were set to the declared defaults
  /// (CreateDefaultContext(), SetDefaultContext()), to adjust what a subclass computes from
  /// them (a state that follows from parameters). The default does nothing. It does not
  /// change the system's defaults (the set_default_*() mutators do).
  virtual void AdjustDefaultContext(LeafContext* context) const;

  /// Evaluates an internal cache entry declared with DeclareVectorCacheEntry().
  const Eigen::VectorXd& EvalCacheVector(const LeafContext& context,
                                         CacheEntryIndex cache_index) const;
  /// Evaluates a typed cache entry (recomputed only when its prerequisites changed).
  template <typename T>
  const T& EvalCacheEntry(const LeafContext& context, CacheIndex<T> index) const {
    return EvalCacheAbstract(context, index.get()).template get_value<T>();
  }
  /// The scratch entry `index` of `context`, for writing (see DeclareScratchEntry()).
  template <typename T>
  T& GetMutableScratch(const LeafContext& context, ScratchIndex<T> index) const {
    return GetMutableScratchValue(context, index.get()).template get_mutable_value<T>();
  }

 private:
  friend class Diagram;  // calls DoCalcTimeDerivatives() on its leaves without re-validation
  friend class internal::DerivativePlan;  // likewise, and reads the cache declarations
  friend class LeafContext;  // makes its cache and scratch entries from the declarations
  int num_cache_entries() const { return static_cast<int>(cache_entries_.size()); }
  const CacheEntryDeclaration& get_cache_entry(CacheEntryIndex index) const {
    return *cache_entries_[index];
  }
  // Which cache entries depend on each source, input and entry (for invalidation walks).
  struct Dependents {
    std::vector<int> of_source[kNumSources];  // by bit of Source
    std::vector<std::vector<int>> of_input;  // by input port
    std::vector<std::vector<int>> of_cache;  // by cache entry
  };
  const Dependents& GetDependents() const;
  int num_scratch_entries() const { return static_cast<int>(scratch_models_.size()); }
  const AbstractValue& get_scratch_model_value(int index) const { return *scratch_models_[index]; }
  std::unique_ptr<Context> DispatchCreateDefaultContext() const final;
  void DispatchSetDefaultContext(Context* context) const final;
  void DispatchCalcTimeDerivatives(const Context& context,
                                   DerivativeOutput* derivatives) const final;
  OutputPort& AddVectorOutputPort(std::string name, int size, VectorCalc calc,
                                  VectorKernel kernel, Prerequisites prerequisites,
                                  std::vector<std::string> element_names);
  OutputPort& DeclareAbstractOutputPortErased(
      std::string name, std::unique_ptr<AbstractValue> model,
      std::function<void(const LeafContext&, AbstractValue*)> calc, Prerequisites prereqs);
  CacheEntryIndex AddCacheEntry(std::unique_ptr<CacheEntryDeclaration> entry);
  CacheEntryIndex DeclareAbstractCacheEntryErased(
      std::string name, std::unique_ptr<AbstractValue> model,
      std::function<void(const LeafContext&, AbstractValue*)> calc, Prerequisites prerequisites);
  const AbstractValue& EvalCacheAbstract(const LeafContext& context,
                                         CacheEntryIndex cache_index) const;
  AbstractValue& GetMutableScratchValue(const LeafContext& context, int index) const;
  void ComputeDependents() const;
  void CheckNotFinalized(const char* function) const;

  Eigen::VectorXd default_xc_;
  std::vector<std::string> xc_names_;
  std::vector<Eigen::VectorXd> default_xd_;
  std::vector<std::unique_ptr<AbstractValue>> default_xa_;
  std::vector<Eigen::VectorXd> default_params_;
  std::vector<std::string> param_names_;
  std::vector<std::unique_ptr<Guard>> guards_;
  std::vector<PeriodicDiscreteUpdate> periodic_updates_;
  std::vector<std::function<void(LeafContext*)>> per_step_updates_;
  std::vector<std::unique_ptr<CacheEntryDeclaration>> cache_entries_;
  std::vector<CacheEntryIndex> output_cache_index_;
  std::vector<std::string> scratch_names_;
  std::vector<std::unique_ptr<AbstractValue>> scratch_models_;
  mutable std::once_flag dependents_once_;
  mutable Dependents dependents_;
  mutable bool finalized_ = false;
  VectorKernel derivative_kernel_ = nullptr;
};

}  // namespace poincare
