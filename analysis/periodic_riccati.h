#pragma once
/// @file
/// PeriodicRiccati: the periodic solution P(t) = P(t + T) of the Riccati differential
/// equation of a transverse linearization (the second seed's (2.51)-(2.53)), its LQR gains
/// K(t) (2.52), and the monodromy and multipliers of the closed-loop linear system.
///
/// The problem. Along a TransverseLinearization, x' = A(t) x + B(t) v with the jumps
/// x+ = eta x- of a hybrid motion. For weights Q = Q^T >= 0 (G of (2.51)), R = R^T > 0
/// (Gamma) and a cross term N (g), the cost-to-go of the infinite-horizon problem
///     min int (x^T Q x + 2 x^T N v + v^T R v) dt
/// is x^T P(t) x with P the T-periodic solution of
///     -P' = A^T P + P A + Q - (P B + N) R^-1 (P B + N)^T                          (2.51)
/// on each arc, and P- = eta^T P+ eta at each jump (no control acts during a jump). The gain
/// is K = -R^-1 (B^T P + N^T) (2.52), v = K x. (2.51) is printed with the boundary condition
/// P(T) = Q of a finite-horizon problem; the periodic solution is that problem's limit as the
/// horizon grows, and it is the one that stabilizes the periodic system.
///
/// The method. Let Psi(P_T) be P(0) obtained by integrating (2.51) backward over one period
/// from P(T) = P_T (a "sweep"; the reduced dynamics are integrated alongside, so the nominal
/// is exact to the integrator's tolerance). The periodic solution is the fixed point
/// Psi(P_T) = P_T.
///  - kBackwardSweeps iterates P_T <- Psi(P_T) (the finite-horizon problem with a growing
///    horizon); the error contracts by about rho^2 per sweep, rho the spectral radius of the
///    closed-loop monodromy.
///  - kNewton (the default) starts with sweeps_before_newton sweeps, then takes Newton steps
///    on Psi(P_T) - P_T = 0. The derivative of Psi is dPsi[D] = Phi^T D Phi, Phi = Phi(T, 0) the
///    closed-loop transition of the sweep (the Riccati flow linearizes to the closed-loop
///    Lyapunov flow), so a step solves the Stein equation D - Phi^T D Phi = Psi(P_T) - P_T
///    (by Kronecker products, (2n-1)^2 unknowns). Convergence is quadratic; a step that would
///    leave P_T not positive definite is replaced by a sweep.
/// Converged when |Psi(P_T) - P_T|_F <= tolerance |P_T|_F. The summary reports the residual
/// of every iteration, the symmetry and the eigenvalue range of P over the samples, the
/// closed-loop monodromy Phi(T, 0) of the last sweep and its eigenvalues (the multipliers).
///
/// Failures are summary values, never exceptions: invalid weights, a sweep whose integration
/// fails (P blows up: no stabilizing solution from this start), a singular Stein equation.
///
/// Cost: one sweep integrates 2 (2n-1)^2 + 2 equations over a period, each evaluation one
/// TransverseLinearization::CalcCoefficients().
/// Units: SI; P has the units that make x^T P x a cost.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/analysis/transverse_linearization.h"
#include "poincare/framework/integrator.h"

namespace poincare {

/// How PeriodicRiccati finds the fixed point (see the file comment).
enum class PeriodicRiccatiMethod {
  kBackwardSweeps,  ///< P_T <- Psi(P_T) until periodic.
  kNewton,          ///< A few sweeps, then Newton steps on Psi(P_T) = P_T.
};

/// How the solve ended; each value says whether the solution is usable.
enum class PeriodicRiccatiTermination {
  /// |P(0) - P(T)|_F <= tolerance |P(T)|_F: P, K and the multipliers are usable.
  kConvergence,
  /// max_iterations reached first: P is the last sweep's, periodic only to the residual
  /// reported.
  kNoConvergence,
  /// A sweep failed (P not finite) or the Newton system was singular; nothing is usable.
  kFailure,
};

/// "CONVERGENCE", "NO_CONVERGENCE", "FAILURE".
const char* to_string(PeriodicRiccatiTermination termination);

struct PeriodicRiccatiOptions {
  // --- The cost (2.53) -------------------------------------------------------------------
  /// Q (G of (2.51)), (2n-1) x (2n-1), symmetric positive semidefinite. Required.
  Eigen::MatrixXd state_weight;
  /// R (Gamma), (n-1) x (n-1), symmetric positive definite. Required.
  Eigen::MatrixXd input_weight;
  /// N (g), (2n-1) x (n-1); empty means zero.
  Eigen::MatrixXd cross_weight;

  // --- The iteration ---------------------------------------------------------------------
  PeriodicRiccatiMethod method = PeriodicRiccatiMethod::kNewton;
  /// P(T) of the first sweep; empty: state_weight plus the identity (positive definite).
  Eigen::MatrixXd initial_guess;
  /// At most this many sweeps, >= 1.
  int max_iterations = 200;
  /// kNewton: plain sweeps before the first Newton step, >= 0.
  int sweeps_before_newton = 2;
  /// Converged when |Psi(P_T) - P_T|_F <= tolerance |P_T|_F.
  double tolerance = 1e-11;
  /// The integrator's tolerances for the sweeps.
  IntegratorOptions integrator{.relative_tolerance = 1e-12, .absolute_tolerance = 1e-12};
  /// Samples of P per arc kept for interpolation (cubic Hermite with P'); 0: the
  /// linearization's samples_per_phase.
  int samples_per_phase = 0;

  /// True if the options are usable for a linearization with x of dim d and v of dim m;
  /// otherwise says why in `why`.
  bool IsValid(int d, int m, std::string* why) const;
};

struct PeriodicRiccatiSummary {
  PeriodicRiccatiTermination termination_type = PeriodicRiccatiTermination::kFailure;
  std::string message = "PeriodicRiccati was not solved.";
  /// termination_type == kConvergence.
  bool converged = false;
  PeriodicRiccatiMethod method = PeriodicRiccatiMethod::kNewton;

  // --- Convergence -----------------------------------------------------------------------
  /// Sweeps run (every iteration is one sweep), of which Newton steps.
  int num_iterations = -1;
  int num_newton_steps = -1;
  /// |Psi(P_T) - P_T|_F / |P_T|_F of every sweep, in order; the last is the final residual.
  std::vector<double> residual_history;
  /// The final |P(0) - P(T)|_F / |P(T)|_F.
  double periodicity_error = -1.0;
  double wall_time_sec = -1.0;

  // --- P along the orbit (the last sweep's samples) --------------------------------------
  /// max over the samples of |P - P^T|_F / |P|_F.
  double symmetry_error = -1.0;
  /// The smallest and largest eigenvalue of P over the samples, and where the smallest is.
  double min_eigenvalue = -1.0;
  double max_eigenvalue = -1.0;
  int min_eigenvalue_phase = -1;
  double min_eigenvalue_time_in_phase_sec = -1.0;
  /// min_eigenvalue > 0.
  bool is_positive_definite = false;
  /// P(0) (the start of phase 0).
  Eigen::MatrixXd cost_to_go_at_start;

  // --- The closed loop -------------------------------------------------------------------
  /// Phi(T, 0) of x' = (A + B K) x with the jumps, from the last sweep.
  Eigen::MatrixXd monodromy_matrix;
  /// Its eigenvalues, largest magnitude first, and the largest magnitude.
  Eigen::VectorXcd multipliers;
  double spectral_radius = -1.0;

  /// converged and spectral_radius < 1.
  bool is_stable() const { return converged && spectral_radius >= 0.0 && spectral_radius < 1.0; }
  /// One line: termination, iterations, periodicity, definiteness, multipliers, verdict.
  std::string BriefReport() const;
  /// Everything: the residual history, P(0), the monodromy and the multipliers.
  std::string FullReport() const;
};

/// The periodic Riccati solution along a TransverseLinearization (see the file comment).
/// The solve runs in the constructor; the result is immutable. Keeps a reference to the
/// linearization, which must outlive it.
class PeriodicRiccati {
 public:
  /// Solves (2.51) for its periodic solution. A solve that fails is a summary that says why
  /// (PeriodicRiccatiSummary).
  /// @throws std::exception if the options are invalid for this linearization
  ///         (PeriodicRiccatiOptions::IsValid(): weights of the wrong size, not symmetric...).
  PeriodicRiccati(const TransverseLinearization& linearization, PeriodicRiccatiOptions options);
  PeriodicRiccati(const PeriodicRiccati&) = delete;
  PeriodicRiccati& operator=(const PeriodicRiccati&) = delete;

  const PeriodicRiccatiSummary& summary() const { return summary_; }
  const PeriodicRiccatiOptions& options() const { return options_; }
  const TransverseLinearization& linearization() const { return *linearization_; }

  /// P at time t [s] of arc `phase` (cubic Hermite in the samples and P'), symmetric.
  /// @throws std::exception if the solve produced no samples or the phase does not exist.
  Eigen::MatrixXd CalcCostToGo(int phase, double time_in_phase_sec) const;
  /// P at time t [s] from the start of phase 0 (TransverseLinearization::LocateTime()).
  Eigen::MatrixXd CalcCostToGoAt(double t_sec) const;
  /// K = -R^-1 (B^T P + N^T) (2.52) at time t of arc `phase`, (n-1) x (2n-1). Cost: one
  /// TransverseLinearization::CalcCoefficientsInPhase().
  Eigen::MatrixXd CalcGain(int phase, double time_in_phase_sec) const;
  /// A TransverseGainFunction calling CalcGain(); it refers to this object.
  TransverseGainFunction MakeGainFunction() const;

 private:
  struct Samples {
    double step_sec = 0.0;
    std::vector<Eigen::MatrixXd> P, P_dot;  // at k * step_sec
  };
  // One backward sweep from P(T) = p_end. Fills P(0), Phi(T, 0) and (if keep) the samples.
  bool Sweep(const Eigen::MatrixXd& p_end, Eigen::MatrixXd* p_start, Eigen::MatrixXd* transition,
             bool keep, std::string* message);
  void Solve();
  void Summarize();

  const TransverseLinearization* linearization_;
  PeriodicRiccatiOptions options_;
  PeriodicRiccatiSummary summary_;
  Eigen::MatrixXd Q_, R_, N_, R_inv_;
  std::vector<Samples> samples_;
};

}  // namespace poincare
