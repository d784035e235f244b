#pragma once
/// @file
/// internal::DerivativePlan: the flattened evaluation of all time derivatives of a root
/// diagram context, made once per context tree (on first use) and run by
/// Diagram::CalcTimeDerivatives.
///
/// It is a list of steps in topological order. A leaf whose derivatives have a kernel
/// (LeafSystem::DeclareDerivativeKernel()) is preceded by a step for each output that
/// feeds its inputs and has a kernel too, recursively through those outputs' own input
/// prerequisites; each such step computes the output if it is not valid (and marks it
/// valid for the current epochs, as any evaluation does), so that the derivative kernel
/// finds its inputs computed and is called directly, with the input values, writing into
/// its segment of the root derivative. A leaf without a derivative kernel gets a step that
/// calls its DoCalcTimeDerivatives() (inputs evaluated on demand, as without the plan);
/// an output without a kernel is computed on demand by whatever reads it.
///
/// Exact by construction: a kernel is the only code that computes its value (the
/// on-demand path calls the same kernel), the plan computes exactly the outputs the
/// derivative kernels would read on demand, and each value depends only on its inputs, so
/// the order does not change any bit.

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

  /// The number of steps that compute an output, for tests.
  int num_output_steps() const;
  /// The number of leaves whose derivative kernel the plan calls, for tests.
  int num_kernel_derivative_steps() const;

 private:
  enum class Kind { kOutput, kDerivativeKernel, kDerivativeVirtual };
  struct Step {
    Kind kind;
    const LeafContext* leaf;
    const LeafSystem* system;
    const CacheSlot* slot;  // kOutput: the entry
    int cache_index;        // kOutput
    int xc_offset;          // the derivatives' segment in the root's
    int size;
  };
  // Adds, in topological order, a step for each output with a kernel that feeds an input
  // of `leaf` that `prerequisites` lists (every input when null), and for theirs.
  void AddInputSources(const LeafContext& leaf, const Prerequisites* prerequisites,
                       std::unordered_set<const CacheSlot*>* added);

  const ContextRoot* root_;
  std::vector<Step> steps_;
};

}  // namespace internal
}  // namespace poincare
