#pragma once
/// @file
/// HybridSystem: a leaf system with named discrete modes, one flow per mode, and named
/// transitions (guards with resets) from one mode to another.
///
/// Units: SI (seconds for time); the units of the state are those of the subclass.

#include <deque>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "poincare/framework/guard.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"

namespace poincare {

/// The base of hybrid automata written as leaf systems: a subclass declares, in its
/// constructor, its continuous state, its modes (each with its flow x' = f_q(t, x, u)) and
/// its transitions. A transition is a guard of the leaf (guard.h semantics) that is active
/// only in its source mode; when it fires, its reset runs and the mode becomes the target.
///
/// @system
/// name: HybridSystem
/// input_ports: (declared by the subclass)
/// output_ports:
/// - mode
/// - (others declared by the subclass)
/// @endsystem
///
/// - Ports: `mode` (size 1) is the index of the current mode, as a double; it depends only
///   on the discrete state (no direct feedthrough). Subclasses add their own ports.
/// - State: the mode is discrete-state group 0 (mode_state_group()), one element holding
///   the mode index (0 .. num_modes() - 1) as a double. It is numeric, not abstract, so
///   that analysis code can read, copy and perturb the whole state of a diagram as
///   vectors. Subclasses declare the continuous state and any further groups.
/// - Guards: one per transition, named after it, active only in its source mode
///   (GuardOptions::active_when, a condition on the mode alone: the simulator checks it
///   after events and does not evaluate the guard in any other mode; Guard::Evaluate()
///   returns the pre-crossing constant there, +1 for kFalling and kBoth, -1 for kRising).
///   A condition given in the transition's options is combined with the mode's. Becoming
///   active is never a crossing: a guard that becomes active on or beyond its surface waits
///   until it has first left it to the pre-crossing side (guard.h).
/// - Resets: the transition's own reset (which may change continuous, discrete and
///   abstract state and read the inputs) runs first; then the mode is set to the target.
///   If the reset throws, the exception leaves Simulator::AdvanceTo() (the simulator does
///   not catch it) and the mode is unchanged: resets throw only for caller errors.
class HybridSystem : public LeafSystem {
 public:
  /// The flow of one mode: writes x' (already sized) for the context's state.
  using ModeFlow = std::function<void(const LeafContext& context, DerivativeOutput* xdot)>;
  /// The same as a plain function, which also receives the system (the subclass that
  /// declared it, to read its members through a static_cast): called directly, without
  /// type erasure, for models whose derivatives are evaluated millions of times.
  using ModeFlowFunction = void (*)(const HybridSystem& system, const LeafContext& context,
                                    DerivativeOutput* xdot);

  /// A transition from one mode to another, as declared.
  struct Transition {
    std::string name;           ///< Also the name of its guard.
    int from_mode = -1;         ///< Source mode index.
    int to_mode = -1;           ///< Target mode index.
    CrossingDirection direction = CrossingDirection::kBoth;
    const Guard* guard = nullptr;  ///< The leaf's guard; Guard::ApplyReset() runs the reset
                                   ///< and then sets the mode to to_mode.
    bool has_reset = false;     ///< False if only the mode changes.
  };

  HybridSystem(const HybridSystem&) = delete;
  HybridSystem& operator=(const HybridSystem&) = delete;
  ~HybridSystem() override;

  int num_modes() const { return static_cast<int>(modes_.size()); }
  /// @throws std::exception if `mode` is out of range.
  const std::string& get_mode_name(int mode) const;
  /// The index of mode `name`. @throws std::exception if there is none; lists the modes.
  int GetModeIndex(std::string_view name) const;
  /// The discrete-state group that holds the mode (always 0).
  DiscreteStateIndex mode_state_group() const { return 0; }
  const OutputPort& mode_output_port() const { return get_output_port(mode_output_port_); }

  /// The mode index in `context`, a context of this system or of a diagram containing it.
  /// @throws std::exception if the context is neither, or holds an invalid mode value.
  int GetMode(const Context& context) const;
  /// The name of the mode in `context`.
  const std::string& GetModeName(const Context& context) const;
  /// Sets the mode of `context` (this system's, or a diagram's containing it). Only the
  /// mode changes; the subclass may need other state to match.
  void SetMode(Context* context, std::string_view mode_name) const;
  /// The default (initial) mode of contexts made from now on.
  /// @throws std::exception if there is no such mode.
  void set_default_mode(std::string_view mode_name);

  int num_transitions() const { return static_cast<int>(transitions_.size()); }
  const Transition& get_transition(int index) const { return transitions_.at(index); }
  /// @throws std::exception if there is no transition `name`; lists them.
  const Transition& GetTransition(std::string_view name) const;
  /// The transitions that leave mode `mode`, in declaration order.
  std::vector<const Transition*> GetTransitionsFrom(int mode) const;
  /// The transitions that leave the current mode of `context`.
  std::vector<const Transition*> GetActiveTransitions(const Context& context) const;

 protected:
  HybridSystem();

  /// Declares a mode with its flow; returns its index. The first mode declared is the
  /// default mode. Names must be unique.
  int DeclareMode(std::string name, ModeFlow flow);
  /// The same with the flow as a plain function (not null).
  int DeclareMode(std::string name, ModeFlowFunction flow);
  /// Declares a transition `name` from mode `from` to mode `to`, fired when `guard`
  /// crosses zero in `direction` while the mode is `from`. `reset` (optional) changes the
  /// state before the mode becomes `to`. `options` as LeafSystem::DeclareGuard().
  /// @throws std::exception if a mode is unknown or the name is taken.
  const Transition& DeclareTransition(std::string name, std::string_view from,
                                      std::string_view to, CrossingDirection direction,
                                      Guard::Function guard, Guard::Reset reset = {},
                                      GuardOptions options = {});

  /// The leaf context of this system inside `context` (itself, or found in a diagram).
  /// @throws std::exception naming `function` if `context` contains no context of it.
  const LeafContext& GetMyLeafContext(const Context& context, const char* function) const;
  LeafContext& GetMyMutableLeafContext(Context* context, const char* function) const;

 private:
  struct Mode {
    std::string name;
    ModeFlow flow;
    ModeFlowFunction function = nullptr;  // called instead of `flow` when set
  };
  int AddMode(std::string name, ModeFlow flow, ModeFlowFunction function);
  void DoCalcTimeDerivatives(const LeafContext& context, DerivativeOutput* xdot) const final;
  int ReadMode(const LeafContext& context, const char* function) const;
  // The flow of mode `mode`, by whatever means the mode declared it; with `mode` -1, of the
  // mode the context holds, which ReadMode() checks (and reports if it is no mode index).
  void CalcFlow(int mode, const LeafContext& context, DerivativeOutput* xdot) const;

  std::vector<Mode> modes_;
  std::deque<Transition> transitions_;  // stable addresses
  OutputPortIndex mode_output_port_;
};

}  // namespace poincare
