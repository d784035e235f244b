#pragma once
/// @file
/// GuardResetWrapper: adds guards with resets to an existing continuous leaf system without
/// touching its code, so that a smooth model (a falling body, a spring, a linear system)
/// becomes a hybrid one (an impact, a contact switch).
///
/// Units: those of the wrapped system; time in s.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/framework/guard.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/systems/context_workspace.h"

namespace poincare {

/// Wraps a LeafSystem that has only continuous state, numeric parameters and vector
/// ports, and adds guards and resets on its state.
///
/// @system
/// name: GuardResetWrapper
/// input_ports:
/// - (the wrapped system's input ports, same names and sizes)
/// output_ports:
/// - (the wrapped system's output ports, same names and sizes)
/// @endsystem
///
/// - Ports: every input and output of the wrapped system, in the same order, with the same
///   names, sizes and element names. An output depends directly on exactly the inputs it
///   depends on in the wrapped system (so algebraic-loop checks are unchanged).
/// - State: the wrapped system's continuous state (same size, names and default); no
///   abstract state (the wrapped system's own context is a scratch entry, see Design).
/// - Parameters: the wrapped system's numeric parameters, same names and defaults.
/// - Guards: the ones given to the constructor, on the wrapper's context: a guard function
///   reads the (wrapped) continuous state, time, parameters, inputs and, through this
///   wrapper's output ports, the wrapped outputs; a reset changes the continuous state.
///
/// Design. The wrapped system computes its derivatives and outputs from a context of its
/// own type, so the wrapper owns one such context per wrapper context, held in a scratch
/// entry of the wrapper's context (made on its first use; a clone of the wrapper's context
/// gets its own, so contexts of one wrapper stay independent and usable from different
/// threads, one thread per context, with no lock). Before each derivative or output evaluation the
/// wrapper copies into it the time, the continuous state, the parameters and the values of
/// the inputs that evaluation may read (for an output: only those it feeds through), then
/// evaluates the wrapped system. Cost per evaluation: O(n_x + n_p + n_u) copies and the
/// invalidation of the inner cache, on top of the wrapped computation; the inner cache is
/// never reused across evaluations. The alternatives are worse: a context built per call
/// allocates, and a context shared by all users of the system would break thread safety
/// and the rule that systems are immutable. The inner context is bookkeeping, not state:
/// nothing reads it between evaluations.
class GuardResetWrapper final : public LeafSystem {
 public:
  /// A guard to add: as LeafSystem::DeclareGuard().
  struct GuardSpec {
    std::string name;
    CrossingDirection direction = CrossingDirection::kBoth;
    Guard::Function function;
    Guard::Reset reset;  ///< Optional; null makes a witness.
    GuardOptions options{};
  };

  /// @throws std::exception if `wrapped` is null, has discrete or abstract state, guards,
  ///         periodic or per-step updates, or abstract ports; or if a guard has no function
  ///         or a duplicate name.
  GuardResetWrapper(std::unique_ptr<LeafSystem> wrapped, std::vector<GuardSpec> guards);
  ~GuardResetWrapper() override;

  const LeafSystem& get_wrapped_system() const { return *wrapped_; }
  /// Changes the default continuous state.
  void set_default_state(const Eigen::VectorXd& x) { set_default_continuous_state(x); }

 private:
  // Copies time, state, parameters and the listed inputs into the inner context.
  LeafContext& Sync(const LeafContext& context, const std::vector<int>& inputs) const;
  void DoCalcTimeDerivatives(const LeafContext& context, DerivativeOutput* xdot) const final;

  std::unique_ptr<LeafSystem> wrapped_;
  std::vector<int> all_inputs_;
  ScratchIndex<ContextWorkspace<Context>> inner_;
};

}  // namespace poincare
