#include "poincare/framework/evaluation_plan.h"

#include "poincare/framework/derivative_output.h"
#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"

namespace poincare {
namespace internal {

DerivativePlan::DerivativePlan(const Context& root) : root_(&root.root_data()) {
  std::unordered_set<const CacheSlot*> added;
  for (int k = 0; k < root.num_leaf_contexts(); ++k) {
    const LeafContext& leaf = root.get_leaf_context(k);
    const LeafSystem& system = leaf.get_leaf_system();
    const int n = system.num_continuous_states();
    if (n == 0) continue;
    const bool has_kernel = system.derivative_kernel() != nullptr;
    if (has_kernel) AddInputSources(leaf, nullptr, &added);
    steps_.push_back({has_kernel ? Kind::kDerivativeKernel : Kind::kDerivativeVirtual, &leaf,
                      &system, nullptr, -1, root.leaf_continuous_state_offset(k), n});
  }
}

void DerivativePlan::AddInputSources(const LeafContext& leaf, const Prerequisites* prerequisites,
                                     std::unordered_set<const CacheSlot*>* added) {
  for (int i = 0; i < static_cast<int>(leaf.input_slots_.size()); ++i) {
    if (prerequisites != nullptr && !prerequisites->depends_on_input(i)) continue;
    const InputSlot& source = leaf.input_slots_[i];
    if (source.entry == nullptr) continue;  // a fixed value
    const LeafSystem& owner = source.owner->get_leaf_system();
    const CacheEntryDeclaration& entry = owner.get_cache_entry(source.cache_index);
    if (entry.kernel == nullptr) continue;  // computed on demand by its reader
    if (!added->insert(source.entry).second) continue;
    // Acyclic: Build() rejected loops through direct feedthrough.
    AddInputSources(*source.owner, &entry.prerequisites, added);
    steps_.push_back({Kind::kOutput, source.owner, &owner, source.entry, source.cache_index, 0,
                      entry.size});
  }
}

void DerivativePlan::Run(double* xdot) const {
  const Step* step = steps_.data();
  const Step* const end = step + steps_.size();
  try {  // one handler for the loop, as in Diagram
    for (; step != end; ++step) {
      switch (step->kind) {
        case Kind::kOutput:
          if (!step->slot->IsValid(*root_)) ComputeCacheSlot(*step->leaf, step->cache_index);
          break;
        case Kind::kDerivativeKernel: {
          const KernelInputs inputs(*step->leaf, nullptr);
          step->system->derivative_kernel()(*step->system, *step->leaf, inputs.data(),
                                            xdot + step->xc_offset);
          break;
        }
        case Kind::kDerivativeVirtual: {
          DerivativeOutput derivatives(xdot + step->xc_offset, step->size, *step->system);
          step->system->DoCalcTimeDerivatives(*step->leaf, &derivatives);
          break;
        }
      }
    }
  } catch (...) {
    RethrowWithContext(
        StrCat("the time derivatives of system '", step->system->GetPathName(), "'"));
  }
}

int DerivativePlan::num_output_steps() const {
  int count = 0;
  for (const Step& step : steps_) count += step.kind == Kind::kOutput;
  return count;
}

int DerivativePlan::num_kernel_derivative_steps() const {
  int count = 0;
  for (const Step& step : steps_) count += step.kind == Kind::kDerivativeKernel;
  return count;
}

}  // namespace internal
}  // namespace poincare
