#include "poincare/studies/semiquad_walk.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "poincare/studies/gait_check.h"
#include "poincare/analysis/reduced_dynamics.h"
#include "poincare/framework/error.h"
#include "poincare/framework/output_file.h"

namespace poincare {

using diagrams::CalcSemiQuadSwingFootKinematics;
using diagrams::SemiQuadDoubleSupport;
using diagrams::SemiQuadLandingVelocity;
using diagrams::SemiQuadRearContact;
using diagrams::SemiQuadNominalPhase;
using diagrams::SemiQuadWalker;
using diagrams::SemiQuadWalkerMode;
using diagrams::SemiQuadWalkerOptions;
using diagrams::SemiQuadWalkerPlant;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kDoubleSupportMode = static_cast<int>(SemiQuadWalkerMode::kDoubleSupport);

// The samples of one phase occurrence, for the integral of motion.
struct PhaseSegment {
  int mode = -1;
  std::vector<double> theta, theta_dot;
};

// max |I| over a phase occurrence, I measured from the nominal start (theta0 at rest).
double MaxAbsIntegral(const ReducedDynamics& dynamics, double theta0, bool increasing,
                      const PhaseSegment& segment) {
  std::vector<std::size_t> order(segment.theta.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const double sign = increasing ? 1.0 : -1.0;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return sign * segment.theta[a] < sign * segment.theta[b];
  });
  std::vector<double> along_theta, along_rate;
  double worst = 0.0;
  for (std::size_t i : order) {
    if (sign * (segment.theta[i] - theta0) < 0.0) {  // behind the nominal start: one by one
      worst = std::max(worst, std::abs(dynamics.CalcIntegralOfMotion(
                                  segment.theta[i], segment.theta_dot[i], theta0, 0.0)));
    } else {
      along_theta.push_back(segment.theta[i]);
      along_rate.push_back(segment.theta_dot[i]);
    }
  }
  if (!along_theta.empty()) {
    const Eigen::VectorXd I =
        dynamics.CalcIntegralOfMotionAlong(along_theta, along_rate, theta0, 0.0);
    worst = std::max(worst, I.cwiseAbs().maxCoeff());
  }
  return worst;
}

}  // namespace

std::vector<SemiQuadNominalPhase> MakeSemiQuadNominalPhases(const MultibodyModel& model,
                                                            double sample_period_sec,
                                                            double phase3_start_theta) {
  // Phase 3 from rest at (B.7), 4 from its rest, 1 from rest at (B.1), 2 from its rest
  // (docs/semiquad_gait.md, "How the gait check runs the gait").
  std::vector<SemiQuadNominalPhase> out(4);
  double theta0 = phase3_start_theta;
  for (int k : {3, 4, 1, 2}) {
    if (k == 1) theta0 = models::GetSemiQuadGaitPhase(1).theta_begin_rad;
    const ReducedDynamics dynamics =
        MakeSemiQuadReducedDynamics(model, models::GetSemiQuadGaitPhase(k));
    ReducedSimulationOptions options;
    options.sample_period_sec = sample_period_sec;
    options.max_duration_sec = 5.0;
    options.stop_at_rest = k == 1 || k == 3;
    if (!options.stop_at_rest)
      options.switching_function = [](const Eigen::VectorXd& q) {
        return models::CalcSemiQuadSwingFootHeight(q.head<5>());
      };
    const ReducedTrajectory r = SimulateReducedDynamics(dynamics, theta0, 0.0, options);
    const auto expected = options.stop_at_rest ? ReducedTrajectory::Ending::kRest
                                               : ReducedTrajectory::Ending::kSwitchingSurface;
    POINCARE_THROW_UNLESS(r.ending == expected, "MakeSemiQuadNominalPhases(): phase ", k,
                          " did not end as designed: ", r.message);
    std::vector<double> t, th, thd, thdd;
    std::vector<Eigen::VectorXd> u;
    for (std::size_t i = 0; i < r.time_sec.size(); ++i) {
      if (!t.empty() && r.time_sec[i] - r.time_sec[0] <= t.back()) continue;
      t.push_back(r.time_sec[i] - r.time_sec[0]);
      th.push_back(r.theta[i]);
      thd.push_back(r.theta_dot[i]);
      thdd.push_back(dynamics.CalcThetaDDot(r.theta[i], r.theta_dot[i]));
      u.push_back(dynamics.CalcConstrainedMotion(r.theta[i], r.theta_dot[i]).actuator_input);
    }
    out[k - 1] = SemiQuadNominalPhase(k, std::move(t), std::move(th), std::move(thd),
                                      std::move(thdd), std::move(u));
    theta0 = r.theta_end;
  }
  return out;
}

void AddSemiQuadNominalPhases(SemiQuadWalkerOptions* options) {
  if (!options->nominal_phases.empty()) return;
  const SemiQuadWalkerPlant plant(options->model, options->plant);
  options->nominal_phases =
      MakeSemiQuadNominalPhases(plant.model(), 1e-3, plant.phase3_start_theta());
}

SemiQuadWalkerOptions MakeSemiQuadWalkerOptionsWithNominalPhases(VirtualConstraintControlLaw law,
                                                                 bool motors) {
  SemiQuadWalkerOptions options = diagrams::MakeSemiQuadWalkerOptions(law, motors);
  AddSemiQuadNominalPhases(&options);
  return options;
}

std::unique_ptr<SemiQuadWalker> MakeSemiQuadWalker(VirtualConstraintControlLaw law, bool motors) {
  return std::make_unique<SemiQuadWalker>(MakeSemiQuadWalkerOptionsWithNominalPhases(law, motors));
}

const char* SemiQuadControllerName(VirtualConstraintControlLaw law) {
  switch (law) {
    case VirtualConstraintControlLaw::kComputedTorque: return "computed-torque";
    case VirtualConstraintControlLaw::kPidOnTimeReference: return "pid";
    case VirtualConstraintControlLaw::kPid: return "pid-on-y";
  }
  return "unknown";
}

std::vector<std::string> SemiQuadWalkReport::CsvColumns() {
  std::vector<std::string> c = {"time", "mode"};
  for (int i = 1; i <= 5; ++i) c.push_back("q" + std::to_string(i));
  for (int i = 1; i <= 5; ++i) c.push_back("v" + std::to_string(i));
  for (int i = 2; i <= 5; ++i) c.push_back("q" + std::to_string(i) + "_ref");
  for (int i = 2; i <= 5; ++i) c.push_back("v" + std::to_string(i) + "_ref");
  for (const char* name : {"stance_fx", "stance_fz", "rear_fx", "rear_fz", "theta_nominal",
                           "thetadot_nominal"})
    c.push_back(name);
  return c;
}

std::unique_ptr<Context> MakeSemiQuadWalkStartContext(const SemiQuadWalker& walker) {
  auto context = walker.get_diagram().CreateDefaultContext();
  walker.SetStateOnConstraint(context.get(), 3, walker.get_plant().phase3_start_theta(),
                              0.0);  // (B.7), from rest
  return context;
}

SemiQuadWalkReport SimulateSemiQuadWalk(const SemiQuadWalkOptions& options) {
  const char* fn = "SimulateSemiQuadWalk()";
  POINCARE_THROW_UNLESS(options.steps >= 1, fn, ": steps = ", options.steps, "; expected >= 1.");
  POINCARE_THROW_UNLESS(options.max_phase_duration_sec > 0 && options.theta_margin_rad > 0, fn,
                        ": max_phase_duration_sec = ", options.max_phase_duration_sec,
                        " and theta_margin_rad = ", options.theta_margin_rad,
                        "; expected both > 0 [s], [rad].");
  SemiQuadWalkerOptions walker_options = options.walker;
  AddSemiQuadNominalPhases(&walker_options);
  const SemiQuadWalker walker(walker_options);
  const SemiQuadWalkerPlant& plant = walker.get_plant();
  const Diagram& diagram = walker.get_diagram();
  SemiQuadWalkReport report;
  report.controller = SemiQuadControllerName(options.walker.law);
  report.motors = options.walker.motors;
  report.double_support =
      options.walker.plant.double_support == SemiQuadDoubleSupport::kKinematic ? "kinematic"
                                                                               : "dynamic";
  report.steps_requested = options.steps;
  report.min_normal_force_by_mode_N.fill(kInf);
  report.min_rear_normal_force_N = kInf;

  // Each phase's theta range: the nominal's, widened by the margin.
  std::array<std::pair<double, double>, 4> range;
  for (int k = 0; k < 4; ++k) {
    const std::vector<double>& th = walker.nominal_phases()[k].theta();
    range[k] = {*std::min_element(th.begin(), th.end()) - options.theta_margin_rad,
                *std::max_element(th.begin(), th.end()) + options.theta_margin_rad};
  }

  Simulator simulator(diagram, MakeSemiQuadWalkStartContext(walker), options.simulator);
  const Context* plant_context = &diagram.GetSubsystemContext(plant, simulator.get_context());
  std::string fall;
  double fall_time = 0.0;
  simulator.set_stop_predicate([&](const Context& root) {
    const Context& c = diagram.GetSubsystemContext(plant, root);
    const int mode = static_cast<int>(plant.GetMode(c));
    const double theta = plant.state_output_port().Eval(c)[0];
    const double fz = plant.ground_reaction_output_port().Eval(c)[1];
    const double rear_fz = plant.rear_ground_reaction_output_port().Eval(c)[1];
    const double elapsed = plant.mode_time_output_port().Eval(c)[0];
    std::ostringstream why;
    why.precision(6);
    if (std::isfinite(fz)) {
      report.min_normal_force_by_mode_N[mode] = std::min(report.min_normal_force_by_mode_N[mode], fz);
      if (fz <= 0.0) why << "the stance foot's normal force fell to " << fz << " N";
    }
    if (mode == kDoubleSupportMode && std::isfinite(rear_fz)) {
      report.min_rear_normal_force_N = std::min(report.min_rear_normal_force_N, rear_fz);
      // The rear foot lifts off at rear_fz = 0 (the plant's guard); below is a pull, which
      // only a bilateral contact can give.
      if (rear_fz < -1e-6 && options.walker.plant.rear_contact == SemiQuadRearContact::kUnilateral)
        why << "the rear foot's normal force fell to " << rear_fz << " N";
    }
    if (mode < 4 && (theta < range[mode].first || theta > range[mode].second))
      why << "theta = " << theta << " left phase " << mode + 1 << "'s range ["
          << range[mode].first << ", " << range[mode].second << "]";
    if (elapsed > options.max_phase_duration_sec)
      why << "mode " << mode << " did not end within " << options.max_phase_duration_sec << " s";
    if (why.str().empty()) return false;
    fall = why.str();
    fall_time = root.get_time();
    return true;
  });
  simulator.StopAtGuard("semiquad/phase4_to_phase1", options.steps);
  const int log_state = simulator.AddLoggedPort(plant.state_output_port());
  const int log_mode = simulator.AddLoggedPort(plant.mode_output_port());
  const int log_force = simulator.AddLoggedPort(plant.ground_reaction_output_port());
  const int log_rear = simulator.AddLoggedPort(plant.rear_ground_reaction_output_port());
  const int log_ref = simulator.AddLoggedPort(walker.get_controller().reference_output_port());
  const int log_ds_ref =
      simulator.AddLoggedPort(walker.get_double_support_controller().reference_output_port());
  const int log_mode_time = simulator.AddLoggedPort(plant.mode_time_output_port());
  const double horizon = options.steps * 5 * options.max_phase_duration_sec + 1.0;
  const SimulatorStatus status = simulator.AdvanceTo(horizon);
  (void)plant_context;
  report.final_time_sec = simulator.get_context().get_time();

  // Steps, step length and time from the landings.
  const std::vector<EventRecord>& events = simulator.get_event_log().records();
  const SemiQuadNominalPhase& nominal4 = walker.nominal_phases()[3];
  double advance = 0.0, first_landing_time = -1.0, last_landing_time = -1.0;
  for (const EventRecord& e : events) {
    const bool front = e.guard_name == "phase2_to_double_support";
    const bool back = e.guard_name == "phase4_to_phase1";
    if (!front && !back) continue;
    Eigen::Vector2d foot;
    CalcSemiQuadSwingFootKinematics(e.state_before.head(5), Eigen::VectorXd::Zero(5), &foot,
                                    nullptr, nullptr);
    if (!back) {
      if (first_landing_time >= 0.0) advance += foot.x();
      continue;
    }
    SemiQuadStepRecord r;
    r.step = static_cast<int>(report.steps.size()) + 1;
    r.time_sec = e.time_sec;
    r.theta = e.state_before[0];
    r.theta_dot = e.state_before[5];
    r.theta_deviation = r.theta - nominal4.theta_end();
    r.theta_dot_deviation = r.theta_dot - nominal4.theta_dot_end();
    report.steps.push_back(r);
    if (first_landing_time >= 0.0) advance += foot.x();
    if (first_landing_time < 0.0) first_landing_time = e.time_sec;
    last_landing_time = e.time_sec;
  }
  report.steps_completed = static_cast<int>(report.steps.size());
  if (report.steps_completed >= 2) {
    const int n = report.steps_completed - 1;
    report.step_length_m = advance / n;
    report.step_time_sec = (last_landing_time - first_landing_time) / n;
    report.speed_m_per_s = report.step_length_m / report.step_time_sec;
  } else {
    report.step_measures_unavailable = internal::StrCat(
        "the walk completed ", report.steps_completed, report.steps_completed == 1 ? " step" : " steps",
        "; step length, step time and speed need two landings of the back foot");
  }
  if (!report.steps.empty()) {
    auto size = [](const SemiQuadStepRecord& r) {
      return std::max(std::abs(r.theta_deviation), std::abs(r.theta_dot_deviation));
    };
    double worst = 0.0;
    for (const SemiQuadStepRecord& r : report.steps) worst = std::max(worst, size(r));
    const double first = size(report.steps.front());
    report.deviation_growth = first > 0.0 ? worst / first : (worst > 0.0 ? kInf : 1.0);
  }
  double min_force = kInf;
  for (double f : report.min_normal_force_by_mode_N)
    if (std::isfinite(f)) min_force = std::min(min_force, f);
  report.min_normal_force_N = min_force;

  // The verdict.
  report.zeno = status.reason() == SimulatorStatus::Reason::kZeno;
  if (!fall.empty()) {
    report.fell = true;
    report.fall_reason = fall;
    std::ostringstream m;
    m << "fell at t = " << fall_time << " s after " << report.steps_completed << " steps: " << fall;
    report.message = m.str();
  } else if (status.reason() != SimulatorStatus::Reason::kReachedGuard) {
    report.fell = true;
    report.fall_reason = report.zeno ? "Zeno" : "simulator: " + status.FormatMessage();
    report.message = status.FormatMessage();
  } else {
    std::ostringstream m;
    m << "walked " << report.steps_completed << " steps in " << report.final_time_sec << " s";
    report.message = m.str();
  }

  // Samples: the trajectory and the integral of motion per phase.
  const SignalLog& xs = simulator.get_signal_log(log_state);
  const SignalLog& ms = simulator.get_signal_log(log_mode);
  std::vector<PhaseSegment> segments;
  for (int i = 0; i < xs.num_samples(); ++i) {
    const int mode = static_cast<int>(std::lround(ms.sample(i)[0]));
    if (mode < 4) {
      if (segments.empty() || segments.back().mode != mode) segments.push_back({mode, {}, {}});
      segments.back().theta.push_back(xs.sample(i)[0]);
      segments.back().theta_dot.push_back(xs.sample(i)[5]);
    } else if (!segments.empty() && segments.back().mode != -1) {
      segments.push_back({-1, {}, {}});
    }
  }
  report.max_abs_integral.fill(0.0);
  if (options.compute_integral_of_motion) {
    std::vector<ReducedDynamics> dynamics;
    for (int k = 1; k <= 4; ++k)
      dynamics.push_back(MakeSemiQuadReducedDynamics(plant.model(), models::GetSemiQuadGaitPhase(k)));
    for (const PhaseSegment& s : segments) {
      if (s.mode < 0 || s.theta.empty()) continue;
      const SemiQuadNominalPhase& nominal = walker.nominal_phases()[s.mode];
      const bool increasing = nominal.theta_end() > nominal.theta_start();
      report.max_abs_integral[s.mode] =
          std::max(report.max_abs_integral[s.mode],
                   MaxAbsIntegral(dynamics[s.mode], nominal.theta_start(), increasing, s));
    }
  }
  if (options.record_trajectory) {
    const SignalLog& fs = simulator.get_signal_log(log_force);
    const SignalLog& rs = simulator.get_signal_log(log_rear);
    const SignalLog& refs = simulator.get_signal_log(log_ref);
    const SignalLog& ds_refs = simulator.get_signal_log(log_ds_ref);
    const SignalLog& mode_times = simulator.get_signal_log(log_mode_time);
    for (int i = 0; i < xs.num_samples(); ++i) {
      Eigen::VectorXd row(static_cast<int>(SemiQuadWalkReport::CsvColumns().size()) - 1);
      const int mode = static_cast<int>(std::lround(ms.sample(i)[0]));
      Eigen::VectorXd ref = refs.sample(i);
      if (mode == kDoubleSupportMode) {  // the double support's path of q1..q3
        ref.setConstant(std::numeric_limits<double>::quiet_NaN());
        ref.segment(0, 2) = ds_refs.sample(i).segment(1, 2);
        ref.segment(4, 2) = ds_refs.sample(i).segment(4, 2);
      }
      // The nominal (theta*, theta*') of the current phase at its time (NaN in double support).
      Eigen::Vector2d nominal = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
      if (mode < 4)
        walker.nominal_phases()[mode].Evaluate(mode_times.sample(i)[0], &nominal[0], &nominal[1]);
      row << mode, xs.sample(i), ref, fs.sample(i), rs.sample(i), nominal;
      report.time_sec.push_back(xs.times()[i]);
      report.samples.push_back(row);
    }
  }
  return report;
}

void SemiQuadWalkReport::WriteCsv(const std::string& path) const {
  POINCARE_THROW_UNLESS(!samples.empty(), "SemiQuadWalkReport::WriteCsv(): no trajectory was "
                        "recorded; set SemiQuadWalkOptions::record_trajectory.");
  OutputFile out(path, "SemiQuadWalkReport::WriteCsv()");
  std::ostream& file = out.stream();
  const std::vector<std::string> columns = CsvColumns();
  for (std::size_t c = 0; c < columns.size(); ++c) file << (c ? "," : "") << columns[c];
  file << "\n";
  file.precision(12);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    file << time_sec[i];
    for (int c = 0; c < samples[i].size(); ++c) file << "," << samples[i][c];
    file << "\n";
  }
  out.Commit();
}

LimitCycleFinderOptions MakeSemiQuadStepToStepFinderOptions(const SemiQuadWalker& walker) {
  LimitCycleFinderOptions o;
  o.section = PoincareSection::AtGuard("semiquad/phase4_to_phase1");
  for (int i = 1; i <= 5; ++i) o.section.AddContinuousCoordinate("semiquad/q" + std::to_string(i));
  if (walker.options().plant.landing == SemiQuadLandingVelocity::kCarry)
    for (int i = 1; i <= 5; ++i) o.section.AddContinuousCoordinate("semiquad/v" + std::to_string(i));
  o.warmup_crossings = 1;
  o.max_return_time_sec = 20.0;
  o.compute_monodromy = false;
  o.simulator.integrator.relative_tolerance = 1e-10;
  o.simulator.integrator.absolute_tolerance = 1e-10;
  // The residual is set against the simulation's accuracy. Under the PID against references
  // in time a step repeats only to ~1e-8 whatever the integrator tolerance (measured: the
  // residual stalls at 1.44e-8 at 1e-10 and at 4.7e-8 at 1e-12, while computed torque
  // reaches 2e-15): the references and feed-forward torques are sampled in time (torques
  // interpolated linearly between 1 ms samples), so the closed loop is not smooth in time and
  // the step does not converge with the tolerance. A limit of 1e-8 stalls; 1e-7 converges.
  o.residual_tolerance = 1e-7;
  return o;
}

}  // namespace poincare
