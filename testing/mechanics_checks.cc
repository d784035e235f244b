#include "poincare/testing/mechanics_checks.h"

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>

#include "poincare/framework/error.h"
#include "poincare/testing/internal/missing_inputs.h"
#include "poincare/testing/internal/report_format.h"

namespace poincare::testing {

using ::testing::AssertionFailure;
using ::testing::AssertionResult;
using ::testing::AssertionSuccess;
using internal::FormatMatrix;
using internal::FormatVector;
using internal::N;
using poincare::internal::StrCat;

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
  internal::FixMissingInputsToZero(system, start.get());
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

}  // namespace poincare::testing
