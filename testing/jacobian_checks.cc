#include "poincare/testing/jacobian_checks.h"

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/framework/system_names.h"
#include "poincare/testing/internal/central_differences.h"
#include "poincare/testing/internal/named_items.h"
#include "poincare/testing/internal/random_sampler.h"
#include "poincare/testing/internal/report_format.h"

namespace poincare::testing {

using ::testing::AssertionFailure;
using ::testing::AssertionResult;
using ::testing::AssertionSuccess;
using internal::FormatMatrix;
using internal::N;
using poincare::internal::StrCat;

namespace {

std::string DescribeInputElement(const InputPort& port, int j) {
  const std::string element = port.element_names().empty()
                                  ? StrCat(port.get_name(), "[", j, "]")
                                  : JoinSystemPath(port.get_name(), port.element_names()[j]);
  return StrCat("u[", j, "] ('", element, "')");
}

// The arguments every Jacobian check takes: a context of `system`, valid options and a
// Jacobian function that is not empty.
void ValidateJacobianCheck(const System& system, const Context& context, bool has_jacobian,
                           const JacobianCheckOptions& options, const char* function) {
  system.ValidateContext(context, function);
  POINCARE_THROW_UNLESS(options.relative_step > 0.0 && options.absolute_tolerance >= 0.0 &&
                            options.relative_tolerance >= 0.0 &&
                            options.num_random_points >= 0 && options.state_perturbation >= 0.0,
                        function, ": invalid options: need relative_step > 0, tolerances >= 0, "
                        "num_random_points >= 0 and state_perturbation >= 0.");
  POINCARE_THROW_UNLESS(has_jacobian, function, ": the Jacobian function is empty.");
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

// The shared body of the Jacobian checks. For each point p (0: the given context),
// `make_point` prepares a context, `variables` reads the differentiated variables from it,
// `f` evaluates the function at given variables, `analytic` computes the user's Jacobian.
struct JacobianProblem {
  const char* function;
  std::string what;  // "the state Jacobian df/dx"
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
               " s, x = ", internal::FormatVector(point->CopyContinuousStateVector()), ")");
    if (analytic.rows() != problem.rows || analytic.cols() != z.size())
      return AssertionFailure() << problem.function << ": " << problem.what << " of system '"
                                << system.GetPathName() << "' is " << analytic.rows() << " x "
                                << analytic.cols() << " at " << location << ", expected "
                                << problem.rows << " x " << z.size() << ".";
    try {
      const Context& c = *point;
      numeric = internal::CentralDifferences(
          [&](const Eigen::VectorXd& v) { return problem.f(c, v); }, z, options.relative_step,
          problem.rows);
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
  auto sampler = std::make_shared<internal::Sampler>(options.seed);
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

// A problem whose variables are the continuous state, at `context` and perturbed states:
// rows named `row_prefix`[i], columns `column_prefix`[j]. The caller sets f and analytic.
JacobianProblem StateProblem(const System& system, const Context& context,
                             const JacobianCheckOptions& options, const char* function,
                             std::string what, const char* row_prefix,
                             const char* column_prefix) {
  JacobianProblem problem;
  problem.function = function;
  problem.what = std::move(what);
  problem.row_names = StateNames(system, row_prefix);
  problem.col_names = StateNames(system, column_prefix);
  problem.rows = system.num_continuous_states();
  problem.make_point = PerturbedPoints(context, options, false, -1);
  problem.variables = [](const Context& c) { return c.CopyContinuousStateVector(); };
  return problem;
}

// The time derivatives at a copy of `context` changed by `change`.
Eigen::VectorXd DerivativesAt(const System& system, const Context& context,
                              const std::function<void(Context*)>& change) {
  std::unique_ptr<Context> work = context.Clone();
  change(work.get());
  Eigen::VectorXd xdot;
  system.CalcTimeDerivatives(*work, &xdot);
  return xdot;
}

}  // namespace

AssertionResult CheckStateJacobian(const System& system, const Context& context,
                                   const StateJacobianFunction& jacobian,
                                   const JacobianCheckOptions& options) {
  const char* function = "CheckStateJacobian()";
  ValidateJacobianCheck(system, context, static_cast<bool>(jacobian), options, function);
  JacobianProblem problem = StateProblem(system, context, options, function,
                                         "the state Jacobian df/dx", "xdot", "x");
  problem.f = [&system](const Context& c, const Eigen::VectorXd& x) {
    return DerivativesAt(system, c, [&x](Context* work) { work->SetContinuousStateVector(x); });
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
  ValidateJacobianCheck(system, context, static_cast<bool>(jacobian), options, function);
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
    return DerivativesAt(system, c,
                         [index, &u](Context* work) { work->FixInputPortValue(index, u); });
  };
  problem.analytic = jacobian;
  return RunJacobianCheck(system, problem, options);
}

AssertionResult CheckResetJacobian(const System& system, const Context& context,
                                   std::string_view guard, const ResetJacobianFunction& jacobian,
                                   const JacobianCheckOptions& options) {
  const char* function = "CheckResetJacobian()";
  ValidateJacobianCheck(system, context, static_cast<bool>(jacobian), options, function);
  const internal::NamedItem item =
      internal::FindItem(system, internal::ItemKind::kGuard, guard, function);
  const Guard& g = context.get_leaf_context(item.leaf).get_leaf_system().get_guard(item.index);
  POINCARE_THROW_UNLESS(g.has_reset(), function, ": ", g.GetDescription(),
                        " has no reset (it is a witness), so it has no reset Jacobian.");
  JacobianProblem problem =
      StateProblem(system, context, options, function,
                   StrCat("the Jacobian of the reset of ", g.GetDescription()), "x+", "x-");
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
  ValidateJacobianCheck(system, context, static_cast<bool>(jacobian), options, function);
  POINCARE_THROW_UNLESS(duration_sec > 0.0 && std::isfinite(duration_sec), function,
                        ": duration_sec must be finite and > 0; it is ", duration_sec, ".");
  JacobianProblem problem =
      StateProblem(system, context, options, function,
                   StrCat("the flow Jacobian dx(t0 + ", N(duration_sec), " s)/dx(t0)"),
                   "x(t0+T)", "x(t0)");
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

}  // namespace poincare::testing
