// The SemiQuad of Breivik's thesis in the command-line tool: the walker on the Appendix B
// gait (semiquad-walker, with the periodic transverse LQR as controller=transverse) and the
// gait's reduced-dynamics check (gait-check semiquad).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>

#include "poincare/cli/entries/builtin.h"
#include "poincare/cli/entries/support.h"
#include "poincare/cli/gnuplot_runner.h"
#include "poincare/framework/error.h"
#include "poincare/studies/gait_check.h"
#include "poincare/studies/json.h"
#include "poincare/studies/semiquad_transverse.h"
#include "poincare/studies/semiquad_walk.h"

namespace poincare::cli {

using entries::ModelBase;

namespace {

// The laws `--set controller=NAME` offers on the walker, by SemiQuadControllerName(); a new
// law joins here. The choice after them, "transverse", is the periodic transverse LQR on the
// orbit of studies/semiquad_transverse.h (SemiQuadTransverseModel below).
constexpr VirtualConstraintControlLaw kSemiQuadCliLaws[] = {
    VirtualConstraintControlLaw::kPidOnTimeReference,  // "pid", the default
    VirtualConstraintControlLaw::kComputedTorque,      // "computed-torque"
};
constexpr int kSemiQuadTransverseChoice = static_cast<int>(std::size(kSemiQuadCliLaws));

class SemiQuadWalkerModel final : public ModelBase {
 public:
  explicit SemiQuadWalkerModel(const ParameterValues& v)
      : law_(kSemiQuadCliLaws[static_cast<int>(v.at("controller"))]),
        motors_(v.at("motors") != 0.0),
        steps_(static_cast<int>(v.at("steps"))),
        tolerance_(v.at("tolerance")) {
    POINCARE_THROW_UNLESS(v.at("steps") == std::floor(v.at("steps")), "steps = ", v.at("steps"),
                          " is not a whole number.");
    POINCARE_THROW_UNLESS(v.at("push") == 1.0, "push = ", v.at("push"), " is offered with "
                          "controller=transverse only; leave it at 1.");
    diagrams::SemiQuadWalkerOptions o = diagrams::MakeSemiQuadWalkerOptions(law_, motors_);
    const bool dynamic = v.at("double_support") != 0.0;
    const double duration = v.at("ds_duration");
    if (dynamic) o.plant = diagrams::MakeSemiQuadDynamicDoubleSupportOptions();
    if (duration > 0.0) o.plant.double_support_duration_sec = duration;
    AddSemiQuadNominalPhases(&o);
    walker_ = std::make_unique<diagrams::SemiQuadWalker>(o);
  }
  const System& get_system() const final { return walker_->get_diagram(); }
  std::unique_ptr<Context> MakeContext() const final {
    return MakeSemiQuadWalkStartContext(*walker_);
  }
  LimitCycleFinderOptions MakeFinderOptions() const final {
    LimitCycleFinderOptions o = MakeSemiQuadStepToStepFinderOptions(*walker_);
    if (tolerance_ > 0.0) {
      o.simulator.integrator.relative_tolerance = tolerance_;
      o.simulator.integrator.absolute_tolerance = tolerance_;
    }
    return o;
  }
  void AddCycleReport(const LimitCycleSummary& s, std::ostream* out, Json* json) const final {
    const std::string note = CycleNote(s);
    if (out) *out << "  note              " << note << "\n";
    if (json) (*json)["note"] = note;
  }
  std::optional<CliSimulateReport> Simulate(const std::string& csv_path) const final {
    SemiQuadWalkOptions o;
    o.walker = walker_->options();
    o.steps = steps_;
    if (tolerance_ > 0.0) {
      o.simulator.integrator.relative_tolerance = tolerance_;
      o.simulator.integrator.absolute_tolerance = tolerance_;
    }
    o.record_trajectory = !csv_path.empty();
    const SemiQuadWalkReport walk = SimulateSemiQuadWalk(o);
    if (!csv_path.empty()) walk.WriteCsv(csv_path);
    CliSimulateReport r;
    r.succeeded = !walk.fell && walk.steps_completed == steps_;
    r.message = walk.message;
    r.json = walk;
    r.text = FormatWalk(walk);
    r.plot_commands = PlotCommands(csv_path);
    r.plot_width = 1200;
    r.plot_height = 900;
    return r;
  }

 private:
  std::string CycleNote(const LimitCycleSummary& s) const {
    std::string note;
    if (walker_->options().plant.double_support == diagrams::SemiQuadDoubleSupport::kKinematic)
      note = "the kinematic double support puts the robot at the phase-3 start at rest every "
             "step (and the controller restarts at each switch), so the step-to-step map is "
             "constant: its multipliers are the simulation's noise over the difference step "
             "(spectral radius " + FormatNumber(s.spectral_radius) + ")";
    else
      note = "the dynamic double support tracks a rest-to-rest path from wherever the robot "
             "landed, so a landing's error reaches the next step only through the tracking "
             "error at the phase-3 start (spectral radius " + FormatNumber(s.spectral_radius) +
             ")";
    if (law_ == VirtualConstraintControlLaw::kPidOnTimeReference)
      note += std::string(note.empty() ? "" : "; ") +
              "the PID's step is only as smooth as its simulation (references and torques in "
              "time): the residual stays near 1e-8 at any integrator tolerance, so the finder "
              "converges at 1e-7 (MakeSemiQuadStepToStepFinderOptions())";
    return note;
  }

  static std::string FormatNumber(double x, int precision = 3) {
    std::ostringstream out;
    out.precision(precision);
    out << x;
    return out.str();
  }

  static std::string FormatWalk(const SemiQuadWalkReport& w) {
    std::ostringstream out;
    out.precision(6);
    out << "  " << w.message << "\n"
        << (w.step_measures_unavailable.empty()
                ? "  step length       " + FormatNumber(w.step_length_m, 6) + " m, step time " +
                      FormatNumber(w.step_time_sec, 6) + " s, speed " +
                      FormatNumber(w.speed_m_per_s, 6) + " m/s\n"
                : "  step length       not measured: " + w.step_measures_unavailable + "\n")
        << "  min normal force  " << w.min_normal_force_N << " N (front foot)";
    if (std::isfinite(w.min_rear_normal_force_N))
      out << ", rear foot in double support " << w.min_rear_normal_force_N << " N"
          << (w.min_rear_normal_force_N < 0.0 ? " (a pull: the contact holds the foot)" : "");
    out << "\n  max |I| by phase  ";
    for (int k = 0; k < 4; ++k) out << (k ? ", " : "") << w.max_abs_integral[k];
    out << " [rad^2/s^2]\n"
        << "  deviation at the phase-4 to phase-1 switch (theta, theta') [rad, rad/s]; growth "
        << (std::isfinite(w.deviation_growth) ? FormatNumber(w.deviation_growth, 6)
                                               : std::string("not measured (no step)"))
        << "\n";
    for (const SemiQuadStepRecord& s : w.steps)
      out << "    " << std::setw(4) << s.step << "  t = " << std::setw(9) << s.time_sec << " s  "
          << std::setw(12) << s.theta_deviation << "  " << std::setw(12)
          << s.theta_dot_deviation << "\n";
    return out.str();
  }

  // Figures 3.20 (the theta phase portrait with the nominal), 3.9 (the stance knee q2
  // against its reference) and 3.4 (the stance foot's normal force), from the walk's CSV.
  static std::string PlotCommands(const std::string& csv_path) {
    if (csv_path.empty()) return "";
    const std::vector<std::string> columns = SemiQuadWalkReport::CsvColumns();
    auto col = [&](const std::string& name) {  // gnuplot's 1-based column (time is 1)
      return std::to_string(std::find(columns.begin(), columns.end(), name) - columns.begin() + 1);
    };
    const std::string data = GnuplotQuote(csv_path);
    std::ostringstream p;
    p << "set datafile separator ','\nset datafile missing 'nan'\nset grid\n"
      << "set multiplot layout 2,2 title 'SemiQuad walker'\n"
      << "set title 'theta phase portrait (Figure 3.20)'\nset xlabel 'theta [rad]'\n"
      << "set ylabel 'theta dot [rad/s]'\n"
      << "plot " << data << " every ::1 using " << col("q1") << ":" << col("v1")
      << " with points pt 7 ps 0.2 title 'walk', " << data << " every ::1 using "
      << col("theta_nominal") << ":" << col("thetadot_nominal")
      << " with points pt 7 ps 0.1 title 'nominal'\n"
      << "set title 'joint q2 against its reference (Figure 3.9)'\nset xlabel 'time [s]'\n"
      << "set ylabel 'q2 [rad]'\n"
      << "plot " << data << " every ::1 using 1:" << col("q2") << " with lines title 'q2', "
      << data << " every ::1 using 1:" << col("q2_ref")
      << " with lines dashtype 2 title 'reference'\n"
      << "set title 'normal force (Figure 3.4)'\nset ylabel 'f_z [N]'\n"
      << "plot " << data << " every ::1 using 1:" << col("stance_fz")
      << " with lines title 'stance foot', " << data << " every ::1 using 1:" << col("rear_fz")
      << " with lines title 'rear foot'\n"
      << "unset multiplot\n";
    return p.str();
  }

  VirtualConstraintControlLaw law_;
  bool motors_;
  int steps_;
  double tolerance_;
  std::unique_ptr<diagrams::SemiQuadWalker> walker_;
};

// controller=transverse: the periodic transverse LQR (docs/transverse_linearization.md,
// section 5) on its orbit, the Appendix B gait with the lines anchored at the switches and the
// double support as a fixed displacement, so that landing errors reach the next step. The
// study (linearization and periodic Riccati solution) takes 10-20 s to build.
class SemiQuadTransverseModel final : public ModelBase {
 public:
  explicit SemiQuadTransverseModel(const ParameterValues& v)
      : steps_(static_cast<int>(v.at("steps"))), push_(v.at("push")) {
    POINCARE_THROW_UNLESS(v.at("steps") == std::floor(v.at("steps")), "steps = ", v.at("steps"),
                          " is not a whole number.");
    POINCARE_THROW_UNLESS(v.at("motors") == 0.0, "controller=transverse: motors=on is not "
                          "offered (the transverse study's model has the rotors in its link "
                          "inertias, as the walker's motors=off); use motors=off.");
    POINCARE_THROW_UNLESS(v.at("double_support") == 0.0 && v.at("ds_duration") == 0.0,
                          "controller=transverse: its orbit has its own double support (a fixed "
                          "displacement, docs/transverse_linearization.md); leave double_support "
                          "and ds_duration unset.");
    POINCARE_THROW_UNLESS(v.at("tolerance") == 0.0, "controller=transverse: tolerance is "
                          "fixed by the study (1e-10); leave it at 0.");
    study_ = MakeSemiQuadTransverseStudy();
    loop_ = MakeSemiQuadTransverseLoop(*study_, SemiQuadTransverseControl::kTransverseLqr);
  }
  const System& get_system() const final { return *loop_.diagram; }
  std::unique_ptr<Context> MakeContext() const final { return loop_.context->Clone(); }
  LimitCycleFinderOptions MakeFinderOptions() const final { return loop_.finder; }
  void AddCycleReport(const LimitCycleSummary&, std::ostream* out, Json* json) const final {
    const std::string note =
        "transverse LQR on the orbit of docs/transverse_linearization.md section 5 (Appendix "
        "B lines anchored at the switches, double support as a fixed displacement); section "
        "after the phase-4 landing, coordinates q1..q5";
    if (out) *out << "  note              " << note << "\n";
    if (json) (*json)["note"] = note;
  }
  std::optional<CliSimulateReport> Simulate(const std::string& csv_path) const final {
    POINCARE_THROW_UNLESS(csv_path.empty(), "controller=transverse: --csv and --plot are not "
                          "offered; the example semiquad_transverse --plot draws K(t) and "
                          "x_perp.");
    const SemiQuadPushResponse r = SimulateSemiQuadPush(
        *study_, SemiQuadTransverseControl::kTransverseLqr, push_, steps_);
    CliSimulateReport report;
    report.succeeded = r.completed;
    report.message = r.message;
    report.json = {{"controller", "transverse"},
                   {"push_velocity_scale", push_},
                   {"steps_requested", steps_},
                   {"steps_completed", static_cast<int>(r.landing_errors.size())},
                   {"fell", !r.completed},
                   {"recovered", r.recovered},
                   {"landing_errors", r.landing_errors},
                   {"message", r.message}};
    std::ostringstream text;
    text.precision(6);
    text << "  " << r.message << "\n  velocities scaled by " << push_
         << " in the middle of phase 4; |q - q*| [rad] after each phase-4 landing:\n";
    for (size_t k = 0; k < r.landing_errors.size(); ++k)
      text << "    " << std::setw(4) << k + 1 << "  " << r.landing_errors[k] << "\n";
    text << "  " << (r.recovered ? "recovered" : "not recovered") << " (last error below 1e-3 "
         << "rad)\n";
    report.text = text.str();
    return report;
  }

 private:
  int steps_;
  double push_;
  std::unique_ptr<SemiQuadTransverseStudy> study_;
  SemiQuadTransverseLoop loop_;
};

}  // namespace

void RegisterSemiQuad(DiagramRegistry* registry) {
  std::vector<std::string> controllers;
  for (VirtualConstraintControlLaw law : kSemiQuadCliLaws)
    controllers.emplace_back(SemiQuadControllerName(law));
  controllers.emplace_back("transverse");
  registry->Register(
      {.name = "semiquad-walker",
       .description = "the SemiQuad walking the Appendix B gait (Breivik's thesis, 3.6): "
                      "simulate walks it, limit-cycle finds its step-to-step cycle",
       .parameters = {{.name = "controller", .default_value = 0.0,
                       .description = "the joint control law", .sweepable = false,
                       .choices = controllers},
                      {.name = "motors", .default_value = 0.0,
                       .description = "DC motors of Table 3.4 between controller and plant",
                       .sweepable = false, .choices = {"off", "on"}},
                      {.name = "steps", .default_value = 20.0,
                       .description = "simulate: steps to walk", .min = 1.0, .max = 1000.0,
                       .sweepable = false, .integer = true},
                      {.name = "tolerance", .default_value = 0.0,
                       .description = "integrator tolerance; 0: the command's own (simulate "
                                      "1e-8, limit-cycle 1e-10)",
                       .min = 0.0, .max = 1e-3, .sweepable = false},
                      {.name = "push", .default_value = 1.0,
                       .description = "simulate, controller=transverse: every velocity scaled "
                                      "by this in the middle of the first phase 4 (1: none)",
                       .min = -10.0, .max = 10.0, .sweepable = false},
                      {.name = "double_support", .default_value = 0.0,
                       .description = "the reconfiguration on two feet: a prescribed path, or "
                                      "dynamics (rear foot held, 3 dof, 4 torques)",
                       .sweepable = false, .choices = {"kinematic", "dynamic"}},
                      {.name = "ds_duration", .default_value = 0.0,
                       .description = "double support's duration [s]; 0: kinematic 0.5, "
                                      "dynamic 2",
                       .min = 0.0, .max = 10.0, .sweepable = false}},
       .make = [](const ParameterValues& v) -> std::unique_ptr<CliModel> {
         if (static_cast<int>(v.at("controller")) == kSemiQuadTransverseChoice)
           return std::make_unique<SemiQuadTransverseModel>(v);
         return std::make_unique<SemiQuadWalkerModel>(v);
       }});
  registry->RegisterGait(
      {.name = "semiquad",
       .description = "the SemiQuad's Appendix B gait (Breivik's thesis, section 3.6)",
       .run = [] {
         const SemiQuadGaitCheck check = CheckSemiQuadGait();
         return CliGaitReport{.ok = check.ok, .message = check.message, .json = check,
                              .text = check.FormatTable()};
       }});
}

}  // namespace poincare::cli
