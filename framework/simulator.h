#pragma once
/// @file
/// Simulator: advances a System's Context through time — continuous integration,
/// periodic discrete updates, and guard events isolated on the integrator's dense output.
///
/// Stepping. Each iteration of AdvanceTo():
///  1. applies the periodic discrete updates due now (all computed from the same
///     pre-update context, then written), and restarts the integrator;
///  2. takes one integration step, never past the next update time or the end time;
///  3. evaluates every guard at the step end and at guard_samples_per_step interior points
///     of the dense output, and more densely where a step is longer than a bound on the
///     sample spacing (max_guard_sample_spacing_sec, or a guard's own
///     GuardOptions::max_sampling_interval_sec), so that a crossing and re-crossing inside
///     one step is seen if a sample falls between them;
///  4. if guards crossed, isolates each crossing in its bracket with the Illinois method to
///     within event_time_tolerance_sec (or to the resolution of t, if coarser), forms the
///     earliest group of simultaneous crossings at t* (see guard.h), fires the group in
///     order, records each event (state before and after), restarts the integrator at t*
///     and continues; the rest of the step is discarded;
///  5. otherwise commits the step, runs per-step updates, samples the logs, and checks the
///     stop predicate.
/// The run stops at the end time, at the k-th crossing of a named guard (StopAtGuard), when
/// a predicate holds, or with a failure status: Zeno (zeno_max_events event instants within
/// zeno_window_sec, or one guard firing twice too close to resolve), a non-finite state,
/// derivative or guard value, a step size below its minimum, or too many steps. Logs keep
/// everything recorded up to the stop.
///
/// Errors in user code. An exception thrown by a derivative, guard, reset, update or
/// predicate leaves AdvanceTo() with its standard type kept and its message prefixed by the
/// time and the system or guard (internal::RethrowWithContext); a derivative that resizes
/// its output is a std::logic_error naming the system. The context is then at the failing
/// evaluation; the logs keep what was recorded before it.
///
/// Guard semantics (direction, re-arming, simultaneity) are defined in guard.h.
/// Units: SI (seconds).

#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "poincare/framework/context.h"
#include "poincare/framework/guard.h"
#include "poincare/framework/integrator.h"
#include "poincare/framework/simulation_log.h"
#include "poincare/framework/simulator_status.h"
#include "poincare/framework/system.h"

namespace poincare {

/// A note about a run that is not a failure (Simulator::get_warnings()).
struct SimulatorWarning {
  double time_sec{};     ///< When it happened [s].
  std::string guard;     ///< The guard slot's name ("system_path/guard").
  std::string message;   ///< What happened and what to do about it.
};

/// Simulator settings. The defaults reproduce the seeds' results.
struct SimulatorOptions {
  IntegrationScheme scheme = IntegrationScheme::kDormandPrince;
  /// Step sizes and tolerances of the integrator.
  IntegratorOptions integrator{};
  /// The width [s] of the final bracket around each crossing time.
  double event_time_tolerance_sec = 1e-12;
  /// Interior points of each step at which guards are sampled (besides the step end),
  /// evenly spaced. The spacing grows with the step: a higher-order scheme's longer steps
  /// (kDormandPrince853's are about 8 times Dormand-Prince 5(4)'s at 1e-12) need more
  /// samples, or a bound on the spacing (below), to see the same crossing pairs.
  int guard_samples_per_step = 2;
  /// The longest time [s] between two guard samples, for every guard, whatever the step
  /// (GuardOptions::max_sampling_interval_sec bounds it for one guard): a step longer than
  /// that is sampled at evenly spaced points no farther apart. Set it below the shortest
  /// time any guard can spend on one side of its surface. Infinity (the default): the
  /// samples of guard_samples_per_step only.
  double max_guard_sample_spacing_sec = std::numeric_limits<double>::infinity();
  /// After its reset, a guard left on its pre-crossing side with |g| <= guard_rearm_band
  /// (in the guard's units) is disarmed until |g| exceeds the band.
  double guard_rearm_band = 1e-10;
  /// A Zeno or chattering run: zeno_max_events event instants within zeno_window_sec [s]
  /// (guards firing together at one instant count once), or two firings of one guard less
  /// than 100 event time tolerances apart.
  int zeno_max_events = 10;
  double zeno_window_sec = 1e-5;
  /// Stop with kMaxStepsExceeded after this many integration steps in one AdvanceTo().
  long long max_steps = 100'000'000;
  /// Record every event in the event log.
  bool record_events = true;
  /// Logs sample every accepted step and both sides of each event (0), or at multiples of
  /// this period [s] through the dense output (> 0). With a period, a run that stops before
  /// its end time (a stop guard or predicate, Zeno, a failed step) adds one last sample
  /// where it stopped. The event log's states are the crossing's in either case.
  double log_period_sec = 0.0;

  /// True if the options are usable; otherwise says why in `why`.
  bool IsValid(std::string* why) const;
};

class Simulator {
 public:
  /// Simulates `system` from its default context. The system must outlive the simulator.
  explicit Simulator(const System& system, SimulatorOptions options = {});
  /// Simulates `system` from `context` (a context of `system`).
  Simulator(const System& system, std::unique_ptr<Context> context,
            SimulatorOptions options = {});
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;
  ~Simulator();

  const System& get_system() const { return *system_; }
  const Context& get_context() const { return *context_; }
  /// The context for changes; the next AdvanceTo() re-initializes from it.
  Context& get_mutable_context() {
    needs_initialize_ = true;
    return *context_;
  }
  const SimulatorOptions& get_options() const { return options_; }
  /// @throws std::exception if the options are invalid (the message says which field).
  void set_options(const SimulatorOptions& options);

  /// Prepares the run from the current context: integrator, guard values, update times.
  /// Called by AdvanceTo() when needed.
  void Initialize();

  /// Advances to `t_final_sec`, or until a stop condition or a failure.
  /// @throws std::exception if t_final_sec is before the current time or not finite.
  SimulatorStatus AdvanceTo(double t_final_sec);
  const SimulatorStatus& get_last_status() const { return last_status_; }

  /// Stops the run when the guard `guard` (its full name "system_path/guard", its name relative
  /// to the simulated system, or a unique suffix after a '/': system_names.h) has fired `count`
  /// more times. With apply_reset = false the context is left at the crossing, before the reset;
  /// the next AdvanceTo() applies the withheld reset first and goes on as if it had not stopped,
  /// unless get_mutable_context() changed the context in between (the caller took over).
  /// @throws std::exception if no guard or witness matches (the message lists them) or the
  ///         name is ambiguous (it lists the candidates).
  void StopAtGuard(std::string_view guard, int count = 1, bool apply_reset = true);
  /// Stops the run, after any accepted step or event, when `predicate(context)` is true.
  void set_stop_predicate(std::function<bool(const Context&)> predicate) {
    predicate_ = std::move(predicate);
  }
  void ClearStopConditions();

  /// Adds a witness: a guard without reset on the root context, detected and isolated like
  /// any guard (a Poincaré section, a crossing to count). `options` as for a guard
  /// (GuardOptions). Returns its slot index.
  int AddWitness(std::string name, CrossingDirection direction,
                 std::function<double(const Context&)> function, GuardOptions options = {});

  /// Records the whole continuous state (columns named "system_path/state_name").
  void EnableStateLogging();
  /// Records an output port of `system` or of any subsystem inside it; returns the index
  /// of its log in get_signal_log().
  int AddLoggedPort(const OutputPort& port);
  const SignalLog& get_state_log() const { return state_log_; }
  const SignalLog& get_signal_log(int index) const { return port_logs_.at(index).log; }
  const EventLog& get_event_log() const { return event_log_; }
  /// Things a run did that may not be what was meant, though they follow the documented
  /// rules: a guard with a reset that passed through its surface without firing because it
  /// started on it, or because its own reset left the state inside the re-arm band.
  const std::vector<SimulatorWarning>& get_warnings() const { return warnings_; }
  /// Clears the logs, the event log and the warnings.
  void ClearLogs();

  /// Index of a guard or witness slot by name (system_names.h: its full name, its name
  /// relative to the simulated system, or a unique suffix after a '/'); -1 if none matches or
  /// the name is ambiguous.
  int FindGuardSlot(std::string_view guard) const;
  /// Names of all guard slots ("system_path/guard", then witness names).
  std::vector<std::string> GetGuardNames() const;
  /// Number of times each slot has fired since construction.
  long long guard_fire_count(int slot) const { return slots_.at(slot).fired; }

  struct Statistics {
    long long steps = 0;
    long long rejected_steps = 0;
    long long derivative_evaluations = 0;
    /// Evaluations of guard functions and witnesses (inactive guards are not evaluated).
    long long guard_evaluations = 0;
    long long events = 0;
    long long discrete_updates = 0;
    /// Events whose crossing could not be isolated to event_time_tolerance_sec because the
    /// spacing of doubles near t is coarser (t > about 4e3 s at 1e-12 s): isolated to
    /// the resolution of t instead (EventRecord::isolation_width_sec says how well).
    long long events_at_time_resolution = 0;
  };
  Statistics get_statistics() const;

 private:
  // Whether a guard can fire (guard.h): armed; held just after it fired, until the first
  // sample after hold_until (so that its own isolation margin cannot count as a crossing
  // back); or disarmed inside the re-arm band, until |g| > guard_rearm_band.
  enum class Arming { kArmed, kHeld, kInBand };
  // When a guard's activity condition (GuardOptions::active_when) is read: never (it has
  // none), at the start and after events and updates only, or at every sample.
  enum class Activity { kAlways, kAtEvents, kPerSample };
  struct GuardSlot {
    const Guard* guard = nullptr;  // null for a witness
    int leaf = -1;
    std::string name;  // "system_path/guard" or the witness's name
    CrossingDirection direction = CrossingDirection::kBoth;
    std::function<double(const Context&)> witness;
    double max_sampling_interval = std::numeric_limits<double>::infinity();
    Arming arming = Arming::kArmed;
    double hold_until = 0.0;
    // Warn if the guard leaves its surface (or the band) to its far side without firing.
    bool warn_on_pass = false;
    long long fired = 0;
    double last_fired_time = -std::numeric_limits<double>::infinity();
    Activity activity = Activity::kAlways;
    bool active = true;          // at the latest evaluation
    bool active_before = true;   // at the sample a crossing would start from
    double inactive_value = 1.0;  // what an inactive guard reads as (guard.h)
    int value_of = -1;  // the slot whose value this one is (guard.h, "Shared values")
    // The diagram's candidate for value_of and the source leaf's output port that carries
    // it; Initialize() shares only where the context connects that output to the input.
    int shareable_value_of = -1;
    int shareable_output_port = -1;
  };
  // One isolated crossing: its bracket's far end and width.
  struct Crossing {
    int slot;
    double time;
    double width;
  };
  struct UpdateSlot {
    int leaf;
    int index;
    long long k;
    double next_time;
    double last_applied_time = -1e300;  // so that re-initializing never repeats an update
  };
  struct PortLog {
    const OutputPort* port;
    const Context* context;
    SignalLog log;
  };

  // The integrator's right-hand side (`simulator` is this): sets the root context's time
  // and state and runs the root diagram's derivative plan directly, or
  // System::CalcTimeDerivatives() where there is no plan (a leaf, or the plan off).
  static void EvalDerivatives(void* simulator, double t, const Eigen::VectorXd& x,
                              Eigen::VectorXd* xdot);
  // Looks up the root's derivative plan (at Initialize(), at each AdvanceTo() and after
  // user code that may re-resolve the context's inputs: resets and per-step updates).
  void ResolveDerivativePlan();
  void BuildSlots();
  // The slot whose value slot k's guard shares (an input guard fed by a guard's output
  // port), or -1.
  int FindSharedValueSlot(int k, int* output_port) const;
  void ResolveSharedSlots();
  double EvaluateSlot(int k);
  SimulatorStatus AdvanceToWithoutContext(double t_final_sec);
  // Returns false if a value is not finite (then CheckGuardValues() says which).
  bool EvaluateAllSlots(Eigen::VectorXd* values);
  // g_prev_ after an event, an update or the start: reads the activity conditions that
  // change only there, evaluates every slot, and makes that the baseline sample.
  bool EvaluateBaseline();
  // The latest sample becomes the one crossings start from (its activity included).
  void MarkBaseline();
  // Sorts the slots for sampling by their activity now: evaluated, constant (inactive,
  // read only at events) or sharing another's value.
  void UpdateSampledSlots();
  // A crossing of slot k from `before` (the baseline) to `after` (the latest sample) that
  // can fire: armed, active at both samples, and crossed in its direction.
  bool CanFire(int k, double before, double after) const {
    const GuardSlot& slot = slots_[k];
    return slot.arming == Arming::kArmed && slot.active && slot.active_before &&
           IsTriggered(k, before, after);
  }
  void CountWaitingSlots();
  bool IsTriggered(int k, double before, double after) const;
  // The context at time t with the state x (SetTime() and SetContinuousStateVector()).
  void SetContextState(double t, const Eigen::VectorXd& x);
  void SetContextToDense(double t);
  Crossing IsolateCrossing(int k, double a, double b, double ga, double gb);
  bool IsFarSide(int k, double g) const;
  bool PredicateHolds();
  std::string DescribeSlot(int k) const;
  // A failure status if a guard value is not finite; `last_finite_sec`: the previous
  // sample's time, if known.
  std::optional<SimulatorStatus> CheckGuardValues(
      const Eigen::VectorXd& values,
      double last_finite_sec = std::numeric_limits<double>::quiet_NaN());
  void RearmAfterEvent(const std::vector<Crossing>& group, const Eigen::VectorXd& g_before,
                       double t_event);
  void UpdateArming(int k, double t, double g);
  void ApplyWithheldReset();
  std::optional<SimulatorStatus> FireEarliestGroup(double t0, double a, double b,
                                                   const Eigen::VectorXd& g_a,
                                                   const Eigen::VectorXd& g_b);
  bool ApplyDueDiscreteUpdates(double t);
  double NextUpdateTime() const;
  void RunPerStepUpdates();
  void SampleLogs(double t);
  void SampleLogsDense(double t0, double t1);
  std::string DescribeStateElement(int i) const;
  SimulatorStatus Finish(SimulatorStatus status);
  SimulatorStatus MakeNonFiniteStatus(const char* what);
  SimulatorStatus MakeStepTooSmallStatus();

  const System* system_;
  std::unique_ptr<Context> context_;
  SimulatorOptions options_;
  std::unique_ptr<Integrator> integrator_;
  bool system_is_diagram_ = false;
  const internal::DerivativePlan* plan_ = nullptr;  // the root's, by ResolveDerivativePlan()
  bool needs_initialize_ = true;
  std::vector<GuardSlot> slots_;
  int num_waiting_ = 0;
  int num_activity_slots_ = 0;  // slots with an activity condition
  int evaluating_slot_ = -1;  // the guard being evaluated, for an exception's message  // slots held, in the band, or to watch for a pass
  int num_system_slots_ = 0;
  std::vector<int> shared_slots_;  // slots that take another slot's value (value_of)
  std::vector<std::pair<int, int>> shared_values_;  // (k, value_of) of each shared slot
  // By UpdateSampledSlots(): the slots a sample evaluates; those reading as their inactive
  // constant until the next event; those whose condition is read at every sample; and the
  // slots that can fire within a step (evaluated or shared).
  std::vector<int> sampled_slots_, constant_slots_, per_sample_activity_slots_;
  std::vector<int> firing_candidates_;
  bool constants_pending_ = true;  // g_work_ has not got the constant slots' values yet
  std::vector<UpdateSlot> updates_;
  std::vector<int> per_step_update_leaves_;  // the leaves that declare per-step updates
  // Whether one of those leaves has continuous states or outputs, so that what its updates
  // change can reach the derivatives.
  bool has_reaching_per_step_update_ = false;
  Eigen::VectorXd g_prev_, g_work_;
  Eigen::VectorXd g_a_;  // the sample a crossing in the current step would start from
  Eigen::VectorXd x_work_;
  // Stop conditions.
  int stop_slot_ = -1;
  long long stop_target_ = 0;
  bool stop_apply_reset_ = true;
  // The guard slot whose reset a stop withheld (apply_reset = false), applied on resume.
  int withheld_reset_slot_ = -1;
  double withheld_pre_value_ = 0.0;  // its guard's value before that crossing
  double start_state_size_ = 0.0;    // max |x_i| when AdvanceTo() was called
  std::function<bool(const Context&)> predicate_;
  // Zeno detection.
  std::deque<double> recent_event_times_;
  double last_per_step_time_ = -1e300;
  // Logs.
  bool log_state_ = false;
  SignalLog state_log_;
  std::vector<PortLog> port_logs_;
  double next_log_time_ = 0.0;
  EventLog event_log_;
  std::vector<SimulatorWarning> warnings_;
  double min_sampling_interval_ = std::numeric_limits<double>::infinity();
  SimulatorStatus last_status_;
  Statistics stats_;
  long long base_steps_ = 0, base_rejected_ = 0, base_f_evals_ = 0;
  // Stiffness detections of the current integrator already turned into a warning.
  long long stiffness_reported_ = 0;
};

}  // namespace poincare
