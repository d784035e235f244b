#pragma once
/// @file
/// Jacobians of return maps and monodromy matrices, by two independent methods.
///
/// Central differences through the simulator (JacobianMethod::kCentralDifferences). Column j
/// of dP/dxi is (P(xi + h_j e_j) - P(xi - h_j e_j)) / (2 h_j), two simulations per
/// coordinate. The step is h_j = eta * max(|xi_j|, 0.1 max_i |xi_i|, 1e-8), with
///   eta = cbrt(eps_sim),  eps_sim = max(integrator tolerance, event tolerance / T, 2.2e-16):
/// the relative error of one simulated return is about the integrator's tolerance (for RK4:
/// fixed_step_sec^4), plus the state error of a crossing isolated to event_time_tolerance_sec
/// on an orbit of period T, which moves the crossing point by |x'| dt, about |x| dt / T. A
/// central difference has truncation error ~ eta^2 |P'''| and noise error ~ eps_sim / eta;
/// eta = cbrt(eps_sim) balances them when |P'''| is of the order of |P'|, and the Jacobian is
/// then good to about eps_sim^(2/3) relative: 1e-8 for the finder's default 1e-12 tolerances.
/// A strongly curved map is worse: on the simplest walker's gaits the truncation error at
/// eta = 1e-4 is 3e-6 relative. ExtrapolateReturnMapJacobian() (which the finder uses at the
/// fixed point) removes the h^2 term with steps h / 2 and h / 4 and estimates the error that
/// remains (1e-9 there). For a discrete-update section (no integration) eps_sim is the machine
/// epsilon and eta is 6e-6.
///
/// Smoothness. Each perturbed run's event sequence (GetEventSequence(), return_map.h) is
/// compared with the nominal run's; where they differ the map is not smooth at the point and,
/// with require_same_events, the Jacobian fails saying which coordinate, direction and event.
/// A map can also jump with the same events: a guard grazed near the orbit (a crossing pair
/// that a perturbed run has and the nominal run has not) makes the same guard fire much
/// earlier. A column whose second difference |P(xi + h) + P(xi - h) - 2 P(xi)| exceeds half of
/// |P(xi + h) - P(xi - h)| (plus 100 eps_sim |P|, the map's noise) straddles such a jump, or is
/// too curved for its step: it is computed again with half the step, up to 6 times, and then
/// counts as an event change. On the simplest walker's short gait (a multiplier of 4) the
/// swing foot leaves the ground 0.65 ms before the stance condition of the heelstrike guard
/// holds; a start 7e-6 rad lower fires heelstrike 1 s early, and the automatic step
/// (1.9e-5 rad) is halved.
///
/// Variational equations with saltation matrices (JacobianMethod::kVariational). Along the
/// simulated orbit the sensitivity Phi = dz(t)/dz(0) of the extended state
/// z = (t, continuous state, every discrete-state element) is integrated with the diagram's
/// own integrator, Phi' = [dF/dz] Phi with F = (1, xdot, 0). At every event it is mapped by
/// the saltation matrix
///   S = dR/dz + (F+ - dR/dz F-) dg/dz^T / (dg/dz . F-),
/// and at the crossing that ends the map by the section projection
///   D = dR/dz (I - F- dg/dz^T / (dg/dz . F-))   (dR/dz = I without reset),
/// where g is the guard (or section function), R its reset, F- and F+ the field before and
/// after. The local derivatives dF/dz, dg/dz and dR/dz are taken by central differences of the
/// system's own functions (CalcTimeDerivatives, Guard::Evaluate, Guard::ApplyReset) at one
/// point each, with steps cbrt(machine epsilon) * max(1, |z_j|): no simulation is differenced,
/// so their error is ~1e-10 and independent of the integrator's. The framework does not let a
/// system declare analytic derivatives; when it does, they should replace these. Limitations:
/// the mode group of a HybridSystem (an integer that selects the flow) is held fixed and
/// abstract state does not enter z (a real number kept in abstract state that a reset sets from
/// the state is invisible to this method); periodic discrete updates inside a continuous run
/// are not supported (the result says so); a coordinate in a HybridSystem's mode group is
/// refused. For a discrete-time system (no continuous state, a discrete-update section) there
/// is no integration to difference, so both methods are central differences of the map with
/// eta = cbrt(machine epsilon).
///
/// Cost: central differences, 2 n simulations (n coordinates), parallel over columns with
/// num_threads; variational, one simulation plus one integration of n_c (1 + n_z) variables
/// with 2 n_z + 1 derivative evaluations per right-hand side (n_c continuous states,
/// n_z = 1 + n_c + discrete elements).
/// Units: SI.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/analysis/return_map.h"

namespace poincare {

/// How derivatives of a return map are computed (see the file comment).
enum class JacobianMethod {
  kCentralDifferences,  ///< Central differences through the simulator.
  kVariational,         ///< Variational equations with saltation matrices.
};

/// "central differences" or "variational".
const char* to_string(JacobianMethod method);

struct ReturnMapJacobianOptions {
  JacobianMethod method = JacobianMethod::kCentralDifferences;
  /// Central differences: the relative step eta; 0 picks eta = cbrt(eps_sim) as in the file
  /// comment.
  double relative_step = 0.0;
  /// Central differences: columns computed in parallel on this many threads (>= 1); inside
  /// another tool's parallel work (a sweep's thread) on that thread alone (parallel_for.h).
  int num_threads = 1;
  /// Compare the events of every perturbed run (central differences) or of every perturbed
  /// start (variational) with the nominal run's; where they differ the map is not smooth at
  /// the point and the Jacobian fails, saying which coordinate, which direction and which
  /// event. false: the Jacobian is computed anyway and the difference is only reported in
  /// ReturnMapJacobian::event_change (the finder does this at its trial points, where the
  /// Jacobian only steers the iterations).
  bool require_same_events = true;
  /// Central differences: Richardson extrapolation (ExtrapolateReturnMapJacobian()): the
  /// Jacobian is also computed with the steps h / 2 and h / 4, and the better of
  /// (4 J(h / 2) - J(h)) / 3 (no h^2 error term) and J(h) is returned with an error estimate.
  /// Costs 4 n more simulations.
  bool extrapolate = false;
};

struct ReturnMapJacobian {
  bool succeeded = false;
  std::string message = "CalcReturnMapJacobian() was not called.";
  /// d(to coordinates)/d(from coordinates), dim to.size() x from.size().
  Eigen::MatrixXd jacobian;
  /// Central differences: the relative step eta and the step h_j used for each column.
  double relative_step = 0.0;
  Eigen::VectorXd steps;
  /// Simulations run.
  int num_simulations = 0;
  /// Empty if every perturbed run crossed the same events as the nominal run; otherwise the
  /// first difference: the coordinate, the direction of its step and the event.
  std::string event_change;
  /// True if the failure (succeeded = false) is an event change: the map is not smooth here.
  bool not_smooth = false;
  /// Richardson extrapolation (ReturnMapJacobianOptions::extrapolate): from J(h), J(h / 2)
  /// and J(h / 4), R(h) = (4 J(h / 2) - J(h)) / 3 has no h^2 error term, and
  /// max |R(h) - R(h / 2)| (R(h / 2) = (4 J(h / 4) - J(h / 2)) / 3) estimates its error (its
  /// h^4 part, or its rounding noise, whichever dominates); max |J(h) - J(h / 2)| estimates that
  /// of J(h). `jacobian` is the one of the two with the smaller estimate (`extrapolated` says
  /// which), `coarse_jacobian` its partner (R(h / 2) or J(h / 2)) and `error_estimate` that
  /// estimate. -1 when not estimated.
  bool extrapolated = false;
  Eigen::MatrixXd coarse_jacobian;
  double error_estimate = -1.0;
};

/// The automatic relative step eta = cbrt(eps_sim) of the file comment, for a return of
/// duration `return_time_sec` [s] simulated with `options` (no integration: pass
/// return_time_sec = 0 and options = nullptr).
double CalcAutomaticRelativeStep(const SimulatorOptions* options, double return_time_sec);

/// dP/dxi at `point` of `map`, with `template_context` as in ReturnMap::Calc().
/// @param nominal the run of the map from `point` (for the automatic step and the events to
///        compare with), or null (one extra simulation makes it).
/// A failed run is a result that says why.
/// @throws std::exception (std::logic_error) as ReturnMap::Calc() does: a point of another
///         size, or a model's mistake during a run.
ReturnMapJacobian CalcReturnMapJacobian(const ReturnMap& map, const Context& template_context,
                                        const Eigen::Ref<const Eigen::VectorXd>& point,
                                        const ReturnMapJacobianOptions& options = {},
                                        const ReturnMapResult* nominal = nullptr);

/// Richardson extrapolation of the central differences `fine` = J(h) (a successful result of
/// CalcReturnMapJacobian() at `point` with `options`, whose run is `nominal`): computes
/// J(h / 2) and J(h / 4) and returns R(h) or J(h), whichever has the smaller error estimate,
/// with that estimate, as described in ReturnMapJacobian. If a run with the smaller steps fails
/// or crosses other events than the nominal run, returns `fine` without an estimate and says so
/// in the message. Costs 4 n simulations.
ReturnMapJacobian ExtrapolateReturnMapJacobian(const ReturnMap& map,
                                               const Context& template_context,
                                               const Eigen::Ref<const Eigen::VectorXd>& point,
                                               const ReturnMapJacobianOptions& options,
                                               const ReturnMapResult& nominal,
                                               const ReturnMapJacobian& fine);

struct MonodromyMatrix {
  bool succeeded = false;
  std::string message = "CalcMonodromyMatrix() was not called.";
  /// dx(T)/dx(0) of the continuous state, dim n x n.
  Eigen::MatrixXd matrix;
  int num_simulations = 0;
};

/// The monodromy matrix dx(t0 + T)/dx(t0) of the flow of map.get_system() from `start` over
/// `period_sec`, for the whole continuous state: on a smooth periodic orbit its eigenvalues are
/// the Floquet multipliers, one of them 1 (along the flow). Uses map's simulator options.
MonodromyMatrix CalcMonodromyMatrix(const ReturnMap& map, const Context& start, double period_sec,
                                    const ReturnMapJacobianOptions& options = {});

}  // namespace poincare
