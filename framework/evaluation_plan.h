#pragma once
/// @file
/// internal::DerivativePlan: the flattened evaluation of all time derivatives of a root
/// diagram context, made once per context tree (on first use) and run by
/// Diagram::CalcTimeDerivatives.
///
/// It is a list of steps in topological order, with every input resolved when the plan is
/// made. A leaf whose derivatives have a kernel (LeafSystem::DeclareDerivativeKernel()) is
/// preceded by a step for each output that feeds its inputs, recursively through those
/// outputs' own input prerequisites:
///  - an output with a kernel gets a step that, if the output is not valid, calls the
///    kernel with its inputs' values and marks the output valid for the current epochs (as
///    any evaluation does);
///  - an output without a kernel gets a step that evaluates it (computes it if it is not
///    valid), as the reader's on-demand evaluation would.
/// An output that is a segment of its leaf's continuous state (DeclareStateOutputPort())
/// gets no step: its readers' pointers are the state's elements in the root.
/// The derivative kernel is then called directly with its input values, writing into its
/// segment of the root derivative. Each step's input values are found through pointers to
/// the source values (the source slots' vectors, or fixed values) resolved when the plan is
/// made: no port lookup, type check or validity test per input. A leaf without a derivative
/// kernel gets a step that calls its DoCalcTimeDerivatives() (inputs evaluated on demand, as
/// without the plan). A step with an input that has no value (unconnected) computes through
/// the on-demand path, which reports it.
///
/// Exact by construction: a kernel is the only code that computes its value (the on-demand
/// path calls the same kernel), the plan computes exactly the values the derivative kernels
/// would read on demand, in the same order, and each value depends only on its inputs, so
/// nothing changes in any bit.

#include <cstdint>
#include <unordered_set>
#include <vector>

#include "poincare/framework/context.h"
#include "poincare/framework/leaf_system.h"

namespace poincare {
namespace internal {

class DerivativePlan {
 public:
  /// Makes the plan of `root`, a root DiagramContext (its inputs resolved).
  explicit DerivativePlan(const Context& root);
  /// Writes the time derivatives of the whole tree into `xdot` (num_continuous_states()).
  void Run(double* xdot) const;

  /// The number of steps that compute an output with a kernel, for tests.
  int num_output_steps() const;
  /// The number of steps that evaluate an output without a kernel, for tests.
  int num_on_demand_steps() const;
  /// The number of leaves whose derivative kernel the plan calls, for tests.
  int num_kernel_derivative_steps() const;

 private:
  // kDerivativeDirect: a kDerivativeKernel step whose inputs are all resolved and never move
  // (the common case), called without either test.
  enum class Kind : unsigned char {
    kOutput,
    kOnDemand,
    kDerivativeKernel,
    kDerivativeDirect,
    kDerivativeVirtual
  };
  // One cache line: the plan of a large diagram is read once per run.
  struct alignas(64) Step {
    Kind kind;
    bool resolved;     // kOutput, kDerivativeKernel: every input it reads has a source
    bool refresh;      // an input's source may move its elements (see sources_)
    int num_inputs;
    VectorKernel kernel;
    const LeafSystem* system;
    const LeafContext* leaf;
    CacheSlot* slot;         // kOutput, kOnDemand: the entry
    const double** inputs;   // kernel steps: &pointers_[first_input], set once made
    int first_input;         // its inputs in sources_ and pointers_ (one per input port)
    int cache_index;         // kOutput, kOnDemand
    int xc_offset;           // kDerivative*: the derivatives' segment in the root's
    int size;
  };
  static_assert(sizeof(Step) == 64);
  // Adds, in topological order, a step for each output that feeds an input of `leaf` that
  // `prerequisites` lists (every input when null), and for the outputs that feed those.
  void AddInputSources(const LeafContext& leaf, const Prerequisites* prerequisites,
                       std::unordered_set<const CacheSlot*>* added);
  // Appends the sources of `leaf`'s inputs that `prerequisites` lists (every vector input
  // when null) to sources_; returns false if one it reads has no value.
  // Sets `refresh` if the elements of one may move (see pointers_).
  bool AddInputPointers(const LeafContext& leaf, const Prerequisites* prerequisites,
                        bool* refresh);
  // The input values of a kernel step.
  const double* const* Inputs(const Step& step) const;
  // `latest`: the root's latest epoch for each slot mask (Run()).
  void RunOutput(const Step& step, const std::uint64_t* latest) const;
  void RunDerivativeKernel(const Step& step, double* xdot) const;

  const ContextRoot* root_;
  std::vector<Step> steps_;
  int num_output_steps_ = 0;
  // Per step: the system an error names, the one whose evaluation needs the step.
  std::vector<const LeafSystem*> readers_;
  // Per kernel step and input port: the vector that holds the input's value (a source
  // slot's or a fixed value), an empty vector (data() null) for an input not read, or null
  // for a state output (DeclareStateOutputPort(), read in the root's state); and
  // its elements, which the kernel receives. A kernel output's elements and a fixed value's
  // stay where they are while the plan exists (their sizes are the ports'; the plan is
  // dropped when an input is fixed or re-resolved), but a calc function may move its
  // vector's elements (by assigning another vector to it), so the pointers of a step that
  // reads such an output are read again at each run.
  std::vector<const Eigen::VectorXd*> sources_;
  mutable std::vector<const double*> pointers_;
};

}  // namespace internal
}  // namespace poincare
