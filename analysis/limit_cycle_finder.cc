#include "poincare/analysis/limit_cycle_finder.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <iomanip>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>

#include <ceres/ceres.h>
#include <glog/logging.h>

#include "poincare/analysis/floquet.h"
#include "poincare/analysis/system_paths.h"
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

// Ceres logs some failures of a solve (a residual or Jacobian that fails at the start, a
// non-finite value) to glog's ERROR and WARNING logs whatever Solver::Options::logging_type
// says; the finder reports them in its summary. While at least one solve runs, and unless the
// application initialized glog itself, glog's minimum log level is FATAL; the last solve to
// end restores the value it had before the first began. The count under a mutex makes
// concurrent solves (a sweep's threads) save and restore the flag once, not each other's.
class ScopedQuietCeresLogging {
 public:
  ScopedQuietCeresLogging() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (active_++ > 0) return;
    changed_ = !google::IsGoogleLoggingInitialized();
    if (!changed_) return;
    saved_ = FLAGS_minloglevel;
    FLAGS_minloglevel = google::GLOG_FATAL;
  }
  ~ScopedQuietCeresLogging() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (--active_ == 0 && changed_) FLAGS_minloglevel = saved_;
  }
  ScopedQuietCeresLogging(const ScopedQuietCeresLogging&) = delete;
  ScopedQuietCeresLogging& operator=(const ScopedQuietCeresLogging&) = delete;

 private:
  static inline std::mutex mutex_;
  static inline int active_ = 0;
  static inline bool changed_ = false;
  static inline decltype(FLAGS_minloglevel) saved_ = 0;
};

// How a step ended the search: the summary's termination and message.
struct Ending {
  LimitCycleTermination termination;
  std::string message;
};
// A step's result: nothing to continue with the next step, or the end of the search.
using Outcome = std::optional<Ending>;

// What the steps of the search share: the problem, the legs between the nodes, the nodes'
// points (Ceres' unknowns), the runs at the fixed point and the summary being filled in.
struct Search {
  Search(const System& system_in, const LimitCycleFinderOptions& options_in)
      : system(system_in), options(options_in), wall_start(std::chrono::steady_clock::now()) {
    summary.stability_margin = options.stability_margin;
    summary.jacobian_method = options.jacobian.method;
    summary.shooting = options.shooting;
  }
  int num_nodes() const { return static_cast<int>(node_sections.size()); }

  // The summary with the ending and the totals.
  LimitCycleSummary Finish(Ending ending) {
    summary.termination_type = ending.termination;
    summary.message = std::move(ending.message);
    summary.converged = ending.termination == LimitCycleTermination::kConvergence;
    summary.num_simulations = shared.simulations;
    summary.wall_time_sec =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return summary;
  }

  const System& system;
  const LimitCycleFinderOptions& options;
  const std::chrono::steady_clock::time_point wall_start;
  LimitCycleSummary summary;
  Shared shared;
  // Node i's section; the nodes are the sections crossed in one period, in order.
  std::vector<PoincareSection> node_sections;
  ReturnMapOptions map_options;
  // Leg i runs from node i to node i + 1 (mod m).
  std::vector<std::unique_ptr<Leg>> legs;
  // The nodes' points in their sections' coordinates; Ceres changes them in place.
  std::vector<Eigen::VectorXd> nodes;
  // At the fixed point: each leg's run, and whether the orbit is smooth.
  std::vector<std::shared_ptr<const ReturnMapResult>> runs;
  bool smooth = false;
};

// The nodes' sections and the return maps between them, which also checks every section
// name against the system: single shooting has one node whose map crosses it k times;
// multiple shooting one node per crossing of [section, intermediate_sections...] in a period.
Outcome MakeLegs(Search* s, const Context& template_context) {
  const LimitCycleFinderOptions& options = s->options;
  if (options.shooting == ShootingMethod::kSingle) {
    s->node_sections.push_back(options.section);
  } else {
    for (int k = 0; k < options.crossings_per_period; ++k) {
      s->node_sections.push_back(options.section);
      for (const PoincareSection& section : options.intermediate_sections)
        s->node_sections.push_back(section);
    }
  }
  const int m = s->num_nodes();
  s->summary.num_nodes = m;
  s->map_options.simulator = options.simulator;
  s->map_options.max_return_time_sec = options.max_return_time_sec;
  s->map_options.crossings =
      options.shooting == ShootingMethod::kSingle ? options.crossings_per_period : 1;
  try {
    s->system.ValidateContext(template_context, "FindLimitCycle()");
    for (int i = 0; i < m; ++i) {
      auto leg = std::make_unique<Leg>();
      leg->map = std::make_unique<ReturnMap>(s->system, s->node_sections[i],
                                             s->node_sections[(i + 1) % m], s->map_options);
      s->legs.push_back(std::move(leg));
    }
  } catch (const std::exception&) {
    internal::RethrowWithContext("FindLimitCycle()");
  }
  s->summary.coordinate_names = s->legs[0]->map->from_chart().GetCoordinateNames();
  const int n = s->legs[0]->map->from_chart().size();
  POINCARE_THROW_UNLESS(s->options.initial_guess.size() == 0 || s->options.initial_guess.size() == n,
                        "FindLimitCycle(): LimitCycleFinderOptions::initial_guess has ",
                        s->options.initial_guess.size(), " elements; the section's coordinates "
                        "are ", n, ": ", QuoteNames(s->summary.coordinate_names), ".");
  try {
    // The names given to IgnoreInStateCheck() must be state elements.
    for (int i = 0; i < m; ++i)
      CheckStateReturn(s->legs[i]->map->to_chart(), template_context, template_context, 1.0);
  } catch (const std::exception&) {
    internal::RethrowWithContext("FindLimitCycle()");
  }
  return std::nullopt;
}

// Node 0's template context (the first crossing of its section after the warm-up) and its
// start (the initial guess, or the template's own coordinates).
Outcome StartAtNodeZero(Search* s, const Context& template_context) {
  const LimitCycleFinderOptions& options = s->options;
  std::unique_ptr<Context> node_context;
  ReturnMapOptions warm = s->map_options;
  warm.crossings = 1 + options.warmup_crossings;
  if (options.template_on_section) warm.crossings = std::max(1, options.warmup_crossings);
  if (options.template_on_section && options.warmup_crossings == 0) {
    node_context = template_context.Clone();
  } else {
    const ReturnMap warmup(s->system, s->node_sections[0], s->node_sections[0], warm);
    ReturnMapResult r = warmup.CalcFromContext(template_context);
    ++s->shared.simulations;
    if (!r.succeeded())
      return Ending{LimitCycleTermination::kFailure,
                    "FindLimitCycle(): from the template context to the section: " + r.message};
    node_context = std::move(r.context);
  }
  Eigen::VectorXd xi0 = s->legs[0]->map->from_chart().CalcCoordinates(*node_context);
  if (options.initial_guess.size() > 0) {
    xi0 = options.initial_guess;
  }
  s->summary.initial_guess = xi0;
  s->nodes.assign(s->num_nodes(), Eigen::VectorXd());
  s->nodes[0] = xi0;
  s->legs[0]->template_context = std::move(node_context);
  return std::nullopt;
}

// The other nodes' templates and starting points, simulated leg by leg from node 0; then the
// maps again, with a minimum return time now that each leg's duration is known (so that a
// crossing just after the start is not taken for the return).
Outcome StartTheOtherNodes(Search* s) {
  const int m = s->num_nodes();
  for (int i = 0; i < m; ++i) {
    const ReturnMapResult r = s->legs[i]->map->Calc(*s->legs[i]->template_context, s->nodes[i]);
    ++s->shared.simulations;
    if (!r.succeeded())
      return Ending{LimitCycleTermination::kFailure,
                    internal::StrCat("FindLimitCycle(): the return map fails at the start", m > 1 ?
                                     internal::StrCat(" (leg ", i, " of ", m, ")") : std::string(),
                                     ": ", r.message)};
    s->legs[i]->initial_time_sec = r.return_time_sec;
    if (i + 1 < m) {
      s->nodes[i + 1] = r.point;
      s->legs[i + 1]->template_context = r.context->Clone();
    }
  }
  for (int i = 0; i < m; ++i) {
    ReturnMapOptions leg_options = s->map_options;
    leg_options.min_return_time_sec = std::min(
        s->options.min_return_fraction * s->legs[i]->initial_time_sec / s->map_options.crossings,
        0.5 * s->options.max_return_time_sec);
    s->legs[i]->map = std::make_unique<ReturnMap>(s->system, s->node_sections[i],
                                                  s->node_sections[(i + 1) % m], leg_options);
  }
  return std::nullopt;
}

// |r|_2 over every leg at `points`; false in *ok if a leg's map fails there.
double ResidualNorm(Search* s, const std::vector<Eigen::VectorXd>& points, bool* ok) {
  const int m = s->num_nodes();
  double sum = 0.0;
  *ok = true;
  for (int i = 0; i < m; ++i) {
    const std::shared_ptr<const ReturnMapResult> run =
        EvaluateLeg(s->legs[i].get(), &s->shared, points[i]);
    if (run == nullptr) {
      *ok = false;
      return -1.0;
    }
    sum += s->legs[i]->map->to_chart().Difference(run->point, points[(i + 1) % m]).squaredNorm();
  }
  return std::sqrt(sum);
}

// Why the iterations ended away from a fixed point, from Ceres' termination and what the
// evaluations recorded.
std::string NoConvergenceReason(const ceres::Solver::Summary& ceres_summary, const Shared& shared,
                                int max_iterations) {
  std::string reason;
  if (ceres_summary.termination_type == ceres::FAILURE) {
    reason = "Ceres failed: " + ceres_summary.message +
             (shared.last_failure.empty() ? "" : " Last failure: " + shared.last_failure);
  } else if (ceres_summary.termination_type == ceres::NO_CONVERGENCE) {
    reason = internal::StrCat("the iteration limit (", max_iterations, ") was reached");
  } else {
    reason = "the iterations stalled at a point where |P(x) - x| no longer decreases (a "
             "local minimum of the residual, not a fixed point: there is no cycle near this "
             "start, or the return map is not smooth there)";
  }
  if (!shared.first_event_change.empty())
    reason += "; the return map is not smooth at some trial points: " + shared.first_event_change;
  if (shared.failures > 0 && ceres_summary.termination_type != ceres::FAILURE)
    reason += internal::StrCat("; ", shared.failures, " trial points had no valid return (last: ",
                               shared.last_failure, ")");
  return reason;
}

// The Ceres solve of r = 0 from the nodes' starting points (none if the start already is a
// fixed point), then the end point's residual: a fixed point of the coordinates, or the reason
// there is none.
Outcome SolveWithCeres(Search* s) {
  const LimitCycleFinderOptions& options = s->options;
  LimitCycleSummary& summary = s->summary;
  const int m = s->num_nodes();
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (int i = 0; i < m; ++i) {
    auto* cost = new LegCost(s->legs[i].get(), &s->shared, options.jacobian, m == 1,
                             options.residual_tolerance);
    if (m == 1) {
      problem.AddResidualBlock(cost, nullptr, s->nodes[0].data());
    } else {
      problem.AddResidualBlock(cost, nullptr, s->nodes[i].data(), s->nodes[(i + 1) % m].data());
    }
  }
  bool ok = true;
  summary.initial_residual_norm = ResidualNorm(s, s->nodes, &ok);
  if (!ok)
    return Ending{LimitCycleTermination::kFailure,
                  "FindLimitCycle(): the return map fails at the start: " + s->shared.last_failure};

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = 1e-16;
  solver_options.gradient_tolerance = 0.0;
  solver_options.parameter_tolerance = options.step_tolerance;
  // Ceres prints its per-iteration table only when it logs per iteration.
  solver_options.logging_type =
      options.print_progress ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = options.print_progress;
  solver_options.num_threads = 1;
  StopWhenConverged callback(options.residual_tolerance);
  solver_options.callbacks.push_back(&callback);
  ceres::Solver::Summary ceres_summary;
  if (summary.initial_residual_norm > options.residual_tolerance) {
    {
      const ScopedQuietCeresLogging quiet;
      ceres::Solve(solver_options, &problem, &ceres_summary);
    }
    summary.ceres_report = ceres_summary.FullReport();
    summary.num_iterations = static_cast<int>(ceres_summary.iterations.size()) - 1;
    summary.num_successful_iterations = std::max(0, ceres_summary.num_successful_steps - 1);
  } else {
    summary.num_iterations = 0;
    summary.num_successful_iterations = 0;
  }
  for (int i = 0; i < m; ++i) WrapPeriodic(s->legs[i]->map->from_chart(), &s->nodes[i]);
  summary.residual_norm = ResidualNorm(s, s->nodes, &ok);
  summary.fixed_point = s->nodes[0];
  summary.shooting_points = s->nodes;
  if (!ok)
    return Ending{LimitCycleTermination::kFailure,
                  "FindLimitCycle(): the return map fails at the final point: " +
                      s->shared.last_failure};
  if (summary.residual_norm <= options.residual_tolerance) return std::nullopt;
  return Ending{LimitCycleTermination::kNoConvergence,
                internal::StrCat("FindLimitCycle(): no limit cycle found: |P(x) - x| = ",
                                 FormatNumber(summary.residual_norm), " > residual_tolerance = ",
                                 FormatNumber(options.residual_tolerance), " after ",
                                 summary.num_iterations, " iterations: ",
                                 NoConvergenceReason(ceres_summary, s->shared,
                                                     options.max_iterations),
                                 ".")};
}

// A fixed point of the return map where the vector field vanishes is an equilibrium that the
// section passes through (a zero-amplitude "cycle"), not a limit cycle.
Outcome RejectEquilibrium(Search* s) {
  if (s->node_sections[0].kind() == PoincareSection::Kind::kDiscreteUpdate ||
      s->system.num_continuous_states() == 0)
    return std::nullopt;
  std::unique_ptr<Context> at =
      s->legs[0]->map->from_chart().MakeContext(*s->legs[0]->template_context, s->nodes[0]);
  Eigen::VectorXd xdot;
  s->system.CalcTimeDerivatives(*at, &xdot);
  const Eigen::VectorXd x = at->CopyContinuousStateVector();
  const double scale = std::max(1.0, x.cwiseAbs().maxCoeff());
  if (xdot.cwiseAbs().maxCoeff() > 1e-8 * scale) return std::nullopt;
  return Ending{LimitCycleTermination::kNoConvergence,
                internal::StrCat("FindLimitCycle(): no limit cycle: the iterations converged to "
                                 "an equilibrium on the section (|x'| = ",
                                 FormatNumber(xdot.cwiseAbs().maxCoeff()),
                                 " at the fixed point), where orbits shrink to a point.")};
}

// The cycle at the fixed point: each leg's run, time and events, the period, whether the orbit
// is smooth (a continuous section, no resets, no discrete updates), and the cycle's context.
Outcome EvaluateCycle(Search* s, std::unique_ptr<Context>* cycle_context) {
  LimitCycleSummary& summary = s->summary;
  const int m = s->num_nodes();
  summary.period_sec = 0.0;
  s->smooth = s->node_sections[0].kind() != PoincareSection::Kind::kDiscreteUpdate;
  s->runs.resize(m);
  for (int i = 0; i < m; ++i) {
    s->runs[i] = EvaluateLeg(s->legs[i].get(), &s->shared, s->nodes[i]);
    if (s->runs[i] == nullptr)
      return Ending{LimitCycleTermination::kFailure,
                    "FindLimitCycle(): the return map fails at the fixed point: " +
                        s->shared.last_failure};
    summary.leg_times_sec.push_back(s->runs[i]->return_time_sec);
    summary.period_sec += s->runs[i]->return_time_sec;
    for (const EventRecord& e : s->runs[i]->events.records()) summary.events.push_back(e);
    if (!GetEventSequence(s->system, *s->runs[i]).names.empty() ||
        s->runs[i]->num_discrete_updates > 0)
      s->smooth = false;
  }
  summary.is_smooth = s->smooth;
  if (cycle_context != nullptr)
    *cycle_context =
        s->legs[0]->map->from_chart().MakeContext(*s->legs[0]->template_context, s->nodes[0]);
  return std::nullopt;
}

// The section's coordinates return; the whole state must too (an element that is neither a
// coordinate nor rebuilt by the embedding could differ, and then the point is no cycle).
Outcome CheckWholeStateReturns(Search* s) {
  LimitCycleSummary& summary = s->summary;
  const int m = s->num_nodes();
  const double state_tolerance = s->options.state_tolerance_factor * s->options.residual_tolerance;
  for (int i = 0; i < m; ++i) {
    const int next = (i + 1) % m;
    const Leg& to = *s->legs[next];
    const std::unique_ptr<Context> start =
        to.map->from_chart().MakeContext(*to.template_context, s->nodes[next]);
    int reruns = 0;
    summary.state_check = CheckStateReturnOfCycle(*to.map, *start, *s->runs[i]->context,
                                                  *s->runs[next]->context, state_tolerance, &reruns);
    s->shared.simulations += reruns;
    if (summary.state_check.returned) continue;
    const PoincareSection& section = s->node_sections[next];
    return Ending{
        LimitCycleTermination::kStateDoesNotReturn,
        internal::StrCat(
            "FindLimitCycle(): no limit cycle: the section's coordinates return (|P(x) - x| = ",
            FormatNumber(summary.residual_norm), ") but the whole state does not",
            m > 1 ? internal::StrCat(" (leg ", i, " to node ", next, ")") : std::string(), ": ",
            summary.state_check.message, ". Every state element that can differ between points "
            "of ", section.GetDescription(), " must be a coordinate, or be rebuilt "
            "from the coordinates by ",
            section.has_embedding() ? "its embedding (which does not rebuild these)"
                                    : "an embedding (PoincareSection::SetEmbedding())",
            "; an element that does not act on the flow can be left out with "
            "PoincareSection::IgnoreInStateCheck().")};
  }
  return std::nullopt;
}

// The return-map Jacobian at the fixed point (the legs' Jacobians multiplied around the cycle
// from node 0), refined by extrapolation where asked, its multipliers and spectral radius, and
// the error estimates from the coarser Jacobian. A map that is not smooth there has none.
Outcome ReturnMapMultipliers(Search* s) {
  const LimitCycleFinderOptions& options = s->options;
  LimitCycleSummary& summary = s->summary;
  const int m = s->num_nodes();
  const int n = static_cast<int>(s->nodes[0].size());
  Eigen::MatrixXd J = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd J_coarse = Eigen::MatrixXd::Identity(n, n);
  bool estimated = options.extrapolate_jacobian;
  for (int i = 0; i < m; ++i) {
    Leg& leg = *s->legs[i];
    ReturnMapJacobian leg_jacobian;
    if (!JacobianOfLeg(&leg, &s->shared, options.jacobian, s->nodes[i], *s->runs[i],
                       &leg_jacobian))
      return Ending{LimitCycleTermination::kFailure,
                    "FindLimitCycle(): a cycle was found but its Jacobian failed: " +
                        s->shared.last_failure};
    if (!leg_jacobian.event_change.empty() && options.jacobian.require_same_events) {
      summary.event_change = leg_jacobian.event_change;
      return Ending{
          LimitCycleTermination::kNotSmooth,
          internal::StrCat("FindLimitCycle(): a fixed point was found (|P(x) - x| = ",
                           FormatNumber(summary.residual_norm), ", period ",
                           FormatNumber(summary.period_sec), " s) but the return map is not "
                           "smooth there, so it has no multipliers: ", m > 1 ?
                           internal::StrCat("on leg ", i, ", ") : std::string(),
                           leg_jacobian.event_change,
                           " (the perturbed event sequence differs from the nominal one).")};
    }
    if (options.extrapolate_jacobian && leg_jacobian.steps.size() > 0) {
      const int before = leg_jacobian.num_simulations;
      leg_jacobian = ExtrapolateReturnMapJacobian(*leg.map, *leg.template_context, s->nodes[i],
                                                  options.jacobian, *s->runs[i], leg_jacobian);
      s->shared.simulations += leg_jacobian.num_simulations - before;
    }
    estimated = estimated && leg_jacobian.error_estimate >= 0.0;
    J = leg_jacobian.jacobian * J;
    if (estimated) J_coarse = leg_jacobian.coarse_jacobian * J_coarse;
  }
  if (estimated) {
    summary.jacobian_error_estimate = (J - J_coarse).cwiseAbs().maxCoeff();
    summary.multiplier_error_estimate =
        MaxDistanceToNearest(SortedEigenvalues(J), SortedEigenvalues(J_coarse));
  }
  summary.return_map_jacobian = J;
  summary.multipliers = SortedEigenvalues(J);
  summary.spectral_radius = SpectralRadius(summary.multipliers);
  summary.floquet_multipliers = summary.multipliers;
  return std::nullopt;
}

// A smooth orbit's monodromy matrix over one period and its Floquet multipliers, with the
// trivial one (along the flow) apart: the variational equations first, which on a smooth
// orbit are the direct method and whose error does not grow with the matrix's entries as a
// difference of two runs does; central differences if they fail. Without a monodromy matrix
// the Floquet multipliers stay the return map's.
void FloquetMultipliersOfSmoothOrbit(Search* s) {
  LimitCycleSummary& summary = s->summary;
  const Leg& leg = *s->legs[0];
  std::unique_ptr<Context> start = leg.map->from_chart().MakeContext(*leg.template_context,
                                                                     s->nodes[0]);
  ReturnMapJacobianOptions monodromy_options = s->options.jacobian;
  monodromy_options.method = JacobianMethod::kVariational;
  MonodromyMatrix M = CalcMonodromyMatrix(*leg.map, *start, summary.period_sec, monodromy_options);
  s->shared.simulations += M.num_simulations;
  if (!M.succeeded) {
    monodromy_options.method = JacobianMethod::kCentralDifferences;
    M = CalcMonodromyMatrix(*leg.map, *start, summary.period_sec, monodromy_options);
    s->shared.simulations += M.num_simulations;
  }
  if (!M.succeeded) return;
  summary.monodromy_matrix = M.matrix;
  Eigen::VectorXd f;
  s->system.CalcTimeDerivatives(*start, &f);
  const FloquetMultipliers floquet = SplitTrivialMultiplier(M.matrix, f);
  summary.trivial_multiplier = floquet.trivial;
  summary.trivial_multiplier_alignment = floquet.alignment;
  summary.floquet_multipliers = floquet.nontrivial;
}

// A cycle was found: converged, or unstable when only stable cycles are asked for.
Ending Verdict(const Search& s) {
  const LimitCycleFinderOptions& options = s.options;
  const LimitCycleSummary& summary = s.summary;
  if (options.require_stable && !(summary.spectral_radius < 1.0 - options.stability_margin))
    return Ending{LimitCycleTermination::kUnstable,
                  internal::StrCat("FindLimitCycle(): a cycle was found (|P(x) - x| = ",
                                   FormatNumber(summary.residual_norm),
                                   ") but it is unstable: spectral radius ",
                                   FormatNumber(summary.spectral_radius), " >= ",
                                   FormatNumber(1.0 - options.stability_margin),
                                   " (LimitCycleFinderOptions::require_stable is set).")};
  return Ending{LimitCycleTermination::kConvergence,
                internal::StrCat("FindLimitCycle(): converged: |P(x) - x| = ",
                                 FormatNumber(summary.residual_norm), " <= ",
                                 FormatNumber(options.residual_tolerance), ".")};
}

// The search, step by step; the first step that ends it gives the summary's termination.
LimitCycleSummary Find(const System& system, const Context& template_context,
                       const LimitCycleFinderOptions& options,
                       std::unique_ptr<Context>* cycle_context) {
  std::string why;
  POINCARE_THROW_UNLESS(options.IsValid(&why), "FindLimitCycle(): ", why);
  Search s(system, options);
  if (Outcome end = MakeLegs(&s, template_context)) return s.Finish(std::move(*end));
  if (Outcome end = StartAtNodeZero(&s, template_context)) return s.Finish(std::move(*end));
  if (Outcome end = StartTheOtherNodes(&s)) return s.Finish(std::move(*end));
  if (Outcome end = SolveWithCeres(&s)) return s.Finish(std::move(*end));
  if (Outcome end = RejectEquilibrium(&s)) return s.Finish(std::move(*end));
  if (Outcome end = EvaluateCycle(&s, cycle_context)) return s.Finish(std::move(*end));
  if (Outcome end = CheckWholeStateReturns(&s)) return s.Finish(std::move(*end));
  if (options.compute_multipliers) {
    if (Outcome end = ReturnMapMultipliers(&s)) return s.Finish(std::move(*end));
    if (s.smooth && options.compute_monodromy && system.num_continuous_states() > 0)
      FloquetMultipliersOfSmoothOrbit(&s);
  }
  return s.Finish(Verdict(s));
}

}  // namespace

LimitCycleSummary FindLimitCycle(const System& system, const Context& template_context,
                                 const LimitCycleFinderOptions& options,
                                 std::unique_ptr<Context>* cycle_context) {
  if (cycle_context != nullptr) cycle_context->reset();
  try {
    return Find(system, template_context, options, cycle_context);
  } catch (const std::logic_error&) {
    throw;  // the caller's mistake, or a model's: not an outcome of the search
  } catch (const std::exception& e) {
    LimitCycleSummary summary;
    summary.termination_type = LimitCycleTermination::kFailure;
    summary.message = std::string("FindLimitCycle(): unexpected error: ") + e.what();
    return summary;
  }
}

const char* LimitCycleSummary::stability_verdict() const {
  if (is_stable()) return "stable";
  if (std::abs(spectral_radius - 1.0) <= stability_margin)
    return "not asymptotically stable (a multiplier on the unit circle)";
  return "unstable";
}

std::string LimitCycleSummary::BriefReport() const {
  std::ostringstream out;
  out << std::setprecision(6);
  out << "FindLimitCycle: " << to_string(termination_type);
  if (termination_type == LimitCycleTermination::kFailure ||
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
        << stability_verdict();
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
      << "  wall time          " << std::setprecision(4) << wall_time_sec << " s\n"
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
    out << "  spectral radius " << spectral_radius << ": " << stability_verdict()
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
