#pragma once
/// @file
/// The mechanics checks: that a plant claimed conservative conserves the user's energy
/// function over a simulation (impacts included), and that the mass matrix M(q) of a
/// mechanical plant is symmetric and positive definite at random configurations.
///
///   EXPECT_TRUE(CheckEnergyConserved(pendulum, *context, energy));
///   EXPECT_TRUE(CheckMassMatrixSymmetricPositiveDefinite(2, mass_matrix));
///
/// The checks follow the conventions of consistency_checks.h, which includes every family: a
/// failure with the reason, not an exception, when the property does not hold; random
/// points, where a check takes any, from a seeded generator; the cost stated on each check;
/// SI units (energy in the units of the user's energy function).

#include <functional>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "poincare/framework/context.h"
#include "poincare/framework/simulator.h"
#include "poincare/framework/system.h"
#include "poincare/testing/tight_simulator_options.h"

namespace poincare::testing {

/// The total energy of a plant in `context` (kinetic plus potential, in consistent units).
using EnergyFunction = std::function<double(const Context& context)>;

/// Options of CheckEnergyConserved().
struct EnergyCheckOptions {
  double duration_sec = 10.0;
  /// The worst |E(t) - E(0)| / scale over the run must not exceed this.
  double relative_tolerance = 1e-8;
  /// The scale of the relative drift; 0 means |E(0)|, or 1 if E(0) is 0.
  double energy_scale = 0.0;
  SimulatorOptions simulator = TightSimulatorOptions();
};

/// Simulates `system` from `context` with every vector input that has no value fixed to
/// zero (unforced; inputs fixed in `context` keep their values), evaluates `energy` after
/// every accepted step and every event, and checks the worst relative drift.
///
/// Failure, for example:
///   CheckEnergyConserved(): system 'pendulum' does not conserve energy: E went from
///   4.6346 at t = 0 s to 4.2162 at t = 10 s, a relative drift of 0.0903 (scale 4.6346),
///   more than the allowed 1e-08, over 10 s with unconnected inputs at zero (1794 samples).
///   Look for damping, friction, a force term with the wrong sign, or an energy function
///   that misses a term. ...
/// Cost: one simulation over duration_sec, one energy evaluation per step.
::testing::AssertionResult CheckEnergyConserved(const System& system, const Context& context,
                                                const EnergyFunction& energy,
                                                const EnergyCheckOptions& options = {});

/// The mass matrix M(q) of a mechanical plant at generalized positions q.
/// @param[out] mass_matrix resized by the callee to nq x nq.
using MassMatrixFunction =
    std::function<void(const Eigen::VectorXd& q, Eigen::MatrixXd* mass_matrix)>;

/// Options of CheckMassMatrixSymmetricPositiveDefinite().
struct MassMatrixCheckOptions {
  int num_samples = 20;
  /// q is uniform in [q_lower, q_upper] elementwise; empty means [-pi, pi] (rad).
  Eigen::VectorXd q_lower;
  Eigen::VectorXd q_upper;
  /// |M(i, j) - M(j, i)| <= symmetry_tolerance * max |M|.
  double symmetry_tolerance = 1e-12;
  /// The smallest eigenvalue must exceed this times the largest.
  double min_eigenvalue_ratio = 1e-12;
  unsigned seed = 5489u;
};

/// Checks that M(q) is nq x nq, finite, symmetric and positive definite at random q.
///
/// Failure, for example:
///   CheckMassMatrixSymmetricPositiveDefinite(): M(q) is not positive definite at sample 2,
///   q = [-1.2053, 0.2967]: its smallest eigenvalue is -0.5523 (eigenvalues [-0.5523,
///   6.4649]; it must exceed 1e-12 times the largest). M = [4.91262, 2.91262; 2.91262, 1].
///   Look for a negative or missing mass or inertia, or a wrong sign in a coupling term.
/// Cost: num_samples evaluations of M(q) and as many nq x nq symmetric eigensolves.
::testing::AssertionResult CheckMassMatrixSymmetricPositiveDefinite(
    int num_positions, const MassMatrixFunction& mass_matrix,
    const MassMatrixCheckOptions& options = {});

}  // namespace poincare::testing
