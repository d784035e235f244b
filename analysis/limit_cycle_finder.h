#pragma once
/// @file
/// FindLimitCycle: finds a periodic orbit of a diagram as a fixed point of its return map,
/// and reports its period, its return-map Jacobian and multipliers, and its stability.
///
/// The problem. With P the return map of a Poincaré section (return_map.h) and xi the
/// section coordinates, a limit cycle is a solution of
///   single shooting:    r(xi) = P(xi) - xi = 0,
///   multiple shooting:  r_i = P_i(xi_i) - xi_{i+1} = 0, i = 0..m-1 (xi_m = xi_0),
/// where the m nodes are successive crossings of the sections
/// [section, intermediate_sections...] repeated crossings_per_period times, and P_i runs from
/// node i to the next crossing of node i+1's section. Periodic coordinates (phases) are
/// compared modulo their period. The nonlinear least-squares problem min |r|^2 / 2 is solved
/// by Ceres' Levenberg-Marquardt (trust region) method, which on this square problem behaves as
/// Newton's method near the solution; each residual is one simulation per node and each
/// Jacobian is computed by ReturnMapJacobianOptions' method (return_map_jacobian.h:
/// central differences through the simulator, or variational equations with saltation
/// matrices). A run converges when |r|_2 <= residual_tolerance.
///
/// The results. At the fixed point the summary holds the period (the sum of the legs' times),
/// the return-map Jacobian dP/dxi (for multiple shooting, the product of the legs' Jacobians
/// around the cycle, from node 0 back to node 0), its eigenvalues (the multipliers), their
/// spectral radius and a stability verdict (spectral radius < 1 - stability_margin). For a
/// smooth orbit (no guard with a reset fires during the period, no discrete update) it also
/// holds the monodromy matrix of the whole continuous state over one period (by the
/// variational equations, whatever the Jacobian method; by central differences if they
/// fail); its eigenvalues
/// are the Floquet multipliers, one of which is 1 (perturbations along the flow): that trivial
/// multiplier is identified (the eigenvalue whose eigenvector is most nearly parallel to the
/// vector field; SplitTrivialMultiplier(), floquet.h) and reported apart from the others.
/// analysis/json.h writes the summary as JSON (opt in: it needs nlohmann-json).
///
/// Logging. Ceres reports some failures of a solve (a Jacobian that fails at the start, a
/// non-finite residual) to glog's ERROR and WARNING logs, whatever its own logging options;
/// the summary carries them. Unless the application has initialized glog itself (then its
/// settings are left alone and it sees those messages), glog's minimum log level
/// (FLAGS_minloglevel) is FATAL while a Ceres solve runs, and is restored to the value it had
/// when the solve ends, also if it ends by an exception. Concurrent calls (a sweep's threads)
/// share one such scope: the level is raised when the first solve starts and restored when the
/// last ends, so none restores it under another. While it is raised, glog messages of the
/// application's other threads below FATAL are dropped too, and a change the application makes
/// to FLAGS_minloglevel meanwhile is undone when the last solve ends. Nothing else of glog is
/// touched. With print_progress, Ceres' table of iterations goes to stdout.
///
/// Failures are Summary values, never exceptions (STYLE rule 8): invalid options, a section
/// name that does not resolve, a start from which the orbit never returns to the section, a
/// simulation that stops (Zeno, a non-finite state), iterations that end away from a fixed
/// point. The termination type and the message say which, where and why.
///
/// Cost: about (iterations + 1) x m x (1 + 2 n) simulations with central differences (n
/// coordinates per node), or (iterations + 1) x m x 2 with variational equations (each of them
/// an integration of n_z^2 more variables). Single shooting computes fewer Jacobians: while the
/// residual shrinks at least 4-fold a step, the last Jacobian serves again (a chord step, one
/// simulation); a fresh one is computed for the step predicted to be the last (a Newton step,
/// so the fixed point lands as far inside residual_tolerance as with a Jacobian every step)
/// and at the fixed point for the multipliers. The Jacobian columns of central differences run on
/// num_threads threads.
/// Units: SI (seconds).

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/analysis/poincare_section.h"
#include "poincare/analysis/return_map.h"
#include "poincare/analysis/return_map_jacobian.h"
#include "poincare/framework/context.h"
#include "poincare/framework/simulator.h"
#include "poincare/framework/system.h"

namespace poincare {

/// Single or multiple shooting (see the file comment).
enum class ShootingMethod {
  kSingle,    ///< Unknowns: one point on `section`; the map is its k-th return.
  kMultiple,  ///< Unknowns: one point per node; residuals between consecutive nodes.
};

/// How FindLimitCycle() ended; each value says whether the summary's cycle is usable.
enum class LimitCycleTermination {
  /// |r|_2 <= residual_tolerance: the fixed point, period and multipliers are usable.
  kConvergence,
  /// The iterations stopped (iteration limit, or a point where |r| no longer decreases) with
  /// |r|_2 > residual_tolerance: no cycle near the start, or a start too far away.
  /// fixed_point holds the best point found; it is not a cycle.
  kNoConvergence,
  /// A simulation of the return map failed (no return to the section, Zeno, non-finite state)
  /// at the start or at every trial step; nothing is usable beyond the message.
  kFailure,
  /// A fixed point was found but it is unstable and Options::require_stable is set. The
  /// cycle's values are filled in and usable as an unstable cycle.
  kUnstable,
  /// The section's coordinates return (|r|_2 <= residual_tolerance) but the whole state does
  /// not: an element that is not a coordinate, and is not rebuilt by the section's embedding,
  /// differs after one period (summary.state_check names them and by how much). The point is
  /// no cycle of the system; no multipliers are computed.
  kStateDoesNotReturn,
  /// A fixed point was found (the whole state returns) but the return map is not smooth
  /// there: a perturbed run of the Jacobian crosses other events than the nominal run (an
  /// event that fires at once, two events that change order). The period and fixed point are
  /// usable; the multipliers would not be, and are not computed.
  kNotSmooth,
};

/// "CONVERGENCE", "NO_CONVERGENCE", "FAILURE", "UNSTABLE", "STATE_DOES_NOT_RETURN",
/// "NOT_SMOOTH".
const char* to_string(LimitCycleTermination termination);

/// The finder's default simulator settings: DOP853 (Dormand-Prince 8(5,3)) with relative and
/// absolute tolerance 1e-12, 8 guard samples a step, events isolated to 1e-12 s. At these
/// tolerances DOP853 takes about 8 times fewer steps than Dormand-Prince 5(4) and 3 times
/// fewer derivatives; the 8 samples keep the time between guard samples what 2 a step of the
/// shorter method give (docs/performance.md, section 6).
SimulatorOptions MakeLimitCycleSimulatorOptions();

struct LimitCycleFinderOptions {
  // --- The problem ---------------------------------------------------------------------
  /// The section of node 0 and its coordinates (poincare_section.h). Required.
  PoincareSection section;
  /// Multiple shooting: the sections of nodes 1, 2, ... in the order the orbit crosses them
  /// after `section` (e.g. the other hopper's bottom). Must be empty for single shooting.
  std::vector<PoincareSection> intermediate_sections;
  /// Crossings of `section` in one period (k >= 1): the cycle has period k on the section.
  int crossings_per_period = 1;
  ShootingMethod shooting = ShootingMethod::kSingle;

  // --- The start -----------------------------------------------------------------------
  /// false: the template context passed to FindLimitCycle() may be anywhere; it is simulated
  /// to its first crossing of `section`, which becomes the template (and, without an initial
  /// guess, the start). true: it is already on the section.
  bool template_on_section = false;
  /// Crossings to simulate before starting (to let transients decay), >= 0.
  int warmup_crossings = 0;
  /// The start in node 0's coordinates; empty: the template's own coordinates.
  Eigen::VectorXd initial_guess;

  // --- Simulation and derivatives ------------------------------------------------------
  /// The simulator's settings for every run. The defaults are tighter than the simulator's
  /// own (relative and absolute tolerance 1e-12) so that the residual can reach 1e-10.
  SimulatorOptions simulator = MakeLimitCycleSimulatorOptions();
  /// A return that takes longer than this [s] is a failure (no return).
  double max_return_time_sec = 1000.0;
  /// Crossings earlier than this fraction of a leg's initial time are not counted
  /// (ReturnMapOptions::min_return_time_sec), in [0, 1).
  double min_return_fraction = 0.2;
  /// How Jacobians are computed, and the central-difference step and threads.
  ReturnMapJacobianOptions jacobian{};

  // --- Stopping rules ------------------------------------------------------------------
  /// Converged when |P(xi) - xi|_2 <= residual_tolerance (in the coordinates' units) and the
  /// whole state returns (below).
  double residual_tolerance = 1e-10;
  /// After the solve, every state element must return after one period to within
  /// state_tolerance_factor * residual_tolerance * max(1, |element|) (CheckStateReturn(),
  /// return_map.h); >= 1. An element that depends on the coordinates with a gain g returns to
  /// about g * residual_tolerance, so the factor leaves room for gains up to about 100.
  double state_tolerance_factor = 100.0;
  /// At most this many Levenberg-Marquardt iterations (accepted or rejected steps), >= 1.
  int max_iterations = 50;
  /// Ceres stops when a step changes the unknowns by less than
  /// step_tolerance * (|xi|_2 + step_tolerance).
  double step_tolerance = 1e-14;

  // --- Results -------------------------------------------------------------------------
  /// Compute the Jacobian and multipliers at the fixed point.
  bool compute_multipliers = true;
  /// Central differences: at the fixed point, compute the Jacobian also with the steps h / 2
  /// and h / 4 (ExtrapolateReturnMapJacobian(), 4 n more simulations per leg), keep the
  /// Richardson extrapolation or the plain J(h), whichever has the smaller error estimate, and
  /// report the error estimates of the Jacobian and the multipliers. false: J(h), no estimate.
  bool extrapolate_jacobian = true;
  /// For a smooth orbit, also the monodromy matrix and Floquet multipliers.
  bool compute_monodromy = true;
  /// Stable when the spectral radius is below 1 - stability_margin, in [0, 1). The default
  /// keeps a neutral cycle (a multiplier on the unit circle, computed to ~1e-8) from being
  /// called stable.
  double stability_margin = 1e-6;
  /// A converged but unstable cycle ends with kUnstable (converged = false) instead of
  /// kConvergence.
  bool require_stable = false;
  /// Print Ceres' per-iteration progress (its table: iteration, cost, step, trust region) to
  /// stdout.
  bool print_progress = false;

  /// True if the options are usable; otherwise says why in `why`.
  bool IsValid(std::string* why) const;
};

struct LimitCycleSummary {
  LimitCycleTermination termination_type = LimitCycleTermination::kFailure;
  /// What happened, in one or two sentences; for a failure, why and where.
  std::string message = "FindLimitCycle was not called.";
  /// termination_type == kConvergence.
  bool converged = false;

  // --- The cycle -----------------------------------------------------------------------
  /// Names of node 0's coordinates ("hopper1/x", "coupler/d0[0]").
  std::vector<std::string> coordinate_names;
  /// The start (node 0) and the fixed point (node 0), in section coordinates.
  Eigen::VectorXd initial_guess;
  Eigen::VectorXd fixed_point;
  /// Multiple shooting: every node's point (fixed_point is the first).
  std::vector<Eigen::VectorXd> shooting_points;
  /// The period [s] and each leg's time [s] (one leg for single shooting).
  double period_sec = -1.0;
  std::vector<double> leg_times_sec;
  /// Every event of one period from node 0, in order.
  std::vector<EventRecord> events;

  /// The shooting method and the number of nodes m.
  ShootingMethod shooting = ShootingMethod::kSingle;
  int num_nodes = -1;

  // --- Convergence ---------------------------------------------------------------------
  /// |r|_2 at the start and at the end.
  double initial_residual_norm = -1.0;
  double residual_norm = -1.0;
  int num_iterations = -1;
  int num_successful_iterations = -1;
  /// Simulations run (every return-map evaluation, including the Jacobians' columns).
  int num_simulations = -1;
  double wall_time_sec = -1.0;

  // --- Linearization -------------------------------------------------------------------
  JacobianMethod jacobian_method = JacobianMethod::kCentralDifferences;
  /// dP/dxi at the fixed point (node 0 to node 0 around the cycle), dim n x n.
  Eigen::MatrixXd return_map_jacobian;
  /// Its eigenvalues, largest magnitude first.
  Eigen::VectorXcd multipliers;
  /// Central differences with extrapolate_jacobian: max |J - J'| over the entries of the
  /// return-map Jacobian J (R(h) or J(h), see ReturnMapJacobian) and its partner J'
  /// (R(h / 2) or J(h / 2)), and the largest distance from a multiplier of J to the nearest
  /// multiplier of J'. Both bound the error of the reported Jacobian and multipliers. -1 when
  /// not estimated.
  double jacobian_error_estimate = -1.0;
  double multiplier_error_estimate = -1.0;
  /// max |multiplier|; -1 if not computed.
  double spectral_radius = -1.0;
  /// True for a smooth orbit (no resets, no discrete updates in a period).
  bool is_smooth = false;
  /// Smooth orbits: the monodromy matrix of the continuous state over one period, its
  /// eigenvalues without the trivial one (largest magnitude first), the trivial one, and
  /// |cos| of the angle between its eigenvector and the vector field (1: parallel).
  /// Otherwise floquet_multipliers repeats `multipliers` and the rest are empty / NaN.
  Eigen::MatrixXd monodromy_matrix;
  Eigen::VectorXcd floquet_multipliers;
  std::complex<double> trivial_multiplier{NAN, NAN};
  double trivial_multiplier_alignment = -1.0;

  /// The check that the whole state returns after one period (for multiple shooting, the
  /// first leg whose end does not match the next node, or the last leg). Filled whenever the
  /// coordinates converged.
  StateReturnCheck state_check;
  /// The first event change seen in a Jacobian's perturbed runs (at a trial point or at the
  /// fixed point), or empty.
  std::string event_change;

  /// Ceres' own FullReport() of the solve (empty if Ceres did not run).
  std::string ceres_report;

  /// converged (or kUnstable) and spectral_radius < 1 - stability_margin.
  bool is_stable() const;
  /// The verdict in words: "stable", "unstable", or, for a spectral radius of 1 within
  /// stability_margin (every orbit of a harmonic oscillator is periodic), "not asymptotically
  /// stable (a multiplier on the unit circle)".
  const char* stability_verdict() const;
  /// One line: termination, residual, iterations, simulations, period, multipliers, verdict.
  std::string BriefReport() const;
  /// Everything: the problem, the fixed point by coordinate, the Jacobian, the multipliers
  /// with magnitudes, the monodromy and the trivial multiplier for smooth orbits, and Ceres'
  /// FullReport().
  std::string FullReport() const;

  /// Stability margin used by is_stable() (copied from the options).
  double stability_margin = 1e-6;
};

/// Finds a limit cycle of `system` near the orbit of `template_context` (see the file comment
/// and LimitCycleFinderOptions). The outcomes of the search (no convergence, a simulation that
/// fails or does not return, an unstable or non-smooth cycle) are summaries with a reason;
/// mistakes throw (docs/architecture.md, "Errors").
/// @throws std::exception (a std::logic_error) if the options are invalid (IsValid()), the
///         template context is not of `system`, the sections do not resolve in `system`,
///         initial_guess has another size than the section's coordinates, or a model throws
///         a std::logic_error during a simulation (the message names the simulation).
/// @param[out] cycle_context if not null, set to the context on node 0's section at the fixed
///             point (null unless a fixed point was found): a template for continuation.
LimitCycleSummary FindLimitCycle(const System& system, const Context& template_context,
                                 const LimitCycleFinderOptions& options,
                                 std::unique_ptr<Context>* cycle_context = nullptr);

}  // namespace poincare
