// The C++ side of the peer comparison (tests/benchmarks/peers/run_peer_benchmarks.sh):
// poincare's diagrams against hand-written loops with the same integrator and event
// isolation, timed in the same process, interleaved, the minimum of the repeats kept.
// Each command prints one JSON object on stdout; the script assembles the table.
//
//   peer_comparison hoppers  [--repeats N] [--duration S] [--events FILE]
//   peer_comparison walker   [--repeats N] [--steps K] [--events FILE]
//   peer_comparison limit-cycle [--repeats N]
//   peer_comparison ring     [--repeats N] [--sizes 1,10,100,1000] [--plan 0|1]
//   peer_comparison profile-hoppers [--repeats N]   (per-call costs, for docs/performance.md)
//   peer_comparison dc-motor [--repeats N] [--scheme radau5|dop853|dp5]  (a stiff problem)
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "poincare/studies/coupled_hoppers_section.h"
#include "hand_event_loop.h"
#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/diagrams/coupled_hoppers.h"
#include "poincare/diagrams/semiquad_walker.h"
#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/simulator.h"
#include "poincare/models/hopper_analytic.h"
#include "poincare/models/semiquad_gait.h"
#include "poincare/models/semiquad_model.h"
#include "poincare/models/vertical_hopper.h"
#include "poincare/systems/constant.h"
#include "poincare/systems/dc_motor.h"
#include "poincare/systems/linear_system.h"
#include "poincare/systems/multibody/multibody_model.h"
#include "poincare/systems/mux.h"
#include "poincare/systems/virtual_constraint.h"

namespace poincare::peers {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPi = std::numbers::pi;

std::string Num(double x);

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double CpuNow() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Wall and CPU time [s] of the best of several runs (each minimum on its own).
struct Timing {
  double wall = 1e300;
  double cpu = 1e300;
  std::string Json(const std::string& prefix) const {
    return "\"" + prefix + "_sec\": " + Num(wall) + ", \"" + prefix + "_cpu_sec\": " + Num(cpu);
  }
};

// Runs f once and keeps its wall and CPU time in `t` if smaller.
template <typename F>
void Time(Timing* t, F&& f) {
  const double c0 = CpuNow();
  const auto a = Clock::now();
  f();
  t->wall = std::min(t->wall, Seconds(a, Clock::now()));
  t->cpu = std::min(t->cpu, CpuNow() - c0);
}

struct Args {
  std::string command;
  int repeats = 5;
  double duration = 100.0;
  int steps = 10;
  std::string events_file;
  std::vector<int> sizes{1, 10, 100, 1000};
  // The integrator: "dp5", "dop853" or "radau5" (with the simulator's default 2 guard
  // samples a step unless --guard-samples). Empty: Dormand-Prince 5(4) for hoppers (the rows
  // against the hand-written loop and SciPy's RK45 compare the same method), the tool's
  // default (MakeLimitCycleSimulatorOptions(): DOP853, 8 samples a step) for limit-cycle,
  // Radau5 for dc-motor.
  std::string scheme;
  int guard_samples = -1;  // SimulatorOptions::guard_samples_per_step; -1: the default
  bool plan = true;        // ring: the diagram's evaluation plan on (--plan 0: off)
};

Args Parse(int argc, char** argv) {
  Args a;
  if (argc > 1) a.command = argv[1];
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--repeats") a.repeats = std::stoi(v);
    else if (k == "--duration") a.duration = std::stod(v);
    else if (k == "--steps") a.steps = std::stoi(v);
    else if (k == "--events") a.events_file = v;
    else if (k == "--scheme") a.scheme = v;
    else if (k == "--guard-samples") a.guard_samples = std::stoi(v);
    else if (k == "--plan") a.plan = std::stoi(v) != 0;
    else if (k == "--sizes") {
      a.sizes.clear();
      std::stringstream ss(v);
      std::string item;
      while (std::getline(ss, item, ',')) a.sizes.push_back(std::stoi(item));
    } else {
      throw std::runtime_error("unknown option " + k);
    }
  }
  return a;
}

std::string Num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// ------------------------------------------------------------------------------------------
// Coupled hoppers, written by hand: the same equations as diagrams::CoupledHoppers with the
// model period (eqs. 11, 3, 16). Continuous state (x1, x1', x2, x2'); per hopper the mode and
// the cycle record (x_b, t_b, tau, k); the phase estimators' last crossing t_c is t_b.
class HandHoppers {
 public:
  explicit HandHoppers(const diagrams::CoupledHoppers::Params& p) : p_(p) {
    const models::HopperPeriodConstants c = models::CalcPeriodConstants(
        {.omega = p.hopper.omega, .beta = p.hopper.beta, .gravity = p.hopper.gravity});
    a_ = c.a;
    b_ = c.b;
    c_ = c.c;
    for (int i = 0; i < 2; ++i) {
      const auto r = models::VerticalHopper::ReconstructCycle(
          {.omega = p.hopper.omega, .beta = p.hopper.beta, .gravity = p.hopper.gravity},
          p.initial_states[i], 0.0);
      h_[i] = {r.mode, r.bottom_height, r.bottom_time_sec, r.thrust_factor, r.set_point};
    }
  }
  Eigen::VectorXd InitialState() const {
    Eigen::VectorXd x(4);
    x << p_.initial_states[0].height, p_.initial_states[0].velocity, p_.initial_states[1].height,
        p_.initial_states[1].velocity;
    return x;
  }
  int num_guards() const { return 2; }
  CrossingDirection direction(int k) const {
    return h_[k].mode == kFlight ? CrossingDirection::kFalling : CrossingDirection::kRising;
  }
  double guard(int k, double, const Eigen::VectorXd& x) const {
    return h_[k].mode == kCompression ? x[2 * k + 1] : x[2 * k];
  }
  void derivatives(double, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) const {
    const double w = p_.hopper.omega, b = p_.hopper.beta;
    for (int i = 0; i < 2; ++i) {
      const double q = x[2 * i], v = x[2 * i + 1];
      (*xdot)[2 * i] = v;
      if (h_[i].mode == kFlight) {
        (*xdot)[2 * i + 1] = -p_.hopper.gravity;
      } else {
        const double wi = h_[i].mode == kCompression ? w : w * h_[i].tau;
        (*xdot)[2 * i + 1] = -wi * wi * (1.0 + b * b) * q - 2.0 * wi * b * v;
      }
    }
  }
  void reset(int k, double t, Eigen::VectorXd* x) {
    Hopper& h = h_[k];
    if (h.mode == kFlight) {
      h.mode = kCompression;
    } else if (h.mode == kDecompression) {
      h.mode = kFlight;
    } else {  // bottom: the set-point (16) from the other hopper's phase (3)
      const Hopper& o = h_[1 - k];
      const double phase = std::clamp((t - o.t_b) / Period(o.k, o.x_b), 0.0, 1.0 - 0x1p-53);
      const double k_new = p_.k_b - p_.k_s * std::sin(2.0 * kPi * phase);
      const double x_b = (*x)[2 * k];
      h = {kDecompression, x_b, t, (1.0 - k_new) * std::exp(p_.hopper.beta * kPi) / (1.0 - x_b),
           k_new};
    }
  }
  bool stop_after(int) const { return false; }
  bool is_bottom(int k) const { return h_[k].mode == kDecompression; }

 private:
  static constexpr int kFlight = models::VerticalHopper::kFlight;
  static constexpr int kCompression = models::VerticalHopper::kCompression;
  static constexpr int kDecompression = models::VerticalHopper::kDecompression;
  struct Hopper {
    int mode;
    double x_b, t_b, tau, k;
  };
  double Period(double k, double x) const {
    return a_ * (1.0 - x) / (1.0 - k) - b_ * (1.0 - k) * x / (1.0 - x) + c_;
  }
  diagrams::CoupledHoppers::Params p_;
  double a_, b_, c_;
  Hopper h_[2];
};

// The tolerances of `poincare simulate coupled-hoppers`.
// MakeLimitCycleSimulatorOptions() with the integrator `scheme` (as Args::scheme) and the
// simulator's default guard samples; empty: Dormand-Prince 5(4), or with `tool_default`
// MakeLimitCycleSimulatorOptions() unchanged.
SimulatorOptions OptionsWithScheme(const std::string& scheme, bool tool_default = false) {
  SimulatorOptions options = MakeLimitCycleSimulatorOptions();
  if (scheme.empty() && tool_default) return options;
  options.guard_samples_per_step = SimulatorOptions().guard_samples_per_step;
  if (scheme == "dp5" || scheme.empty()) options.scheme = IntegrationScheme::kDormandPrince;
  else if (scheme == "dop853") options.scheme = IntegrationScheme::kDormandPrince853;
  else if (scheme == "radau5") options.scheme = IntegrationScheme::kRadau5;
  else throw std::runtime_error("unknown scheme " + scheme);
  return options;
}

void WriteEvents(const std::string& file, const std::vector<std::pair<std::string, double>>& ev) {
  if (file.empty()) return;
  std::ofstream out(file);
  out.precision(17);
  for (const auto& [name, t] : ev) out << name << "," << t << "\n";
}

double MaxDifference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

int RunHoppers(const Args& args) {
  const diagrams::CoupledHoppers hoppers;  // the CLI's defaults (Figure 2)
  SimulatorOptions options = OptionsWithScheme(args.scheme);
  if (args.guard_samples >= 0) options.guard_samples_per_step = args.guard_samples;
  const double T = args.duration;
  HandLoopOptions hand_options{.scheme = options.scheme,
                               .integrator = options.integrator,
                               .event_time_tolerance_sec = options.event_time_tolerance_sec,
                               .samples_per_step = options.guard_samples_per_step,
                               .rearm_band = options.guard_rearm_band};
  // Event times, once each.
  std::vector<std::pair<std::string, double>> poincare_bottoms;
  long long poincare_steps = 0, poincare_evals = 0, poincare_events = 0;
  {
    Simulator sim(hoppers.get_diagram(), options);
    const SimulatorStatus s = sim.AdvanceTo(T);
    if (!s.succeeded()) throw std::runtime_error(s.FormatMessage());
    for (const EventRecord& e : sim.get_event_log().records())
      if (e.guard_name == "bottom")
        poincare_bottoms.emplace_back(e.system_path.substr(e.system_path.rfind('/') + 1),
                                      e.time_sec);
    poincare_steps = sim.get_statistics().steps;
    poincare_evals = sim.get_statistics().derivative_evaluations;
    poincare_events = sim.get_statistics().events;
  }
  std::vector<double> hand_times[2], poincare_times[2];
  long long hand_steps = 0, hand_evals = 0;
  {
    HandHoppers model(hoppers.get_params());
    const HandLoopResult r = RunHandLoop(&model, 0.0, model.InitialState(), T, hand_options);
    // Guard k of the hand loop fires touchdown, bottom and lift-off of hopper k in turn;
    // after a bottom reset the hopper is in decompression.
    HandHoppers replay(hoppers.get_params());
    Eigen::VectorXd x = replay.InitialState();
    for (const HandEvent& e : r.events) {
      replay.reset(e.guard, e.time_sec, &x);
      if (replay.is_bottom(e.guard)) hand_times[e.guard].push_back(e.time_sec);
    }
    hand_steps = r.steps;
    hand_evals = r.derivative_evaluations;
  }
  for (const auto& [name, t] : poincare_bottoms) poincare_times[name == "hopper1" ? 0 : 1].push_back(t);
  WriteEvents(args.events_file, poincare_bottoms);

  options.record_events = false;
  Timing best_poincare, best_hand;
  for (int r = 0; r < args.repeats; ++r) {
    Time(&best_poincare, [&] {
      Simulator sim(hoppers.get_diagram(), options);
      sim.AdvanceTo(T);
    });
    Time(&best_hand, [&] {
      HandHoppers model(hoppers.get_params());
      RunHandLoop(&model, 0.0, model.InitialState(), T, hand_options);
    });
  }
  std::cout << "{" << best_poincare.Json("poincare") << ", " << best_hand.Json("hand")
            << ", \"poincare_steps\": " << poincare_steps << ", \"hand_steps\": " << hand_steps
            << ", \"poincare_derivative_evaluations\": " << poincare_evals
            << ", \"hand_derivative_evaluations\": " << hand_evals
            << ", \"poincare_events\": " << poincare_events
            << ", \"bottoms\": [" << poincare_times[0].size() << ", " << poincare_times[1].size()
            << "], \"hand_bottom_difference_sec\": "
            << Num(std::max(MaxDifference(poincare_times[0], hand_times[0]),
                            MaxDifference(poincare_times[1], hand_times[1])))
            << "}\n";
  return 0;
}

// ------------------------------------------------------------------------------------------
// Limit cycle of the coupled hoppers: FindLimitCycle with the command-line tool's section.
int RunLimitCycle(const Args& args) {
  const diagrams::CoupledHoppers hoppers;
  const auto context = hoppers.get_diagram().CreateDefaultContext();
  LimitCycleFinderOptions options;
  options.simulator = OptionsWithScheme(args.scheme, /*tool_default=*/true);
  if (args.guard_samples >= 0) options.simulator.guard_samples_per_step = args.guard_samples;
  options.section = MakeCoupledHoppersSection();
  options.warmup_crossings = 2;
  options.compute_monodromy = false;
  LimitCycleSummary summary;
  Timing best;
  for (int r = 0; r < args.repeats; ++r)
    Time(&best, [&] { summary = FindLimitCycle(hoppers.get_diagram(), *context, options); });
  std::cout << "{" << best.Json("poincare") << ", \"converged\": "
            << (summary.converged ? "true" : "false") << ", \"period_sec\": "
            << Num(summary.period_sec) << ", \"residual\": " << Num(summary.residual_norm)
            << ", \"iterations\": " << summary.num_iterations
            << ", \"simulations\": " << summary.num_simulations
            << ", \"spectral_radius\": " << Num(summary.spectral_radius) << ", \"fixed_point\": [";
  for (int i = 0; i < summary.fixed_point.size(); ++i)
    std::cout << (i ? ", " : "") << Num(summary.fixed_point[i]);
  std::cout << "]}\n";
  return 0;
}

// ------------------------------------------------------------------------------------------
// The SemiQuad walker with a bare MultibodyModel loop: the same plant modes, switching
// surfaces and relabelling, and the same computed-torque law on the same virtual constraints,
// with M, C v and G computed once per derivative (as the diagram does: its controllers read
// the plant's manipulator_terms output).
class BareWalker {
 public:
  BareWalker(const diagrams::SemiQuadWalkerOptions& o, const diagrams::SemiQuadWalkerPlant& path,
             int steps)
      : model_(models::MakeSemiQuadDescription(o.model)),
        ws_(model_.MakeWorkspace()),
        path_(&path),
        options_(o),
        steps_(steps) {
    std::vector<std::string> actuated;
    for (const char* name : models::kSemiQuadActuatedJoints) actuated.emplace_back(name);
    model_.CalcActuationMatrix(actuated, &B_);
    for (int k = 1; k <= 4; ++k)
      phases_.push_back(diagrams::MakeSemiQuadPhaseConstraint(models::GetSemiQuadGaitPhase(k)));
    phases_.push_back(phases_[2]);  // double support: phase 3's constraint
    phases_[2].CalcConfiguration(models::GetSemiQuadGaitPhase(3).theta_begin_rad, &phase3_start_,
                                 nullptr, nullptr);
    M_.resize(5, 5);
  }
  // At the start of phase `phase` on its constraint at rest at theta.
  Eigen::VectorXd StartOnConstraint(int phase, double theta) {
    Eigen::VectorXd q, dq;
    phases_[phase - 1].CalcConfiguration(theta, &q, &dq, nullptr);
    mode_ = phase - 1;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(14);
    x.head(5) = q;
    return x;
  }
  int num_guards() const { return 1; }  // the active mode's switching surface
  CrossingDirection direction(int) const {
    return mode_ == kPhase1 || mode_ == kPhase2 || mode_ == kPhase4 ? CrossingDirection::kFalling
                                                                    : CrossingDirection::kRising;
  }
  double guard(int, double t, const Eigen::VectorXd& x) const {
    switch (mode_) {
      case kPhase1:
      case kPhase3:
        return x[5];
      case kDoubleSupport:
        return t - ds_start_time_ - options_.plant.double_support_duration_sec;
      default:
        return models::CalcSemiQuadSwingFootHeight(x.head<5>());
    }
  }
  void derivatives(double t, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) const {
    const VirtualConstraint& c = phases_[mode_];
    Eigen::VectorXd y;
    c.CalcOutput(x.head(5), x.segment(5, 5), &y, nullptr);
    xdot->tail(4) = y;
    if (mode_ == kDoubleSupport) {
      const double s = t - ds_start_time_, T = options_.plant.double_support_duration_sec;
      Eigen::VectorXd q, qd, qd_plus, qd_minus;
      path_->CalcDoubleSupportPath(ds_start_pose_, s, nullptr, &qd);
      const double h = 1e-5 * T;
      path_->CalcDoubleSupportPath(ds_start_pose_, s + h, &q, &qd_plus);
      path_->CalcDoubleSupportPath(ds_start_pose_, s - h, &q, &qd_minus);
      xdot->head(5) = qd;
      xdot->segment(5, 5) = (qd_plus - qd_minus) / (2 * h);
      return;
    }
    const auto q = x.head(5), v = x.segment(5, 5);
    model_.CalcMassMatrix(ws_.get(), q, &M_);
    model_.CalcBiasTerm(ws_.get(), q, v, &Cv_);
    model_.CalcGravityTerm(ws_.get(), q, &G_);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(M_);
    // The computed-torque law on y = S q - phi(theta) (systems/virtual_constraint_controller).
    const Eigen::VectorXd& cv = c.theta_coefficients();
    const double theta = cv.dot(q), theta_dot = cv.dot(v);
    Eigen::VectorXd phi, dphi, ddphi;
    c.CalcConstraint(theta, &phi, &dphi, &ddphi);
    const Eigen::MatrixXd& S = c.selection_matrix();
    const Eigen::VectorXd e = S * q - phi;
    const Eigen::VectorXd edot = S * v - dphi * theta_dot;
    const Eigen::VectorXd pid = options_.kp * e + options_.kd * edot + options_.ki * x.tail(4);
    const Eigen::MatrixXd J = S - dphi * cv.transpose();
    const Eigen::VectorXd bias = Cv_ + G_;
    const Eigen::MatrixXd N = J * ldlt.solve(B_);
    const Eigen::VectorXd R = -J * ldlt.solve(bias) - ddphi * theta_dot * theta_dot;
    const Eigen::VectorXd u = N.completeOrthogonalDecomposition().solve(-pid - R);
    xdot->head(5) = v;
    xdot->segment(5, 5) = ldlt.solve(B_ * u - bias);
  }
  void reset(int, double t, Eigen::VectorXd* x) {
    models::SemiQuadVector q_plus, v_plus;
    switch (mode_) {
      case kPhase1:
        mode_ = kPhase2;
        break;
      case kPhase2:
        models::CalcSemiQuadRelabelling(x->head<5>(), models::SemiQuadImpact::kPhase2To3, &q_plus);
        x->head(10).setZero();
        x->head(5) = q_plus;
        ds_start_time_ = t;
        ds_start_pose_ = q_plus;
        mode_ = kDoubleSupport;
        break;
      case kDoubleSupport:
        x->head(10).setZero();
        x->head(5) = phase3_start_;
        mode_ = kPhase3;
        ++completed_;
        break;
      case kPhase3:
        mode_ = kPhase4;
        break;
      default:
        models::CalcSemiQuadRelabelling(x->head<5>(), models::SemiQuadImpact::kPhase4To1, &q_plus);
        models::CalcSemiQuadVelocityRelabelling(x->segment<5>(5), &v_plus);
        x->head(5) = q_plus;
        if (options_.plant.landing == diagrams::SemiQuadLandingVelocity::kStop)
          x->segment(5, 5).setZero();
        else
          x->segment(5, 5) = v_plus;
        mode_ = kPhase1;
    }
  }
  bool stop_after(int) const { return completed_ >= steps_; }

 private:
  enum { kPhase1 = 0, kPhase2 = 1, kPhase3 = 2, kPhase4 = 3, kDoubleSupport = 4 };
  MultibodyModel model_;
  std::unique_ptr<MultibodyWorkspace> ws_;
  const diagrams::SemiQuadWalkerPlant* path_;
  diagrams::SemiQuadWalkerOptions options_;
  Eigen::MatrixXd B_;
  mutable Eigen::MatrixXd M_;
  mutable Eigen::VectorXd Cv_, G_;
  std::vector<VirtualConstraint> phases_;
  Eigen::VectorXd phase3_start_, ds_start_pose_;
  double ds_start_time_ = 0.0;
  int mode_ = kPhase3;
  int completed_ = 0;
  int steps_;
};

// The bare loop models the double support as the prescribed path; where the plant also has
// a dynamic double support, the diagram is set to the path too.
template <typename PlantOptions>
void UseKinematicDoubleSupport(PlantOptions* o) {
  if constexpr (requires { o->double_support; })
    o->double_support = decltype(o->double_support)::kKinematic;
}

SimulatorOptions WalkerSimulatorOptions() {
  SimulatorOptions options;  // the walker tests' tolerances
  options.integrator.relative_tolerance = 1e-10;
  options.integrator.absolute_tolerance = 1e-10;
  return options;
}

int RunWalker(const Args& args) {
  diagrams::SemiQuadWalkerOptions walker_options;
  UseKinematicDoubleSupport(&walker_options.plant);
  const diagrams::SemiQuadWalker walker(walker_options);
  SimulatorOptions options = WalkerSimulatorOptions();
  const HandLoopOptions hand_options{.integrator = options.integrator,
                                     .event_time_tolerance_sec = options.event_time_tolerance_sec,
                                     .samples_per_step = options.guard_samples_per_step,
                                     .rearm_band = options.guard_rearm_band};
  // A step: phases 3, 4, 1, 2 and the double support, back at the phase-3 start.
  auto run_poincare = [&](std::vector<double>* times, double* t_end, long long* steps) {
    auto context = walker.get_diagram().CreateDefaultContext();
    walker.SetStateOnConstraint(context.get(), 3, 0.35, 0.0);  // (B.7), from rest
    Simulator sim(walker.get_diagram(), std::move(context), options);
    sim.StopAtGuard("double_support_to_phase3", args.steps);
    const SimulatorStatus s = sim.AdvanceTo(1e4);
    if (s.reason() != SimulatorStatus::Reason::kReachedGuard)
      throw std::runtime_error(s.FormatMessage());
    if (times)
      for (const EventRecord& e : sim.get_event_log().records()) times->push_back(e.time_sec);
    if (t_end) *t_end = sim.get_context().get_time();
    if (steps) *steps = sim.get_statistics().steps;
  };
  auto run_bare = [&](std::vector<double>* times, long long* steps) {
    BareWalker bare(walker_options, walker.get_plant(), args.steps);
    const Eigen::VectorXd x0 = bare.StartOnConstraint(3, 0.35);
    const HandLoopResult r = RunHandLoop(&bare, 0.0, x0, 1e4, hand_options);
    if (times)
      for (const HandEvent& e : r.events) times->push_back(e.time_sec);
    if (steps) *steps = r.steps;
  };
  std::vector<double> poincare_times, bare_times;
  double t_end = 0.0;
  long long poincare_steps = 0, bare_steps = 0;
  run_poincare(&poincare_times, &t_end, &poincare_steps);
  run_bare(&bare_times, &bare_steps);
  std::vector<std::pair<std::string, double>> ev;
  for (double t : poincare_times) ev.emplace_back("event", t);
  WriteEvents(args.events_file, ev);
  options.record_events = false;
  Timing best_poincare, best_bare;
  for (int r = 0; r < args.repeats; ++r) {
    Time(&best_poincare, [&] { run_poincare(nullptr, nullptr, nullptr); });
    Time(&best_bare, [&] { run_bare(nullptr, nullptr); });
  }
  std::cout << "{" << best_poincare.Json("poincare") << ", " << best_bare.Json("bare")
            << ", \"simulated_sec\": " << Num(t_end) << ", \"events\": " << poincare_times.size()
            << ", \"bare_events\": " << bare_times.size() << ", \"poincare_steps\": "
            << poincare_steps << ", \"bare_steps\": " << bare_steps
            << ", \"event_difference_sec\": " << Num(MaxDifference(poincare_times, bare_times))
            << "}\n";
  return 0;
}

// ------------------------------------------------------------------------------------------
// A ring of n damped oscillators, each coupled to its two neighbours by springs:
//   x_i'' = -omega^2 x_i - c x_i' + k (x_{i-1} - 2 x_i + x_{i+1}).
// As a diagram: per oscillator a LinearSystem (state (x_i, x_i'), input (x_{i-1}, x_{i+1}),
// output x_i) and a Mux of its neighbours' outputs: 2 n blocks, 3 n connections.
constexpr double kOmega = 1.0, kDamping = 0.05, kSpring = 0.5;

Eigen::VectorXd RingInitialState(int n) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * n);
  for (int i = 0; i < n; ++i) x[2 * i] = 1.0 + 0.5 * std::sin(2.0 * kPi * i / n) + 0.1 * (i % 3);
  return x;
}

std::unique_ptr<Diagram> BuildRing(int n) {
  DiagramBuilder builder;
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -(kOmega * kOmega + 2.0 * kSpring), -kDamping;
  Eigen::Matrix2d B;
  B << 0.0, 0.0, kSpring, kSpring;
  Eigen::MatrixXd C(1, 2), D = Eigen::MatrixXd::Zero(1, 2);
  C << 1.0, 0.0;
  const Eigen::VectorXd x0 = RingInitialState(n);
  std::vector<LinearSystem*> oscillators;
  std::vector<Mux*> muxes;
  for (int i = 0; i < n; ++i) {
    auto osc = std::make_unique<LinearSystem>(A, B, C, D);
    osc->set_default_state(x0.segment(2 * i, 2));
    oscillators.push_back(builder.AddNamedSystem("oscillator" + std::to_string(i), std::move(osc)));
    muxes.push_back(builder.AddNamedSystem("neighbours" + std::to_string(i),
                                           std::make_unique<Mux>(std::vector<int>{1, 1})));
  }
  for (int i = 0; i < n; ++i) {
    builder.Connect(oscillators[(i + n - 1) % n]->get_output_port(0), muxes[i]->get_input_port(0));
    builder.Connect(oscillators[(i + 1) % n]->get_output_port(0), muxes[i]->get_input_port(1));
    builder.Connect(muxes[i]->get_output_port(0), oscillators[i]->get_input_port(0));
  }
  return builder.Build("ring");
}

void RingDerivatives(int n, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
  const double a = -(kOmega * kOmega + 2.0 * kSpring);
  for (int i = 0; i < n; ++i) {
    const double left = x[2 * ((i + n - 1) % n)], right = x[2 * ((i + 1) % n)];
    (*xdot)[2 * i] = x[2 * i + 1];
    (*xdot)[2 * i + 1] = a * x[2 * i] - kDamping * x[2 * i + 1] + kSpring * (left + right);
  }
}

int RunRing(const Args& args) {
  SimulatorOptions options;  // the simulator's default tolerances (1e-10)
  std::cout << "{\"rings\": [";
  bool first = true;
  for (int n : args.sizes) {
    const std::unique_ptr<Diagram> ring = BuildRing(n);
    // Enough simulated time for about 0.1 s of wall time in the diagram.
    const double T = n <= 1 ? 400.0 : n <= 10 ? 200.0 : n <= 100 ? 20.0 : 2.0;
    Timing best_poincare, best_hand;
    double difference = 0.0;
    long long steps_p = 0, steps_h = 0, evals_p = 0;
    for (int r = 0; r < args.repeats; ++r) {
      Eigen::VectorXd xp, xh;
      Time(&best_poincare, [&] {
        Simulator sim(*ring, options);
        sim.get_mutable_context().set_evaluation_plan_enabled(args.plan);
        sim.AdvanceTo(T);
        xp = sim.get_context().CopyContinuousStateVector();
        steps_p = sim.get_statistics().steps;
        evals_p = sim.get_statistics().derivative_evaluations;
      });
      Time(&best_hand, [&] {
        auto integrator = Integrator::Make(
            IntegrationScheme::kDormandPrince,
            [n](double, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
              RingDerivatives(n, x, xdot);
            },
            options.integrator);
        integrator->Reset(0.0, RingInitialState(n));
        while (integrator->time() < T) integrator->Step(T);
        xh = integrator->state();
        steps_h = integrator->num_steps();
      });
      difference = (xp - xh).cwiseAbs().maxCoeff();
    }
    std::cout << (first ? "" : ", ") << "{\"n\": " << n << ", \"simulated_sec\": " << Num(T)
              << ", " << best_poincare.Json("poincare") << ", " << best_hand.Json("hand")
              << ", \"poincare_steps\": " << steps_p << ", \"poincare_derivative_evaluations\": "
              << evals_p << ", \"hand_steps\": "
              << steps_h << ", \"state_difference\": " << Num(difference) << "}";
    first = false;
  }
  std::cout << "]}\n";
  return 0;
}

// ------------------------------------------------------------------------------------------
// A stiff problem: a DC motor in voltage mode with its armature inductance (electrical time
// constant L / R = 10 us) spinning a rotor (mechanical time constant about 40 ms) from rest
// under a 12 V step, for 1 s. The same data are in stiff_scipy.py. Linear, so the reference
// is exact: x(t) = x_ss + exp(A t) (x0 - x_ss) for x = (i, omega).
namespace dc {
constexpr double kVolts = 12.0, kResistance = 1.0, kInductance = 1e-5, kTorqueConstant = 0.05;
constexpr double kInertia = 1e-4, kDamping = 1e-5;
constexpr double kSampleTimes[] = {1e-5, 3e-5, 1e-4, 1e-3, 1e-2, 0.1, 1.0};

// J omega' = tau - b omega; input joint_torque, output omega.
class Rotor final : public LeafSystem {
 public:
  Rotor() {
    DeclareVectorInputPort("torque", 1);
    DeclareContinuousState(Eigen::VectorXd::Zero(1), {"omega"});
    DeclareVectorOutputPort(
        "omega", 1,
        [](const LeafContext& c, Eigen::VectorXd* y) { *y = c.get_continuous_state(); },
        Prerequisites::Of({Source::kContinuousState}));
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    (*xdot)[0] = (get_input_port(0).Eval(c)[0] - kDamping * c.get_continuous_state()[0]) / kInertia;
  }
};

Eigen::Vector2d Exact(double t) {
  Eigen::Matrix2d a;
  a << -kResistance / kInductance, -kTorqueConstant / kInductance, kTorqueConstant / kInertia,
      -kDamping / kInertia;
  const Eigen::Vector2d b(kVolts / kInductance, 0.0);
  const Eigen::Vector2d x_ss = -a.partialPivLu().solve(b);
  // Sylvester's formula with A's real, distinct eigenvalues l1, l2:
  // exp(A t) = (e^(l1 t) (A - l2 I) - e^(l2 t) (A - l1 I)) / (l1 - l2).
  const double mean = 0.5 * a.trace(), det = a.determinant();
  const double root = std::sqrt(mean * mean - det), l1 = mean + root, l2 = mean - root;
  const Eigen::Matrix2d i2 = Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d e =
      (std::exp(l1 * t) * (a - l2 * i2) - std::exp(l2 * t) * (a - l1 * i2)) / (l1 - l2);
  return x_ss + e * (Eigen::Vector2d::Zero() - x_ss);
}
}  // namespace dc

int RunDcMotor(const Args& args) {
  DiagramBuilder builder;
  DcMotorParams params;
  params.torque_constant_N_m_per_A = dc::kTorqueConstant;
  params.armature_resistance_ohm = dc::kResistance;
  params.armature_inductance_H = dc::kInductance;
  auto* motor = builder.AddNamedSystem(
      "motor", std::make_unique<DcMotor>(DcMotorCommand::kVoltage, params));
  auto* rotor = builder.AddNamedSystem("rotor", std::make_unique<dc::Rotor>());
  auto* source = builder.AddNamedSystem("voltage", std::make_unique<Constant>(dc::kVolts));
  builder.Connect(source->output_port(), motor->command_input_port());
  builder.Connect(rotor->get_output_port(0), motor->joint_speed_input_port());
  builder.Connect(motor->joint_torque_output_port(), rotor->get_input_port(0));
  const auto diagram = builder.Build("dc_motor");
  std::cout << "{\"runs\": [";
  bool first = true;
  for (double tol : {1e-4, 1e-6, 1e-8, 1e-10}) {
    SimulatorOptions options = OptionsWithScheme(args.scheme.empty() ? "radau5" : args.scheme);
    options.integrator.relative_tolerance = tol;
    options.integrator.absolute_tolerance = tol;
    // The error at the sample times, relative to the largest |i| and |omega| (the state's
    // order is the diagram's: motor current, then rotor speed).
    double error = 0.0;
    long long steps = 0, evals = 0;
    {
      Simulator sim(*diagram, options);
      for (double t : dc::kSampleTimes) {
        const SimulatorStatus s = sim.AdvanceTo(t);
        if (!s.succeeded()) throw std::runtime_error(s.FormatMessage());
        const Eigen::VectorXd x = sim.get_context().CopyContinuousStateVector();
        const Eigen::Vector2d exact = dc::Exact(t);
        error = std::max({error, std::abs(x[0] - exact[0]) / 12.0,
                          std::abs(x[1] - exact[1]) / 240.0});
      }
      steps = sim.get_statistics().steps;
      evals = sim.get_statistics().derivative_evaluations;
    }
    Timing best;
    for (int r = 0; r < args.repeats; ++r)
      Time(&best, [&] {
        Simulator sim(*diagram, options);
        for (double t : dc::kSampleTimes) sim.AdvanceTo(t);
      });
    std::cout << (first ? "" : ", ") << "{\"tolerance\": " << Num(tol) << ", "
              << best.Json("poincare") << ", \"error\": " << Num(error) << ", \"steps\": " << steps
              << ", \"derivative_evaluations\": " << evals << "}";
    first = false;
  }
  std::cout << "]}\n";
  return 0;
}

}  // namespace
}  // namespace poincare::peers

int main(int argc, char** argv) {
  using namespace poincare::peers;
  try {
    const Args args = Parse(argc, argv);
    if (args.command == "hoppers") return RunHoppers(args);
    if (args.command == "walker") return RunWalker(args);
    if (args.command == "limit-cycle") return RunLimitCycle(args);
    if (args.command == "dc-motor") return RunDcMotor(args);
    if (args.command == "ring") return RunRing(args);
    std::cerr << "usage: peer_comparison hoppers|walker|limit-cycle|ring|dc-motor [--repeats N] ...\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "peer_comparison: " << e.what() << "\n";
    return 1;
  }
}
