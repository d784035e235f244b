#include "poincare/testing/consistency_checks.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/testing/internal/central_differences.h"
#include "poincare/testing/internal/missing_inputs.h"
#include "poincare/testing/internal/named_items.h"
#include "poincare/testing/internal/random_sampler.h"
#include "poincare/testing/internal/report_format.h"
#include "poincare/testing/matchers.h"

namespace poincare::testing {

using ::testing::AssertionFailure;
using ::testing::AssertionResult;
using ::testing::AssertionSuccess;
using internal::CentralDifferences;
using internal::FixMissingInputsToZero;
using internal::FormatMatrix;
using internal::FormatNames;
using internal::FormatVector;
using internal::N;
using internal::Sampler;
using poincare::internal::StrCat;

namespace {

// True if the two values differ: by more than `tolerance`, or, for tolerance 0, in any
// bit (NaN equals NaN).
bool Differs(double a, double b, double tolerance) {
  if (std::isnan(a) && std::isnan(b)) return false;
  if (tolerance == 0.0) return std::bit_cast<std::uint64_t>(a) != std::bit_cast<std::uint64_t>(b);
  return !(std::abs(a - b) <= tolerance);
}

std::string DescribeInputElement(const InputPort& port, int j) {
  const std::string element = port.element_names().empty()
                                  ? StrCat(port.get_name(), "[", j, "]")
                                  : StrCat(port.get_name(), "/", port.element_names()[j]);
  return StrCat("u[", j, "] ('", element, "')");
}

}  // namespace

SimulatorOptions TightSimulatorOptions() {
  SimulatorOptions options;
  options.integrator.relative_tolerance = 1e-12;
  options.integrator.absolute_tolerance = 1e-12;
  return options;
}

// =======================================================================================
// Direct feedthrough.

AssertionResult CheckDirectFeedthrough(const System& system,
                                       const FeedthroughCheckOptions& options) {
  const std::unique_ptr<Context> context = system.CreateDefaultContext();
  return CheckDirectFeedthrough(system, *context, options);
}

AssertionResult CheckDirectFeedthrough(const System& system, const Context& context,
                                       const FeedthroughCheckOptions& options) {
  const char* function = "CheckDirectFeedthrough()";
  system.ValidateContext(context, function);
  POINCARE_THROW_UNLESS(options.num_samples >= 1 && options.input_scale > 0.0 &&
                            options.tolerance >= 0.0 && options.state_perturbation >= 0.0,
                        function, ": invalid options: need num_samples >= 1, input_scale > 0, "
                        "tolerance >= 0 and state_perturbation >= 0; they are ",
                        options.num_samples, ", ", options.input_scale, ", ", options.tolerance,
                        " and ", options.state_perturbation, ".");
  std::vector<int> inputs, outputs;
  for (int i = 0; i < system.num_input_ports(); ++i)
    if (system.get_input_port(i).get_data_type() == PortDataType::kVector) inputs.push_back(i);
  for (int j = 0; j < system.num_output_ports(); ++j)
    if (system.get_output_port(j).get_data_type() == PortDataType::kVector) outputs.push_back(j);
  const std::string where = StrCat("system '", system.GetPathName(), "'");
  if (inputs.empty() || outputs.empty())
    return AssertionSuccess() << function << ": " << where << " has no vector "
                              << (inputs.empty() ? "input" : "output")
                              << " ports; there is nothing to check.";

  std::unique_ptr<Context> base = context.Clone();
  FixMissingInputsToZero(system, base.get());
  Sampler sampler(options.seed);
  const int num_in = system.num_input_ports();
  const int num_out = system.num_output_ports();
  std::vector<std::vector<char>> changed(num_in, std::vector<char>(num_out, 0));
  std::vector<std::vector<char>> reported(num_in, std::vector<char>(num_out, 0));
  std::vector<std::string> violations;
  auto eval_fresh = [&](const Context& c, int j) -> Eigen::VectorXd {
    const std::unique_ptr<Context> fresh = c.Clone();
    return system.get_output_port(j).Eval(*fresh);
  };
  int sample = 0;
  try {
    for (sample = 0; sample < options.num_samples; ++sample) {
      std::unique_ptr<Context> point = base->Clone();
      if (sample > 0 && point->num_continuous_states() > 0)
        point->SetContinuousStateVector(
            point->CopyContinuousStateVector() +
            sampler.Vector(point->num_continuous_states(), options.state_perturbation));
      for (int i : inputs)
        point->FixInputPortValue(i, sampler.Vector(system.get_input_port(i).size(),
                                                   options.input_scale));
      std::vector<Eigen::VectorXd> y0(num_out);
      for (int j : outputs) y0[j] = eval_fresh(*point, j);
      for (int i : inputs) {
        const InputPort& in = system.get_input_port(i);
        std::unique_ptr<Context> moved = point->Clone();
        const Eigen::VectorXd u0 = in.Eval(*point);
        const Eigen::VectorXd u1 = sampler.Vector(in.size(), options.input_scale);
        moved->FixInputPortValue(i, u1);
        for (int j : outputs) {
          const Eigen::VectorXd y1 = eval_fresh(*moved, j);
          double largest = 0.0;
          int largest_k = -1;
          for (Eigen::Index k = 0; k < y1.size(); ++k)
            if (Differs(y0[j][k], y1[k], options.tolerance)) {
              const double d = std::abs(y1[k] - y0[j][k]);
              if (largest_k < 0 || !(d <= largest)) {
                largest = d;
                largest_k = static_cast<int>(k);
              }
            }
          if (largest_k < 0) continue;
          changed[i][j] = 1;
          if (system.HasDirectFeedthrough(i, j) || reported[i][j]) continue;
          reported[i][j] = 1;
          const OutputPort& out = system.get_output_port(j);
          violations.push_back(StrCat(
              where, " declares that output port '", out.get_name(),
              "' has no direct feedthrough from input port '", in.get_name(), "', but ",
              out.get_name(), " changed when only ", in.get_name(), " changed: at sample ",
              sample, " of ", options.num_samples, " (t = ", N(point->get_time()), " s), ",
              in.get_name(), " went from ", FormatVector(u0), " to ", FormatVector(u1),
              " and ", out.get_name(), " from ", FormatVector(y0[j]), " to ", FormatVector(y1),
              " (largest change ", N(largest), " in element ", largest_k, "; tolerance ",
              N(options.tolerance), ")."));
        }
      }
    }
  } catch (const std::exception& e) {
    return AssertionFailure() << function << ": evaluating the outputs of " << where
                              << " at sample " << sample << " threw: " << e.what();
  }
  std::vector<std::string> unused;
  int pairs = 0;
  for (int i : inputs)
    for (int j : outputs) {
      ++pairs;
      if (system.HasDirectFeedthrough(i, j) && !changed[i][j])
        unused.push_back(StrCat("output port '", system.get_output_port(j).get_name(),
                                "' declares direct feedthrough from input port '",
                                system.get_input_port(i).get_name(), "' but did not change in ",
                                options.num_samples, " samples"));
    }
  if (!violations.empty()) {
    AssertionResult failure = AssertionFailure();
    failure << function << ": " << violations[0];
    for (size_t k = 1; k < violations.size(); ++k) failure << "\nAlso: " << violations[k];
    failure << "\nA context caches such an output without watching the input, so it goes "
               "stale when the input changes, and DiagramBuilder::Build() cannot see an "
               "algebraic loop through it. Fix: add the input to the output's prerequisites "
               "(Prerequisites::Of({...}).AndInput(index)), or declare it with "
               "Prerequisites::All().";
    return failure;
  }
  AssertionResult success = AssertionSuccess();
  success << function << ": " << where << ": " << pairs
          << " input/output pairs behave as declared at " << options.num_samples
          << " samples.";
  for (const std::string& u : unused)
    success << "\nInformation: " << u
            << "; declaring it without feedthrough would break fewer algebraic loops, if it "
               "truly does not read the input.";
  return success;
}

// =======================================================================================
// Jacobians.

namespace {

void ValidateJacobianOptions(const JacobianCheckOptions& options, const char* function) {
  POINCARE_THROW_UNLESS(options.relative_step > 0.0 && options.absolute_tolerance >= 0.0 &&
                            options.relative_tolerance >= 0.0 &&
                            options.num_random_points >= 0 && options.state_perturbation >= 0.0,
                        function, ": invalid options: need relative_step > 0, tolerances >= 0, "
                        "num_random_points >= 0 and state_perturbation >= 0.");
}

struct JacobianComparison {
  bool agrees = true;
  Eigen::Index row = 0, col = 0;
  double analytic = 0.0, numeric = 0.0, allowed = 0.0;
};

JacobianComparison CompareJacobians(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& numeric,
                                    const JacobianCheckOptions& options) {
  JacobianComparison result;
  double worst = -std::numeric_limits<double>::infinity();
  for (Eigen::Index r = 0; r < analytic.rows(); ++r)
    for (Eigen::Index c = 0; c < analytic.cols(); ++c) {
      const double allowed =
          options.absolute_tolerance + options.relative_tolerance * std::abs(numeric(r, c));
      const double d = std::abs(analytic(r, c) - numeric(r, c));
      const double excess = std::isnan(d) ? std::numeric_limits<double>::infinity() : d - allowed;
      if (excess > worst) {
        worst = excess;
        result.row = r;
        result.col = c;
        result.analytic = analytic(r, c);
        result.numeric = numeric(r, c);
        result.allowed = allowed;
      }
    }
  result.agrees = !(worst > 0.0);
  return result;
}

// The shared body of the Jacobian checks. For each point p (0: the given context), `set_up`
// prepares a context, `variables` reads the differentiated variables from it, `f` evaluates
// the function at given variables, `analytic` computes the user's Jacobian.
struct JacobianProblem {
  const char* function;
  std::string what;  // "the state Jacobian df/dx"
  std::string of;    // "xdot"
  std::vector<std::string> row_names, col_names;
  std::function<std::unique_ptr<Context>(int point)> make_point;
  std::function<Eigen::VectorXd(const Context&)> variables;
  std::function<Eigen::VectorXd(const Context&, const Eigen::VectorXd&)> f;
  std::function<void(const Context&, Eigen::MatrixXd*)> analytic;
  int rows = 0;
};

AssertionResult RunJacobianCheck(const System& system, const JacobianProblem& problem,
                                 const JacobianCheckOptions& options) {
  const int num_points = 1 + options.num_random_points;
  for (int p = 0; p < num_points; ++p) {
    std::unique_ptr<Context> point;
    Eigen::VectorXd z;
    Eigen::MatrixXd analytic, numeric;
    const std::string at =
        p == 0 ? std::string("point 0 (the given context") : StrCat("random point ", p, " (");
    try {
      point = problem.make_point(p);
      z = problem.variables(*point);
      analytic = Eigen::MatrixXd::Zero(problem.rows, z.size());
      problem.analytic(*point, &analytic);
    } catch (const std::exception& e) {
      return AssertionFailure() << problem.function << ": computing " << problem.what
                                << " of system '" << system.GetPathName() << "' at " << at
                                << ") threw: " << e.what();
    }
    const std::string location =
        StrCat(at, p == 0 ? "; " : "", "t = ", N(point->get_time()),
               " s, x = ", FormatVector(point->CopyContinuousStateVector()), ")");
    if (analytic.rows() != problem.rows || analytic.cols() != z.size())
      return AssertionFailure() << problem.function << ": " << problem.what << " of system '"
                                << system.GetPathName() << "' is " << analytic.rows() << " x "
                                << analytic.cols() << " at " << location << ", expected "
                                << problem.rows << " x " << z.size() << ".";
    try {
      const Context& c = *point;
      numeric = CentralDifferences([&](const Eigen::VectorXd& v) { return problem.f(c, v); }, z,
                                   options.relative_step, problem.rows);
    } catch (const std::exception& e) {
      return AssertionFailure() << problem.function << ": the central differences for "
                                << problem.what << " of system '" << system.GetPathName()
                                << "' at " << location << " failed: " << e.what();
    }
    const JacobianComparison cmp = CompareJacobians(analytic, numeric, options);
    if (!cmp.agrees) {
      return AssertionFailure()
             << problem.function << ": " << problem.what << " of system '"
             << system.GetPathName() << "' disagrees with central differences at " << location
             << ": worst element (" << cmp.row << ", " << cmp.col << "), d " << problem.row_names[cmp.row]
             << " / d " << problem.col_names[cmp.col] << ", is " << N(cmp.analytic)
             << " analytic vs " << N(cmp.numeric) << " numeric: |difference| "
             << N(std::abs(cmp.analytic - cmp.numeric)) << " exceeds the allowed " << N(cmp.allowed)
             << " (absolute_tolerance + relative_tolerance * |numeric|).\nAnalytic: "
             << FormatMatrix(analytic) << "\nNumeric:  " << FormatMatrix(numeric)
             << "\nCheck the sign and the index of that term, and that the Jacobian is taken at "
                "the context's own state and inputs.";
    }
  }
  return AssertionSuccess() << problem.function << ": " << problem.what << " of system '"
                            << system.GetPathName() << "' agrees with central differences at "
                            << num_points << " points.";
}

std::vector<std::string> StateNames(const System& system, const char* prefix) {
  std::vector<std::string> names = internal::ContinuousStateNames(system);
  for (int i = 0; i < static_cast<int>(names.size()); ++i)
    names[i] = StrCat(prefix, "[", i, "] ('", names[i], "')");
  return names;
}

std::function<std::unique_ptr<Context>(int)> PerturbedPoints(const Context& context,
                                                             const JacobianCheckOptions& options,
                                                             bool perturb_inputs, int input) {
  auto sampler = std::make_shared<Sampler>(options.seed);
  return [&context, &options, sampler, perturb_inputs, input](int p) {
    std::unique_ptr<Context> point = context.Clone();
    if (p == 0) return point;
    const int n = point->num_continuous_states();
    if (n > 0)
      point->SetContinuousStateVector(point->CopyContinuousStateVector() +
                                      sampler->Vector(n, options.state_perturbation));
    if (perturb_inputs) {
      const InputPort& port = context.get_system().get_input_port(input);
      const Eigen::VectorXd u = port.Eval(context);
      point->FixInputPortValue(input,
                               u + sampler->Vector(static_cast<int>(u.size()),
                                                   options.state_perturbation));
    }
    return point;
  };
}

}  // namespace

AssertionResult CheckStateJacobian(const System& system, const Context& context,
                                   const StateJacobianFunction& jacobian,
                                   const JacobianCheckOptions& options) {
  const char* function = "CheckStateJacobian()";
  system.ValidateContext(context, function);
  ValidateJacobianOptions(options, function);
  POINCARE_THROW_UNLESS(static_cast<bool>(jacobian), function, ": the Jacobian function is empty.");
  const int n = system.num_continuous_states();
  JacobianProblem problem;
  problem.function = function;
  problem.what = "the state Jacobian df/dx";
  problem.row_names = StateNames(system, "xdot");
  problem.col_names = StateNames(system, "x");
  problem.rows = n;
  problem.make_point = PerturbedPoints(context, options, false, -1);
  problem.variables = [](const Context& c) { return c.CopyContinuousStateVector(); };
  problem.f = [&system](const Context& c, const Eigen::VectorXd& x) {
    std::unique_ptr<Context> work = c.Clone();
    work->SetContinuousStateVector(x);
    Eigen::VectorXd xdot;
    system.CalcTimeDerivatives(*work, &xdot);
    return xdot;
  };
  problem.analytic = jacobian;
  return RunJacobianCheck(system, problem, options);
}

AssertionResult CheckStateJacobian(const System& system, const Context& context,
                                   const JacobianCheckOptions& options) {
  const auto* provider = dynamic_cast<const ProvidesStateJacobian*>(&system);
  if (provider == nullptr)
    return AssertionFailure()
           << "CheckStateJacobian(): system '" << system.GetPathName()
           << "' does not derive from poincare::testing::ProvidesStateJacobian, so it provides "
              "no Jacobian to check; derive from it and override CalcStateJacobian(), or pass "
              "the Jacobian as a function.";
  return CheckStateJacobian(
      system, context,
      [provider](const Context& c, Eigen::MatrixXd* j) { provider->CalcStateJacobian(c, j); },
      options);
}

AssertionResult CheckInputJacobian(const System& system, const Context& context,
                                   std::string_view input_port,
                                   const InputJacobianFunction& jacobian,
                                   const JacobianCheckOptions& options) {
  const char* function = "CheckInputJacobian()";
  system.ValidateContext(context, function);
  ValidateJacobianOptions(options, function);
  POINCARE_THROW_UNLESS(static_cast<bool>(jacobian), function, ": the Jacobian function is empty.");
  const InputPort& port = system.GetInputPort(input_port);
  POINCARE_THROW_UNLESS(port.get_data_type() == PortDataType::kVector, function, ": ",
                        port.GetDescription(), " is abstract; only vector inputs have a Jacobian.");
  POINCARE_THROW_UNLESS(port.HasValue(context), function, ": ", port.GetDescription(),
                        " has no value in the context; fix it with FixInputPortValue() first.");
  const int index = port.get_index();
  JacobianProblem problem;
  problem.function = function;
  problem.what = StrCat("the input Jacobian df/du for input port '", port.get_name(), "'");
  problem.row_names = StateNames(system, "xdot");
  for (int j = 0; j < port.size(); ++j) problem.col_names.push_back(DescribeInputElement(port, j));
  problem.rows = system.num_continuous_states();
  problem.make_point = PerturbedPoints(context, options, true, index);
  problem.variables = [&port](const Context& c) { return Eigen::VectorXd(port.Eval(c)); };
  problem.f = [&system, index](const Context& c, const Eigen::VectorXd& u) {
    std::unique_ptr<Context> work = c.Clone();
    work->FixInputPortValue(index, u);
    Eigen::VectorXd xdot;
    system.CalcTimeDerivatives(*work, &xdot);
    return xdot;
  };
  problem.analytic = jacobian;
  return RunJacobianCheck(system, problem, options);
}

AssertionResult CheckResetJacobian(const System& system, const Context& context,
                                   std::string_view guard, const ResetJacobianFunction& jacobian,
                                   const JacobianCheckOptions& options) {
  const char* function = "CheckResetJacobian()";
  system.ValidateContext(context, function);
  ValidateJacobianOptions(options, function);
  POINCARE_THROW_UNLESS(static_cast<bool>(jacobian), function, ": the Jacobian function is empty.");
  const internal::NamedItem item =
      internal::FindItem(system, internal::ItemKind::kGuard, guard, function);
  const Guard& g = context.get_leaf_context(item.leaf).get_leaf_system().get_guard(item.index);
  POINCARE_THROW_UNLESS(g.has_reset(), function, ": ", g.GetDescription(),
                        " has no reset (it is a witness), so it has no reset Jacobian.");
  JacobianProblem problem;
  problem.function = function;
  problem.what = StrCat("the Jacobian of the reset of ", g.GetDescription());
  problem.row_names = StateNames(system, "x+");
  problem.col_names = StateNames(system, "x-");
  problem.rows = system.num_continuous_states();
  problem.make_point = PerturbedPoints(context, options, false, -1);
  problem.variables = [](const Context& c) { return c.CopyContinuousStateVector(); };
  const int leaf = item.leaf;
  problem.f = [&g, leaf](const Context& c, const Eigen::VectorXd& x) {
    std::unique_ptr<Context> work = c.Clone();
    work->SetContinuousStateVector(x);
    g.ApplyReset(&work->GetMutableLeafContext(leaf));
    return work->CopyContinuousStateVector();
  };
  problem.analytic = jacobian;
  return RunJacobianCheck(system, problem, options);
}

AssertionResult CheckFlowJacobian(const System& system, const Context& context,
                                  double duration_sec, const FlowJacobianFunction& jacobian,
                                  const JacobianCheckOptions& options) {
  const char* function = "CheckFlowJacobian()";
  system.ValidateContext(context, function);
  ValidateJacobianOptions(options, function);
  POINCARE_THROW_UNLESS(static_cast<bool>(jacobian), function, ": the Jacobian function is empty.");
  POINCARE_THROW_UNLESS(duration_sec > 0.0 && std::isfinite(duration_sec), function,
                        ": duration_sec must be finite and > 0; it is ", duration_sec, ".");
  JacobianProblem problem;
  problem.function = function;
  problem.what = StrCat("the flow Jacobian dx(t0 + ", N(duration_sec), " s)/dx(t0)");
  problem.row_names = StateNames(system, "x(t0+T)");
  problem.col_names = StateNames(system, "x(t0)");
  problem.rows = system.num_continuous_states();
  problem.make_point = PerturbedPoints(context, options, false, -1);
  problem.variables = [](const Context& c) { return c.CopyContinuousStateVector(); };
  auto nominal_events = std::make_shared<int>(-1);
  problem.f = [&system, &options, duration_sec, nominal_events](const Context& c,
                                                                const Eigen::VectorXd& x) {
    std::unique_ptr<Context> work = c.Clone();
    work->SetContinuousStateVector(x);
    const double t0 = work->get_time();
    Simulator simulator(system, std::move(work), options.simulator);
    const SimulatorStatus status = simulator.AdvanceTo(t0 + duration_sec);
    POINCARE_THROW_UNLESS(status.succeeded(), "a perturbed simulation stopped: ",
                          status.FormatMessage());
    const int events = simulator.get_event_log().size();
    if (*nominal_events < 0) *nominal_events = events;
    POINCARE_THROW_UNLESS(events == *nominal_events, "the number of events changed from ",
                          *nominal_events, " to ", events, " under a perturbation of the start; "
                          "choose a duration that does not end near an event.");
    return simulator.get_context().CopyContinuousStateVector();
  };
  problem.analytic = [&jacobian, duration_sec, nominal_events](const Context& c,
                                                               Eigen::MatrixXd* j) {
    *nominal_events = -1;
    jacobian(c, duration_sec, j);
  };
  return RunJacobianCheck(system, problem, options);
}

// =======================================================================================
// Guard resets.

namespace {

void ValidateGuardOptions(const GuardResetCheckOptions& options, const char* function) {
  std::string why;
  POINCARE_THROW_UNLESS(options.simulator.IsValid(&why), function, ": invalid options: ", why);
  POINCARE_THROW_UNLESS(options.max_time_sec > 0.0 && options.retrigger_window_sec >= 0.0 &&
                            options.crossing_tolerance >= 0.0,
                        function, ": invalid options: need max_time_sec > 0, "
                        "retrigger_window_sec >= 0 and crossing_tolerance >= 0.");
}

const Guard& ResolveResetGuard(const System& system, std::string_view guard, const char* function,
                               internal::NamedItem* item) {
  *item = internal::FindItem(system, internal::ItemKind::kGuard, guard, function);
  std::vector<const LeafSystem*> leaves;
  system.GetLeafSystems(&leaves);
  const Guard& g = leaves[item->leaf]->get_guard(item->index);
  POINCARE_THROW_UNLESS(g.has_reset(), function, ": ", g.GetDescription(),
                        " has no reset (it is a witness); there is no reset to check.");
  return g;
}

// The sign of g on the side a crossing comes from: +1, -1, or 0 if it cannot be told.
int PreCrossingSign(const System& system, const Context& crossing, const Guard& guard, int leaf) {
  if (guard.get_direction() == CrossingDirection::kFalling) return +1;
  if (guard.get_direction() == CrossingDirection::kRising) return -1;
  // Step back along the flow: g(x - delta f(x), t - delta).
  Eigen::VectorXd xdot;
  system.CalcTimeDerivatives(crossing, &xdot);
  for (double delta : {1e-6, 1e-4, 1e-2}) {
    std::unique_ptr<Context> back = crossing.Clone();
    back->SetTime(crossing.get_time() - delta);
    back->SetContinuousStateVector(crossing.CopyContinuousStateVector() - delta * xdot);
    const double g = guard.Evaluate(back->get_leaf_context(leaf));
    if (g > 0.0) return +1;
    if (g < 0.0) return -1;
  }
  return 0;
}

enum class GuardCheckOutcome { kPassed, kFailed, kDidNotCross };

GuardCheckOutcome CheckResetAt(const System& system, const Context& crossing,
                               const Guard& guard, const internal::NamedItem& item,
                               const GuardResetCheckOptions& options, const char* function,
                               bool from_simulation, std::string* message) {
  const std::string where = guard.GetDescription();
  const double g_before = guard.Evaluate(crossing.get_leaf_context(item.leaf));
  if (!from_simulation && !(std::abs(g_before) <= options.crossing_tolerance)) {
    *message = StrCat(function, ": the given context is not at a crossing of ", where,
                      ": g = ", N(g_before), " but a crossing needs |g| <= crossing_tolerance = ",
                      N(options.crossing_tolerance), ". Give a context on the guard's surface, "
                      "or use CheckGuardReset() to find the crossing by simulation.");
    return GuardCheckOutcome::kFailed;
  }
  const int pre = PreCrossingSign(system, crossing, guard, item.leaf);
  if (pre == 0) {
    *message = StrCat(function, ": cannot tell which side of ", where,
                      " (direction both) the flow comes from at t = ", N(crossing.get_time()),
                      " s: g does not change along the flow there. Check the reset at a "
                      "transversal crossing.");
    return GuardCheckOutcome::kFailed;
  }
  std::unique_ptr<Context> after = crossing.Clone();
  guard.ApplyReset(&after->GetMutableLeafContext(item.leaf));
  const double g_after = guard.Evaluate(after->get_leaf_context(item.leaf));
  const double band = options.simulator.guard_rearm_band;
  const std::string side = StrCat(to_string(guard.get_direction()),
                                  " guard: the pre-crossing side is g ", pre > 0 ? "> 0" : "< 0");
  const std::string values = StrCat("g = ", N(g_after), " after the reset, ", N(g_before),
                                    " before it, at t = ", N(crossing.get_time()), " s");
  if (pre * g_after > 0.0 && std::abs(g_after) <= band) {
    *message = StrCat(
        function, ": the reset of ", where, " lands on the pre-crossing side of the guard within "
        "the re-arm band: ", values, " (", side, "; SimulatorOptions::guard_rearm_band = ",
        N(band), "). The simulator disarms the guard until |g| > ", N(band),
        ", so a crossing that follows at once is missed. State before the reset: ",
        FormatVector(crossing.CopyContinuousStateVector()), ", after: ",
        FormatVector(after->CopyContinuousStateVector()),
        ". Fix: make the reset land on the surface or the far side (g ", pre > 0 ? "<=" : ">=",
        " 0), or clearly outside the band.");
    return GuardCheckOutcome::kFailed;
  }
  if (options.retrigger_window_sec > 0.0) {
    Simulator simulator(system, after->Clone(), options.simulator);
    simulator.StopAtGuard(item.full_name, 1, true);
    const SimulatorStatus status =
        simulator.AdvanceTo(after->get_time() + options.retrigger_window_sec);
    if (status.reason() == SimulatorStatus::Reason::kReachedGuard) {
      *message = StrCat(
          function, ": ", where, " fires again ", N(status.time_sec() - after->get_time()),
          " s after its reset, within the re-trigger window of ", N(options.retrigger_window_sec),
          " s: ", values, " (", side, "); the state after the reset, ",
          FormatVector(after->CopyContinuousStateVector()),
          ", flows straight back across the surface. Fix: the reset must send the state away "
          "from the surface (for an impact, reverse the normal velocity).");
      return GuardCheckOutcome::kFailed;
    }
    if (!status.succeeded()) {
      *message = StrCat(function, ": the simulation after the reset of ", where,
                        " stopped: ", status.FormatMessage());
      return GuardCheckOutcome::kFailed;
    }
  }
  *message = StrCat(function, ": the reset of ", where, " is consistent: ", values, " (", side,
                    ").");
  return GuardCheckOutcome::kPassed;
}

GuardCheckOutcome SimulateAndCheckReset(const System& system, const Context& context,
                                        const Guard& guard, const internal::NamedItem& item,
                                        const GuardResetCheckOptions& options,
                                        const char* function, std::string* message) {
  Simulator simulator(system, context.Clone(), options.simulator);
  simulator.StopAtGuard(item.full_name, 1, /*apply_reset=*/false);
  const SimulatorStatus status = simulator.AdvanceTo(context.get_time() + options.max_time_sec);
  if (status.reason() != SimulatorStatus::Reason::kReachedGuard) {
    *message = StrCat(function, ": ", guard.GetDescription(), " did not cross within ",
                      N(options.max_time_sec), " s of t = ", N(context.get_time()),
                      " s, so its reset was not checked (the run: ", status.FormatMessage(),
                      "). Start from a context from which it crosses, raise max_time_sec, or "
                      "give the crossing to CheckGuardResetAtCrossing().");
    return status.succeeded() ? GuardCheckOutcome::kDidNotCross : GuardCheckOutcome::kFailed;
  }
  return CheckResetAt(system, simulator.get_context(), guard, item, options, function, true,
                      message);
}

}  // namespace

AssertionResult CheckGuardReset(const System& system, const Context& context,
                                std::string_view guard, const GuardResetCheckOptions& options) {
  const char* function = "CheckGuardReset()";
  system.ValidateContext(context, function);
  ValidateGuardOptions(options, function);
  internal::NamedItem item;
  const Guard& g = ResolveResetGuard(system, guard, function, &item);
  std::string message;
  GuardCheckOutcome outcome;
  try {
    outcome = SimulateAndCheckReset(system, context, g, item, options, function, &message);
  } catch (const std::exception& e) {
    return AssertionFailure() << function << ": checking " << g.GetDescription()
                              << " threw: " << e.what();
  }
  if (outcome == GuardCheckOutcome::kPassed) return AssertionSuccess() << message;
  return AssertionFailure() << message;
}

AssertionResult CheckGuardResetAtCrossing(const System& system, const Context& crossing,
                                          std::string_view guard,
                                          const GuardResetCheckOptions& options) {
  const char* function = "CheckGuardResetAtCrossing()";
  system.ValidateContext(crossing, function);
  ValidateGuardOptions(options, function);
  internal::NamedItem item;
  const Guard& g = ResolveResetGuard(system, guard, function, &item);
  std::string message;
  GuardCheckOutcome outcome;
  try {
    outcome = CheckResetAt(system, crossing, g, item, options, function, false, &message);
  } catch (const std::exception& e) {
    return AssertionFailure() << function << ": checking " << g.GetDescription()
                              << " threw: " << e.what();
  }
  if (outcome == GuardCheckOutcome::kPassed) return AssertionSuccess() << message;
  return AssertionFailure() << message;
}

AssertionResult CheckAllGuardResets(const System& system, const Context& context,
                                    const GuardResetCheckOptions& options) {
  const char* function = "CheckAllGuardResets()";
  system.ValidateContext(context, function);
  ValidateGuardOptions(options, function);
  std::vector<const LeafSystem*> leaves;
  system.GetLeafSystems(&leaves);
  std::vector<std::string> failures, passed, not_crossed;
  for (const internal::NamedItem& item : internal::ListItems(system, internal::ItemKind::kGuard)) {
    const Guard& g = leaves[item.leaf]->get_guard(item.index);
    if (!g.has_reset()) continue;
    std::string message;
    GuardCheckOutcome outcome;
    try {
      outcome = SimulateAndCheckReset(system, context, g, item, options, function, &message);
    } catch (const std::exception& e) {
      outcome = GuardCheckOutcome::kFailed;
      message = StrCat(function, ": checking ", g.GetDescription(), " threw: ", e.what());
    }
    if (outcome == GuardCheckOutcome::kFailed) failures.push_back(message);
    if (outcome == GuardCheckOutcome::kPassed) passed.push_back(item.full_name);
    if (outcome == GuardCheckOutcome::kDidNotCross) not_crossed.push_back(item.full_name);
  }
  if (!failures.empty()) {
    AssertionResult failure = AssertionFailure();
    for (size_t k = 0; k < failures.size(); ++k) failure << (k > 0 ? "\n" : "") << failures[k];
    return failure;
  }
  AssertionResult success = AssertionSuccess();
  success << function << ": system '" << system.GetPathName() << "': the resets of "
          << FormatNames(passed) << " are consistent.";
  if (!not_crossed.empty())
    success << "\nInformation: " << FormatNames(not_crossed) << " did not cross within "
            << N(options.max_time_sec) << " s and were not checked.";
  return success;
}

// =======================================================================================
// Mechanics.

AssertionResult CheckEnergyConserved(const System& system, const Context& context,
                                     const EnergyFunction& energy,
                                     const EnergyCheckOptions& options) {
  const char* function = "CheckEnergyConserved()";
  system.ValidateContext(context, function);
  POINCARE_THROW_UNLESS(static_cast<bool>(energy), function, ": the energy function is empty.");
  std::string why;
  POINCARE_THROW_UNLESS(options.simulator.IsValid(&why), function, ": invalid options: ", why);
  POINCARE_THROW_UNLESS(options.duration_sec > 0.0 && options.relative_tolerance >= 0.0 &&
                            options.energy_scale >= 0.0,
                        function, ": invalid options: need duration_sec > 0, "
                        "relative_tolerance >= 0 and energy_scale >= 0.");
  const std::string where = StrCat("system '", system.GetPathName(), "'");
  std::unique_ptr<Context> start = context.Clone();
  FixMissingInputsToZero(system, start.get());
  const double t0 = start->get_time();
  double e0 = 0.0;
  try {
    e0 = energy(*start);
  } catch (const std::exception& e) {
    return AssertionFailure() << function << ": the energy function threw at the start: "
                              << e.what();
  }
  const double scale =
      options.energy_scale > 0.0 ? options.energy_scale : (e0 != 0.0 ? std::abs(e0) : 1.0);
  double worst = 0.0, worst_time = t0, worst_energy = e0;
  long long samples = 0;
  SimulatorStatus status;
  try {
    Simulator simulator(system, std::move(start), options.simulator);
    simulator.set_stop_predicate([&](const Context& c) {
      const double e = energy(c);
      const double drift = std::abs(e - e0) / scale;
      ++samples;
      if (!(drift <= worst)) {
        worst = drift;
        worst_time = c.get_time();
        worst_energy = e;
      }
      return false;
    });
    status = simulator.AdvanceTo(t0 + options.duration_sec);
  } catch (const std::exception& e) {
    return AssertionFailure() << function << ": simulating " << where << " threw: " << e.what();
  }
  if (!status.succeeded())
    return AssertionFailure() << function << ": the simulation of " << where
                              << " stopped before the end: " << status.FormatMessage();
  const std::string summary =
      StrCat("E went from ", N(e0), " at t = ", N(t0), " s to ", N(worst_energy), " at t = ",
             N(worst_time), " s, a relative drift of ", N(worst), " (scale ", N(scale), ")");
  if (!(worst <= options.relative_tolerance))
    return AssertionFailure()
           << function << ": " << where << " does not conserve energy: " << summary
           << ", more than the allowed " << N(options.relative_tolerance) << ", over "
           << N(options.duration_sec) << " s with unconnected inputs at zero (" << samples
           << " samples). Look for damping, friction, a force term with the wrong sign, or an "
              "energy function that misses a term. If the drift is small and shrinks with the "
              "integrator tolerances, it is the integrator's; tighten them or loosen "
              "relative_tolerance.";
  return AssertionSuccess() << function << ": " << where << " conserves energy: " << summary
                            << ", within " << N(options.relative_tolerance) << " over "
                            << N(options.duration_sec) << " s (" << samples << " samples).";
}

AssertionResult CheckMassMatrixSymmetricPositiveDefinite(int num_positions,
                                                         const MassMatrixFunction& mass_matrix,
                                                         const MassMatrixCheckOptions& options) {
  const char* function = "CheckMassMatrixSymmetricPositiveDefinite()";
  POINCARE_THROW_UNLESS(num_positions >= 1, function, ": num_positions must be >= 1; it is ",
                        num_positions, ".");
  POINCARE_THROW_UNLESS(static_cast<bool>(mass_matrix), function,
                        ": the mass-matrix function is empty.");
  POINCARE_THROW_UNLESS(options.num_samples >= 1, function, ": num_samples must be >= 1.");
  const Eigen::VectorXd lower = options.q_lower.size() > 0
                                    ? options.q_lower
                                    : Eigen::VectorXd::Constant(num_positions, -std::numbers::pi);
  const Eigen::VectorXd upper = options.q_upper.size() > 0
                                    ? options.q_upper
                                    : Eigen::VectorXd::Constant(num_positions, std::numbers::pi);
  POINCARE_THROW_UNLESS(lower.size() == num_positions && upper.size() == num_positions, function,
                        ": q_lower and q_upper must have size ", num_positions, "; they have ",
                        lower.size(), " and ", upper.size(), ".");
  std::mt19937 engine(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int s = 0; s < options.num_samples; ++s) {
    Eigen::VectorXd q(num_positions);
    for (int i = 0; i < num_positions; ++i) q[i] = lower[i] + (upper[i] - lower[i]) * unit(engine);
    const std::string at = StrCat("at sample ", s, ", q = ", FormatVector(q));
    Eigen::MatrixXd m;
    try {
      mass_matrix(q, &m);
    } catch (const std::exception& e) {
      return AssertionFailure() << function << ": M(q) threw " << at << ": " << e.what();
    }
    if (m.rows() != num_positions || m.cols() != num_positions)
      return AssertionFailure() << function << ": M(q) is " << m.rows() << " x " << m.cols()
                                << " " << at << ", expected " << num_positions << " x "
                                << num_positions << ".";
    if (!m.allFinite())
      return AssertionFailure() << function << ": M(q) is not finite " << at << ": "
                                << FormatMatrix(m) << ".";
    const double max_abs = m.cwiseAbs().maxCoeff();
    const Eigen::MatrixXd asymmetry = (m - m.transpose()).cwiseAbs();
    Eigen::Index r = 0, c = 0;
    const double worst = asymmetry.maxCoeff(&r, &c);
    if (r > c) std::swap(r, c);
    if (worst > options.symmetry_tolerance * max_abs)
      return AssertionFailure()
             << function << ": M(q) is not symmetric " << at << ": |M(" << r << ", " << c
             << ") - M(" << c << ", " << r << ")| = " << N(worst) << " exceeds "
             << N(options.symmetry_tolerance) << " * max|M| = "
             << N(options.symmetry_tolerance * max_abs) << ". M = " << FormatMatrix(m)
             << ". A mass matrix is symmetric by construction (M = sum J^T m J); look for a "
                "coupling term added to one side only.";
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (m + m.transpose()),
                                                               Eigen::EigenvaluesOnly);
    const Eigen::VectorXd lambda = eigen.eigenvalues();
    const double largest = lambda.cwiseAbs().maxCoeff();
    if (!(lambda.minCoeff() > options.min_eigenvalue_ratio * largest))
      return AssertionFailure()
             << function << ": M(q) is not positive definite " << at
             << ": its smallest eigenvalue is " << N(lambda.minCoeff()) << " (eigenvalues "
             << FormatVector(lambda) << "; it must exceed " << N(options.min_eigenvalue_ratio)
             << " times the largest). M = " << FormatMatrix(m)
             << ". Look for a negative or missing mass or inertia, or a wrong sign in a "
                "coupling term.";
  }
  return AssertionSuccess() << function << ": M(q) is " << num_positions << " x "
                            << num_positions << ", symmetric and positive definite at "
                            << options.num_samples << " random q.";
}

// =======================================================================================
// Determinism.

namespace {

struct RunRecord {
  SimulatorStatus status;
  double time = 0.0;
  Eigen::VectorXd x;
  std::vector<std::vector<Eigen::VectorXd>> discrete;
  EventLog events;
};

std::string FirstDifference(const System& system, const RunRecord& a, const RunRecord& b) {
  auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  auto vector_difference = [&](const Eigen::VectorXd& va, const Eigen::VectorXd& vb,
                               const std::vector<std::string>& names, const std::string& what,
                               std::string* out) {
    if (va.size() != vb.size()) {
      *out = StrCat(what, " has size ", va.size(), " in one run and ", vb.size(), " in the other");
      return true;
    }
    for (Eigen::Index i = 0; i < va.size(); ++i)
      if (bits(va[i]) != bits(vb[i])) {
        *out = StrCat(what, " element ", i,
                      i < static_cast<Eigen::Index>(names.size()) ? " ('" + names[i] + "')" : "",
                      " is ", N(va[i]), " in run A and ", N(vb[i]), " in run B (",
                      va[i] == vb[i] ? "equal values, different bits" : "bits differ", ")");
        return true;
      }
    return false;
  };
  const std::vector<std::string> names = internal::ContinuousStateNames(system);
  std::string d;
  if (a.status.reason() != b.status.reason())
    return StrCat("the runs ended differently: '", a.status.FormatMessage(), "' in run A and '",
                  b.status.FormatMessage(), "' in run B");
  if (bits(a.time) != bits(b.time))
    return StrCat("the final time is ", N(a.time), " s in run A and ", N(b.time), " s in run B");
  const int na = a.events.size(), nb = b.events.size();
  for (int k = 0; k < std::min(na, nb); ++k) {
    const EventRecord& ea = a.events[k];
    const EventRecord& eb = b.events[k];
    const std::string event = StrCat("event ", k, " (guard '", ea.guard_name, "' of '",
                                     ea.system_path, "' at t = ", N(ea.time_sec), " s)");
    if (ea.guard_name != eb.guard_name || ea.system_path != eb.system_path)
      return StrCat(event, " is guard '", eb.guard_name, "' of '", eb.system_path, "' in run B");
    if (bits(ea.time_sec) != bits(eb.time_sec))
      return StrCat(event, " happens at t = ", N(eb.time_sec), " s in run B");
    if (vector_difference(ea.state_before, eb.state_before, names,
                          event + ": the state before the reset,", &d))
      return d;
    if (vector_difference(ea.state_after, eb.state_after, names,
                          event + ": the state after the reset,", &d))
      return d;
  }
  if (na != nb) return StrCat("run A has ", na, " events and run B has ", nb);
  if (vector_difference(a.x, b.x, names, "the final continuous state", &d)) return d;
  for (size_t k = 0; k < a.discrete.size(); ++k)
    for (size_t g = 0; g < a.discrete[k].size(); ++g)
      if (vector_difference(a.discrete[k][g], b.discrete[k][g], {},
                            StrCat("discrete-state group ", g, " of leaf ", k, ","), &d))
        return d;
  return "";
}

}  // namespace

namespace {
// One simulation from a copy of `context`, its caching on or off.
RunRecord RecordRun(const System& system, const Context& context, double duration_sec,
                    const SimulatorOptions& options, bool caching, bool plan = true) {
  RunRecord record;
  std::unique_ptr<Context> copy = context.Clone();
  copy->set_caching_enabled(caching);
  copy->set_evaluation_plan_enabled(plan);
  Simulator simulator(system, std::move(copy), options);
  record.status = simulator.AdvanceTo(context.get_time() + duration_sec);
  const Context& end = simulator.get_context();
  record.time = end.get_time();
  record.x = end.CopyContinuousStateVector();
  for (int k = 0; k < end.num_leaf_contexts(); ++k)
    record.discrete.push_back(end.get_leaf_context(k).get_discrete_state_groups());
  record.events = simulator.get_event_log();
  return record;
}
}  // namespace

AssertionResult CheckSimulationDeterministic(const System& system, const Context& context,
                                             const DeterminismCheckOptions& options) {
  const char* function = "CheckSimulationDeterministic()";
  system.ValidateContext(context, function);
  std::string why;
  POINCARE_THROW_UNLESS(options.simulator.IsValid(&why), function, ": invalid options: ", why);
  POINCARE_THROW_UNLESS(options.num_runs >= 2 && options.duration_sec >= 0.0, function,
                        ": invalid options: need num_runs >= 2 and duration_sec >= 0; they are ",
                        options.num_runs, " and ", options.duration_sec, ".");
  const std::string where = StrCat("system '", system.GetPathName(), "'");
  std::vector<RunRecord> runs;
  for (int r = 0; r < options.num_runs; ++r) {
    try {
      runs.push_back(RecordRun(system, context, options.duration_sec, options.simulator,
                               context.is_caching_enabled()));
    } catch (const std::exception& e) {
      return AssertionFailure() << function << ": run " << r + 1 << " of " << where
                                << " threw: " << e.what();
    }
  }
  for (int r = 1; r < options.num_runs; ++r) {
    const std::string difference = FirstDifference(system, runs[0], runs[r]);
    if (!difference.empty())
      return AssertionFailure()
             << function << ": runs 1 (A) and " << r + 1 << " (B) of " << where
             << " from one context differ over " << N(options.duration_sec) << " s: "
             << difference
             << ". Look for global or static variables, caches kept in mutable members of the "
                "system, random numbers not seeded from the context, or reads of the wall "
                "clock: every value a system reads must come from its context.";
  }
  return AssertionSuccess() << function << ": " << options.num_runs << " runs of " << where
                            << " agree bit for bit over " << N(options.duration_sec) << " s ("
                            << runs[0].events.size() << " events; "
                            << runs[0].status.FormatMessage() << ")";
}

AssertionResult CheckSameResultsWithoutCaching(const System& system, const Context& context,
                                               const CachingCheckOptions& options) {
  const char* function = "CheckSameResultsWithoutCaching()";
  system.ValidateContext(context, function);
  std::string why;
  POINCARE_THROW_UNLESS(options.simulator.IsValid(&why), function, ": invalid options: ", why);
  POINCARE_THROW_UNLESS(options.duration_sec >= 0.0, function,
                        ": invalid options: need duration_sec >= 0; it is ",
                        options.duration_sec, ".");
  const std::string where = StrCat("system '", system.GetPathName(), "'");
  // A: caching on; B: caching off; C: caching on, the diagram's evaluation plan off.
  RunRecord runs[3];
  const char* const run_names[3] = {"with caching", "without caching",
                                    "without the evaluation plan"};
  for (int r = 0; r < 3; ++r) {
    try {
      runs[r] = RecordRun(system, context, options.duration_sec, options.simulator, r != 1,
                          r != 2);
    } catch (const std::exception& e) {
      return AssertionFailure() << function << ": the run " << run_names[r] << " of " << where
                                << " threw: " << e.what();
    }
  }
  const std::string difference = FirstDifference(system, runs[0], runs[1]);
  if (!difference.empty())
    return AssertionFailure()
           << function << ": " << where << " with caching (A) and without (B) differs over "
           << N(options.duration_sec) << " s: " << difference
           << ". Some cached value is read stale: check that the prerequisites of every "
              "output and cache entry include everything its calculation reads.";
  const std::string plan_difference = FirstDifference(system, runs[0], runs[2]);
  if (!plan_difference.empty())
    return AssertionFailure()
           << function << ": " << where << " with the evaluation plan (A) and without (B) "
           << "differs over " << N(options.duration_sec) << " s: " << plan_difference
           << ". A kernel computes something other than what its system computes on demand.";
  return AssertionSuccess() << function << ": " << where
                            << " agrees bit for bit with and without caching (and without the "
                               "evaluation plan) over "
                            << N(options.duration_sec) << " s (" << runs[0].events.size()
                            << " events; " << runs[0].status.FormatMessage() << ")";
}

// =======================================================================================
// Periodic orbits.

double ReturnMapEstimate::spectral_radius() const {
  double rho = 0.0;
  for (Eigen::Index i = 0; i < multipliers.size(); ++i) rho = std::max(rho, std::abs(multipliers[i]));
  return rho;
}

namespace {

struct ReturnMap {
  const System* system;
  const Context* claimed;
  const PeriodicOrbitClaim* claim;
  const PeriodicOrbitCheckOptions* options;
  std::string slot_name;  // the name given to StopAtGuard()
  const Guard* guard = nullptr;  // null for a section function
  int leaf = -1;
  int n = 0;  // continuous states

  int size() const { return n + (options->time_period_sec > 0.0 ? 1 : 0); }

  Eigen::VectorXd Start() const {
    Eigen::VectorXd z(size());
    z.head(n) = claimed->CopyContinuousStateVector();
    if (size() > n) z[n] = claimed->get_time();
    return z;
  }

  // P(z); the return time in *return_time_sec. Throws with the reason on a failed run.
  Eigen::VectorXd operator()(const Eigen::VectorXd& z, double* return_time_sec = nullptr) const {
    std::unique_ptr<Context> context = claimed->Clone();
    context->SetContinuousStateVector(z.head(n));
    const double t0 = size() > n ? z[n] : claimed->get_time();
    context->SetTime(t0);
    if (!options->apply_reset && guard != nullptr)
      guard->ApplyReset(&context->GetMutableLeafContext(leaf));
    Simulator simulator(*system, std::move(context), options->simulator);
    if (claim->section_function)
      simulator.AddWitness(claim->guard, claim->section_direction, claim->section_function);
    simulator.StopAtGuard(slot_name, 1, true);
    SimulatorStatus status = simulator.AdvanceTo(t0 + options->start_crossing_window_sec);
    POINCARE_THROW_UNLESS(status.succeeded(), "the run from ", FormatVector(z),
                          " stopped: ", status.FormatMessage());
    simulator.StopAtGuard(slot_name, claim->crossings, options->apply_reset);
    status = simulator.AdvanceTo(t0 + options->max_time_sec);
    POINCARE_THROW_UNLESS(status.reason() == SimulatorStatus::Reason::kReachedGuard,
                          "the run from ", FormatVector(z), " did not reach crossing ",
                          claim->crossings, " of '", slot_name, "' within max_time_sec = ",
                          N(options->max_time_sec), " s: ", status.FormatMessage());
    const Context& end = simulator.get_context();
    Eigen::VectorXd out(size());
    out.head(n) = end.CopyContinuousStateVector();
    const double elapsed = end.get_time() - t0;
    if (size() > n) {
      const double period = options->time_period_sec;
      out[n] = end.get_time() - std::round(elapsed / period) * period;
    }
    if (return_time_sec != nullptr) *return_time_sec = elapsed;
    return out;
  }
};

std::string FormatComplexVector(const Eigen::VectorXcd& v) {
  return internal::FormatComplexList(internal::ToComplexList(v));
}

}  // namespace

AssertionResult CheckPeriodicOrbit(const System& system, const Context& claimed,
                                   const PeriodicOrbitClaim& claim,
                                   const PeriodicOrbitCheckOptions& options,
                                   ReturnMapEstimate* estimate) {
  const char* function = "CheckPeriodicOrbit()";
  system.ValidateContext(claimed, function);
  std::string why;
  POINCARE_THROW_UNLESS(options.simulator.IsValid(&why), function, ": invalid options: ", why);
  POINCARE_THROW_UNLESS(claim.crossings >= 1, function, ": claim.crossings must be >= 1; it is ",
                        claim.crossings, ".");
  POINCARE_THROW_UNLESS(options.time_period_sec >= 0.0 && options.relative_step > 0.0 &&
                            options.max_time_sec > 0.0 && options.start_crossing_window_sec >= 0.0,
                        function, ": invalid options: need time_period_sec >= 0, relative_step "
                        "> 0, max_time_sec > 0 and start_crossing_window_sec >= 0.");
  ReturnMap map{&system, &claimed, &claim, &options, claim.guard};
  map.n = system.num_continuous_states();
  if (!claim.section_function) {
    const internal::NamedItem item =
        internal::FindItem(system, internal::ItemKind::kGuard, claim.guard, function);
    std::vector<const LeafSystem*> leaves;
    system.GetLeafSystems(&leaves);
    map.guard = &leaves[item.leaf]->get_guard(item.index);
    map.leaf = item.leaf;
    map.slot_name = item.full_name;
  }
  const std::string where = StrCat("system '", system.GetPathName(), "'");
  const std::string section = StrCat("crossing ", claim.crossings, " of ",
                                     claim.section_function ? "the section '" : "guard '",
                                     map.slot_name, "'");
  ReturnMapEstimate local;
  ReturnMapEstimate& out = estimate != nullptr ? *estimate : local;
  out = ReturnMapEstimate{};
  out.start = map.Start();
  std::vector<std::string> coordinate_names = internal::ContinuousStateNames(system);
  if (map.size() > map.n) coordinate_names.push_back("time modulo the period");
  try {
    out.end = map(out.start, &out.return_time_sec);
  } catch (const std::exception& e) {
    return AssertionFailure() << function << ": the return map of " << where << " to "
                              << section << " could not be evaluated at the claimed point: "
                              << e.what();
  }
  const Eigen::VectorXd residual = out.end - out.start;
  Eigen::Index worst = 0;
  const double residual_norm = residual.size() > 0 ? residual.cwiseAbs().maxCoeff(&worst) : 0.0;
  if (!(residual_norm <= options.fixed_point_tolerance)) {
    return AssertionFailure()
           << function << ": the claimed point of " << where
           << " is not a fixed point of its return map to " << section
           << ": max |P(x*) - x*| = " << N(residual_norm) << " exceeds "
           << N(options.fixed_point_tolerance) << " (worst element " << worst << ", '"
           << coordinate_names[worst] << "': " << N(out.end[worst]) << " after the return vs "
           << N(out.start[worst]) << " claimed; the return took " << N(out.return_time_sec)
           << " s). x* = " << FormatVector(out.start) << ", P(x*) = " << FormatVector(out.end)
           << ". If the point is right, the orbit may have another period (try crossings = "
           << claim.crossings + 1 << ") or the point may be on the other side of the reset "
              "(apply_reset). The multipliers were not checked.";
  }
  std::vector<std::string> problems;
  if (claim.expected_period_sec >= 0.0 &&
      !(std::abs(out.return_time_sec - claim.expected_period_sec) <= options.period_tolerance_sec))
    problems.push_back(StrCat("the return took ", N(out.return_time_sec), " s, not the claimed ",
                              N(claim.expected_period_sec), " s (difference ",
                              N(out.return_time_sec - claim.expected_period_sec),
                              ", tolerance ", N(options.period_tolerance_sec), " s)"));
  const bool want_jacobian = claim.expected_multipliers.size() > 0 || estimate != nullptr;
  if (want_jacobian) {
    try {
      out.jacobian = CentralDifferences([&map](const Eigen::VectorXd& z) { return map(z); },
                                        out.start, options.relative_step, map.size());
    } catch (const std::exception& e) {
      return AssertionFailure() << function << ": the Jacobian of the return map of " << where
                                << " to " << section << " could not be computed: " << e.what()
                                << ". Reduce relative_step, or move the point away from a "
                                   "grazing or simultaneous event.";
    }
    const Eigen::EigenSolver<Eigen::MatrixXd> eigen(out.jacobian, false);
    std::vector<std::complex<double>> mu(eigen.eigenvalues().data(),
                                         eigen.eigenvalues().data() + eigen.eigenvalues().size());
    std::stable_sort(mu.begin(), mu.end(), [](const std::complex<double>& a,
                                              const std::complex<double>& b) {
      return std::abs(a) > std::abs(b);
    });
    out.multipliers = Eigen::Map<Eigen::VectorXcd>(mu.data(), static_cast<Eigen::Index>(mu.size()));
  }
  if (claim.expected_multipliers.size() > 0) {
    const std::vector<std::complex<double>> computed = internal::ToComplexList(out.multipliers);
    const std::vector<std::complex<double>> expected =
        internal::ToComplexList(claim.expected_multipliers);
    if (expected.size() > computed.size()) {
      problems.push_back(StrCat("there are ", expected.size(), " expected multipliers but the map has only ",
                                computed.size(), " coordinates"));
    } else {
      const std::vector<int> match = internal::MatchNearest(computed, expected);
      std::vector<char> used(computed.size(), 0);
      for (size_t i = 0; i < expected.size(); ++i) {
        used[match[i]] = 1;
        const double d = std::abs(computed[match[i]] - expected[i]);
        if (!(d <= options.multiplier_tolerance))
          problems.push_back(StrCat(
              "the multipliers ", FormatComplexVector(out.multipliers),
              " do not match the expected ", FormatComplexVector(claim.expected_multipliers),
              " within ", N(options.multiplier_tolerance), ": expected ",
              internal::FormatComplexList({expected[i]}), " is best paired with ",
              internal::FormatComplexList({computed[match[i]]}), " (distance ", N(d), ")"));
      }
      for (size_t k = 0; k < computed.size(); ++k)
        if (!used[k] && !(std::abs(computed[k]) <= options.trivial_multiplier_tolerance))
          problems.push_back(StrCat(
              "the computed multiplier ", internal::FormatComplexList({computed[k]}),
              " is neither expected nor trivial (|mu| <= ",
              N(options.trivial_multiplier_tolerance), "); all computed: ",
              FormatComplexVector(out.multipliers)));
    }
  }
  if (!problems.empty()) {
    AssertionResult failure = AssertionFailure();
    failure << function << ": the claimed orbit of " << where << " (x* = "
            << FormatVector(out.start) << ", " << section << ") is a fixed point (residual "
            << N(residual_norm) << ") but ";
    for (size_t k = 0; k < problems.size(); ++k) failure << (k > 0 ? "; and " : "") << problems[k];
    failure << ". The Jacobian by central differences is " << FormatMatrix(out.jacobian) << ".";
    return failure;
  }
  AssertionResult success = AssertionSuccess();
  success << function << ": " << where << " returns to x* = " << FormatVector(out.start)
          << " at " << section << " after " << N(out.return_time_sec) << " s (residual "
          << N(residual_norm) << ")";
  if (out.multipliers.size() > 0)
    success << "; multipliers " << FormatComplexVector(out.multipliers);
  return success << ".";
}

}  // namespace poincare::testing
