#include "poincare/testing/periodic_orbit_checks.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/testing/internal/central_differences.h"
#include "poincare/testing/internal/named_items.h"
#include "poincare/testing/internal/report_format.h"
#include "poincare/testing/matchers.h"

namespace poincare::testing {

using ::testing::AssertionFailure;
using ::testing::AssertionResult;
using ::testing::AssertionSuccess;
using internal::FormatVector;
using internal::N;
using poincare::internal::StrCat;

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
      out.jacobian =
          internal::CentralDifferences([&map](const Eigen::VectorXd& z) { return map(z); },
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
    failure << ". The Jacobian by central differences is "
            << internal::FormatMatrix(out.jacobian) << ".";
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
