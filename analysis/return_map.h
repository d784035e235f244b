#pragma once
/// @file
/// ReturnMap: the Poincaré map of a diagram. From a point on a section (coordinates plus a
/// template context, see poincare_section.h) it simulates to the k-th crossing of a target
/// section and returns the point there, the time taken, the events passed and a status.
///
/// It works on any diagram: smooth (a section function), hybrid (a guard; resets, mode
/// changes and simultaneous events are the simulator's, guard.h), and discrete-time (a
/// LeafSystem whose periodic discrete update is the map; the section is the update itself and
/// k crossings are k steps).
///
/// Cost: every Calc() is one simulation of k crossings (for a discrete-update section, k
/// updates). ReturnMap is immutable; Calc() may be called from many threads at once (each call
/// makes its own Simulator and Context). The system must outlive the ReturnMap.
/// Units: SI (seconds).

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/analysis/poincare_section.h"
#include "poincare/framework/simulation_log.h"
#include "poincare/framework/simulator.h"
#include "poincare/framework/simulator_status.h"

namespace poincare {

struct ReturnMapOptions {
  /// The simulator's settings for every run.
  SimulatorOptions simulator{};
  /// The map returns at the k-th counted crossing of the target section, k >= 1.
  int crossings = 1;
  /// A run that has not made its k crossings after this long [s] ends with kNoReturn.
  double max_return_time_sec = 1000.0;
  /// Crossings less than this long [s] after the start are not counted. A start placed next
  /// to the section on its pre-crossing side (a perturbed coordinate, a template that is off
  /// the section by the event tolerance) crosses at once; this keeps that from counting as a
  /// return. Zero counts every crossing.
  double min_return_time_sec = 0.0;

  /// True if the options are usable; otherwise says why in `why`.
  bool IsValid(std::string* why) const;
};

/// How a return-map evaluation ended.
enum class ReturnMapStatus {
  kReturned,          ///< The k-th crossing was reached; the point is valid.
  kNoReturn,          ///< The run reached max_return_time_sec without k crossings.
  kSimulationFailed,  ///< The simulator stopped early (Zeno, non-finite state, step size).
  kInvalidPoint,      ///< The section's embedding rejected the point (outside its domain).
};

/// "returned", "no return", "simulation failed", "invalid point".
const char* to_string(ReturnMapStatus status);

struct ReturnMapResult {
  ReturnMapStatus status = ReturnMapStatus::kSimulationFailed;
  /// One line: what happened; for a failure, why and where.
  std::string message = "ReturnMap::Calc() was not called.";
  /// The target section's coordinates at the k-th crossing (empty unless kReturned).
  Eigen::VectorXd point;
  /// Time [s] from the start to the k-th crossing (for a discrete-update section, k update
  /// periods).
  double return_time_sec = -1.0;
  /// Time [s] from the start to each counted crossing.
  std::vector<double> crossing_times_sec;
  /// Every event of the run, in order (guards and the section's own crossings).
  EventLog events;
  /// The simulator's last status.
  SimulatorStatus simulator_status;
  /// The whole context at the k-th crossing (null unless kReturned): a template for the
  /// target section.
  std::unique_ptr<Context> context;
  /// Integration steps and derivative evaluations of the run.
  long long num_steps = 0;
  long long num_derivative_evaluations = 0;
  /// Periodic discrete updates applied during the run.
  long long num_discrete_updates = 0;
  /// The time [s] of the run's start context.
  double start_time_sec = 0.0;

  bool succeeded() const { return status == ReturnMapStatus::kReturned; }
};

/// What a run crossed that can change its state, in order: the names
/// ("diagram/walker/heelstrike") and times [s, from the start] of the events of guards with a
/// reset (counted section crossings or not), and the number of periodic discrete updates.
/// Witnesses (guards without a reset, section functions) change nothing and are left out.
/// Two runs of a return map from nearby points are on the same smooth branch of the map only
/// if their sequences have the same names in the same order and the same number of updates;
/// the times differ.
struct EventSequence {
  std::vector<std::string> names;
  std::vector<double> times_sec;
  long long num_discrete_updates = 0;
};

/// The event sequence of a run of a return map of `system`.
EventSequence GetEventSequence(const System& system, const ReturnMapResult& result);

/// Empty if `perturbed` has the names and update count of `nominal`; otherwise one sentence
/// that names the first difference ("the perturbed run has an extra event,
/// 'diagram/walker/heelstrike' at t = 1.2e-05 s after the start, before the nominal run's
/// first event ...").
std::string DescribeEventSequenceDifference(const EventSequence& nominal,
                                            const EventSequence& perturbed);

/// Where a state element is in a root context.
struct StateElementLocation {
  enum class Kind { kContinuous, kDiscrete, kAbstract };
  Kind kind = Kind::kContinuous;
  int leaf = -1;   ///< Discrete and abstract: the leaf's index (GetLeafSystems() order).
  int group = -1;  ///< Discrete: the group.
  int index = -1;  ///< Continuous: the root index; discrete: the element; abstract: the index.
};

/// One state element that does not come back after a period (see CheckStateReturn()).
struct StateElementMismatch {
  /// "walker/ph" (continuous), "hopper1/d1[0]" (discrete group 1, element 0), "hopper1/mode"
  /// (a HybridSystem's mode), "leaf/a0" or "leaf/a0[2]" (abstract state 0).
  std::string name;
  double start = 0.0;       ///< Its value at the start of the period.
  double end = 0.0;         ///< Its value one period later.
  double difference = 0.0;  ///< end - start (wrapped for a periodic coordinate).
  double tolerance = 0.0;   ///< The bound it exceeds.
  std::string note;         ///< For modes and non-numeric values: what they were.
  StateElementLocation location;
};

/// The result of CheckStateReturn().
struct StateReturnCheck {
  /// Every compared element came back within its tolerance.
  bool returned = false;
  /// Elements compared (continuous, discrete, and abstract values of a comparable type), not
  /// counting those found to be bookkeeping (CheckStateReturnOfCycle()).
  int num_compared = 0;
  /// The elements that did not come back, largest |difference| / tolerance first.
  std::vector<StateElementMismatch> mismatches;
  /// Abstract states of a type that cannot be compared, "leaf/a0 (type)"; the elements left
  /// out by PoincareSection::IgnoreInStateCheck(); and the elements that do not return but do
  /// not act on the flow (CheckStateReturnOfCycle()), with their values.
  std::vector<std::string> not_compared;
  /// One sentence: which elements do not return and by how much, or that all do.
  std::string message;
};

/// Checks that the whole state of `end` (a context one period after `start`, both root
/// contexts of chart.get_system() on chart's section) is the state of `start`: every element
/// of the continuous state and of every discrete-state group, and every abstract state of a
/// comparable type (bool, int, long, double, std::string, Eigen::VectorXd; others are listed
/// as not compared). Element k returns if |end_k - start_k| <= tolerance * max(1, |start_k|),
/// where
///  - a periodic coordinate's difference is wrapped into [-period/2, period/2);
///  - a time-relative coordinate is compared relative to each context's time;
///  - a discrete or abstract real that is not a coordinate returns if it comes back to its
///    value or to its value plus the time elapsed (a time stamp the period sets again, like
///    the time of the event that defines the section);
///  - a HybridSystem's mode must be equal.
/// The time itself is not compared. Cost: O(size of the state).
/// @throws std::exception if the contexts do not belong to the chart's system, or a name given
///         to IgnoreInStateCheck() is no element of it (the message lists the valid names).
StateReturnCheck CheckStateReturn(const SectionChart& chart, const Context& start,
                                  const Context& end, double tolerance);

/// Follows a return-map run event by event (used for variational equations). OnEvents() is
/// called after every group of simultaneous events.
class ReturnMapObserver {
 public:
  virtual ~ReturnMapObserver() = default;
  /// @param segment_start the context at the start of the smooth segment that ends at these
  ///        events (after the previous events): its discrete and abstract state are those in
  ///        force during the segment.
  /// @param after the context after the events (for the final crossing of a section with
  ///        apply_reset = false: before that guard's reset).
  /// @param events the events, in firing order, all at one time.
  /// @param final_record index into `events` of the crossing that ends the run, or -1.
  virtual void OnEvents(const Context& segment_start, const Context& after,
                        const std::vector<EventRecord>& events, int final_record) = 0;
  /// Called once at the end of a run that reached its end time (fixed-time runs).
  virtual void OnEndTime(const Context& segment_start, const Context& end) {
    (void)segment_start;
    (void)end;
  }
};

class ReturnMap {
 public:
  /// The return map of `section` to itself.
  /// @throws std::exception if the section does not bind to `system` or the options are
  ///         invalid; the message says which name or field.
  ReturnMap(const System& system, PoincareSection section, ReturnMapOptions options = {});
  /// The map from section `from` to the k-th following crossing of section `to` (one leg of
  /// multiple shooting).
  ReturnMap(const System& system, PoincareSection from, PoincareSection to,
            ReturnMapOptions options = {});

  const System& get_system() const { return *system_; }
  const SectionChart& from_chart() const { return from_; }
  const SectionChart& to_chart() const { return to_; }
  const ReturnMapOptions& get_options() const { return options_; }

  /// P(point): writes `point` into a copy of `template_context` (a context on the `from`
  /// section, see poincare_section.h) and simulates to the k-th crossing of `to`.
  /// A run that fails is a status that says why: the simulator's failures (Zeno, a non-finite
  /// state), a std::runtime_error thrown during the run (a model whose state left its
  /// domain), a point the embedding rejects (kInvalidPoint).
  /// @throws std::exception (std::logic_error) if `point` has another size than the chart,
  ///         the context is not of the system, or the run throws a std::logic_error (a
  ///         mistake in a model, such as a derivative of the wrong size).
  ReturnMapResult Calc(const Context& template_context,
                       const Eigen::Ref<const Eigen::VectorXd>& point) const;
  /// Simulates from `start` (a root context anywhere, on the section or not) to the k-th
  /// crossing of `to`. This is how a template context on a section is found.
  ReturnMapResult CalcFromContext(const Context& start,
                                  ReturnMapObserver* observer = nullptr) const;
  /// Simulates from `start` for `duration_sec` [s] exactly (no section), reporting each event
  /// group to `observer`. Used for monodromy matrices of smooth orbits.
  /// @throws std::exception if duration_sec is negative or not finite.
  ReturnMapResult CalcFixedTime(const Context& start, double duration_sec,
                                ReturnMapObserver* observer = nullptr) const;

 private:
  ReturnMapResult Run(const Context& start, double fixed_duration_sec,
                      ReturnMapObserver* observer) const;

  const System* system_;
  SectionChart from_;
  SectionChart to_;
  ReturnMapOptions options_;
};

/// CheckStateReturn(end vs start), and then, for the elements that do not return, whether
/// they act on the flow: `map` is run from `start` with those elements set to their values in
/// `end`, and the run's end is compared with `map_end` (the end of `map`'s run from `start`)
/// on every other element. Elements whose values change nothing there over one period are
/// bookkeeping (a step counter, an odometer, a measured period nothing reads); they are
/// accepted and listed in not_compared. For single shooting `map_end` is `end`; for multiple
/// shooting, `start` is node i + 1, `end` the end of leg i, `map` leg i + 1 and `map_end` its
/// end. Costs one run of `map`, made only when some element does not return.
/// @param[out] num_simulations incremented by the runs made.
StateReturnCheck CheckStateReturnOfCycle(const ReturnMap& map, const Context& start,
                                         const Context& end, const Context& map_end,
                                         double tolerance, int* num_simulations);

}  // namespace poincare
