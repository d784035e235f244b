#include "poincare/analysis/limit_cycle_finder.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <iomanip>
#include <memory>
#include <mutex>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <ceres/ceres.h>
#include <glog/logging.h>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"

namespace poincare {

const char* to_string(LimitCycleTermination termination) {
  switch (termination) {
    case LimitCycleTermination::kConvergence:
      return "CONVERGENCE";
    case LimitCycleTermination::kNoConvergence:
      return "NO_CONVERGENCE";
    case LimitCycleTermination::kFailure:
      return "FAILURE";
    case LimitCycleTermination::kUnstable:
      return "UNSTABLE";
    case LimitCycleTermination::kStateDoesNotReturn:
      return "STATE_DOES_NOT_RETURN";
    case LimitCycleTermination::kNotSmooth:
      return "NOT_SMOOTH";
    case LimitCycleTermination::kInvalidOptions:
      return "INVALID_OPTIONS";
  }
  return "UNKNOWN";
}

SimulatorOptions MakeLimitCycleSimulatorOptions() {
  SimulatorOptions options;
  options.scheme = IntegrationScheme::kDormandPrince853;
  // DOP853's steps are about 8 times Dormand-Prince 5(4)'s at 1e-12: as many guard samples
  // per unit of time as 2 a step of the shorter method see the same crossing pairs.
  options.guard_samples_per_step = 8;
  options.integrator.relative_tolerance = 1e-12;
  options.integrator.absolute_tolerance = 1e-12;
  options.event_time_tolerance_sec = 1e-12;
  return options;
}

bool LimitCycleFinderOptions::IsValid(std::string* why) const {
  auto fail = [why](std::string message) {
    if (why != nullptr) *why = "LimitCycleFinderOptions::" + std::move(message);
    return false;
  };
  if (section.is_empty())
    return fail("section is not set; use PoincareSection::AtGuard(), AtFunction() or "
                "AtDiscreteUpdate().");
  for (const PoincareSection& s : intermediate_sections)
    if (s.is_empty()) return fail("intermediate_sections holds an empty section.");
  if (shooting == ShootingMethod::kSingle && !intermediate_sections.empty())
    return fail(internal::StrCat("intermediate_sections has ", intermediate_sections.size(),
                                 " sections, but they are used by multiple shooting only; set "
                                 "shooting = ShootingMethod::kMultiple."));
  if (crossings_per_period < 1)
    return fail(internal::StrCat("crossings_per_period must be >= 1; it is ",
                                 crossings_per_period, "."));
  if (warmup_crossings < 0)
    return fail(internal::StrCat("warmup_crossings must be >= 0; it is ", warmup_crossings, "."));
  if (!(max_return_time_sec > 0.0) || !std::isfinite(max_return_time_sec))
    return fail(internal::StrCat("max_return_time_sec must be > 0 and finite; it is ",
                                 max_return_time_sec, "."));
  if (!(min_return_fraction >= 0.0 && min_return_fraction < 1.0))
    return fail(internal::StrCat("min_return_fraction must be in [0, 1); it is ",
                                 min_return_fraction, "."));
  if (!(residual_tolerance > 0.0))
    return fail(internal::StrCat("residual_tolerance must be > 0; it is ", residual_tolerance,
                                 "."));
  if (!(state_tolerance_factor >= 1.0) || !std::isfinite(state_tolerance_factor))
    return fail(internal::StrCat("state_tolerance_factor must be >= 1 and finite; it is ",
                                 state_tolerance_factor, "."));
  if (max_iterations < 1)
    return fail(internal::StrCat("max_iterations must be >= 1; it is ", max_iterations, "."));
  if (!(step_tolerance >= 0.0))
    return fail(internal::StrCat("step_tolerance must be >= 0; it is ", step_tolerance, "."));
  if (!(stability_margin >= 0.0 && stability_margin < 1.0))
    return fail(internal::StrCat("stability_margin must be in [0, 1); it is ", stability_margin,
                                 "."));
  if (jacobian.num_threads < 1)
    return fail(internal::StrCat("jacobian.num_threads must be >= 1; it is ",
                                 jacobian.num_threads, "."));
  if (!(jacobian.relative_step >= 0.0 && jacobian.relative_step < 1.0))
    return fail(internal::StrCat("jacobian.relative_step must be in [0, 1) (0: automatic); it is ",
                                 jacobian.relative_step, "."));
  if (!initial_guess.allFinite()) return fail("initial_guess is not finite.");
  std::string simulator_why;
  if (!simulator.IsValid(&simulator_why)) return fail("simulator: " + simulator_why);
  return true;
}

bool LimitCycleSummary::is_stable() const {
  return (converged || termination_type == LimitCycleTermination::kUnstable) &&
         spectral_radius >= 0.0 && spectral_radius < 1.0 - stability_margin;
}

namespace {

std::string FormatComplex(const std::complex<double>& z, int precision = 10) {
  std::ostringstream out;
  out << std::setprecision(precision);
  const double scale = std::max(1.0, std::abs(z));
  if (std::abs(z.imag()) <= 1e-14 * scale) {
    out << z.real();
  } else {
    out << z.real() << (z.imag() < 0 ? " - " : " + ") << std::abs(z.imag()) << "i";
  }
  return out.str();
}

Eigen::VectorXcd SortedEigenvalues(const Eigen::MatrixXd& m, Eigen::MatrixXcd* vectors = nullptr) {
  if (m.size() == 0) return Eigen::VectorXcd();
  Eigen::EigenSolver<Eigen::MatrixXd> solver(m, vectors != nullptr);
  Eigen::VectorXcd values = solver.eigenvalues();
  std::vector<int> order(values.size());
  for (int i = 0; i < values.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const double da = std::abs(values[a]), db = std::abs(values[b]);
    if (std::abs(da - db) > 1e-14 * std::max(da, db)) return da > db;
    return values[a].imag() > values[b].imag();
  });
  Eigen::VectorXcd sorted(values.size());
  Eigen::MatrixXcd sorted_vectors;
  if (vectors != nullptr) sorted_vectors.resize(m.rows(), m.cols());
  for (int i = 0; i < values.size(); ++i) {
    sorted[i] = values[order[i]];
    if (vectors != nullptr) sorted_vectors.col(i) = solver.eigenvectors().col(order[i]);
  }
  if (vectors != nullptr) *vectors = sorted_vectors;
  return sorted;
}

// One leg of the shooting problem: from node i to node i+1.
struct Leg {
  std::unique_ptr<ReturnMap> map;
  std::unique_ptr<Context> template_context;  // on the `from` section
  double initial_time_sec = 0.0;
  // Caches of the last evaluations (Ceres evaluates a candidate, then its Jacobian there).
  std::mutex mutex;
  Eigen::VectorXd cached_point;
  std::shared_ptr<const ReturnMapResult> cached_result;
  Eigen::VectorXd cached_jacobian_point;
  ReturnMapJacobian cached_jacobian;
  // Single shooting: |r| where Ceres last asked for the Jacobian (-1: not yet).
  double residual_at_last_jacobian = -1.0;
};

// Single shooting reuses the last computed Jacobian at a new point (a chord step) while the
// step taken with it shrank |r| at least this much: near the fixed point that takes one or two
// more cheap iterations (1 simulation each) instead of a Jacobian (2 n simulations) per
// iteration. A fresh one is computed after a slower contraction, for the step that the
// contraction predicts to be the last (so that it is a Newton step, which lands far inside
// the tolerance as before, not a chord step just inside it), and at the converged point
// (whose Jacobian gives the multipliers).
constexpr double kJacobianReuseContraction = 0.25;

struct Shared {
  std::atomic<int> simulations{0};
  std::mutex mutex;
  std::string last_failure;
  std::string first_event_change;
  int failures = 0;
  int evaluations = 0;
};

// P_i(xi) with caching. Returns null (and records why) on failure.
std::shared_ptr<const ReturnMapResult> EvaluateLeg(Leg* leg, Shared* shared,
                                                   const Eigen::VectorXd& xi) {
  {
    std::lock_guard<std::mutex> lock(leg->mutex);
    if (leg->cached_point.size() == xi.size() && leg->cached_point == xi) return leg->cached_result;
  }
  auto r = std::make_shared<ReturnMapResult>(leg->map->Calc(*leg->template_context, xi));
  ++shared->simulations;
  if (!r->succeeded()) {
    std::lock_guard<std::mutex> lock(shared->mutex);
    shared->last_failure = r->message;
    ++shared->failures;
    return nullptr;
  }
  std::lock_guard<std::mutex> lock(leg->mutex);
  leg->cached_point = xi;
  leg->cached_result = r;
  return r;
}

// dP_i/dxi at xi, whose run is `nominal`, with caching. At trial points (require_same_events
// false in `options`) an event change is recorded and the Jacobian used anyway: it only
// steers the iterations. Returns false (and records why) on failure.
bool JacobianOfLeg(Leg* leg, Shared* shared, const ReturnMapJacobianOptions& options,
                   const Eigen::VectorXd& xi, const ReturnMapResult& nominal,
                   ReturnMapJacobian* jacobian) {
  {
    std::lock_guard<std::mutex> lock(leg->mutex);
    if (leg->cached_jacobian_point.size() == xi.size() && leg->cached_jacobian_point == xi) {
      *jacobian = leg->cached_jacobian;
      return true;
    }
  }
  ReturnMapJacobianOptions lenient = options;
  lenient.require_same_events = false;
  const ReturnMapJacobian j =
      CalcReturnMapJacobian(*leg->map, *leg->template_context, xi, lenient, &nominal);
  shared->simulations += j.num_simulations;
  std::lock_guard<std::mutex> lock(shared->mutex);
  if (!j.succeeded) {
    shared->last_failure = j.message;
    ++shared->failures;
    return false;
  }
  if (!j.event_change.empty() && shared->first_event_change.empty())
    shared->first_event_change = j.event_change;
  std::lock_guard<std::mutex> leg_lock(leg->mutex);
  leg->cached_jacobian_point = xi;
  leg->cached_jacobian = j;
  *jacobian = j;
  return true;
}

// r_i = P_i(xi_i) - xi_{i+1} with its Jacobian blocks (J_i and -I), or P(xi) - xi.
class LegCost final : public ceres::CostFunction {
 public:
  LegCost(Leg* leg, Shared* shared, const ReturnMapJacobianOptions& options, bool single,
          double residual_tolerance)
      : leg_(leg),
        shared_(shared),
        options_(options),
        single_(single),
        residual_tolerance_(residual_tolerance) {
    set_num_residuals(leg->map->to_chart().size());
    mutable_parameter_block_sizes()->push_back(leg->map->from_chart().size());
    if (!single) mutable_parameter_block_sizes()->push_back(leg->map->to_chart().size());
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const final {
    const int n_from = leg_->map->from_chart().size();
    const int n_to = leg_->map->to_chart().size();
    const Eigen::VectorXd xi = Eigen::Map<const Eigen::VectorXd>(parameters[0], n_from);
    const Eigen::VectorXd next =
        Eigen::Map<const Eigen::VectorXd>(single_ ? parameters[0] : parameters[1], n_to);
    const std::shared_ptr<const ReturnMapResult> run = EvaluateLeg(leg_, shared_, xi);
    if (run == nullptr) return false;
    Eigen::Map<Eigen::VectorXd>(residuals, n_to) = leg_->map->to_chart().Difference(run->point, next);
    if (jacobians == nullptr) return true;
    if (jacobians[0] != nullptr) {
      ReturnMapJacobian jacobian;
      if (!ReusableJacobian(Eigen::Map<const Eigen::VectorXd>(residuals, n_to).norm(), &jacobian) &&
          !JacobianOfLeg(leg_, shared_, options_, xi, *run, &jacobian))
        return false;
      Eigen::MatrixXd J = jacobian.jacobian;
      if (single_) J -= Eigen::MatrixXd::Identity(n_to, n_from);
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          jacobians[0], n_to, n_from) = J;
    }
    if (!single_ && jacobians[1] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          jacobians[1], n_to, n_to) = -Eigen::MatrixXd::Identity(n_to, n_to);
    }
    return true;
  }

 private:
  Leg* leg_;
  Shared* shared_;
  ReturnMapJacobianOptions options_;
  bool single_;
  double residual_tolerance_;

  // Single shooting: the last computed Jacobian, if the chord rule (above) lets it serve at a
  // point whose residual norm is `residual`. The leg's cache keeps the point it was computed at.
  bool ReusableJacobian(double residual, ReturnMapJacobian* jacobian) const {
    if (!single_) return false;
    std::lock_guard<std::mutex> lock(leg_->mutex);
    const double before = leg_->residual_at_last_jacobian;
    leg_->residual_at_last_jacobian = residual;
    if (residual <= residual_tolerance_ || !(before > 0.0) ||
        residual > kJacobianReuseContraction * before ||
        residual * (residual / before) <= residual_tolerance_ ||
        leg_->cached_jacobian_point.size() == 0)
      return false;
    *jacobian = leg_->cached_jacobian;
    return true;
  }
};

class StopWhenConverged final : public ceres::IterationCallback {
 public:
  explicit StopWhenConverged(double tolerance) : tolerance_(tolerance) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) final {
    if (std::sqrt(2.0 * summary.cost) <= tolerance_) return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    return ceres::SOLVER_CONTINUE;
  }

 private:
  double tolerance_;
};

void WrapPeriodic(const SectionChart& chart, Eigen::VectorXd* point) {
  for (int i = 0; i < chart.size(); ++i) {
    const double p = chart.coordinates()[i].wrap_period;
    if (p > 0.0) (*point)[i] -= p * std::floor((*point)[i] / p);
  }
}

// Ceres reports a failed solve (our failures are summaries) through glog's ERROR log. Unless
// the application set glog up itself, its messages are kept off stderr.
void QuietCeresLogging() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!google::IsGoogleLoggingInitialized()) FLAGS_minloglevel = google::GLOG_FATAL;
  });
}

LimitCycleSummary Find(const System& system, const Context& template_context,
                       const LimitCycleFinderOptions& options,
                       std::unique_ptr<Context>* cycle_context) {
  QuietCeresLogging();
  LimitCycleSummary summary;
  summary.stability_margin = options.stability_margin;
  summary.jacobian_method = options.jacobian.method;
  summary.shooting = options.shooting;
  const auto wall_start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  Shared shared;
  auto finish = [&](LimitCycleTermination termination, std::string message) {
    summary.termination_type = termination;
    summary.message = std::move(message);
    summary.converged = termination == LimitCycleTermination::kConvergence;
    summary.num_simulations = shared.simulations;
    summary.wall_time_in_seconds = elapsed();
    return summary;
  };

  std::string why;
  if (!options.IsValid(&why)) return finish(LimitCycleTermination::kInvalidOptions, why);

  // The nodes' sections.
  std::vector<PoincareSection> node_sections;
  if (options.shooting == ShootingMethod::kSingle) {
    node_sections.push_back(options.section);
  } else {
    for (int k = 0; k < options.crossings_per_period; ++k) {
      node_sections.push_back(options.section);
      for (const PoincareSection& s : options.intermediate_sections) node_sections.push_back(s);
    }
  }
  const int m = static_cast<int>(node_sections.size());
  summary.num_nodes = m;
  std::vector<std::unique_ptr<Leg>> legs;
  ReturnMapOptions map_options;
  map_options.simulator = options.simulator;
  map_options.max_return_time_sec = options.max_return_time_sec;
  map_options.crossings = options.shooting == ShootingMethod::kSingle ? options.crossings_per_period : 1;
  try {
    system.ValidateContext(template_context, "FindLimitCycle()");
    for (int i = 0; i < m; ++i) {
      auto leg = std::make_unique<Leg>();
      leg->map = std::make_unique<ReturnMap>(system, node_sections[i], node_sections[(i + 1) % m],
                                             map_options);
      legs.push_back(std::move(leg));
    }
  } catch (const std::exception& e) {
    return finish(LimitCycleTermination::kInvalidOptions, std::string("FindLimitCycle(): ") + e.what());
  }
  summary.coordinate_names = legs[0]->map->from_chart().GetCoordinateNames();
  try {
    // The names given to IgnoreInStateCheck() must be state elements.
    for (int i = 0; i < m; ++i)
      CheckStateReturn(legs[i]->map->to_chart(), template_context, template_context, 1.0);
  } catch (const std::exception& e) {
    return finish(LimitCycleTermination::kInvalidOptions, std::string("FindLimitCycle(): ") + e.what());
  }

  // Node 0's template: the first crossing after the warm-up.
  std::unique_ptr<Context> node_context;
  {
    ReturnMapOptions warm = map_options;
    warm.crossings = 1 + options.warmup_crossings;
    if (options.template_on_section) warm.crossings = std::max(1, options.warmup_crossings);
    if (options.template_on_section && options.warmup_crossings == 0) {
      node_context = template_context.Clone();
    } else {
      const ReturnMap warmup(system, node_sections[0], node_sections[0], warm);
      ReturnMapResult r = warmup.CalcFromContext(template_context);
      ++shared.simulations;
      if (!r.succeeded())
        return finish(LimitCycleTermination::kFailure,
                      "FindLimitCycle(): from the template context to the section: " + r.message);
      node_context = std::move(r.context);
    }
  }
  Eigen::VectorXd xi0 = legs[0]->map->from_chart().CalcCoordinates(*node_context);
  if (options.initial_guess.size() > 0) {
    if (options.initial_guess.size() != xi0.size())
      return finish(LimitCycleTermination::kInvalidOptions,
                    internal::StrCat("LimitCycleFinderOptions::initial_guess has ",
                                     options.initial_guess.size(), " elements but the section has ",
                                     xi0.size(), " coordinates (",
                                     internal::StrCat(summary.coordinate_names.size()), ")."));
    xi0 = options.initial_guess;
  }
  summary.initial_guess = xi0;

  // Templates and starting points of the other nodes: simulate leg by leg from node 0.
  std::vector<Eigen::VectorXd> nodes(m);
  nodes[0] = xi0;
  legs[0]->template_context = std::move(node_context);
  for (int i = 0; i < m; ++i) {
    const ReturnMapResult r = legs[i]->map->Calc(*legs[i]->template_context, nodes[i]);
    ++shared.simulations;
    if (!r.succeeded())
      return finish(LimitCycleTermination::kFailure,
                    internal::StrCat("FindLimitCycle(): the return map fails at the start", m > 1 ?
                                     internal::StrCat(" (leg ", i, " of ", m, ")") : std::string(),
                                     ": ", r.message));
    legs[i]->initial_time_sec = r.return_time_sec;
    if (i + 1 < m) {
      nodes[i + 1] = r.point;
      legs[i + 1]->template_context = r.context->Clone();
    }
  }
  // Rebuild the maps with the minimum return time now that the legs' durations are known.
  for (int i = 0; i < m; ++i) {
    ReturnMapOptions leg_options = map_options;
    leg_options.min_return_time_sec = std::min(
        options.min_return_fraction * legs[i]->initial_time_sec / map_options.crossings,
        0.5 * options.max_return_time_sec);
    legs[i]->map = std::make_unique<ReturnMap>(system, node_sections[i], node_sections[(i + 1) % m],
                                               leg_options);
  }

  // The Ceres problem.
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (int i = 0; i < m; ++i) {
    auto* cost = new LegCost(legs[i].get(), &shared, options.jacobian, m == 1,
                             options.residual_tolerance);
    if (m == 1) {
      problem.AddResidualBlock(cost, nullptr, nodes[0].data());
    } else {
      problem.AddResidualBlock(cost, nullptr, nodes[i].data(), nodes[(i + 1) % m].data());
    }
  }
  auto residual_norm = [&](const std::vector<Eigen::VectorXd>& points, bool* ok) {
    double sum = 0.0;
    *ok = true;
    for (int i = 0; i < m; ++i) {
      const std::shared_ptr<const ReturnMapResult> run = EvaluateLeg(legs[i].get(), &shared, points[i]);
      if (run == nullptr) {
        *ok = false;
        return -1.0;
      }
      sum += legs[i]->map->to_chart().Difference(run->point, points[(i + 1) % m]).squaredNorm();
    }
    return std::sqrt(sum);
  };
  bool ok = true;
  summary.initial_residual_norm = residual_norm(nodes, &ok);
  if (!ok)
    return finish(LimitCycleTermination::kFailure,
                  "FindLimitCycle(): the return map fails at the start: " + shared.last_failure);

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = 1e-16;
  solver_options.gradient_tolerance = 0.0;
  solver_options.parameter_tolerance = options.step_tolerance;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = options.print_progress;
  solver_options.num_threads = 1;
  StopWhenConverged callback(options.residual_tolerance);
  solver_options.callbacks.push_back(&callback);
  ceres::Solver::Summary ceres_summary;
  if (summary.initial_residual_norm > options.residual_tolerance) {
    ceres::Solve(solver_options, &problem, &ceres_summary);
    summary.ceres_report = ceres_summary.FullReport();
    summary.num_iterations = static_cast<int>(ceres_summary.iterations.size()) - 1;
    summary.num_successful_iterations = std::max(0, ceres_summary.num_successful_steps - 1);
  } else {
    summary.num_iterations = 0;
    summary.num_successful_iterations = 0;
  }
  for (int i = 0; i < m; ++i) WrapPeriodic(legs[i]->map->from_chart(), &nodes[i]);
  summary.residual_norm = residual_norm(nodes, &ok);
  summary.fixed_point = nodes[0];
  summary.shooting_points = nodes;
  if (!ok) {
    return finish(LimitCycleTermination::kFailure,
                  "FindLimitCycle(): the return map fails at the final point: " +
                      shared.last_failure);
  }
  const bool found = summary.residual_norm <= options.residual_tolerance;
  if (!found) {
    std::string reason;
    if (ceres_summary.termination_type == ceres::FAILURE) {
      reason = "Ceres failed: " + ceres_summary.message +
               (shared.last_failure.empty() ? "" : " Last failure: " + shared.last_failure);
    } else if (ceres_summary.termination_type == ceres::NO_CONVERGENCE) {
      reason = internal::StrCat("the iteration limit (", options.max_iterations,
                                ") was reached");
    } else {
      reason = "the iterations stalled at a point where |P(x) - x| no longer decreases (a "
               "local minimum of the residual, not a fixed point: there is no cycle near this "
               "start, or the return map is not smooth there)";
    }
    if (!shared.first_event_change.empty())
      reason += "; the return map is not smooth at some trial points: " + shared.first_event_change;
    if (shared.failures > 0 && ceres_summary.termination_type != ceres::FAILURE)
      reason += internal::StrCat("; ", shared.failures,
                                 " trial points had no valid return (last: ", shared.last_failure,
                                 ")");
    return finish(LimitCycleTermination::kNoConvergence,
                  internal::StrCat("FindLimitCycle(): no limit cycle found: |P(x) - x| = ",
                                   FormatNumber(summary.residual_norm), " > residual_tolerance = ",
                                   FormatNumber(options.residual_tolerance), " after ",
                                   summary.num_iterations, " iterations: ", reason, "."));
  }

  // A fixed point of the return map where the vector field vanishes is an equilibrium that
  // the section passes through (a zero-amplitude "cycle"), not a limit cycle.
  if (node_sections[0].kind() != PoincareSection::Kind::kDiscreteUpdate &&
      system.num_continuous_states() > 0) {
    std::unique_ptr<Context> at =
        legs[0]->map->from_chart().MakeContext(*legs[0]->template_context, nodes[0]);
    Eigen::VectorXd xdot;
    system.CalcTimeDerivatives(*at, &xdot);
    const Eigen::VectorXd x = at->CopyContinuousStateVector();
    const double scale = std::max(1.0, x.cwiseAbs().maxCoeff());
    if (xdot.cwiseAbs().maxCoeff() <= 1e-8 * scale)
      return finish(LimitCycleTermination::kNoConvergence,
                    internal::StrCat("FindLimitCycle(): no limit cycle: the iterations converged "
                                     "to an equilibrium on the section (|x'| = ",
                                     FormatNumber(xdot.cwiseAbs().maxCoeff()),
                                     " at the fixed point), where orbits shrink to a point."));
  }

  // The cycle: legs' times and events, and the whole state's return.
  summary.period_sec = 0.0;
  bool smooth = node_sections[0].kind() != PoincareSection::Kind::kDiscreteUpdate;
  std::vector<std::shared_ptr<const ReturnMapResult>> runs(m);
  for (int i = 0; i < m; ++i) {
    runs[i] = EvaluateLeg(legs[i].get(), &shared, nodes[i]);
    if (runs[i] == nullptr)
      return finish(LimitCycleTermination::kFailure,
                    "FindLimitCycle(): the return map fails at the fixed point: " +
                        shared.last_failure);
    summary.leg_times_sec.push_back(runs[i]->return_time_sec);
    summary.period_sec += runs[i]->return_time_sec;
    for (const EventRecord& e : runs[i]->events.records()) summary.events.push_back(e);
    if (!GetEventSequence(system, *runs[i]).names.empty() || runs[i]->num_discrete_updates > 0)
      smooth = false;
  }
  summary.is_smooth = smooth;
  if (cycle_context != nullptr)
    *cycle_context = legs[0]->map->from_chart().MakeContext(*legs[0]->template_context, nodes[0]);
  const double state_tolerance = options.state_tolerance_factor * options.residual_tolerance;
  for (int i = 0; i < m; ++i) {
    const int next = (i + 1) % m;
    const std::unique_ptr<Context> start =
        legs[next]->map->from_chart().MakeContext(*legs[next]->template_context, nodes[next]);
    int reruns = 0;
    summary.state_check = CheckStateReturnOfCycle(*legs[next]->map, *start, *runs[i]->context,
                                                  *runs[next]->context, state_tolerance, &reruns);
    shared.simulations += reruns;
    if (summary.state_check.returned) continue;
    const bool has_embedding = node_sections[next].has_embedding();
    return finish(
        LimitCycleTermination::kStateDoesNotReturn,
        internal::StrCat(
            "FindLimitCycle(): no limit cycle: the section's coordinates return (|P(x) - x| = ",
            FormatNumber(summary.residual_norm), ") but the whole state does not",
            m > 1 ? internal::StrCat(" (leg ", i, " to node ", next, ")") : std::string(), ": ",
            summary.state_check.message, ". Every state element that can differ between points "
            "of ", node_sections[next].GetDescription(), " must be a coordinate, or be rebuilt "
            "from the coordinates by ",
            has_embedding ? "its embedding (which does not rebuild these)"
                          : "an embedding (PoincareSection::SetEmbedding())",
            "; an element that does not act on the flow can be left out with "
            "PoincareSection::IgnoreInStateCheck()."));
  }

  // The Jacobian and multipliers.
  if (options.compute_multipliers) {
    const int n = static_cast<int>(nodes[0].size());
    Eigen::MatrixXd J = Eigen::MatrixXd::Identity(n, n);
    Eigen::MatrixXd J_coarse = Eigen::MatrixXd::Identity(n, n);
    bool estimated = options.extrapolate_jacobian;
    for (int i = 0; i < m; ++i) {
      ReturnMapJacobian leg_jacobian;
      if (!JacobianOfLeg(legs[i].get(), &shared, options.jacobian, nodes[i], *runs[i],
                         &leg_jacobian))
        return finish(LimitCycleTermination::kFailure,
                      "FindLimitCycle(): a cycle was found but its Jacobian failed: " +
                          shared.last_failure);
      if (!leg_jacobian.event_change.empty() && options.jacobian.require_same_events) {
        summary.event_change = leg_jacobian.event_change;
        return finish(
            LimitCycleTermination::kNotSmooth,
            internal::StrCat("FindLimitCycle(): a fixed point was found (|P(x) - x| = ",
                             FormatNumber(summary.residual_norm), ", period ",
                             FormatNumber(summary.period_sec), " s) but the return map is not "
                             "smooth there, so it has no multipliers: ", m > 1 ?
                             internal::StrCat("on leg ", i, ", ") : std::string(),
                             leg_jacobian.event_change,
                             " (the perturbed event sequence differs from the nominal one)."));
      }
      if (options.extrapolate_jacobian && leg_jacobian.steps.size() > 0) {
        const int before = leg_jacobian.num_simulations;
        leg_jacobian = ExtrapolateReturnMapJacobian(*legs[i]->map, *legs[i]->template_context,
                                                    nodes[i], options.jacobian, *runs[i],
                                                    leg_jacobian);
        shared.simulations += leg_jacobian.num_simulations - before;
      }
      estimated = estimated && leg_jacobian.error_estimate >= 0.0;
      J = leg_jacobian.jacobian * J;
      if (estimated) J_coarse = leg_jacobian.coarse_jacobian * J_coarse;
    }
    if (estimated) {
      summary.jacobian_error_estimate = (J - J_coarse).cwiseAbs().maxCoeff();
      const Eigen::VectorXcd fine = SortedEigenvalues(J), coarse = SortedEigenvalues(J_coarse);
      summary.multiplier_error_estimate = 0.0;
      for (int k = 0; k < fine.size(); ++k)
        summary.multiplier_error_estimate = std::max(
            summary.multiplier_error_estimate, (coarse.array() - fine[k]).abs().minCoeff());
    }
    summary.return_map_jacobian = J;
    summary.multipliers = SortedEigenvalues(J);
    summary.spectral_radius = summary.multipliers.size() > 0 ? summary.multipliers.cwiseAbs().maxCoeff() : 0.0;
    summary.floquet_multipliers = summary.multipliers;
    if (smooth && options.compute_monodromy && system.num_continuous_states() > 0) {
      std::unique_ptr<Context> start =
          legs[0]->map->from_chart().MakeContext(*legs[0]->template_context, nodes[0]);
      // The variational equations first: on a smooth orbit they are the direct method, and
      // their error does not grow with the entries of the monodromy matrix as a difference
      // of two runs does. Central differences if they fail.
      ReturnMapJacobianOptions monodromy_options = options.jacobian;
      monodromy_options.method = JacobianMethod::kVariational;
      MonodromyMatrix M =
          CalcMonodromyMatrix(*legs[0]->map, *start, summary.period_sec, monodromy_options);
      shared.simulations += M.num_simulations;
      if (!M.succeeded) {
        monodromy_options.method = JacobianMethod::kCentralDifferences;
        M = CalcMonodromyMatrix(*legs[0]->map, *start, summary.period_sec, monodromy_options);
        shared.simulations += M.num_simulations;
      }
      if (M.succeeded) {
        summary.monodromy_matrix = M.matrix;
        Eigen::MatrixXcd vectors;
        const Eigen::VectorXcd values = SortedEigenvalues(M.matrix, &vectors);
        Eigen::VectorXd f;
        system.CalcTimeDerivatives(*start, &f);
        int trivial = -1;
        double best = -1.0;
        for (int k = 0; k < values.size(); ++k) {
          const double alignment =
              std::abs(vectors.col(k).dot(f.cast<std::complex<double>>())) /
              std::max(1e-300, vectors.col(k).norm() * f.norm());
          const double score = alignment - 1e-3 * std::abs(values[k] - 1.0);
          if (score > best) {
            best = score;
            trivial = k;
            summary.trivial_multiplier_alignment = alignment;
          }
        }
        summary.trivial_multiplier = values[trivial];
        Eigen::VectorXcd rest(values.size() - 1);
        for (int k = 0, j = 0; k < values.size(); ++k)
          if (k != trivial) rest[j++] = values[k];
        summary.floquet_multipliers = rest;
      }
    }
  }
  if (options.require_stable && !(summary.spectral_radius < 1.0 - options.stability_margin)) {
    return finish(LimitCycleTermination::kUnstable,
                  internal::StrCat("FindLimitCycle(): a cycle was found (|P(x) - x| = ",
                                   FormatNumber(summary.residual_norm),
                                   ") but it is unstable: spectral radius ",
                                   FormatNumber(summary.spectral_radius), " >= ",
                                   FormatNumber(1.0 - options.stability_margin),
                                   " (LimitCycleFinderOptions::require_stable is set)."));
  }
  return finish(LimitCycleTermination::kConvergence,
                internal::StrCat("FindLimitCycle(): converged: |P(x) - x| = ",
                                 FormatNumber(summary.residual_norm), " <= ",
                                 FormatNumber(options.residual_tolerance), "."));
}

}  // namespace

LimitCycleSummary FindLimitCycle(const System& system, const Context& template_context,
                                 const LimitCycleFinderOptions& options,
                                 std::unique_ptr<Context>* cycle_context) {
  if (cycle_context != nullptr) cycle_context->reset();
  try {
    return Find(system, template_context, options, cycle_context);
  } catch (const std::exception& e) {
    LimitCycleSummary summary;
    summary.termination_type = LimitCycleTermination::kFailure;
    summary.message = std::string("FindLimitCycle(): unexpected error: ") + e.what();
    return summary;
  }
}

std::string LimitCycleSummary::BriefReport() const {
  std::ostringstream out;
  out << std::setprecision(6);
  out << "FindLimitCycle: " << to_string(termination_type);
  if (termination_type == LimitCycleTermination::kInvalidOptions ||
      termination_type == LimitCycleTermination::kFailure ||
      termination_type == LimitCycleTermination::kNoConvergence ||
      termination_type == LimitCycleTermination::kStateDoesNotReturn ||
      termination_type == LimitCycleTermination::kNotSmooth) {
    out << ". " << message;
    return out.str();
  }
  out << ", |P(x) - x| = " << residual_norm << " after " << num_iterations << " iterations ("
      << num_simulations << " simulations); period " << std::setprecision(12) << period_sec
      << " s";
  if (multipliers.size() > 0) {
    // Multipliers that vanish to rounding (redundant coordinates) are counted, not listed.
    const double floor = 1e-6 * std::max(1.0, spectral_radius);
    out << "; multipliers ";
    int shown = 0, zeros = 0;
    for (int i = 0; i < floquet_multipliers.size(); ++i) {
      if (std::abs(floquet_multipliers[i]) < floor && shown > 0) {
        ++zeros;
        continue;
      }
      out << (shown++ ? ", " : "") << FormatComplex(floquet_multipliers[i], 6);
    }
    if (zeros > 0) out << " and " << zeros << " below " << std::setprecision(2) << floor;
    out << std::setprecision(6) << "; spectral radius " << spectral_radius << ": "
        << (is_stable() ? "stable" : "unstable");
  }
  out << ".";
  return out.str();
}

std::string LimitCycleSummary::FullReport() const {
  std::ostringstream out;
  out << std::setprecision(12);
  out << "FindLimitCycle report\n"
      << "  termination        " << to_string(termination_type) << "\n"
      << "  message            " << message << "\n"
      << "  shooting           " << (shooting == ShootingMethod::kSingle ? "single" : "multiple")
      << ", " << num_nodes << " node(s)\n"
      << "  jacobian           " << to_string(jacobian_method) << "\n"
      << "  iterations         " << num_iterations << " (" << num_successful_iterations
      << " successful)\n"
      << "  simulations        " << num_simulations << "\n"
      << "  wall time          " << std::setprecision(4) << wall_time_in_seconds << " s\n"
      << std::setprecision(6) << "  residual |P(x)-x|  initial " << initial_residual_norm
      << ", final " << residual_norm << "\n";
  out << std::setprecision(15);
  if (period_sec >= 0.0) {
    out << "  period             " << period_sec << " s";
    if (leg_times_sec.size() > 1) {
      out << " (legs";
      for (double t : leg_times_sec) out << " " << t;
      out << ")";
    }
    out << "\n  events per period  " << events.size() << "\n";
  }
  if (fixed_point.size() > 0) {
    out << (converged || termination_type == LimitCycleTermination::kUnstable
                ? "Fixed point (node 0)\n"
                : "Last point (node 0; not a fixed point)\n");
    for (int i = 0; i < fixed_point.size(); ++i) {
      out << "  " << std::left << std::setw(28)
          << (i < static_cast<int>(coordinate_names.size()) ? coordinate_names[i] : "?")
          << std::right << " " << fixed_point[i];
      if (initial_guess.size() == fixed_point.size()) out << "   (start " << initial_guess[i] << ")";
      out << "\n";
    }
  }
  if (return_map_jacobian.size() > 0) {
    out << "Return-map Jacobian dP/dx (" << to_string(jacobian_method) << ")\n";
    Eigen::IOFormat format(10, 0, "  ", "\n", "  [", "]");
    out << return_map_jacobian.format(format) << "\n";
    out << "Multipliers (eigenvalues of dP/dx)\n";
    for (int i = 0; i < multipliers.size(); ++i)
      out << "  " << std::setw(2) << i + 1 << ": " << std::left << std::setw(36)
          << FormatComplex(multipliers[i], 12) << std::right << " |mu| = " << std::setprecision(12)
          << std::abs(multipliers[i]) << "\n";
    out << "  spectral radius " << spectral_radius << ": " << (is_stable() ? "stable" : "unstable")
        << "\n";
    if (multiplier_error_estimate >= 0.0)
      out << std::setprecision(3) << "  error estimate     multipliers " << multiplier_error_estimate
          << ", Jacobian entries " << jacobian_error_estimate << " (central differences with steps h, h / 2, h / 4)\n"
          << std::setprecision(12);
  }
  if (!state_check.message.empty()) out << "Whole state after one period\n  " << state_check.message << "\n";
  if (!event_change.empty()) out << "Event change\n  " << event_change << "\n";
  if (monodromy_matrix.size() > 0) {
    Eigen::IOFormat format(10, 0, "  ", "\n", "  [", "]");
    out << "Monodromy matrix (smooth orbit, continuous state over one period)\n"
        << monodromy_matrix.format(format) << "\n"
        << "  trivial multiplier   " << FormatComplex(trivial_multiplier, 12)
        << " (along the flow; |cos| to the vector field " << std::setprecision(6)
        << trivial_multiplier_alignment << ")\n"
        << std::setprecision(12) << "  Floquet multipliers ";
    for (int i = 0; i < floquet_multipliers.size(); ++i)
      out << (i ? ", " : "") << FormatComplex(floquet_multipliers[i], 12);
    out << "\n";
  }
  if (!ceres_report.empty()) out << "Ceres report\n" << ceres_report << "\n";
  return out.str();
}

}  // namespace poincare
