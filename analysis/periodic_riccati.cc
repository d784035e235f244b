#include "poincare/analysis/periodic_riccati.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <utility>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "poincare/framework/error.h"

namespace poincare {
namespace {

Eigen::MatrixXd Symmetrize(const Eigen::MatrixXd& p) { return 0.5 * (p + p.transpose()); }

bool IsSymmetric(const Eigen::MatrixXd& p) {
  return (p - p.transpose()).norm() <= 1e-12 * std::max(1.0, p.norm());
}

std::string FormatComplex(const std::complex<double>& z) {
  std::ostringstream out;
  out << FormatNumber(z.real());
  if (z.imag() != 0.0) out << (z.imag() > 0 ? " + " : " - ") << FormatNumber(std::abs(z.imag())) << "i";
  return out.str();
}

const char* MethodName(PeriodicRiccatiMethod method) {
  return method == PeriodicRiccatiMethod::kNewton ? "Newton" : "backward sweeps";
}

}  // namespace

const char* to_string(PeriodicRiccatiTermination termination) {
  switch (termination) {
    case PeriodicRiccatiTermination::kConvergence:
      return "CONVERGENCE";
    case PeriodicRiccatiTermination::kNoConvergence:
      return "NO_CONVERGENCE";
    case PeriodicRiccatiTermination::kFailure:
      return "FAILURE";
  }
  return "UNKNOWN";
}

bool PeriodicRiccatiOptions::IsValid(int d, int m, std::string* why) const {
  auto fail = [why](std::string message) {
    if (why != nullptr) *why = std::move(message);
    return false;
  };
  if (state_weight.rows() != d || state_weight.cols() != d || !state_weight.allFinite() ||
      !IsSymmetric(state_weight))
    return fail(internal::StrCat("state_weight is ", state_weight.rows(), " x ",
                                 state_weight.cols(), "; expected a finite symmetric ", d, " x ", d,
                                 " matrix (Q, over x_perp of dim 2n - 1)"));
  if (Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(state_weight).eigenvalues().minCoeff() <
      -1e-12 * std::max(1.0, state_weight.norm()))
    return fail("state_weight is not positive semidefinite");
  if (input_weight.rows() != m || input_weight.cols() != m || !input_weight.allFinite() ||
      !IsSymmetric(input_weight))
    return fail(internal::StrCat("input_weight is ", input_weight.rows(), " x ",
                                 input_weight.cols(), "; expected a finite symmetric ", m, " x ", m,
                                 " matrix (R, over v of dim n - 1)"));
  if (!(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(input_weight).eigenvalues().minCoeff() >
        0.0))
    return fail("input_weight is not positive definite");
  if (cross_weight.size() > 0 &&
      (cross_weight.rows() != d || cross_weight.cols() != m || !cross_weight.allFinite()))
    return fail(internal::StrCat("cross_weight is ", cross_weight.rows(), " x ",
                                 cross_weight.cols(), "; expected empty or finite ", d, " x ", m));
  if (initial_guess.size() > 0 &&
      (initial_guess.rows() != d || initial_guess.cols() != d || !initial_guess.allFinite() ||
       !IsSymmetric(initial_guess)))
    return fail(internal::StrCat("initial_guess is ", initial_guess.rows(), " x ",
                                 initial_guess.cols(), "; expected empty or a finite symmetric ", d,
                                 " x ", d, " matrix"));
  if (max_iterations < 1)
    return fail(internal::StrCat("max_iterations = ", max_iterations, "; expected >= 1"));
  if (sweeps_before_newton < 0)
    return fail(internal::StrCat("sweeps_before_newton = ", sweeps_before_newton,
                                 "; expected >= 0"));
  if (!(tolerance > 0.0))
    return fail(internal::StrCat("tolerance = ", tolerance, "; expected > 0"));
  if (!(integrator.relative_tolerance > 0.0 && integrator.absolute_tolerance > 0.0))
    return fail("integrator tolerances must be > 0");
  if (samples_per_phase != 0 && samples_per_phase < 3)
    return fail(internal::StrCat("samples_per_phase = ", samples_per_phase,
                                 "; expected 0 or >= 3"));
  return true;
}

PeriodicRiccati::PeriodicRiccati(const TransverseLinearization& linearization,
                                 PeriodicRiccatiOptions options)
    : linearization_(&linearization), options_(std::move(options)) {
  const auto start = std::chrono::steady_clock::now();
  summary_.method = options_.method;
  Solve();
  summary_.wall_time_sec =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

bool PeriodicRiccati::Sweep(const Eigen::MatrixXd& p_end, Eigen::MatrixXd* p_start,
                            Eigen::MatrixXd* transition, bool keep, std::string* message) {
  const TransverseLinearization& lin = *linearization_;
  const int d = lin.transverse_dimension();
  const int K = options_.samples_per_phase > 0 ? options_.samples_per_phase
                                               : lin.options().samples_per_phase;
  Eigen::MatrixXd P = p_end;
  Eigen::MatrixXd X = Eigen::MatrixXd::Identity(d, d);  // Phi(T+, t)
  if (keep) samples_.assign(lin.num_phases(), Samples{});
  auto riccati_rhs = [this](const TransverseCoefficients& point, const Eigen::MatrixXd& p) {
    const Eigen::MatrixXd pb_n = p * point.B + N_;
    return Eigen::MatrixXd(-(point.A.transpose() * p + p * point.A + Q_) +
                           pb_n * R_inv_ * pb_n.transpose());
  };
  for (int j = lin.num_phases() - 1; j >= 0; --j) {
    const Eigen::MatrixXd& eta = lin.jump_matrix(j);
    P = Symmetrize(eta.transpose() * P * eta);
    X = X * eta;
    Eigen::VectorXd z(2 * d * d);
    Eigen::Map<Eigen::MatrixXd>(z.data(), d, d) = P;
    Eigen::Map<Eigen::MatrixXd>(z.data() + d * d, d, d) = X;
    auto f = [&](double, const TransverseCoefficients& point, const Eigen::VectorXd& w,
                 Eigen::VectorXd* w_dot) {
      const Eigen::MatrixXd p = Symmetrize(Eigen::Map<const Eigen::MatrixXd>(w.data(), d, d));
      const Eigen::Map<const Eigen::MatrixXd> x(w.data() + d * d, d, d);
      const Eigen::MatrixXd gain = -R_inv_ * (point.B.transpose() * p + N_.transpose());
      const Eigen::MatrixXd a_cl = point.A + point.B * gain;
      w_dot->resize(2 * d * d);
      Eigen::Map<Eigen::MatrixXd>(w_dot->data(), d, d) = riccati_rhs(point, p);
      Eigen::Map<Eigen::MatrixXd>(w_dot->data() + d * d, d, d) = -x * a_cl;
    };
    const double duration = lin.phase_duration_sec(j);
    std::vector<double> times;
    Samples* samples = nullptr;
    if (keep) {
      samples = &samples_[j];
      samples->step_sec = duration / (K - 1);
      samples->P.assign(K, Eigen::MatrixXd());
      samples->P_dot.assign(K, Eigen::MatrixXd());
      for (int k = K - 1; k >= 0; --k) times.push_back(k == K - 1 ? duration : k * samples->step_sec);
    }
    int next_sample = K - 1;
    auto observe = [&](double, const TransverseCoefficients& point, const Eigen::VectorXd& w) {
      if (samples == nullptr || next_sample < 0) return;
      const Eigen::MatrixXd p = Eigen::Map<const Eigen::MatrixXd>(w.data(), d, d);
      samples->P[next_sample] = p;
      samples->P_dot[next_sample] = riccati_rhs(point, Symmetrize(p));
      --next_sample;
    };
    if (!lin.IntegrateAlongArc(j, duration, 0.0, z, f, times, observe, options_.integrator, &z,
                               message))
      return false;
    P = Symmetrize(Eigen::Map<const Eigen::MatrixXd>(z.data(), d, d));
    X = Eigen::Map<const Eigen::MatrixXd>(z.data() + d * d, d, d);
    if (!P.allFinite() || !X.allFinite()) {
      if (message != nullptr)
        *message = internal::StrCat("the sweep along phase ", j, " produced a non-finite P.");
      return false;
    }
  }
  *p_start = P;
  *transition = X;
  return true;
}

void PeriodicRiccati::Solve() {
  const TransverseLinearization& lin = *linearization_;
  const int d = lin.transverse_dimension(), m = lin.num_inputs();
  std::string why;
  POINCARE_THROW_UNLESS(options_.IsValid(d, m, &why), "PeriodicRiccati: invalid options: ", why,
                        ".");
  Q_ = Symmetrize(options_.state_weight);
  R_ = Symmetrize(options_.input_weight);
  N_ = options_.cross_weight.size() > 0 ? options_.cross_weight : Eigen::MatrixXd::Zero(d, m);
  R_inv_ = Symmetrize(R_.inverse());

  Eigen::MatrixXd p_end = options_.initial_guess.size() > 0
                              ? Symmetrize(options_.initial_guess)
                              : Eigen::MatrixXd(Q_ + Eigen::MatrixXd::Identity(d, d));
  summary_.num_iterations = 0;
  summary_.num_newton_steps = 0;
  Eigen::MatrixXd p_start, transition;
  double residual = INFINITY;
  bool newton_step_was_taken = false;
  for (int iteration = 1; iteration <= options_.max_iterations; ++iteration) {
    std::string message;
    if (!Sweep(p_end, &p_start, &transition, true, &message)) {
      summary_.termination_type = PeriodicRiccatiTermination::kFailure;
      summary_.message = internal::StrCat("PeriodicRiccati: sweep ", iteration, " failed: ",
                                          message, " No stabilizing periodic solution was found "
                                          "from this start; try other weights or initial_guess.");
      samples_.clear();
      return;
    }
    ++summary_.num_iterations;
    if (newton_step_was_taken) ++summary_.num_newton_steps;
    newton_step_was_taken = false;
    residual = (p_start - p_end).norm() / std::max(p_end.norm(), 1e-300);
    summary_.residual_history.push_back(residual);
    if (residual <= options_.tolerance) break;
    if (iteration == options_.max_iterations) break;
    const bool newton = options_.method == PeriodicRiccatiMethod::kNewton &&
                        iteration > options_.sweeps_before_newton;
    if (newton) {
      // D - Phi^T D Phi = Psi(P_T) - P_T, vec(Phi^T D Phi) = (Phi^T kron Phi^T) vec(D).
      const Eigen::MatrixXd phi_t = transition.transpose();
      Eigen::MatrixXd kron(d * d, d * d);
      for (int a = 0; a < d; ++a)
        for (int b = 0; b < d; ++b) kron.block(a * d, b * d, d, d) = phi_t(a, b) * phi_t;
      const Eigen::MatrixXd system = Eigen::MatrixXd::Identity(d * d, d * d) - kron;
      const Eigen::MatrixXd r = p_start - p_end;
      const Eigen::FullPivLU<Eigen::MatrixXd> lu(system);
      if (lu.rank() == d * d) {
        const Eigen::VectorXd vec_d =
            lu.solve(Eigen::Map<const Eigen::VectorXd>(r.data(), d * d));
        const Eigen::MatrixXd candidate =
            Symmetrize(p_end + Eigen::Map<const Eigen::MatrixXd>(vec_d.data(), d, d));
        const double min_eig =
            Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(candidate).eigenvalues().minCoeff();
        if (candidate.allFinite() && min_eig > 0.0) {
          p_end = candidate;
          newton_step_was_taken = true;
          continue;
        }
      }
    }
    p_end = p_start;  // a plain sweep
  }
  summary_.periodicity_error = residual;
  summary_.monodromy_matrix = transition;
  summary_.cost_to_go_at_start = p_start;
  summary_.converged = residual <= options_.tolerance;
  summary_.termination_type = summary_.converged ? PeriodicRiccatiTermination::kConvergence
                                                 : PeriodicRiccatiTermination::kNoConvergence;
  Summarize();
  std::ostringstream message;
  message << "PeriodicRiccati (" << MethodName(options_.method) << "): "
          << (summary_.converged ? "converged" : "did not converge") << " after "
          << summary_.num_iterations << " sweeps (" << summary_.num_newton_steps
          << " Newton steps): |P(0) - P(T)|/|P(T)| = " << FormatNumber(residual)
          << (summary_.converged ? " <= " : " > ") << FormatNumber(options_.tolerance) << ".";
  summary_.message = message.str();
}

void PeriodicRiccati::Summarize() {
  const TransverseLinearization& lin = *linearization_;
  double symmetry = 0.0, min_eig = INFINITY, max_eig = -INFINITY;
  for (int j = 0; j < lin.num_phases(); ++j) {
    const Samples& s = samples_[j];
    for (std::size_t k = 0; k < s.P.size(); ++k) {
      const Eigen::MatrixXd& p = s.P[k];
      symmetry = std::max(symmetry, (p - p.transpose()).norm() / std::max(p.norm(), 1e-300));
      const Eigen::VectorXd eig =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Symmetrize(p)).eigenvalues();
      if (eig.minCoeff() < min_eig) {
        min_eig = eig.minCoeff();
        summary_.min_eigenvalue_phase = j;
        summary_.min_eigenvalue_time_in_phase_sec = k * s.step_sec;
      }
      max_eig = std::max(max_eig, eig.maxCoeff());
    }
  }
  summary_.symmetry_error = symmetry;
  summary_.min_eigenvalue = min_eig;
  summary_.max_eigenvalue = max_eig;
  summary_.is_positive_definite = min_eig > 0.0;
  Eigen::EigenSolver<Eigen::MatrixXd> solver(summary_.monodromy_matrix, false);
  Eigen::VectorXcd mu = solver.eigenvalues();
  std::vector<std::complex<double>> sorted(mu.data(), mu.data() + mu.size());
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) {
    return std::abs(a) > std::abs(b);
  });
  summary_.multipliers = Eigen::Map<Eigen::VectorXcd>(sorted.data(), sorted.size());
  summary_.spectral_radius = sorted.empty() ? -1.0 : std::abs(sorted.front());
}

Eigen::MatrixXd PeriodicRiccati::CalcCostToGo(int phase, double time_in_phase_sec) const {
  const char* fn = "PeriodicRiccati::CalcCostToGo()";
  POINCARE_THROW_UNLESS(!samples_.empty(), fn, ": there is no solution (", summary_.message, ")");
  POINCARE_THROW_UNLESS(phase >= 0 && phase < static_cast<int>(samples_.size()), fn, ": phase ",
                        phase, " does not exist; valid phases are 0 .. ", samples_.size() - 1,
                        ".");
  const Samples& s = samples_[phase];
  const int last = static_cast<int>(s.P.size()) - 1;
  const double t = std::clamp(time_in_phase_sec, 0.0, last * s.step_sec);
  const int k = std::clamp(static_cast<int>(t / s.step_sec), 0, last - 1);
  const double u = std::clamp(t / s.step_sec - k, 0.0, 1.0);
  const double u2 = u * u, u3 = u2 * u, h = s.step_sec;
  const Eigen::MatrixXd p = (2 * u3 - 3 * u2 + 1) * s.P[k] + (u3 - 2 * u2 + u) * h * s.P_dot[k] +
                            (-2 * u3 + 3 * u2) * s.P[k + 1] + (u3 - u2) * h * s.P_dot[k + 1];
  return Symmetrize(p);
}

Eigen::MatrixXd PeriodicRiccati::CalcCostToGoAt(double t_sec) const {
  const auto [phase, t] = linearization_->LocateTime(t_sec);
  return CalcCostToGo(phase, t);
}

Eigen::MatrixXd PeriodicRiccati::CalcGain(int phase, double time_in_phase_sec) const {
  const Eigen::MatrixXd p = CalcCostToGo(phase, time_in_phase_sec);
  const TransverseCoefficients point =
      linearization_->CalcCoefficientsInPhase(phase, time_in_phase_sec);
  return -R_inv_ * (point.B.transpose() * p + N_.transpose());
}

TransverseGainFunction PeriodicRiccati::MakeGainFunction() const {
  return [this](int phase, double t) { return CalcGain(phase, t); };
}

std::string PeriodicRiccatiSummary::BriefReport() const {
  std::ostringstream out;
  out << "PeriodicRiccati: " << to_string(termination_type);
  if (num_iterations >= 0)
    out << ", " << num_iterations << " sweeps (" << num_newton_steps << " Newton)";
  if (periodicity_error >= 0.0)
    out << ", |P(0)-P(T)|/|P(T)| = " << FormatNumber(periodicity_error);
  if (min_eigenvalue != -1.0 || max_eigenvalue != -1.0)
    out << ", eig(P) in [" << FormatNumber(min_eigenvalue) << ", " << FormatNumber(max_eigenvalue)
        << "]" << (is_positive_definite ? " (P > 0)" : " (P NOT > 0)");
  if (multipliers.size() > 0) {
    out << ", |mu| =";
    for (Eigen::Index i = 0; i < multipliers.size(); ++i)
      out << (i ? ", " : " ") << FormatNumber(std::abs(multipliers[i]));
    out << (is_stable() ? ": stable" : ": not stable");
  }
  if (termination_type == PeriodicRiccatiTermination::kFailure)
    out << ". " << message;
  return out.str();
}

std::string PeriodicRiccatiSummary::FullReport() const {
  std::ostringstream out;
  out << BriefReport() << "\n" << message << "\n";
  out << "method: " << MethodName(method) << "\n";
  out << "residual history (|Psi(P_T) - P_T|_F / |P_T|_F):\n";
  for (std::size_t i = 0; i < residual_history.size(); ++i)
    out << "  " << i + 1 << ": " << FormatNumber(residual_history[i]) << "\n";
  out << "symmetry error: " << FormatNumber(symmetry_error) << "\n";
  out << "smallest eigenvalue of P: " << FormatNumber(min_eigenvalue) << " (phase "
      << min_eigenvalue_phase << ", t = " << FormatNumber(min_eigenvalue_time_in_phase_sec)
      << " s)\n";
  if (cost_to_go_at_start.size() > 0) out << "P(0) =\n" << cost_to_go_at_start << "\n";
  if (monodromy_matrix.size() > 0) out << "closed-loop monodromy Phi(T, 0) =\n" << monodromy_matrix << "\n";
  out << "multipliers:";
  for (Eigen::Index i = 0; i < multipliers.size(); ++i)
    out << "\n  " << FormatComplex(multipliers[i]) << "  |mu| = " << FormatNumber(std::abs(multipliers[i]));
  out << "\nwall time: " << FormatNumber(wall_time_sec) << " s\n";
  return out.str();
}

}  // namespace poincare
