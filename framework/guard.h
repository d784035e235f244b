#pragma once
/// @file
/// Guard: a named scalar function g(t, x, u) of a leaf system's context whose zero
/// crossing is an event, with a crossing direction and an optional reset.
///
/// Semantics (relied on by the Simulator and by PoincareSection; docs/hybrid_events.md):
///  - kFalling triggers when g goes from > 0 to <= 0; kRising from < 0 to >= 0; kBoth
///    either. A guard that starts at exactly 0, or stays at 0 along the flow, does not
///    trigger until it has first left zero to the pre-crossing side (a guard with a reset
///    that leaves to its far side instead is reported: Simulator::get_warnings()).
///  - The simulator isolates the crossing time t* on the integrator's dense output to
///    within the event time tolerance (or the spacing of doubles near t*, if coarser), and
///    t* is on the far side: g(t*) has crossed (or is zero). The reset sees the state at t*.
///  - After it fires, a guard whose state (after the resets) is on its far side or on the
///    surface is held for four isolation widths and re-reads its side at the first sample
///    after that: the way back across its own isolation margin, when a reset reverses the
///    motion (a bounce), is not a crossing, for kBoth guards too.
///  - A reset that puts the state back on the pre-crossing side within the re-arm band
///    around zero disarms the guard until it leaves the band
///    (SimulatorOptions::guard_rearm_band), so a reset that lands next to its own guard
///    does not fire it again at once (and, if the flow then carries it through, that is
///    reported as a warning). One clearly beyond the band can fire again.
///  - Crossings are simultaneous when they form one group: t* is the latest crossing
///    within one event time tolerance of the earliest, and every guard that has crossed by
///    t* (its value there decides) fires at t*. They fire in the order of the leaves
///    (System::GetLeafSystems()) and, within a leaf, in declaration order, each reset
///    seeing the state left by the previous ones. A group is one instant for Zeno.
///  - A guard without a reset is a witness: it is detected, logged and can stop a run (a
///    Poincaré section), but changes nothing.
///  - Sampling: at the integrator's steps and interior points, or every
///    GuardOptions::max_sampling_interval_sec (SimulatorOptions::max_guard_sample_spacing_sec
///    for every guard); a crossing and re-crossing between two samples is not seen.
///  - Activity (GuardOptions::active_when): a guard can fire only where its condition holds.
///    The simulator does not evaluate an inactive guard; it reads as a constant on its
///    pre-crossing side (+1 for kFalling and kBoth, -1 for kRising), and a crossing counts
///    only between two samples at which the guard is active, so becoming active or inactive
///    is never a crossing. A guard that becomes active on its far side waits until it has
///    first come back to its pre-crossing side, as at the start of a run. Re-arming: a
///    guard held or in its band (above) when it becomes inactive reads the constant and is
///    armed again; when it becomes active it starts afresh. As with crossings, a condition
///    that turns off and on again between two samples is not seen (a crossing made while it
///    was off then counts, located where it turned on): bound the sampling interval below
///    the shortest time the condition can stay false.
///  - Shared values: a guard declared on an input (LeafSystem::DeclareInputGuard()) that is
///    fed, through any diagram boundaries, by an output carrying another guard's value
///    (LeafSystem::DeclareGuardOutputPort()) has that guard's value everywhere; if it has no
///    activity condition of its own, the Simulator evaluates the source guard once and gives
///    both the value (a phase estimator's section guard on a hopper's bottom). Each keeps
///    its own direction, reset, arming, event records and name: only the evaluation is
///    shared, and every result is what evaluating both would give. The context decides, at
///    each Simulator::Initialize(): a value fixed on the input (in any context of the tree)
///    overrides the connection, and then the guard reads that value and is evaluated on its
///    own.

#include <functional>
#include <limits>
#include <string>

#include "poincare/framework/prerequisites.h"

namespace poincare {

class LeafContext;
class LeafSystem;

/// The direction of a zero crossing that triggers a guard.
enum class CrossingDirection {
  kRising,   ///< g goes from negative to zero or positive.
  kFalling,  ///< g goes from positive to zero or negative.
  kBoth,     ///< Either.
};

/// "rising", "falling" or "both".
const char* to_string(CrossingDirection direction);

/// How a guard is sampled; given to LeafSystem::DeclareGuard().
struct GuardOptions {
  /// The longest time [s] between two samples of this guard along the dense output. A
  /// crossing and re-crossing closer together than the samples is not seen (the guard has
  /// the same sign at both samples), so set this below the shortest time the guard can
  /// spend on one side of its surface: for g = sin(w x(t)), below pi / (w max|x'|). The
  /// default (infinity) samples at the integrator's steps and their interior points only
  /// (SimulatorOptions::guard_samples_per_step).
  double max_sampling_interval_sec = std::numeric_limits<double>::infinity();
  /// The condition under which the guard can fire at all; empty: always. A hybrid system's
  /// transition is active in its source mode; a walker's heelstrike only with the swing
  /// foot in front (see the file comment for how activity meets crossings and re-arming).
  std::function<bool(const LeafContext&)> active_when{};
  /// What `active_when` reads. If that is neither time, continuous state, inputs nor cache
  /// entries (a mode in discrete state, say), the condition can change only where those
  /// sources jump: the simulator evaluates it at the start of a run, after events,
  /// discrete updates and per-step updates, and not at all in between. Otherwise it is
  /// evaluated at every sample of the guard.
  Prerequisites active_when_prerequisites = Prerequisites::All();
};

/// A guard of a leaf system; made only by LeafSystem::DeclareGuard().
class Guard {
 public:
  /// g(context): the guard function; its zero set is the switching surface.
  using Function = std::function<double(const LeafContext&)>;
  /// The reset: changes the state of the leaf's own context in place (continuous,
  /// discrete or abstract state: a jump, a mode change). It may read the leaf's inputs.
  using Reset = std::function<void(LeafContext*)>;

  Guard(const Guard&) = delete;
  Guard& operator=(const Guard&) = delete;

  const std::string& get_name() const { return name_; }
  CrossingDirection get_direction() const { return direction_; }
  const LeafSystem& get_system() const { return *system_; }
  GuardIndex get_index() const { return index_; }
  bool has_reset() const { return static_cast<bool>(reset_); }
  /// The input port whose value this guard is (LeafSystem::DeclareInputGuard()), or an
  /// invalid index.
  InputPortIndex get_value_input_port() const { return value_input_port_; }
  const GuardOptions& get_options() const { return options_; }

  /// Evaluates g in `context` (a context of this guard's system); where the guard is
  /// inactive, the constant inactive_value() instead.
  double Evaluate(const LeafContext& context) const;
  /// g itself, whatever the activity; for callers that track activity (the Simulator).
  double EvaluateFunction(const LeafContext& context) const { return function_(context); }
  /// True if the guard can fire in `context` (GuardOptions::active_when; true without one).
  bool IsActive(const LeafContext& context) const {
    return !options_.active_when || options_.active_when(context);
  }
  bool has_activity_condition() const { return static_cast<bool>(options_.active_when); }
  /// True if the activity condition reads only sources that change at events, discrete
  /// and per-step updates, or between runs (GuardOptions::active_when_prerequisites).
  bool activity_changes_only_at_events() const;
  /// The value an inactive guard reads as: +1 for kFalling and kBoth, -1 for kRising (its
  /// pre-crossing side).
  double inactive_value() const { return direction_ == CrossingDirection::kRising ? -1.0 : 1.0; }
  /// Applies the reset, if any.
  void ApplyReset(LeafContext* context) const;
  /// True if going from `value_before` to `value_after` is a crossing in this guard's
  /// direction (see the file comment).
  bool IsTriggered(double value_before, double value_after) const;
  /// "guard 'bottom' of system 'diagram/hopper1'".
  std::string GetDescription() const;

 private:
  friend class LeafSystem;
  Guard(const LeafSystem* system, GuardIndex index, std::string name, CrossingDirection direction,
        Function function, Reset reset, GuardOptions options);

  const LeafSystem* system_;
  GuardIndex index_;
  std::string name_;
  CrossingDirection direction_;
  Function function_;
  Reset reset_;
  GuardOptions options_;
  InputPortIndex value_input_port_;
};

}  // namespace poincare
