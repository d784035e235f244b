#include "poincare/framework/evaluation_plan.h"

#include <algorithm>

#include "poincare/framework/derivative_output.h"
#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"

namespace poincare {
namespace internal {

namespace {
// The source of an input a kernel does not read: its data() is null.
const Eigen::VectorXd& NoInput() {
  static const Eigen::VectorXd empty;
  return empty;
}
}  // namespace

DerivativePlan::DerivativePlan(const Context& root) : root_(&root.root_data()) {
  std::unordered_set<const CacheSlot*> added;
  for (int k = 0; k < root.num_leaf_contexts(); ++k) {
    const LeafContext& leaf = root.get_leaf_context(k);
    const LeafSystem& system = leaf.get_leaf_system();
    const int n = system.num_continuous_states();
    if (n == 0) continue;
    Step step{Kind::kDerivativeVirtual, false, false, 0, system.derivative_kernel(), &system,
              &leaf, nullptr, nullptr, 0, -1, root.leaf_continuous_state_offset(k), n};
    if (step.kernel != nullptr) {
      AddInputSources(leaf, nullptr, &added);
      step.kind = Kind::kDerivativeKernel;
      step.first_input = static_cast<int>(sources_.size());
      step.num_inputs = system.num_input_ports();
      step.resolved = AddInputPointers(leaf, nullptr, &step.refresh);
      if (step.resolved && !step.refresh) step.kind = Kind::kDerivativeDirect;
    }
    steps_.push_back(step);
    readers_.push_back(&system);
  }
  for (Step& step : steps_) step.inputs = pointers_.data() + step.first_input;
  num_output_steps_ = num_output_steps();
}

void DerivativePlan::AddInputSources(const LeafContext& leaf, const Prerequisites* prerequisites,
                                     std::unordered_set<const CacheSlot*>* added) {
  for (int i = 0; i < static_cast<int>(leaf.input_slots_.size()); ++i) {
    if (prerequisites != nullptr && !prerequisites->depends_on_input(i)) continue;
    const InputSlot& source = leaf.input_slots_[i];
    if (source.entry == nullptr) continue;  // a fixed value (or none: the reader reports it)
    const LeafSystem& owner = source.owner->get_leaf_system();
    const CacheEntryDeclaration& entry = owner.get_cache_entry(source.cache_index);
    if (entry.state_start >= 0) continue;  // read from the state itself: nothing to compute
    if (!added->insert(source.entry).second) continue;
    Step step{Kind::kOnDemand, false, false, 0, entry.kernel, &owner, source.owner, source.entry,
              nullptr, 0, source.cache_index, 0, entry.size};
    const LeafSystem* reader = &leaf.get_leaf_system();
    if (entry.kernel != nullptr) {
      // Acyclic: Build() rejected loops through direct feedthrough.
      AddInputSources(*source.owner, &entry.prerequisites, added);
      step.kind = Kind::kOutput;
      reader = &owner;
      step.first_input = static_cast<int>(sources_.size());
      step.num_inputs = owner.num_input_ports();
      step.resolved = AddInputPointers(*source.owner, &entry.prerequisites, &step.refresh);
    }
    steps_.push_back(step);
    readers_.push_back(reader);
  }
}

bool DerivativePlan::AddInputPointers(const LeafContext& leaf, const Prerequisites* prerequisites,
                                      bool* refresh) {
  const LeafSystem& system = leaf.get_leaf_system();
  bool resolved = true;
  for (int i = 0; i < system.num_input_ports(); ++i) {
    const bool reads = system.get_input_port(i).get_data_type() == PortDataType::kVector &&
                       (prerequisites == nullptr || prerequisites->depends_on_input(i));
    const InputSlot& source = leaf.input_slots_[i];
    const Eigen::VectorXd* value = &NoInput();
    if (reads) {
      if (source.entry != nullptr) {
        const CacheEntryDeclaration& entry =
            source.owner->get_leaf_system().get_cache_entry(source.cache_index);
        if (entry.state_start >= 0) {
          // A state output: its elements in the root's state, which never move.
          sources_.push_back(nullptr);
          pointers_.push_back(source.owner->get_continuous_state().data() + entry.state_start);
          continue;
        }
        value = &source.entry->vector;
        if (entry.kernel == nullptr) *refresh = true;
      } else if (source.fixed_vector != nullptr) {
        value = source.fixed_vector;
      } else {
        resolved = false;  // unconnected: the on-demand path says so
      }
    }
    sources_.push_back(value);
    pointers_.push_back(value->data());
  }
  return resolved;
}

inline const double* const* DerivativePlan::Inputs(const Step& step) const {
  if (step.refresh) {
    const Eigen::VectorXd* const* sources = sources_.data() + step.first_input;
    for (int i = 0; i < step.num_inputs; ++i)
      if (sources[i] != nullptr) step.inputs[i] = sources[i]->data();
  }
  return step.inputs;
}

inline void DerivativePlan::RunOutput(const Step& step, const std::uint64_t* latest) const {
  CacheSlot& slot = *step.slot;
  // CacheSlot::IsValid() with the root's latest epochs looked up for the slot's mask.
  if (slot.valid && slot.stamp >= latest[slot.mask & 7u]) return;
  if (!step.resolved) {
    ComputeCacheSlot(*step.leaf, step.cache_index);
    return;
  }
  // Stamped before the calculation, as LeafContext's on-demand computation does.
  const std::uint64_t stamp = root_->clock;
  step.kernel(*step.system, *step.leaf, Inputs(step), slot.vector.data());
  ++slot.computations;
  slot.stamp = stamp;
  slot.valid = true;
}

inline void DerivativePlan::RunDerivativeKernel(const Step& step, double* xdot) const {
  if (!step.resolved) {
    const KernelInputs inputs(*step.leaf, nullptr);
    step.kernel(*step.system, *step.leaf, inputs.data(), xdot + step.xc_offset);
    return;
  }
  step.kernel(*step.system, *step.leaf, Inputs(step), xdot + step.xc_offset);
}

void DerivativePlan::Run(double* xdot) const {
  // The latest epoch of each combination of the root's sources (a slot's mask); with
  // caching off, a stamp no slot has, so that every output is computed.
  static_assert(kNumEpochs == 3 && kEpochTime == 0 && kEpochContinuous == 1 &&
                    kEpochEverything == 2,
                "one bit of a mask per epoch kind, in this order");
  std::uint64_t latest[8] = {};
  if (num_output_steps_ > 0) {  // a plan without output steps (most hybrid models) skips it
    const std::uint64_t t = root_->epoch[kEpochTime], c = root_->epoch[kEpochContinuous],
                        e = root_->epoch[kEpochEverything], tc = std::max(t, c);
    if (root_->caching) {
      const std::uint64_t values[8] = {0, t, c, tc, e, std::max(e, t), std::max(e, c),
                                       std::max(e, tc)};
      std::copy(values, values + 8, latest);
    } else {
      std::fill(latest, latest + 8, ~std::uint64_t{0});
    }
  }
  const Step* step = steps_.data();
  const Step* const end = step + steps_.size();
  try {  // one handler for the loop, as in Diagram
    for (; step != end; ++step) {
      switch (step->kind) {
        case Kind::kOutput:
          RunOutput(*step, latest);
          break;
        case Kind::kOnDemand:
          if (!step->slot->IsValid(*root_)) ComputeCacheSlot(*step->leaf, step->cache_index);
          break;
        case Kind::kDerivativeDirect:
          // Consecutive direct steps (most of a plan's derivatives) without the dispatch.
          for (;;) {
            step->kernel(*step->system, *step->leaf, step->inputs, xdot + step->xc_offset);
            if (step + 1 == end || step[1].kind != Kind::kDerivativeDirect) break;
            ++step;
          }
          break;
        case Kind::kDerivativeKernel:
          RunDerivativeKernel(*step, xdot);
          break;
        case Kind::kDerivativeVirtual: {
          DerivativeOutput derivatives(xdot + step->xc_offset, step->size, *step->system);
          step->system->DoCalcTimeDerivatives(*step->leaf, &derivatives);
          break;
        }
      }
    }
  } catch (...) {
    RethrowWithContext(
        StrCat("the time derivatives of system '", readers_[step - steps_.data()]->GetPathName(),
               "'"));
  }
}

int DerivativePlan::num_output_steps() const {
  int count = 0;
  for (const Step& step : steps_) count += step.kind == Kind::kOutput;
  return count;
}

int DerivativePlan::num_on_demand_steps() const {
  int count = 0;
  for (const Step& step : steps_) count += step.kind == Kind::kOnDemand;
  return count;
}

int DerivativePlan::num_kernel_derivative_steps() const {
  int count = 0;
  for (const Step& step : steps_)
    count += step.kind == Kind::kDerivativeKernel || step.kind == Kind::kDerivativeDirect;
  return count;
}

}  // namespace internal
}  // namespace poincare
