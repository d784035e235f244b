#pragma once
/// @file
/// SweepParameters: runs the limit-cycle finder, or a plain simulation, at every point of a
/// grid of parameter values, in parallel, and tabulates the results (CSV; JSON in json.h).
///
/// A parameter is named as FindNumericParameter() names it: "hopper1/omega", "coupler/kappa_2",
/// "map/k_s" (element k of a vector parameter: "leaf/name[k]"). An axis may instead carry its
/// own function that writes a value into a context, for a compound parameter (both hoppers'
/// omega at once; k_s given as the coupler's kappa_2 = k_s / (2 pi)).
///
/// Grid and order. The grid is the Cartesian product of the axes, the last axis varying
/// fastest. With continuation (the default for the finder) each point starts from the cycle
/// found at the previous grid point, so a sweep follows a branch of cycles. On several
/// threads the grid's first point is solved first; the rest is cut into num_threads
/// contiguous chunks, each run on its own thread with continuation inside the chunk, its
/// first point starting from the first point's cycle. A point that fails from the previous
/// cycle is tried again from the template. After that, a point that failed next to a
/// converged one is solved again from its neighbour's cycle, forwards then backwards (so a
/// sweep that starts far from any cycle fills in once it finds one). Every thread has its own contexts; the system is
/// shared (systems are immutable). Results do not depend on the number of threads except
/// through where the chunks start.
///
/// Cost: one FindLimitCycle() (or one simulation of duration_sec) per grid point, divided over
/// the threads. Units: SI.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/framework/simulator.h"

namespace poincare {

/// One axis of a sweep grid.
struct SweepAxis {
  /// The parameter's name ("hopper1/omega"), or a label when `apply` is given.
  std::string name{};
  /// The values, in sweep order.
  std::vector<double> values{};
  /// Optional: writes a value into a root context. Empty: sets the numeric parameter `name`.
  std::function<void(double value, Context* context)> apply{};

  /// `count` values from `start` to `stop`, both included (count = 1: start).
  /// @throws std::exception if count < 1 or a bound is not finite.
  static std::vector<double> Linspace(double start, double stop, int count);
};

/// What is computed at each grid point.
enum class SweepMode {
  kLimitCycle,  ///< FindLimitCycle() with ParameterSweepOptions::finder.
  kSimulation,  ///< A simulation of duration_sec from the template context.
};

struct ParameterSweepOptions {
  std::vector<SweepAxis> axes;
  SweepMode mode = SweepMode::kLimitCycle;
  /// kLimitCycle: the finder's options at every point.
  LimitCycleFinderOptions finder;
  /// kLimitCycle: start each point from the previous point's cycle (within a chunk).
  bool continuation = true;
  /// kSimulation: the run's length [s] and the simulator's settings.
  double duration_sec = 10.0;
  SimulatorOptions simulator{};
  /// Threads; 0 uses std::thread::hardware_concurrency(). The finder's Jacobian threads are
  /// within this budget: inside a sweep's thread the Jacobian's columns run on that thread
  /// (parallel_for.h).
  int num_threads = 0;
  /// Optional: when it becomes true (a signal handler may set it), no further point is
  /// started; the points in progress finish, and the result has `stopped` set and keeps
  /// every point computed so far (SweepPoint::computed). Not owned.
  const std::atomic<bool>* stop = nullptr;

  bool IsValid(std::string* why) const;
};

/// The result at one grid point.
struct SweepPoint {
  std::vector<double> values;  ///< One per axis.
  /// False for a point the sweep did not reach (it was stopped first).
  bool computed = false;
  /// kLimitCycle: the finder's summary.
  LimitCycleSummary summary;
  /// kSimulation: whether the run reached duration_sec, its message, and the final
  /// continuous state.
  bool succeeded = false;
  std::string message;
  double end_time_sec = -1.0;
  Eigen::VectorXd final_state;
};

struct ParameterSweepResult {
  SweepMode mode = SweepMode::kLimitCycle;
  std::vector<std::string> axis_names;
  /// Names of the finder's coordinates (kLimitCycle) or of the continuous state.
  std::vector<std::string> state_names;
  std::vector<SweepPoint> points;  ///< In grid order (last axis fastest).
  int num_threads = 0;
  double wall_time_sec = -1.0;
  /// The sweep was stopped (ParameterSweepOptions::stop) before every point was computed.
  bool stopped = false;

  /// The points computed (all of them unless `stopped`).
  long long num_computed() const;
  /// The table as CSV: one header line, then one row per point. kLimitCycle columns: the
  /// axes, converged, termination, period_sec, residual_norm, spectral_radius, stable,
  /// iterations, simulations, mu<i>_re, mu<i>_im, |mu<i>| for each multiplier, the fixed
  /// point's coordinates, message. kSimulation: the axes, succeeded, end_time_sec, the final
  /// state, message. Only computed points have a row.
  std::string ToCsv() const;
  /// Writes ToCsv() through an OutputFile (a failed write leaves no partial file).
  /// @throws std::exception if the file cannot be written completely.
  void WriteCsv(const std::string& path) const;
};

/// Runs the sweep. Each point's outcome is in its summary or message, whatever ends it (a
/// finder that does not converge, a simulation that fails, a model that throws at that
/// parameter value, even a std::logic_error such as a parameter out of the model's range):
/// one point does not cost the others.
/// @throws std::exception if the options are invalid (ParameterSweepOptions::IsValid()), an
///         axis does not name a numeric parameter of `system` (the message lists them), or
///         the template context is not of `system`.
ParameterSweepResult SweepParameters(const System& system, const Context& template_context,
                                     const ParameterSweepOptions& options);

}  // namespace poincare
