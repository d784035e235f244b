#pragma once
/// @file
/// TransverseLinearization: the linear periodic system that describes, to first order, the
/// motion of a mechanical system with one degree of underactuation near a periodic motion
/// of its reduced dynamics under virtual holonomic constraints, in the transverse
/// coordinates x_perp = (I, y, y') (the second seed's section 2.6.2, eqs. (2.17)-(2.46);
/// Shiriaev, Perram and Canudas-de-Wit, IEEE TAC 50(8), 2005; Shiriaev, Freidovich and Gusev,
/// IEEE TAC 55(4), 2010; Manchester, "Transverse dynamics and regions of stability for
/// nonlinear hybrid limit cycles", IFAC 2011). Smooth orbits (one arc that closes on itself)
/// and hybrid ones (arcs under different constraints joined by jumps) are both handled.
///
/// ## The setting
/// The plant M(q) v' + C(q, v) v + G(q) = B u has n coordinates and m >= n - 1 actuators, and
/// B_perp B = 0 for one row B_perp (the unactuated combination; ReducedDynamics). A phase's
/// constraint (systems/virtual_constraint.h) is theta = c^T q and y = S q - phi(theta) = 0,
/// and on it q = Phi(theta). Every configuration near the constraint is
///     q = Phi(theta) + E y,   E = S^T - e_j c_S^T / c_j,                            (a)
/// exactly (j the free coordinate, c_S the entries of c at the constrained coordinates:
/// c^T E = 0 and S E = I). E is constant, so q' = Phi' theta' + E y' and
/// q'' = Phi' theta'' + Phi'' theta'^2 + E y''.
///
/// ## Partial feedback linearization (2.21)-(2.23)
/// With J = S - phi' c^T, y' = J v and y'' = J v' - phi'' theta'^2 = N u + R with
/// N = J M^-1 B, R = -J M^-1 (C v + G) - phi'' theta'^2. The feedback u = N^-1 (v - R) gives
/// y'' = v (2.24): the new input v (dim n - 1) drives the outputs as double integrators
/// (systems/transverse_feedback_controller.h).
///
/// ## The g-functions (2.25)-(2.32), derived
/// Let tau(q, q', q'') = M(q) q'' + C(q, q') q' + G(q) and h = B_perp tau: the unactuated
/// equation is h = 0 for every u. Substituting (a),
///     h(theta, theta', theta'', y, y', v) = B_perp tau(Phi + E y, Phi' theta' + E y',
///                                                   Phi' theta'' + Phi'' theta'^2 + E v),
/// and at y = y' = v = 0 this is alpha theta'' + beta theta'^2 + gamma (tau is linear in q''
/// and quadratic in q'). So h = 0 reads
///     alpha(theta) theta'' + beta(theta) theta'^2 + gamma(theta) = g,
///     g = h(theta, theta', theta'', 0, 0, 0) - h(theta, theta', theta'', y, y', v)      (2.25)
/// and, to first order in (y, y', v), g = g_y y + g_y' y' + g_v v (2.29) with
///     g_y  = -B_perp (d tau / d q)  E,                                            (2.30)
///     g_y' = -B_perp (d tau / d q') E,                                            (2.31)
///     g_v  = -B_perp M(q) E,                                                      (2.32)
/// evaluated on the nominal motion (q*, q*', q*''). The derivatives of tau are the plant's
/// inverse-dynamics derivatives (given in closed form, or by central differences of M, C v, G).
///
/// ## The dynamics of I, exactly
/// Let Y*(theta) = theta*'^2 along the nominal arc; it solves dY/dtheta = -2 (beta/alpha) Y
/// - 2 gamma/alpha (the reduced dynamics with d(theta'^2)/dtheta = 2 theta''), and
/// I = theta'^2 - Y*(theta) is the integral of motion (2.8)/(2.34) of that arc. Along any
/// motion of the plant,
///     I' = 2 theta' theta'' - Y*'(theta) theta'
///        = (2 theta' / alpha) (alpha theta'' + beta Y* + gamma)
///        = (2 theta' / alpha) (g - beta I),                                       (b)
/// with no approximation. Linearized on the nominal (theta*, theta*'),
///     I' = a11 I + a12 y + a13 y' + b1 v,
///     a11 = -2 theta*' beta/alpha, a12 = 2 theta*' g_y/alpha, a13 = 2 theta*' g_y'/alpha,
///     b1 = 2 theta*' g_v/alpha,                                                   (2.39)
/// and with y'' = v this is x_perp' = A(t) x_perp + B(t) v, A and B as in (2.38). Time t is
/// the time along the nominal arc; replacing it by any projection tau(x) of the state onto the
/// orbit (tau = t + O(|x_perp|)) changes nothing at first order, because x_perp vanishes on
/// the orbit.
///
/// ## From the full state (2.40)-(2.43)
/// On the nominal, d x_perp = L(t) (dq, dq') with (2.41):
///     dI  = -2 theta*'' c^T dq + 2 theta*' c^T dq'   (Y*'(theta*) = 2 theta*''),
///     dy  = J dq,    dy' = -phi'' theta*' c^T dq + J dq'.
/// L n = 0 for the flow n = (q*', q*'') (2.42), and [L; n^T] is invertible, which gives
/// (2.43): (dq, dq') = [L; n^T]^-1 (x_perp, 0).
///
/// ## Jumps (2.44)-(2.46)
/// At the end of arc j the nominal meets the switching surface {s(q, q') = 0} (normal
/// m = ds/d(q, q')) and jumps by the reset (q+, q+') = Delta(q-, q-'). A nearby motion meets
/// the surface at a slightly different time; to first order its state there is the
/// perturbation projected onto the surface's tangent plane along the flow n-:
///     Pi = I - n- m^T / (m^T n-)
/// (the construction of (3.18)-(3.23); (2.46) as printed projects orthogonally along n(0),
/// which does not keep the perturbation on the surface). The jump of x_perp is then
///     x_perp+ = eta x_perp-,  eta = L_{j+1}(0+) dDelta Pi [L_j(T-); n-^T]^-1 [I; 0],   (2.44)
/// and the final projection of (3.24)-(3.29) onto the plane normal to n+ is not needed
/// because L_{j+1}(0+) n+ = 0. (eta is the transverse part of the saltation matrix.) For a
/// smooth orbit there is no jump and eta = I.
///
/// ## Checks (tests/analysis/transverse_linearization_test.cc)
/// A(t), B(t) against central differences of the nonlinear closed loop written in x_perp;
/// the monodromy of the open-loop transverse system of a smooth orbit against its closed
/// form; the linear prediction of x_perp against the nonlinear simulation over a period from
/// starts at three amplitudes 10x apart (the error divided by the amplitude falls 10x each
/// time). docs/transverse_linearization.md has the numbers.
///
/// Units: SI (rad, rad/s, s, N m or N). I [rad^2/s^2] when theta is an angle.

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "poincare/analysis/reduced_dynamics.h"
#include "poincare/framework/guard.h"
#include "poincare/framework/integrator.h"
#include "poincare/systems/transverse_feedback_controller.h"

namespace poincare {

/// dtau/dq and dtau/dv (n x n each) of the inverse dynamics tau(q, v, a) = M(q) a + C(q, v) v
/// + G(q), at (q, v, a) (dim n each).
using InverseDynamicsDerivativesFunction = std::function<void(
    const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
    const Eigen::Ref<const Eigen::VectorXd>& a, Eigen::MatrixXd* dtau_dq,
    Eigen::MatrixXd* dtau_dv)>;

/// A gain K (dim (n - 1) x (2n - 1)) as a function of the phase and the time [s] since the
/// phase's arc began: v = K x_perp.
using TransverseGainFunction = std::function<Eigen::MatrixXd(int phase, double time_in_phase_sec)>;

/// One continuous arc of the nominal motion, under one constraint family, and the jump that
/// ends it.
struct TransversePhase {
  /// Used in messages.
  std::string name{};
  /// The plant and this arc's constraint (and B_perp).
  ReducedDynamics dynamics;
  /// Where the arc starts, (theta, theta') [rad, rad/s] on the constraint. Read for phase 0
  /// only: every later phase starts where the previous reset lands.
  double theta_start{};
  double theta_dot_start{};
  /// The switching surface s(q, v) = 0 that ends the arc, crossed in switching_direction
  /// (guard.h semantics: an arc that starts on its own surface must leave it first). Empty:
  /// the arc ends when it returns to its start (a smooth orbit; only for a single phase).
  std::function<double(const Eigen::VectorXd& q, const Eigen::VectorXd& v)> switching_function{};
  CrossingDirection switching_direction = CrossingDirection::kFalling;
  /// The jump (q-, v-) -> (q+, v+) at the switching surface, into the next phase's
  /// coordinates (an impact, a relabelling). Empty: the identity.
  std::function<void(const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::VectorXd* q_plus,
                     Eigen::VectorXd* v_plus)>
      reset{};
  /// The plant's inverse-dynamics derivatives in closed form. Empty: fourth-order central
  /// differences of M, C v and G (TransverseLinearizationOptions::finite_difference_step).
  InverseDynamicsDerivativesFunction calc_inverse_dynamics_derivatives{};
};

/// Settings of a TransverseLinearization.
struct TransverseLinearizationOptions {
  /// The integrator's tolerances for the nominal arcs and every integration along them.
  IntegratorOptions integrator{.relative_tolerance = 1e-12, .absolute_tolerance = 1e-12};
  /// The integration scheme of those integrations (and of IntegrateAlongArc()); an
  /// explicit one: kDormandPrince853 takes fewer, longer steps at these tolerances.
  IntegrationScheme scheme = IntegrationScheme::kDormandPrince;
  /// An arc that has not met its switching surface (or returned) after this long [s] is an
  /// error.
  double max_arc_duration_sec = 100.0;
  /// Samples of each nominal arc at uniform times (cubic Hermite between them), >= 3.
  int samples_per_phase = 2001;
  /// Points of each arc's Y*(theta) table (IntegralOfMotionTable), >= 3, over the arc's range
  /// of theta widened on each side by theta_margin_fraction of that range (less where alpha
  /// vanishes: the table stops before the singular point).
  int theta_grid_points = 2001;
  double theta_margin_fraction = 0.5;
  /// The largest accepted mismatch of the periodic motion: |(theta, theta')| between the end
  /// of the last arc (after its reset) and the start of the first, and |(y, y')| of every
  /// reset's image on the next constraint.
  double closure_tolerance = 1e-6;
  /// Jumps: move the perturbation onto the switching surface along the flow before the reset
  /// (Pi in the file comment; the construction of (3.18)-(3.23)). false omits Pi and keeps
  /// the perturbation in the plane normal to the flow, as (2.46) does as printed; that jump
  /// matrix is wrong to first order whenever the surface is not normal to the flow (kept to
  /// show it: tests/analysis/transverse_linearization_test.cc).
  bool project_onto_switching_surface = true;
  /// Central-difference step, relative to max(1, |x|), for the inverse-dynamics derivatives
  /// (when not given), switching-surface normals and reset Jacobians.
  double finite_difference_step = 1e-3;

  /// True if the options are usable; otherwise says why in `why`.
  bool IsValid(std::string* why) const;
};

/// Everything along the nominal motion at one point of arc `phase`.
struct TransverseCoefficients {
  int phase = 0;
  double theta{};       ///< theta* [rad]
  double theta_dot{};   ///< theta*' [rad/s]
  double theta_ddot{};  ///< theta*'' from (2.5) [rad/s^2]
  ReducedCoefficients reduced;  ///< alpha, beta, gamma at theta*
  Eigen::VectorXd q;     ///< q* = Phi(theta*) (dim n)
  Eigen::VectorXd v;     ///< q*' (dim n)
  Eigen::VectorXd vdot;  ///< q*'' (dim n)
  Eigen::RowVectorXd g_y;      ///< (2.30), 1 x (n - 1)
  Eigen::RowVectorXd g_y_dot;  ///< (2.31), 1 x (n - 1)
  Eigen::RowVectorXd g_v;      ///< (2.32), 1 x (n - 1)
  Eigen::MatrixXd A;     ///< (2.38), (2n - 1) x (2n - 1)
  Eigen::MatrixXd B;     ///< (2.38), (2n - 1) x (n - 1)
  Eigen::MatrixXd L;     ///< (2.41): d x_perp / d(q, q'), (2n - 1) x 2n
  Eigen::VectorXd flow;  ///< (2.42): n = (q*', q*''), dim 2n
};

/// A sampled solution of the transverse linear system.
struct TransverseTrajectory {
  bool succeeded = false;
  std::string message = "TransverseLinearization::SimulateLinearSystem() was not called.";
  /// Sample times [s] from the start of phase 0 (a jump gives two samples at its time:
  /// before and after), the phase in force, and x_perp.
  std::vector<double> time_sec;
  std::vector<int> phase;
  std::vector<Eigen::VectorXd> x_perp;
};

/// The transverse linearization along a (hybrid) periodic motion of the reduced dynamics (see
/// the file comment). Immutable after construction; const methods may be called from several
/// threads if the plants' functions may.
class TransverseLinearization {
 public:
  /// The right-hand side of an ODE integrated along a nominal arc:
  /// z' = f(t, coefficients at the nominal point at t, z), t the time in the phase [s].
  using ArcOdeFunction =
      std::function<void(double time_in_phase_sec, const TransverseCoefficients& point,
                         const Eigen::VectorXd& z, Eigen::VectorXd* z_dot)>;
  /// Called at each requested time with the nominal point and z there.
  using ArcObserver = std::function<void(double time_in_phase_sec,
                                         const TransverseCoefficients& point,
                                         const Eigen::VectorXd& z)>;

  /// Computes the nominal arcs (each integrated from its start to its switching surface, or
  /// for a smooth orbit to its return), the Y* tables and the jump matrices.
  /// Cost: two integrations of the reduced dynamics per phase, and K + K_theta evaluations of
  /// alpha, beta, gamma.
  /// @throws std::exception if the options are invalid, there is no phase, the phases' plants
  ///         have different sizes or too few actuators, a phase after the first or of a
  ///         hybrid motion has no switching function, an arc does not end within
  ///         max_arc_duration_sec or fails (alpha = 0 on it), a reset's image is off the next
  ///         constraint, or the motion does not close (closure_tolerance); the message names
  ///         the phase and the numbers.
  explicit TransverseLinearization(std::vector<TransversePhase> phases,
                                   TransverseLinearizationOptions options = {});

  /// A smooth orbit: one phase through (theta0, theta0'), closed by its return.
  static TransverseLinearization MakeSmooth(
      ReducedDynamics dynamics, double theta0, double theta_dot0,
      InverseDynamicsDerivativesFunction calc_inverse_dynamics_derivatives = {},
      TransverseLinearizationOptions options = {});

  int num_phases() const { return static_cast<int>(phases_.size()); }
  const TransversePhase& phase(int j) const { return phases_.at(j); }
  /// n.
  int num_positions() const { return n_; }
  /// n - 1: the dimension of v and y.
  int num_inputs() const { return n_ - 1; }
  /// 2n - 1: the dimension of x_perp.
  int transverse_dimension() const { return 2 * n_ - 1; }
  /// True when the motion has jumps (some phase has a switching surface).
  bool is_hybrid() const { return hybrid_; }
  const TransverseLinearizationOptions& options() const { return options_; }

  /// The period T [s]: the sum of the arcs' durations.
  double period_sec() const { return period_sec_; }
  double phase_duration_sec(int j) const { return arcs_.at(j).duration_sec; }
  /// The time [s] from the start of phase 0 at which arc j begins.
  double phase_start_time_sec(int j) const { return arcs_.at(j).start_time_sec; }
  /// (theta, theta') at the start and the end (before its reset) of arc j.
  Eigen::Vector2d phase_start(int j) const { return arcs_.at(j).start; }
  Eigen::Vector2d phase_end(int j) const { return arcs_.at(j).end; }
  /// The Y* table of arc j (I = theta'^2 - Y*(theta)).
  const IntegralOfMotionTable& integral_table(int j) const { return arcs_.at(j).table; }
  /// The largest mismatch found when closing the motion (see closure_tolerance).
  double closure_error() const { return closure_error_; }
  /// max |I| at the arcs' samples (the table's accuracy on the nominal itself).
  double max_integral_on_nominal() const { return max_integral_on_nominal_; }

  /// The phase and the time in it for t [s] from the start of phase 0 (wrapped modulo T).
  /// At the boundary of two arcs, the later one.
  std::pair<int, double> LocateTime(double t_sec) const;
  /// (theta*, theta*') at time t of arc `phase` (cubic Hermite between samples; exact at the
  /// arc's ends).
  Eigen::Vector2d CalcNominalInPhase(int phase, double time_in_phase_sec) const;

  /// Everything at the nominal point (theta*, theta*') of arc `phase` (theta*'' from (2.5)).
  /// Cost: one alpha-beta-gamma, one M, and the inverse-dynamics derivatives (8n evaluations
  /// of M, C v, G by central differences when not given in closed form).
  /// @throws std::exception if the phase does not exist.
  TransverseCoefficients CalcCoefficients(int phase, double theta, double theta_dot) const;
  /// As above at time t of arc `phase`.
  TransverseCoefficients CalcCoefficientsInPhase(int phase, double time_in_phase_sec) const;
  /// As above at time t [s] from the start of phase 0 (LocateTime()).
  TransverseCoefficients CalcCoefficientsAt(double t_sec) const;

  /// dtau/dq and dtau/dv of phase `phase`'s plant at (q, v, a): the closed form if given,
  /// else central differences.
  void CalcInverseDynamicsDerivatives(int phase, const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Ref<const Eigen::VectorXd>& v,
                                      const Eigen::Ref<const Eigen::VectorXd>& a,
                                      Eigen::MatrixXd* dtau_dq, Eigen::MatrixXd* dtau_dv) const;

  /// x_perp = (I, y, y') of the plant state (q, v) with respect to arc `phase` (2.33).
  /// @throws std::exception if q, v do not have dim n or the phase does not exist.
  Eigen::VectorXd CalcTransverseCoordinates(int phase, const Eigen::Ref<const Eigen::VectorXd>& q,
                                            const Eigen::Ref<const Eigen::VectorXd>& v) const;
  /// (q, v) = x*(t) + [L; n^T]^-1 (x_perp, 0) (2.43): the state at time t of arc `phase`
  /// lifted from x_perp in the plane normal to the flow; x_perp of the result equals the
  /// argument to first order. Returns (q, v), dim 2n.
  Eigen::VectorXd CalcStateFromTransverseCoordinates(
      int phase, double time_in_phase_sec, const Eigen::Ref<const Eigen::VectorXd>& x_perp) const;

  /// eta of (2.44) for the jump at the end of arc j (into arc j + 1, or arc 0 after the
  /// last); the identity for a smooth orbit.
  const Eigen::MatrixXd& jump_matrix(int j) const { return arcs_.at(j).jump; }

  /// Integrates z' = f along arc `phase` from time t_from to t_to (times in the phase, [s];
  /// t_to < t_from integrates backward), with the reduced dynamics integrated alongside so
  /// that the nominal is as exact as the integrator (it starts from the arc's stored start
  /// or end when t_from is 0 or the duration, else from the sample table). Calls `observe`
  /// at each of `observe_times` (in the direction of integration, within the interval).
  /// The scheme is the options' (TransverseLinearizationOptions::scheme).
  /// @param[out] z_end z at t_to.
  /// @returns false, with the reason in `message`, if the integration fails.
  bool IntegrateAlongArc(int phase, double t_from, double t_to, const Eigen::VectorXd& z_from,
                         const ArcOdeFunction& f, const std::vector<double>& observe_times,
                         const ArcObserver& observe, const IntegratorOptions& integrator,
                         Eigen::VectorXd* z_end, std::string* message) const;

  /// Simulates x_perp' = (A + B K) x_perp with the jumps x_perp+ = eta x_perp- from x0 at
  /// the start of phase 0 for `duration_sec`, sampling every `sample_period_sec` and on both
  /// sides of each jump. An empty gain means v = 0.
  TransverseTrajectory SimulateLinearSystem(const Eigen::Ref<const Eigen::VectorXd>& x0,
                                            double duration_sec, const TransverseGainFunction& gain,
                                            double sample_period_sec) const;

  /// The monodromy matrix Phi(T, 0) of x_perp' = (A + B K) x_perp with its jumps, from the
  /// start of phase 0 (an empty gain: v = 0). Its eigenvalues are the orbit's nontrivial
  /// multipliers under that feedback. Cost: one integration of (2n - 1)^2 + 2 equations over
  /// a period.
  /// @throws std::exception if the integration fails.
  Eigen::MatrixXd CalcMonodromy(const TransverseGainFunction& gain = {}) const;

 private:
  struct Arc {
    double start_time_sec = 0.0;
    double duration_sec = 0.0;
    Eigen::Vector2d start;  // (theta, theta') after the previous jump
    Eigen::Vector2d end;    // before this arc's reset
    double sample_step_sec = 0.0;
    Eigen::VectorXd theta, theta_dot, theta_ddot;  // at k * sample_step_sec
    IntegralOfMotionTable table;
    Eigen::MatrixXd jump;
  };
  void ComputeArc(int j, const Eigen::Vector2d& start);
  void ComputeTable(int j);
  Eigen::MatrixXd ComputeJump(int j, const Eigen::Vector2d& next_start, int next) const;
  void CalcPlantState(int phase, double theta, double theta_dot, Eigen::VectorXd* q,
                      Eigen::VectorXd* v) const;

  std::vector<TransversePhase> phases_;
  TransverseLinearizationOptions options_;
  std::vector<Arc> arcs_;
  std::vector<Eigen::MatrixXd> E_;  // per phase, (a)
  int n_ = 0;
  bool hybrid_ = false;
  double period_sec_ = 0.0;
  double closure_error_ = 0.0;
  double max_integral_on_nominal_ = 0.0;
};

/// The schedule a TransverseFeedbackController follows along `linearization`'s motion, with
/// gain K = gain(phase, t) sampled at `samples_per_phase` uniform times per arc (0: the
/// linearization's own samples_per_phase). For PD on y alone, return [0, -Kp, -Kd].
/// @throws std::exception if samples_per_phase is 1 or 2 or negative, or a gain has the
///         wrong size.
TransverseFeedbackSchedule MakeTransverseFeedbackSchedule(
    const TransverseLinearization& linearization, const TransverseGainFunction& gain,
    int samples_per_phase = 0);

}  // namespace poincare
