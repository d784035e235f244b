#pragma once
/// @file
/// Integrators for x' = f(t, x): fixed-step RK4, adaptive explicit Dormand-Prince 5(4) and
/// 8(5,3), and the implicit Radau IIA of order 5 for stiff problems, each with dense output
/// on the last step (what event isolation uses).
///
/// An integrator advances one step at a time, never beyond a limit it is given (the
/// simulator's next discrete update or end time), and keeps the last step's interval
/// [t_prev, t] so that Interpolate() gives x anywhere inside it. After a jump in the
/// state (an event), Reset() restarts it. Units: SI (seconds); the tolerances are in the
/// state's own units (absolute) or dimensionless (relative).
///
/// Which to choose (measured in docs/performance.md, "Integrators"):
/// - kDormandPrince853 for smooth, non-stiff dynamics at tight tolerances (1e-9 and
///   below, what limit cycles need): about 8x fewer steps and 4x fewer derivatives than
///   Dormand-Prince 5(4) at 1e-12 on the coupled hoppers, 4.5x less CPU time. Its steps are
///   long: raise SimulatorOptions::guard_samples_per_step (8 rather than 2) or bound the
///   spacing (max_guard_sample_spacing_sec) so that a guard crossed and re-crossed within one
///   step stays visible. The limit-cycle tools' default (MakeLimitCycleSimulatorOptions(),
///   with 8 samples a step).
/// - kDormandPrince for loose tolerances (1e-6 and above), where its cheaper steps win,
///   and for the simulator's own default (the seeds' results are computed with it).
/// - kRadau5 when the dynamics are stiff: fast decaying modes (an electrical time constant,
///   stiff contact) that hold an explicit method's step at its stability limit whatever the
///   tolerance. Each step costs a Jacobian by differences (n evaluations of f, reused while
///   Newton converges fast) and LU factorizations of n x n matrices, so it loses to the
///   explicit methods on non-stiff problems. The explicit methods count stiffness detections
///   (num_stiffness_detections()); the Simulator turns them into a warning naming kRadau5.
/// - kRungeKutta4 for a fixed step (reproducible step sequence, real-time-like loops).

#include <functional>
#include <limits>
#include <memory>
#include <string>

#include <Eigen/Core>

namespace poincare {

/// The right-hand side f(t, x) -> xdot.
using OdeFunction =
    std::function<void(double t_sec, const Eigen::VectorXd& x, Eigen::VectorXd* xdot)>;

/// The right-hand side as a plain function of its `data` (which the caller keeps alive):
/// one indirect call per evaluation, for callers that evaluate f millions of times (the
/// Simulator). `function` must not be null.
struct OdeFunctionPointer {
  void (*function)(void* data, double t_sec, const Eigen::VectorXd& x,
                   Eigen::VectorXd* xdot) = nullptr;
  void* data = nullptr;
};

/// The integration methods (see the file comment for when to choose which).
enum class IntegrationScheme {
  kRungeKutta4,    ///< Classic fourth order, fixed step; cubic Hermite dense output.
  /// Dormand-Prince 5(4), adaptive, FSAL, 6 derivatives a step; fourth-order dense output
  /// (free).
  kDormandPrince,
  /// Dormand-Prince 8(5,3) (Hairer's DOP853), adaptive, FSAL, 12 derivatives a step;
  /// seventh-order dense output, which costs 3 more derivatives in a step that is
  /// interpolated (the Simulator interpolates every step while guards are declared).
  kDormandPrince853,
  /// Radau IIA of order 5 (Hairer's RADAU5), implicit and L-stable, for stiff problems:
  /// simplified Newton with a Jacobian of f by forward differences; third-order dense
  /// output from the collocation polynomial.
  kRadau5,
};

/// Why a step did not complete.
enum class StepOutcome {
  kAccepted,
  kStepSizeTooSmall,     ///< The error control asked for a step below min_step_sec.
  kNonFiniteDerivative,  ///< f returned NaN or infinity.
};

/// Settings shared by the integrators; see each field for its meaning and default.
struct IntegratorOptions {
  /// RK4's step [s].
  double fixed_step_sec = 1e-3;
  /// Dormand-Prince accepts a step when its error estimate e satisfies
  /// sqrt(mean_i (e_i / (absolute_tolerance + relative_tolerance * max(|x0_i|, |x1_i|)))^2) <= 1.
  /// DOP853 uses the same weights on its blend of the fifth- and third-order estimates,
  /// err5^2 / sqrt(err5^2 + 0.01 err3^2). Radau5 applies them to its third-order estimate
  /// after transforming the tolerances as Hairer's RADAU5 does (relative 0.1 rtol^(2/3),
  /// absolute that times atol / rtol), so that all three reach similar global errors at the
  /// same settings.
  double relative_tolerance = 1e-10;
  double absolute_tolerance = 1e-10;
  /// First step [s]; 0 picks one from f (Hairer, Norsett and Wanner's heuristic, for the
  /// method's order).
  double initial_step_sec = 0.0;
  /// Largest step [s].
  double max_step_sec = std::numeric_limits<double>::infinity();
  /// Smallest step [s] the error control may ask for before the step fails.
  double min_step_sec = 1e-14;
};

class Integrator {
 public:
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;
  virtual ~Integrator();

  /// Makes an integrator of `scheme` for `f`.
  static std::unique_ptr<Integrator> Make(IntegrationScheme scheme, OdeFunction f,
                                          const IntegratorOptions& options);
  /// The same for `f` given as a plain function. @throws std::exception if it is null.
  static std::unique_ptr<Integrator> Make(IntegrationScheme scheme, OdeFunctionPointer f,
                                          const IntegratorOptions& options);

  /// Starts (or restarts after a jump) at (t0, x0).
  void Reset(double t0_sec, const Eigen::VectorXd& x0);
  /// Takes one step ending at or before t_limit_sec (> time()).
  StepOutcome Step(double t_limit_sec);
  /// Says that f changed at the current point without a jump of the state (a discrete or
  /// abstract state that f reads was updated between steps): the next step evaluates
  /// f(time(), state()) again instead of reusing the last step's final stage, and keeps its
  /// step size. Call CompleteDenseOutput() before f changes if the last step is still to be
  /// interpolated.
  void RestartDerivative() { DoRestartDerivative(); }
  /// Computes now what the last step's dense output still needs (DOP853's 3 extra stages,
  /// evaluated on demand otherwise), so that it is of the f the step was taken with;
  /// returns whether f was evaluated (a caller whose f reads a context must put it back).
  bool CompleteDenseOutput() { return DoCompleteDenseOutput(); }

  double time() const { return t_; }
  const Eigen::VectorXd& state() const { return x_; }
  double previous_time() const { return t_prev_; }
  const Eigen::VectorXd& previous_state() const { return x_prev_; }
  /// x(t) for t in [previous_time(), time()], from the last step's dense output (the
  /// state itself before the first step).
  void Interpolate(double t_sec, Eigen::VectorXd* x) const {
    const double h = t_ - t_prev_;
    if (h <= 0.0) {
      *x = x_;
      return;
    }
    DoInterpolate((t_sec - t_prev_) / h, h, x);
  }
  /// The step size the next Step() will try [s].
  double next_step_sec() const { return h_next_; }
  /// The end time [s] of the last attempted (accepted or rejected) step; after a failed
  /// Step(), where the failure was met.
  double last_attempt_end_time() const { return t_attempt_; }

  long long num_steps() const { return num_steps_; }
  long long num_rejected_steps() const { return num_rejected_; }
  long long num_derivative_evaluations() const { return num_f_evals_; }
  /// How many times since construction the step size was found held at the method's
  /// stability boundary on 15 accepted steps without 6 steps inside it between them
  /// (Hairer's stiffness detection; explicit adaptive methods only, 0 for the others). A
  /// positive count means the problem looks stiff there: an implicit method would take far
  /// longer steps.
  long long num_stiffness_detections() const { return num_stiffness_detections_; }
  /// The time [s] of the last stiffness detection (NaN if there was none).
  double last_stiffness_detection_time() const { return t_stiff_; }
  virtual const char* name() const = 0;

 protected:
  Integrator(OdeFunction f, const IntegratorOptions& options);
  // Const so that a dense output computed on demand (Interpolate) can evaluate f.
  void EvalF(double t, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) const {
    ++num_f_evals_;
    if (f_pointer_.function != nullptr) {
      f_pointer_.function(f_pointer_.data, t, x, xdot);
    } else {
      f_(t, x, xdot);
    }
  }
  // Makes (t1, x1) the current point after an accepted step from (t_, x_).
  void AcceptStep(double t1, const Eigen::VectorXd& x1) {
    t_prev_ = t_;
    x_prev_.swap(x_);
    t_ = t1;
    x_ = x1;
    ++num_steps_;
  }
  // Hairer's stiffness test after an accepted step of size h: `df` = f(t, x1) - f(t, y),
  // `dx` = x1 - y for a stage state y at the step's end; h |df| / |dx| above `boundary`
  // (where the method's stability region meets the negative real axis, roughly) counts
  // toward a detection.
  void CheckStiffness(double h, double df_squared, double dx_squared, double boundary);
  virtual void DoReset() = 0;
  virtual void DoRestartDerivative() = 0;
  virtual bool DoCompleteDenseOutput() { return false; }
  // The dense output at s = (t - t_prev_) / h of the last step, of size h = t_ - t_prev_ > 0.
  virtual void DoInterpolate(double s, double h, Eigen::VectorXd* x) const = 0;
  virtual StepOutcome DoStep(double t_limit_sec) = 0;

  OdeFunction f_;
  OdeFunctionPointer f_pointer_;  // used instead of f_ when set
  IntegratorOptions options_;
  double t_ = 0.0;
  double t_prev_ = 0.0;
  Eigen::VectorXd x_;
  Eigen::VectorXd x_prev_;
  double h_next_ = 0.0;
  double t_attempt_ = 0.0;
  long long num_steps_ = 0;
  long long num_rejected_ = 0;
  mutable long long num_f_evals_ = 0;
  long long num_stiffness_detections_ = 0;
  double t_stiff_ = std::numeric_limits<double>::quiet_NaN();
  int stiff_steps_ = 0;      // consecutive steps beyond the boundary (with short breaks)
  int non_stiff_steps_ = 0;  // steps inside the boundary since the last beyond it
};

}  // namespace poincare
