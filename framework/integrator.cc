#include "poincare/framework/integrator.h"

#include <algorithm>
#include <cmath>
#include <complex>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "poincare/framework/error.h"
#include "poincare/framework/runge_kutta_tableaux.h"

namespace poincare {

Integrator::Integrator(OdeFunction f, const IntegratorOptions& options)
    : f_(std::move(f)), options_(options) {}

Integrator::~Integrator() = default;

void Integrator::Reset(double t0_sec, const Eigen::VectorXd& x0) {
  t_ = t_prev_ = t0_sec;
  x_ = x_prev_ = x0;
  stiff_steps_ = non_stiff_steps_ = 0;
  DoReset();
}

void Integrator::CheckStiffness(double h, double df_squared, double dx_squared,
                                double boundary) {
  if (!(dx_squared > 0.0)) return;
  if (h * h * df_squared > boundary * boundary * dx_squared) {
    non_stiff_steps_ = 0;
    if (++stiff_steps_ == 15) {
      ++num_stiffness_detections_;
      t_stiff_ = t_;
      stiff_steps_ = 0;
    }
  } else if (++non_stiff_steps_ == 6) {
    stiff_steps_ = 0;
  }
}

StepOutcome Integrator::Step(double t_limit_sec) {
  POINCARE_THROW_UNLESS(t_limit_sec > t_, "Integrator::Step(): the limit ", t_limit_sec,
                        " s is not after the current time ", t_, " s.");
  return DoStep(t_limit_sec);
}

namespace internal {

const Radau5Coefficients& GetRadau5Coefficients() {
  static const Radau5Coefficients coefficients = [] {
    Radau5Coefficients r;
    const double s6 = std::sqrt(6.0);
    r.c << (4.0 - s6) / 10.0, (4.0 + s6) / 10.0, 1.0;
    // Collocation: A V = Q with V(j, k) = c_j^k and Q(i, k) = c_i^(k+1) / (k + 1).
    Eigen::Matrix3d v, q;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) {
        v(i, k) = std::pow(r.c[i], k);
        q(i, k) = std::pow(r.c[i], k + 1) / (k + 1);
      }
    r.a = q * v.inverse();
    const Eigen::Matrix3d a_inverse = r.a.inverse();
    const Eigen::EigenSolver<Eigen::Matrix3d> eigen(a_inverse);
    int real_index = 0, complex_index = 0;
    for (int i = 0; i < 3; ++i) {
      if (std::abs(eigen.eigenvalues()[i].imag()) <
          std::abs(eigen.eigenvalues()[real_index].imag()))
        real_index = i;
      if (eigen.eigenvalues()[i].imag() > eigen.eigenvalues()[complex_index].imag())
        complex_index = i;
    }
    r.gamma = eigen.eigenvalues()[real_index].real();
    r.alpha = eigen.eigenvalues()[complex_index].real();
    r.beta = eigen.eigenvalues()[complex_index].imag();
    r.t.col(0) = eigen.eigenvectors().col(real_index).real();
    r.t.col(1) = eigen.eigenvectors().col(complex_index).real();
    r.t.col(2) = eigen.eigenvectors().col(complex_index).imag();
    r.t_inverse = r.t.inverse();
    // The embedded method x^ = x0 + h (b^_0 f(x0) + sum_j b^_j f_j) with b^_0 = 1 / gamma,
    // of order 3: b^_0 [k = 0] + sum_j b^_j c_j^k = 1 / (k + 1), k = 0..2; then
    // h sum_j (b^_j - b_j) f_j = sum_i e_i z_i with e = A^-T (b^ - b).
    Eigen::Vector3d rhs;
    for (int k = 0; k < 3; ++k) rhs[k] = 1.0 / (k + 1) - (k == 0 ? 1.0 / r.gamma : 0.0);
    const Eigen::Vector3d b_hat = v.transpose().partialPivLu().solve(rhs);
    r.e = a_inverse.transpose() * (b_hat - r.a.row(2).transpose());
    return r;
  }();
  return coefficients;
}

}  // namespace internal

namespace {

bool AllFinite(const Eigen::VectorXd& v) { return v.allFinite(); }

// Classic RK4 with cubic Hermite interpolation between the step's end points; the
// derivative at the end is reused as the next step's first stage.
class RungeKutta4 final : public Integrator {
 public:
  RungeKutta4(OdeFunction f, const IntegratorOptions& options) : Integrator(std::move(f), options) {
    POINCARE_THROW_UNLESS(options.fixed_step_sec > 0.0 && std::isfinite(options.fixed_step_sec),
                          "RungeKutta4: fixed_step_sec must be positive and finite; it is ",
                          options.fixed_step_sec, ".");
  }
  const char* name() const final { return "RungeKutta4"; }

  void DoInterpolate(double s, double h, Eigen::VectorXd* x) const final {
    const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
    const double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
    *x = h00 * x_prev_ + h10 * h * f_prev_ + h01 * x_ + h11 * h * f_end_;
  }

 private:
  void DoRestartDerivative() final { have_f_ = false; }
  void DoReset() final {
    have_f_ = false;
    h_next_ = options_.fixed_step_sec;
  }
  StepOutcome DoStep(double t_limit) final {
    const double h = std::min(options_.fixed_step_sec, t_limit - t_);
    t_attempt_ = t_ + h;
    const int n = static_cast<int>(x_.size());
    if (!have_f_) {
      k1_.resize(n);
      EvalF(t_, x_, &k1_);
      have_f_ = true;
    }
    if (!AllFinite(k1_)) return StepOutcome::kNonFiniteDerivative;
    tmp_ = x_ + 0.5 * h * k1_;
    EvalF(t_ + 0.5 * h, tmp_, &k2_);
    tmp_ = x_ + 0.5 * h * k2_;
    EvalF(t_ + 0.5 * h, tmp_, &k3_);
    tmp_ = x_ + h * k3_;
    EvalF(t_ + h, tmp_, &k4_);
    Eigen::VectorXd x1 = x_ + (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
    const double t1 = (t_limit - t_ <= options_.fixed_step_sec) ? t_limit : t_ + h;
    f_prev_ = k1_;
    Eigen::VectorXd f1(n);
    EvalF(t1, x1, &f1);
    if (!AllFinite(x1) || !AllFinite(f1)) return StepOutcome::kNonFiniteDerivative;
    t_prev_ = t_;
    x_prev_ = x_;
    t_ = t1;
    x_ = std::move(x1);
    f_end_ = f1;
    k1_ = f1;
    ++num_steps_;
    return StepOutcome::kAccepted;
  }

  bool have_f_ = false;
  Eigen::VectorXd k1_, k2_, k3_, k4_, tmp_, f_prev_, f_end_;
};

// What the adaptive methods share: the checks of their options, the error norm and the
// starting step.
class AdaptiveIntegrator : public Integrator {
 protected:
  AdaptiveIntegrator(const char* name, OdeFunction f, const IntegratorOptions& options)
      : Integrator(std::move(f), options) {
    POINCARE_THROW_UNLESS(options.relative_tolerance >= 0.0 && options.absolute_tolerance >= 0.0 &&
                              options.relative_tolerance + options.absolute_tolerance > 0.0,
                          name, ": tolerances must be non-negative and not both zero; "
                          "relative_tolerance = ", options.relative_tolerance,
                          ", absolute_tolerance = ", options.absolute_tolerance, ".");
    POINCARE_THROW_UNLESS(options.max_step_sec > 0.0 && options.min_step_sec >= 0.0 &&
                              options.min_step_sec < options.max_step_sec,
                          name, ": need 0 <= min_step_sec < max_step_sec; they are ",
                          options.min_step_sec, " and ", options.max_step_sec, " s.");
  }

  // The size h of the next attempt from t_ toward t_limit: h_next_, at most max_step_sec,
  // shortened or stretched by up to 1 % to land on t_limit (then *hits_limit). Sets
  // t_attempt_. False if h is below min_step_sec (and does not land on the limit).
  bool NextAttempt(double t_limit, double* h, bool* hits_limit) {
    *h = std::min(h_next_, options_.max_step_sec);
    *hits_limit = false;
    if (t_ + *h >= t_limit || t_ + 1.01 * *h >= t_limit) {
      *h = t_limit - t_;
      *hits_limit = true;
    }
    t_attempt_ = t_ + *h;
    return *h >= options_.min_step_sec || *hits_limit;
  }

  // The weight of component i in the error norms: atol + rtol max(|x0_i|, |x1_i|).
  double ErrorScale(const Eigen::VectorXd& x0, const Eigen::VectorXd& x1, int i) const {
    return options_.absolute_tolerance +
           options_.relative_tolerance * std::max(std::abs(x0[i]), std::abs(x1[i]));
  }

  double ErrorNorm(const Eigen::VectorXd& x0, const Eigen::VectorXd& x1,
                   const Eigen::VectorXd& e) const {
    const int n = static_cast<int>(x0.size());
    if (n == 0) return 0.0;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double r = e[i] / ErrorScale(x0, x1, i);
      sum += r * r;
    }
    return std::sqrt(sum / n);
  }

  // Hairer-Norsett-Wanner, Solving ODEs I, section II.4, "Starting step size", for a method
  // of order `order`, from f0 = f(t, x).
  double InitialStep(int order, const Eigen::VectorXd& f0) const {
    const int n = static_cast<int>(x_.size());
    if (n == 0) return options_.max_step_sec;
    Eigen::VectorXd scale(n);
    for (int i = 0; i < n; ++i)
      scale[i] = options_.absolute_tolerance + options_.relative_tolerance * std::abs(x_[i]);
    const double d0 = (x_.array() / scale.array()).matrix().norm() / std::sqrt(n);
    const double d1 = (f0.array() / scale.array()).matrix().norm() / std::sqrt(n);
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    h0 = std::min(h0, options_.max_step_sec);
    Eigen::VectorXd x1 = x_ + h0 * f0, f1(n);
    EvalF(t_ + h0, x1, &f1);
    const double d2 = ((f1 - f0).array() / scale.array()).matrix().norm() / std::sqrt(n) / h0;
    const double h1 = std::max(d1, d2) <= 1e-15 ? std::max(1e-6, h0 * 1e-3)
                                               : std::pow(0.01 / std::max(d1, d2), 1.0 / order);
    return std::min({100 * h0, h1, options_.max_step_sec});
  }
};

// Dormand-Prince 5(4) (Dormand and Prince 1980), with the fourth-order continuous
// extension of Hairer, Norsett and Wanner, "Solving ODEs I", section II.6, and their
// step-size control with a PI stabilizer.
class DormandPrince final : public AdaptiveIntegrator {
 public:
  DormandPrince(OdeFunction f, const IntegratorOptions& options)
      : AdaptiveIntegrator("DormandPrince", std::move(f), options) {}
  const char* name() const final { return "DormandPrince"; }

  void DoInterpolate(double s, double, Eigen::VectorXd* x) const final {
    const double s1 = 1.0 - s;
    *x = r1_ + s * (r2_ + s1 * (r3_ + s * (r4_ + s1 * r5_)));
  }

 private:
  void DoRestartDerivative() final { have_f_ = false; }
  void DoReset() final {
    have_f_ = false;
    err_prev_ = 1e-4;
    h_next_ = options_.initial_step_sec;
  }

  StepOutcome DoStep(double t_limit) final {
    const int n = static_cast<int>(x_.size());
    if (!have_f_) {
      k1_.resize(n);
      EvalF(t_, x_, &k1_);
      have_f_ = true;
      if (!AllFinite(k1_)) return StepOutcome::kNonFiniteDerivative;
      if (h_next_ <= 0.0) h_next_ = InitialStep(5, k1_);
    }
    constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
    constexpr double a21 = 1.0 / 5;
    constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
    constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
    constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                     a54 = -212.0 / 729;
    constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                     a64 = 49.0 / 176, a65 = -5103.0 / 18656;
    constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192,
                     a75 = -2187.0 / 6784, a76 = 11.0 / 84;
    constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                     e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
    constexpr double d1 = -12715105075.0 / 11282082432, d3 = 87487479700.0 / 32700410799,
                     d4 = -10690763975.0 / 1880347072, d5 = 701980252875.0 / 199316789632,
                     d6 = -1453857185.0 / 822651844, d7 = 69997945.0 / 29380423;
    constexpr double safety = 0.9, fac_min = 0.2, fac_max = 10.0, beta = 0.04;
    constexpr double alpha = 0.2 - beta * 0.75;

    bool rejected_before = false;
    for (;;) {
      double h = 0.0;
      bool hits_limit = false;
      if (!NextAttempt(t_limit, &h, &hits_limit)) return StepOutcome::kStepSizeTooSmall;
      k2_.resize(n), k3_.resize(n), k4_.resize(n), k5_.resize(n), k6_.resize(n), k7_.resize(n);
      tmp_ = x_ + h * a21 * k1_;
      EvalF(t_ + c2 * h, tmp_, &k2_);
      tmp_ = x_ + h * (a31 * k1_ + a32 * k2_);
      EvalF(t_ + c3 * h, tmp_, &k3_);
      tmp_ = x_ + h * (a41 * k1_ + a42 * k2_ + a43 * k3_);
      EvalF(t_ + c4 * h, tmp_, &k4_);
      tmp_ = x_ + h * (a51 * k1_ + a52 * k2_ + a53 * k3_ + a54 * k4_);
      EvalF(t_ + c5 * h, tmp_, &k5_);
      tmp_ = x_ + h * (a61 * k1_ + a62 * k2_ + a63 * k3_ + a64 * k4_ + a65 * k5_);
      const double t1 = hits_limit ? t_limit : t_ + h;
      EvalF(t1, tmp_, &k6_);
      x1_ = x_ + h * (a71 * k1_ + a73 * k3_ + a74 * k4_ + a75 * k5_ + a76 * k6_);
      EvalF(t1, x1_, &k7_);
      err_vec_ = h * (e1 * k1_ + e3 * k3_ + e4 * k4_ + e5 * k5_ + e6 * k6_ + e7 * k7_);
      const double err = ErrorNorm(x_, x1_, err_vec_);
      if (!std::isfinite(err)) {
        // A non-finite stage: shrink hard and retry, unless already tiny.
        ++num_rejected_;
        h_next_ = 0.1 * h;
        if (h_next_ < options_.min_step_sec) return StepOutcome::kNonFiniteDerivative;
        rejected_before = true;
        continue;
      }
      if (err <= 1.0) {
        // Dense-output coefficients for this step.
        r1_ = x_;
        r2_ = x1_ - x_;
        r3_ = h * k1_ - r2_;
        r4_ = r2_ - h * k7_ - r3_;
        r5_ = h * (d1 * k1_ + d3 * k3_ + d4 * k4_ + d5 * k5_ + d6 * k6_ + d7 * k7_);
        double fac = err == 0.0 ? fac_max
                                : safety * std::pow(err, -alpha) * std::pow(err_prev_, beta);
        fac = std::clamp(fac, fac_min, rejected_before ? 1.0 : fac_max);
        err_prev_ = std::max(err, 1e-4);
        // A step shortened to reach the limit says nothing about the next step's size.
        h_next_ = hits_limit ? std::max(h_next_, h * fac) : h * fac;
        // Stages 6 and 7 are both at the step's end; 3.25 is where DOPRI5's stability
        // region meets the negative real axis (Hairer's code uses the same bound).
        CheckStiffness(h, (k7_ - k6_).squaredNorm(), (x1_ - tmp_).squaredNorm(), 3.25);
        AcceptStep(t1, x1_);
        k1_ = k7_;
        return StepOutcome::kAccepted;
      }
      ++num_rejected_;
      rejected_before = true;
      h_next_ = h * std::max(fac_min, safety * std::pow(err, -alpha));
    }
  }

  bool have_f_ = false;
  double err_prev_ = 1e-4;
  Eigen::VectorXd k1_, k2_, k3_, k4_, k5_, k6_, k7_, tmp_, x1_, err_vec_;
  Eigen::VectorXd r1_, r2_, r3_, r4_, r5_;
};


// Dormand-Prince 8(5,3): Hairer, Norsett and Wanner, "Solving ODEs I", section II.10, and
// their code DOP853: an eighth-order step from 12 stages, an error estimate that blends the
// embedded fifth- and third-order results (err5^2 / sqrt(err5^2 + 0.01 err3^2), which stays
// reliable when the fifth-order estimate is accidentally small), their step-size control,
// and a seventh-order dense output from 3 more stages, computed only when the step is first
// interpolated.
class DormandPrince853 final : public AdaptiveIntegrator {
 public:
  using Tableau = internal::Dop853Tableau;

  DormandPrince853(OdeFunction f, const IntegratorOptions& options)
      : AdaptiveIntegrator("DormandPrince853", std::move(f), options) {}
  const char* name() const final { return "DormandPrince853"; }

  void DoInterpolate(double s, double, Eigen::VectorXd* x) const final {
    if (!dense_ready_) PrepareDenseOutput();
    const double s1 = 1.0 - s;
    *x = r_[0] +
         s * (r_[1] +
              s1 * (r_[2] + s * (r_[3] + s1 * (r_[4] + s * (r_[5] + s1 * (r_[6] + s * r_[7]))))));
  }

 private:
  // out = x0 + h sum_{j < i} a[i][j] k_j, skipping the zero coefficients.
  void StageState(const Eigen::VectorXd& x0, int i, double h, Eigen::VectorXd* out) const {
    *out = x0;
    for (int j = 0; j < i; ++j)
      if (Tableau::a[i][j] != 0.0) out->noalias() += (h * Tableau::a[i][j]) * k_[j];
  }

  // The 3 extra stages and the coefficients r_ of the last step's interpolant.
  void PrepareDenseOutput() const {
    const double h = t_ - t_prev_;
    const int n = static_cast<int>(x_.size());
    for (int i = Tableau::kStages + 1; i < Tableau::kDenseStages; ++i) {
      k_[i].resize(n);
      StageState(x_prev_, i, h, &tmp_);
      EvalF(t_prev_ + Tableau::c[i] * h, tmp_, &k_[i]);
    }
    r_[0] = x_prev_;
    r_[1] = x_ - x_prev_;
    r_[2] = h * k_[0] - r_[1];
    r_[3] = r_[1] - h * k_[Tableau::kStages] - r_[2];
    for (int m = 0; m < 4; ++m) {
      r_[4 + m].setZero(n);
      for (int j = 0; j < Tableau::kDenseStages; ++j)
        if (Tableau::d[m][j] != 0.0) r_[4 + m].noalias() += (h * Tableau::d[m][j]) * k_[j];
    }
    dense_ready_ = true;
  }

  void DoRestartDerivative() final { have_f_ = false; }
  bool DoCompleteDenseOutput() final {
    if (dense_ready_ || !(t_ > t_prev_)) return false;
    PrepareDenseOutput();
    return true;
  }
  void DoReset() final {
    have_f_ = false;
    dense_ready_ = false;
    h_next_ = options_.initial_step_sec;
  }

  StepOutcome DoStep(double t_limit) final {
    const int n = static_cast<int>(x_.size());
    constexpr int kEnd = Tableau::kStages;  // f(t1, x1), the next step's stage 0
    if (!have_f_) {
      for (auto& k : k_) k.resize(n);
      EvalF(t_, x_, &k_[0]);
      have_f_ = true;
      if (!AllFinite(k_[0])) return StepOutcome::kNonFiniteDerivative;
      // The starting step of a fifth-order method (about 10x shorter than the eighth-order
      // rule at 1e-12): the integrator restarts after every event, and a guard that is
      // crossed again soon after (a perturbed start just past a surface) must not be stepped
      // over; the step then grows by up to 6x a step.
      if (h_next_ <= 0.0) h_next_ = InitialStep(5, k_[0]);
    } else {
      // FSAL: the last step's f(t1, x1) is this step's first stage.
      std::swap(k_[0], k_[kEnd]);
    }
    dense_ready_ = false;
    constexpr double safety = 0.9, fac_min = 0.333, fac_max = 6.0;

    bool rejected_before = false;
    for (;;) {
      double h = 0.0;
      bool hits_limit = false;
      if (!NextAttempt(t_limit, &h, &hits_limit)) return StepOutcome::kStepSizeTooSmall;
      const double t1 = hits_limit ? t_limit : t_ + h;
      for (int i = 1; i < Tableau::kStages; ++i) {
        StageState(x_, i, h, &tmp_);
        EvalF(i == Tableau::kStages - 1 ? t1 : t_ + Tableau::c[i] * h, tmp_, &k_[i]);
      }
      // tmp_ now holds the last stage's state, at t1 (for the stiffness test).
      StageState(x_, kEnd, h, &x1_);
      double err5 = 0.0, err3 = 0.0;
      for (int i = 0; i < n; ++i) {
        double e5 = 0.0, e3 = 0.0;
        for (int j = 0; j < Tableau::kStages; ++j) {
          e5 += Tableau::e5[j] * k_[j][i];
          e3 += (Tableau::b[j] - Tableau::b3[j]) * k_[j][i];
        }
        const double scale = ErrorScale(x_, x1_, i);
        err5 += (e5 / scale) * (e5 / scale);
        err3 += (e3 / scale) * (e3 / scale);
      }
      double denominator = err5 + 0.01 * err3;
      if (denominator <= 0.0) denominator = 1.0;
      const double err = n == 0 ? 0.0 : h * err5 / std::sqrt(n * denominator);
      if (!std::isfinite(err)) {
        ++num_rejected_;
        h_next_ = 0.1 * h;
        if (h_next_ < options_.min_step_sec) return StepOutcome::kNonFiniteDerivative;
        rejected_before = true;
        continue;
      }
      const double fac_err = std::pow(err, 1.0 / 8.0);
      if (err <= 1.0) {
        EvalF(t1, x1_, &k_[kEnd]);
        if (!AllFinite(k_[kEnd])) {
          ++num_rejected_;
          h_next_ = 0.1 * h;
          if (h_next_ < options_.min_step_sec) return StepOutcome::kNonFiniteDerivative;
          rejected_before = true;
          continue;
        }
        double fac = err == 0.0 ? fac_max : safety / fac_err;
        fac = std::clamp(fac, fac_min, rejected_before ? 1.0 : fac_max);
        // A step shortened to reach the limit says nothing about the next step's size.
        h_next_ = hits_limit ? std::max(h_next_, h * fac) : h * fac;
        // Stages 11 and 12 are both at the step's end; 6.1 is where DOP853's stability
        // region meets the negative real axis, roughly (Hairer's bound).
        CheckStiffness(h, (k_[kEnd] - k_[kEnd - 1]).squaredNorm(), (x1_ - tmp_).squaredNorm(),
                       6.1);
        AcceptStep(t1, x1_);
        return StepOutcome::kAccepted;
      }
      ++num_rejected_;
      rejected_before = true;
      h_next_ = h * std::max(fac_min, safety / fac_err);
    }
  }

  bool have_f_ = false;
  mutable bool dense_ready_ = false;
  // Stages 0-11, f(t1, x1) (12) and the dense-output stages (13-15).
  mutable Eigen::VectorXd k_[Tableau::kDenseStages];
  mutable Eigen::VectorXd tmp_;
  mutable Eigen::VectorXd r_[8];
  Eigen::VectorXd x1_;
};


// Radau IIA of order 5 (Hairer and Wanner, "Solving ODEs II", section IV.8, and their code
// RADAU5): 3-stage collocation, stiffly accurate (x1 = x0 + z3), solved by simplified
// Newton iterations on the transformed system (one real and one complex LU of size n a
// step) with a Jacobian of f by forward differences, reused while Newton converges fast;
// the embedded third-order error estimate filtered by (I - h J / gamma)^-1; Gustafsson's
// predictive step control; the collocation polynomial as dense output (and as the start
// of the next step's iteration). The tolerances are transformed as in RADAU5 (rtol' =
// 0.1 rtol^(2/3), atol' = rtol' atol / rtol), which makes the global error comparable to
// that of the explicit methods at the same rtol and atol.
class Radau5 final : public AdaptiveIntegrator {
 public:
  Radau5(OdeFunction f, const IntegratorOptions& options)
      : AdaptiveIntegrator("Radau5", std::move(f), options),
        k_(internal::GetRadau5Coefficients()) {
    const double eps = std::numeric_limits<double>::epsilon();
    if (options.relative_tolerance > 0.0) {
      rtol_ = std::max(0.1 * std::pow(options.relative_tolerance, 2.0 / 3.0), 10.0 * eps);
      atol_ = rtol_ * options.absolute_tolerance / options.relative_tolerance;
    } else {
      rtol_ = 0.0;
      atol_ = 0.1 * std::pow(options.absolute_tolerance, 2.0 / 3.0);
    }
    newton_tolerance_ =
        rtol_ > 0.0 ? std::max(10.0 * eps / rtol_, std::min(0.03, std::sqrt(rtol_))) : 0.03;
  }
  const char* name() const final { return "Radau5"; }

  void DoInterpolate(double s, double, Eigen::VectorXd* x) const final {
    CollocationPolynomial(x_prev_, z_accepted_, s, x);
  }

 private:
  // The collocation polynomial u with u(0) = x0 and u(c_i) = x0 + z_i, at s = (t - t0) / h
  // (s > 1 extrapolates).
  void CollocationPolynomial(const Eigen::VectorXd& x0, const Eigen::MatrixXd& z, double s,
                             Eigen::VectorXd* x) const {
    *x = x0;
    for (int i = 0; i < 3; ++i) {
      double l = s / k_.c[i];  // the Lagrange basis of node c_i on {0, c_1, c_2, c_3}
      for (int m = 0; m < 3; ++m)
        if (m != i) l *= (s - k_.c[m]) / (k_.c[i] - k_.c[m]);
      x->noalias() += l * z.col(i);
    }
  }

  void DoRestartDerivative() final {
    have_f_ = false;
    jacobian_valid_ = false;  // of the f before the change
  }
  void DoReset() final {
    have_f_ = false;
    have_z_ = false;
    jacobian_valid_ = false;
    first_step_ = true;
    h_next_ = options_.initial_step_sec;
  }

  void ComputeJacobian() {
    const int n = static_cast<int>(x_.size());
    jacobian_.resize(n, n);
    tmp_ = x_;
    for (int j = 0; j < n; ++j) {
      const double delta =
          std::sqrt(std::numeric_limits<double>::epsilon() * std::max(1e-5, std::abs(x_[j])));
      tmp_[j] = x_[j] + delta;
      EvalF(t_, tmp_, &f_tmp_);
      jacobian_.col(j) = (f_tmp_ - f0_) / delta;
      tmp_[j] = x_[j];
    }
    jacobian_valid_ = true;
    jacobian_fresh_ = true;
  }

  double ScaledNorm(const Eigen::MatrixXd& v, const Eigen::VectorXd& x0,
                    const Eigen::VectorXd& x1) const {
    const int n = static_cast<int>(v.rows());
    if (n == 0) return 0.0;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double scale = atol_ + rtol_ * std::max(std::abs(x0[i]), std::abs(x1[i]));
      sum += v.row(i).squaredNorm() / (scale * scale);
    }
    return std::sqrt(sum / (n * v.cols()));
  }

  StepOutcome DoStep(double t_limit) final {
    const int n = static_cast<int>(x_.size());
    constexpr int kMaxNewton = 7;
    constexpr double safety = 0.9, fac_min = 0.2, fac_max = 8.0;
    if (!have_f_) {
      f0_.resize(n);
      EvalF(t_, x_, &f0_);
      have_f_ = true;
      if (!AllFinite(f0_)) return StepOutcome::kNonFiniteDerivative;
      if (h_next_ <= 0.0) h_next_ = InitialStep(5, f0_);
    }
    const Eigen::Matrix3d t_inverse_transposed = k_.t_inverse.transpose();
    const Eigen::Matrix3d t_transposed = k_.t.transpose();
    bool rejected_before = false;
    for (;;) {
      double h = 0.0;
      bool hits_limit = false;
      if (!NextAttempt(t_limit, &h, &hits_limit)) return StepOutcome::kStepSizeTooSmall;
      const double t1 = hits_limit ? t_limit : t_ + h;
      if (!jacobian_valid_) ComputeJacobian();
      const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
      real_lu_.compute((k_.gamma / h) * identity - jacobian_);
      complex_lu_.compute(std::complex<double>(k_.alpha / h, -k_.beta / h) * identity -
                          jacobian_.cast<std::complex<double>>());

      // Start from the last step's collocation polynomial, extrapolated.
      z_.setZero(n, 3);
      if (have_z_) {
        const double h_prev = t_ - t_prev_;
        for (int i = 0; i < 3; ++i) {
          CollocationPolynomial(x_prev_, z_accepted_, 1.0 + k_.c[i] * h / h_prev, &tmp_);
          z_.col(i) = tmp_ - x_;
        }
      }
      w_.noalias() = z_ * t_inverse_transposed;
      stage_f_.resize(n, 3);
      bool converged = false, finite = true;
      double previous_norm = 0.0;
      int iterations = 0;
      double rate = std::pow(std::max(rate_, std::numeric_limits<double>::epsilon()), 0.8);
      for (; iterations < kMaxNewton; ++iterations) {
        for (int i = 0; i < 3; ++i) {
          tmp_ = x_ + z_.col(i);
          EvalF(i == 2 ? t1 : t_ + k_.c[i] * h, tmp_, &f_tmp_);
          stage_f_.col(i) = f_tmp_;
        }
        if (!stage_f_.allFinite()) {
          finite = false;
          break;
        }
        g_.noalias() = stage_f_ * t_inverse_transposed;
        g_.col(0) -= (k_.gamma / h) * w_.col(0);
        g_.col(1) -= (k_.alpha * w_.col(1) + k_.beta * w_.col(2)) / h;
        g_.col(2) -= (k_.alpha * w_.col(2) - k_.beta * w_.col(1)) / h;
        dw_.resize(n, 3);
        dw_.col(0) = real_lu_.solve(g_.col(0));
        complex_rhs_ = g_.col(1).cast<std::complex<double>>() +
                       std::complex<double>(0.0, 1.0) * g_.col(2).cast<std::complex<double>>();
        complex_solution_ = complex_lu_.solve(complex_rhs_);
        dw_.col(1) = complex_solution_.real();
        dw_.col(2) = complex_solution_.imag();
        const double norm = ScaledNorm(dw_, x_, x_);
        if (iterations > 0) {
          theta_ = norm / previous_norm;
          if (!(theta_ < 0.99)) break;  // diverging
          rate = theta_ / (1.0 - theta_);
        }
        w_ += dw_;
        z_.noalias() = w_ * t_transposed;
        if (rate * norm <= newton_tolerance_) {
          converged = true;
          ++iterations;
          break;
        }
        previous_norm = norm;
      }
      if (!converged) {
        ++num_rejected_;
        rejected_before = true;
        h_next_ = 0.5 * h;
        if (!finite && h_next_ < options_.min_step_sec) return StepOutcome::kNonFiniteDerivative;
        if (!jacobian_fresh_) jacobian_valid_ = false;
        continue;
      }
      rate_ = rate;

      // The error estimate, filtered through (gamma / h - J)^-1.
      x1_ = x_ + z_.col(2);
      const Eigen::VectorXd weighted = (k_.gamma / h) * (z_ * k_.e);
      err_vec_ = real_lu_.solve(f0_ + weighted);
      double err = ScaledNorm(err_vec_, x_, x1_);
      if (!(err < 1.0) && (first_step_ || rejected_before)) {
        // A second estimate where the first is unreliable (stiff components), as RADAU5.
        tmp_ = x_ + err_vec_;
        EvalF(t_, tmp_, &f_tmp_);
        err_vec_ = real_lu_.solve(f_tmp_ + weighted);
        err = ScaledNorm(err_vec_, x_, x1_);
      }
      if (!std::isfinite(err)) err = 1e10;
      const double fac = std::min(safety, safety * (1 + 2 * kMaxNewton) /
                                              (iterations + 2 * kMaxNewton));
      double quot = std::clamp(std::pow(err, 0.25) / fac, 1.0 / fac_max, 1.0 / fac_min);
      if (err < 1.0) {
        if (!first_step_) {
          // Gustafsson's predictive controller.
          const double gus = std::clamp(
              h_accepted_ / h * std::pow(err * err / err_accepted_, 0.25) / safety,
              1.0 / fac_max, 1.0 / fac_min);
          quot = std::max(quot, gus);
        }
        h_accepted_ = h;
        err_accepted_ = std::max(1e-2, err);
        EvalF(t1, x1_, &f_tmp_);
        if (!AllFinite(f_tmp_)) {
          ++num_rejected_;
          rejected_before = true;
          h_next_ = 0.5 * h;
          if (h_next_ < options_.min_step_sec) return StepOutcome::kNonFiniteDerivative;
          continue;
        }
        double h_new = h / quot;
        if (rejected_before) h_new = std::min(h_new, h);
        h_next_ = hits_limit ? std::max(h_next_, h_new) : h_new;
        first_step_ = false;
        std::swap(z_accepted_, z_);
        have_z_ = true;
        // The Jacobian is kept while Newton contracts fast (RADAU5's theta <= 0.001).
        jacobian_valid_ = theta_ <= 1e-3;
        jacobian_fresh_ = false;
        AcceptStep(t1, x1_);
        f0_ = f_tmp_;
        return StepOutcome::kAccepted;
      }
      ++num_rejected_;
      h_next_ = first_step_ ? 0.1 * h : h / quot;
      rejected_before = true;
    }
  }

  const internal::Radau5Coefficients& k_;
  double rtol_ = 0.0, atol_ = 0.0, newton_tolerance_ = 0.03;
  bool have_f_ = false, have_z_ = false, first_step_ = true;
  bool jacobian_valid_ = false, jacobian_fresh_ = false;
  double rate_ = 0.0, theta_ = 1.0, h_accepted_ = 0.0, err_accepted_ = 1e-2;
  Eigen::VectorXd f0_, f_tmp_, tmp_, x1_, err_vec_;
  Eigen::MatrixXd jacobian_, z_, z_accepted_, w_, dw_, g_, stage_f_;
  Eigen::VectorXcd complex_rhs_, complex_solution_;
  Eigen::PartialPivLU<Eigen::MatrixXd> real_lu_;
  Eigen::PartialPivLU<Eigen::MatrixXcd> complex_lu_;
};

}  // namespace

std::unique_ptr<Integrator> Integrator::Make(IntegrationScheme scheme, OdeFunction f,
                                             const IntegratorOptions& options) {
  switch (scheme) {
    case IntegrationScheme::kRungeKutta4:
      return std::make_unique<RungeKutta4>(std::move(f), options);
    case IntegrationScheme::kDormandPrince:
      return std::make_unique<DormandPrince>(std::move(f), options);
    case IntegrationScheme::kDormandPrince853:
      return std::make_unique<DormandPrince853>(std::move(f), options);
    case IntegrationScheme::kRadau5:
      return std::make_unique<Radau5>(std::move(f), options);
  }
  internal::ThrowLogicError("Integrator::Make(): unknown integration scheme.");
}

std::unique_ptr<Integrator> Integrator::Make(IntegrationScheme scheme, OdeFunctionPointer f,
                                             const IntegratorOptions& options) {
  POINCARE_THROW_UNLESS(f.function != nullptr, "Integrator::Make(): the right-hand side "
                        "(OdeFunctionPointer::function) is null.");
  std::unique_ptr<Integrator> integrator = Make(scheme, OdeFunction(), options);
  integrator->f_pointer_ = f;
  return integrator;
}

}  // namespace poincare
