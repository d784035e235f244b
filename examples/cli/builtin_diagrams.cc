// The diagrams the command-line tool knows. Each is one Register...() function that
// describes its parameters and builds a CliModel; RegisterBuiltinDiagrams() lists them, so a
// new diagram joins with one function and one line there.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <ostream>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "../gnuplot_runner.h"
#include "cli.h"
#include "poincare/studies/coupled_hoppers_section.h"
#include "poincare/analysis/parameter_sweep.h"
#include "poincare/studies/semiquad_transverse.h"
#include "poincare/studies/semiquad_walk.h"
#include "poincare/analysis/system_paths.h"
#include "poincare/diagrams/coupled_hoppers.h"
#include "poincare/diagrams/two_ball_juggler.h"
#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/models/hopper_analytic.h"
#include "poincare/models/hopper_return_map_system.h"
#include "poincare/models/juggler_analytic.h"
#include "poincare/models/juggler_return_map_system.h"
#include "poincare/models/vertical_hopper.h"
#include "poincare/systems/constant.h"
#include "van_der_pol.h"

namespace poincare::cli {
namespace {

constexpr double kPi = std::numbers::pi;

// A model whose sweepable parameters are numeric parameters of its system (one or several
// at once, with a scale: k_s is the coupler's kappa_2 times 2 pi).
class ModelBase : public CliModel {
 public:
  struct Target {
    std::string path;  // "coupler/kappa_2"
    double scale = 1.0;  // the system's value = scale * the tool's value
  };
  void SetParameter(const std::string& name, double value, Context* context) const final {
    const auto it = targets_.find(name);
    POINCARE_THROW_UNLESS(it != targets_.end(), "parameter '", name,
                          "' cannot be swept; set it with --set instead.");
    for (const Target& t : it->second) {
      const ParameterLocator p = FindNumericParameter(get_system(), t.path);
      LeafContext& leaf = context->GetMutableLeafContext(p.leaf.leaf_index);
      Eigen::VectorXd v = leaf.get_numeric_parameter(p.parameter_index);
      v[p.element] = t.scale * value;
      leaf.SetNumericParameter(p.parameter_index, v);
    }
  }
  double default_duration_sec() const final { return duration_; }

 protected:
  void AddTarget(const std::string& name, std::vector<Target> targets) {
    targets_[name] = std::move(targets);
  }
  double duration_ = 10.0;

 private:
  std::map<std::string, std::vector<Target>> targets_;
};

JsonValue MultipliersToJson(const Eigen::VectorXcd& values) {
  JsonValue out = JsonValue::Array();
  for (int i = 0; i < values.size(); ++i) out.Append(MultiplierToJson(values[i]));
  return out;
}

std::string FormatMultipliers(const Eigen::VectorXcd& values) {
  std::ostringstream out;
  out.precision(9);
  for (int i = 0; i < values.size(); ++i) {
    if (i) out << ", ";
    out << values[i].real();
    if (std::abs(values[i].imag()) > 1e-14) out << (values[i].imag() < 0 ? " - " : " + ")
                                                << std::abs(values[i].imag()) << "i";
  }
  return out.str();
}

Eigen::VectorXcd SortedByMagnitude(Eigen::VectorXcd v) {
  std::sort(v.data(), v.data() + v.size(), [](const std::complex<double>& a,
                                              const std::complex<double>& b) {
    return std::abs(a) > std::abs(b) || (std::abs(a) == std::abs(b) && a.imag() > b.imag());
  });
  return v;
}


// The field's rebound R(phi) = kappa1 - 2 pi kappa2 sin(2 pi phi) (docs/seeds/
// klavins_koditschek.md, section 3) is the phase velocity a ball gets at its hit, and the
// paddle sends it up at g / (2 R): R must stay > 0 for every phase, 2 pi |kappa2| < kappa1.
// With R <= 0 the "rebound" sends the ball down through the paddle.
std::string CheckJugglingField(const ParameterValues& v) {
  const double kappa1 = v.at("kappa1"), kappa2 = v.at("kappa2");
  if (2.0 * kPi * std::abs(kappa2) < kappa1) return "";
  std::ostringstream why;
  why.precision(6);
  why << "kappa2 = " << kappa2 << " is too large for kappa1 = " << kappa1
      << ": the rebound's phase velocity kappa1 - 2 pi kappa2 sin(2 pi phi) must stay > 0, "
      << "so |kappa2| < kappa1 / (2 pi) = " << kappa1 / (2.0 * kPi);
  return why.str();
}

// The coupled hoppers' set-point reset k_b - k_s sin(2 pi phi) must stay below 1 m (the
// thrust law's 1 - x_b): kb + |ks| < 1 (diagrams::CoupledHoppers checks the same).
std::string CheckHopperCoupling(const ParameterValues& v) {
  const double kb = v.at("kb"), ks = v.at("ks");
  if (kb + std::abs(ks) < 1.0) return "";
  std::ostringstream why;
  why.precision(6);
  why << "kb + |ks| = " << kb + std::abs(ks) << " must be < 1 (the set-point reset kb - ks "
      << "sin(2 pi phi) must stay below the thrust law's 1 m)";
  return why.str();
}

// The hopper `path` at the end of a run: in flight its leg must be above the touchdown
// height x = 0, and on the ground (compression, decompression) at or below it; otherwise a
// touchdown or a lift-off was missed and the body went through the surface.
std::string CheckHopperFinalState(const System& root, const Context& context,
                                  const std::string& path) {
  const LeafLocator leaf = FindLeaf(root, path);
  const LeafContext& c = context.get_leaf_context(leaf.leaf_index);
  const int mode = static_cast<int>(c.get_discrete_state(0)[0]);
  const double x = c.get_continuous_state()[0];
  constexpr double kTolerance = 1e-6;  // [m], far above the event isolation's
  const bool flight = mode == models::VerticalHopper::kFlight;
  if (std::isfinite(x) && (flight ? x >= -kTolerance : x <= kTolerance)) return "";
  std::ostringstream why;
  why.precision(6);
  why << path << " ends " << (flight ? "in flight" : "on the ground") << " at x = " << x
      << " m, " << (flight ? "below" : "above") << " the touchdown height x = 0: a "
      << (flight ? "touchdown" : "lift-off") << " was missed";
  return why.str();
}

}  // namespace

std::string FindBallBelowPaddle(const SignalLog& log) {
  constexpr double kTolerance = 1e-6;  // [m], far above the impact's isolation error
  const std::vector<std::string>& names = log.column_names();
  for (size_t c = 0; c < names.size(); ++c) {
    const std::string& name = names[c];
    if (name.size() < 2 || name.compare(name.size() - 2, 2, "/b") != 0) continue;
    for (int i = 0; i < log.num_samples(); ++i) {
      const double b = log.sample(i)[static_cast<int>(c)];
      if (std::isfinite(b) && b >= -kTolerance) continue;
      const double last = log.sample(log.num_samples() - 1)[static_cast<int>(c)];
      std::ostringstream why;
      why.precision(6);
      why << name.substr(0, name.size() - 2) << " went below the paddle (b = 0, where it "
          << "should bounce) at t = " << log.times()[i] << " s and ends at b = " << last
          << " m: an impact was missed";
      return why.str();
    }
  }
  return "";
}

namespace {

// simulate's `duration` [s]: at most what keeps the run's log within kMaxLogBytes
// (MaxLoggedDuration(), cli.h) for `num_logged` values at `samples_per_second`, the rate the
// diagram logs at its defaults (measured: the run's CSV rows over its duration; below).
ParameterSpec DurationParameter(double default_sec, int num_logged, double samples_per_second) {
  // Two significant digits, rounded down, so that `list` and the message show the limit.
  double max = MaxLoggedDuration(num_logged, samples_per_second);
  const double scale = std::pow(10.0, std::floor(std::log10(max)) - 1.0);
  max = std::floor(max / scale) * scale;
  return {.name = "duration", .default_value = default_sec,
          .description = "simulate: length of the run [s]", .min = 0.0, .max = max,
          .min_open = true, .sweepable = false};
}
// The same for a map, one sample per iteration.
ParameterSpec MapDurationParameter(double default_iterations, int num_logged) {
  ParameterSpec spec = DurationParameter(default_iterations, num_logged, 1.0);
  spec.description = "simulate: number of iterations [s, one per second]";
  return spec;
}
// Samples per simulated second at the defaults, measured: `poincare simulate NAME --set
// duration=100 --csv F` writes 9421 rows (single-hopper), 14029 (coupled-hoppers), 1001
// (juggler) and 10927 (van-der-pol).
constexpr double kSingleHopperSamplesPerSecond = 94.2;
constexpr double kCoupledHoppersSamplesPerSecond = 140.3;
constexpr double kJugglerSamplesPerSecond = 10.0;
constexpr double kVanDerPolSamplesPerSecond = 109.3;

// ------------------------------------------------------------------------------------------
class SingleHopperModel final : public ModelBase {
 public:
  explicit SingleHopperModel(const ParameterValues& v) : k_b_(v.at("kb")) {
    params_ = {.omega = v.at("omega"), .beta = v.at("beta")};
    DiagramBuilder builder;
    auto* hopper = builder.AddNamedSystem("hopper", std::make_unique<models::VerticalHopper>(params_));
    hopper->set_default_state({.height = v.at("height"), .velocity = 0.0, .set_point = k_b_});
    auto* set_point = builder.AddNamedSystem("set_point", std::make_unique<Constant>(k_b_));
    builder.Connect(set_point->output_port(), hopper->set_point_input_port());
    diagram_ = builder.Build("single_hopper");
    duration_ = v.at("duration");
    AddTarget("omega", {{"hopper/omega"}});
    AddTarget("beta", {{"hopper/beta"}});
    AddTarget("kb", {{"set_point/value"}});
  }
  const System& get_system() const final { return *diagram_; }
  std::unique_ptr<Context> MakeContext() const final { return diagram_->CreateDefaultContext(); }
  LimitCycleFinderOptions MakeFinderOptions() const final {
    LimitCycleFinderOptions o;
    o.section = PoincareSection::AtGuard("hopper/bottom");
    o.section.AddContinuousCoordinate("hopper/x")
        .AddDiscreteCoordinate("hopper", 1, 0)
        .AddDiscreteCoordinate("hopper", 1, 2)
        .AddDiscreteCoordinate("hopper", 1, 3);
    o.warmup_crossings = 1;
    return o;
  }
  std::string CheckRun(const SignalLog&, const Context& final_context) const final {
    return CheckHopperFinalState(*diagram_, final_context, "hopper");
  }
  void AddCycleReport(const LimitCycleSummary&, std::ostream* out, JsonValue* json) const final {
    const models::HopperParams p{.omega = params_.omega, .beta = params_.beta};
    const double T = models::CalcPeriod(p, k_b_, k_b_);
    const double mu = 1.0 / (1.0 - k_b_);
    if (out) out->precision(10);
    if (out) *out << "  closed form       period s_kb(kb) = " << T << " s (corrected eq. 14); "
                  << "multiplier f'(kb) = 1/(1 - kb) = " << mu << " (eq. 13)\n";
    if (json) json->Set("closed_form", JsonValue::Object().Set("period", T).Set("multiplier", mu));
  }

 private:
  models::VerticalHopper::Params params_;
  double k_b_;
  std::unique_ptr<Diagram> diagram_;
};

// The hopper's own parameters, shared by the hopper entries: omega, beta and the desired
// bottom kb (default `kb`, described as `kb_description`).
std::vector<ParameterSpec> HopperParameters(double kb, const char* kb_description) {
  return {{.name = "omega", .default_value = 6.0,
           .description = "compression spring frequency [rad/s]", .min = 0.0, .min_open = true},
          {.name = "beta", .default_value = 0.1, .description = "damping [-]", .min = 0.0},
          {.name = "kb", .default_value = kb, .description = kb_description, .max = 0.0,
           .max_open = true}};
}

// `base` followed by `more`.
std::vector<ParameterSpec> Concat(std::vector<ParameterSpec> base,
                                  const std::vector<ParameterSpec>& more) {
  base.insert(base.end(), more.begin(), more.end());
  return base;
}

void RegisterSingleHopper(DiagramRegistry* registry) {
  registry->Register(
      {.name = "single-hopper",
       .description = "one vertical hopper, eq. (11), with the thrust law and a constant "
                      "set-point (Klavins-Koditschek 3.1, Figure 3)",
       .parameters = Concat(HopperParameters(-1.5, "set-point: desired bottom [m]"), {
                      {.name = "height", .default_value = 1.0,
                       .description = "initial height, at rest [m]", .min = 0.0,
                       .min_open = true, .sweepable = false},
                      DurationParameter(20.0, 2, kSingleHopperSamplesPerSecond)}),
       .make = [](const ParameterValues& v) { return std::make_unique<SingleHopperModel>(v); }});
}

// ------------------------------------------------------------------------------------------
class CoupledHoppersModel final : public ModelBase {
 public:
  explicit CoupledHoppersModel(const ParameterValues& v) {
    diagrams::CoupledHoppers::Params p;
    p.hopper = {.omega = v.at("omega"), .beta = v.at("beta")};
    p.k_b = v.at("kb");
    p.k_s = v.at("ks");
    for (auto& s : p.initial_states) s.set_point = p.k_b;
    hoppers_ = std::make_unique<diagrams::CoupledHoppers>(p);
    duration_ = v.at("duration");
    AddTarget("omega", {{"hopper1/omega"}, {"hopper2/omega"}});
    AddTarget("beta", {{"hopper1/beta"}, {"hopper2/beta"}});
    AddTarget("kb", {{"coupler/kappa_1"}});
    AddTarget("ks", {{"coupler/kappa_2", 1.0 / (2.0 * kPi)}});
  }
  const System& get_system() const final { return hoppers_->get_diagram(); }
  std::unique_ptr<Context> MakeContext() const final {
    return hoppers_->get_diagram().CreateDefaultContext();
  }
  std::string CheckRun(const SignalLog&, const Context& final_context) const final {
    for (const char* hopper : {"hopper1", "hopper2"}) {
      const std::string why = CheckHopperFinalState(get_system(), final_context, hopper);
      if (!why.empty()) return why;
    }
    return "";
  }
  LimitCycleFinderOptions MakeFinderOptions() const final {
    LimitCycleFinderOptions o;
    o.section = MakeCoupledHoppersSection();
    o.warmup_crossings = 2;
    return o;
  }
  void AddCycleReport(const LimitCycleSummary& s, std::ostream* out, JsonValue* json) const final {
    const auto& p = hoppers_->get_params();
    const models::HopperParams hp{.omega = p.hopper.omega, .beta = p.hopper.beta,
                                  .gravity = p.hopper.gravity};
    const models::HopperCoupling coupling{.k_b = p.k_b, .k_s = p.k_s};
    const double T = models::CalcFixedPointPeriod(hp, p.k_b);
    const Eigen::Vector3d fixed = models::CalcCoupledFixedPoint(hp, coupling);
    const Eigen::VectorXcd map17 = SortedByMagnitude(
        models::CalcCoupledReturnMapJacobian(hp, coupling, fixed).eigenvalues());
    models::Vector5d fixed5;
    fixed5 << fixed, p.k_b, p.k_b;
    const Eigen::VectorXcd exact = SortedByMagnitude(
        models::CalcExactCoupledReturnMapJacobian(hp, coupling, fixed5).eigenvalues());
    const bool cycle = s.converged || s.termination_type == LimitCycleTermination::kUnstable;
    const double phase = cycle && s.period_sec > 0 ? -s.fixed_point[10] / s.period_sec : NAN;
    if (out) {
      out->precision(10);
      if (cycle) *out << "  phase difference  phi_2 = " << phase << " at hopper 1's bottom (1/2: anti-phase)\n";
      *out << "  closed forms      T = a - b kb + c = " << T << " s; exact section map: "
           << FormatMultipliers(exact) << "\n"
           << "                    map (17), not exact for the diagram: "
           << FormatMultipliers(map17) << "\n";
    }
    if (json) {
      json->Set("phase_difference", phase);
      json->Set("closed_form", JsonValue::Object().Set("period", T)
                                   .Set("exact_map_multipliers", MultipliersToJson(exact))
                                   .Set("map17_multipliers", MultipliersToJson(map17)));
    }
  }

 private:
  std::unique_ptr<diagrams::CoupledHoppers> hoppers_;
};

void RegisterCoupledHoppers(DiagramRegistry* registry) {
  registry->Register(
      {.name = "coupled-hoppers",
       .description = "two hoppers phase-locked by the reference field (16) "
                      "(Klavins-Koditschek 3.3, Figure 2)",
       .parameters = Concat(HopperParameters(-2.0, "desired bottom k_b [m]"), {
                      {.name = "ks", .default_value = 0.1,
                       .description = "synchronization gain k_s [m]; kb + |ks| < 1"},
                      DurationParameter(30.0, 4, kCoupledHoppersSamplesPerSecond)}),
       .make = [](const ParameterValues& v) { return std::make_unique<CoupledHoppersModel>(v); },
       .check = CheckHopperCoupling});
}

// ------------------------------------------------------------------------------------------
class JugglerModel final : public ModelBase {
 public:
  explicit JugglerModel(const ParameterValues& v) : phase_(v.at("phase")) {
    const std::string why = CheckJugglingField(v);
    POINCARE_THROW_UNLESS(why.empty(), why);
    diagrams::TwoBallJuggler::Params p;
    p.kappa_1 = v.at("kappa1");
    p.kappa_2 = v.at("kappa2");
    juggler_ = std::make_unique<diagrams::TwoBallJuggler>(p);
    duration_ = v.at("duration");
    AddTarget("kappa1", {{"coupler/kappa_1"}});
    AddTarget("kappa2", {{"coupler/kappa_2"}});
  }
  const System& get_system() const final { return juggler_->get_diagram(); }
  std::unique_ptr<Context> MakeContext() const final {
    auto context = juggler_->get_diagram().CreateDefaultContext();
    // Ball 1 just hit with the rebound of the cycle; ball 2 at `phase` of its flight.
    const auto& p = juggler_->get_params();
    const double v0 = p.gravity / (2.0 * p.kappa_1), t = phase_ / p.kappa_1;
    juggler_->SetInitialStates(context.get(), {.height = 1e-9, .velocity = v0},
                               {.height = v0 * t - 0.5 * p.gravity * t * t,
                                .velocity = v0 - p.gravity * t});
    return context;
  }
  std::string CheckRun(const SignalLog& state_log, const Context&) const final {
    return FindBallBelowPaddle(state_log);
  }
  LimitCycleFinderOptions MakeFinderOptions() const final {
    LimitCycleFinderOptions o;
    o.section = PoincareSection::AtGuard("ball1/impact");
    o.section.AddContinuousCoordinate("ball1/bdot")
        .AddContinuousCoordinate("ball2/b")
        .AddContinuousCoordinate("ball2/bdot")
        .AddDiscreteCoordinate("phase2", 0, 0, DiscreteCoordinateKind::kTimeRelative);
    return o;
  }
  void AddCycleReport(const LimitCycleSummary& s, std::ostream* out, JsonValue* json) const final {
    const auto& p = juggler_->get_params();
    const models::JugglingFieldParams field{.kappa1 = p.kappa_1, .kappa2 = p.kappa_2};
    const Eigen::VectorXcd pair = models::CalcOutOfPhaseMultipliers(field);
    const bool cycle = s.converged || s.termination_type == LimitCycleTermination::kUnstable;
    const double phase = cycle && s.period_sec > 0 ? -s.fixed_point[3] / s.period_sec : NAN;
    if (out) {
      out->precision(10);
      if (cycle) *out << "  phase difference  phi_2 = " << phase << " at ball 1's hit (1/2: out of phase, 0: in phase)\n";
      *out << "  closed forms      map (10) out of phase: " << FormatMultipliers(pair)
           << "; stable for kappa2/kappa1 < 1/(2 pi^2) = " << models::kMaxStableJugglingGainRatio
           << " (here " << p.kappa_2 / p.kappa_1 << ")\n";
    }
    if (json) {
      json->Set("phase_difference", phase);
      json->Set("closed_form", JsonValue::Object()
                                   .Set("out_of_phase_multipliers", MultipliersToJson(pair))
                                   .Set("max_stable_kappa_ratio", models::kMaxStableJugglingGainRatio));
    }
  }

 private:
  double phase_;
  std::unique_ptr<diagrams::TwoBallJuggler> juggler_;
};

void RegisterJuggler(DiagramRegistry* registry) {
  registry->Register(
      {.name = "juggler",
       .description = "two balls juggled by a paddle, phase-regulated by the reference field "
                      "(Klavins-Koditschek 2.2)",
       .parameters = {{.name = "kappa1", .default_value = 1.0,
                       .description = "phase velocity of the cycle [1/s]", .min = 0.0,
                       .min_open = true},
                      {.name = "kappa2", .default_value = 0.01,
                       .description = "field gain [1/s]"},
                      {.name = "phase", .default_value = 0.4,
                       .description = "initial phase of ball 2 when ball 1 is hit [-]",
                       .min = 0.0, .max = 1.0, .max_open = true, .sweepable = false},
                      DurationParameter(20.0, 4, kJugglerSamplesPerSecond)},
       .make = [](const ParameterValues& v) { return std::make_unique<JugglerModel>(v); },
       .check = CheckJugglingField});
}

// ------------------------------------------------------------------------------------------
class HopperMapModel final : public ModelBase {
 public:
  explicit HopperMapModel(const ParameterValues& v) {
    params_.hopper = {.omega = v.at("omega"), .beta = v.at("beta")};
    params_.coupling = {.k_b = v.at("kb"), .k_s = v.at("ks")};
    params_.map = v.at("exact") != 0.0 ? models::HopperReturnMapSystem::Map::kExact
                                       : models::HopperReturnMapSystem::Map::kPaper;
    const Eigen::VectorXd fixed = models::HopperReturnMapSystem::CalcFixedPoint(params_);
    params_.initial_offset = 0.2 * fixed;  // 20% off the fixed point
    params_.initial_offset[1] = -0.1;      // phi_2 = 0.4
    map_ = std::make_unique<models::HopperReturnMapSystem>(params_);
    map_->set_name("map");
    duration_ = v.at("duration");
    AddTarget("omega", {{"omega"}});
    AddTarget("beta", {{"beta"}});
    AddTarget("kb", {{"k_b"}});
    AddTarget("ks", {{"k_s"}});
  }
  const System& get_system() const final { return *map_; }
  std::unique_ptr<Context> MakeContext() const final { return map_->CreateDefaultContext(); }
  LimitCycleFinderOptions MakeFinderOptions() const final {
    LimitCycleFinderOptions o;
    o.section = PoincareSection::AtDiscreteUpdate();
    o.template_on_section = true;
    return o;
  }
  void AddCycleReport(const LimitCycleSummary&, std::ostream* out, JsonValue* json) const final {
    const Eigen::VectorXd fixed = models::HopperReturnMapSystem::CalcFixedPoint(params_);
    const Eigen::VectorXcd values = SortedByMagnitude(
        models::HopperReturnMapSystem::CalcMapJacobian(params_, fixed).eigenvalues());
    const double gain = models::CalcSynchronizationGain(params_.hopper, params_.coupling.k_b);
    if (out) out->precision(10);
    if (out) *out << "  closed forms      fixed point (T, 1/2, T), T = " << fixed[0]
                  << " s; multipliers of the analytic Jacobian"
                  << (params_.map == models::HopperReturnMapSystem::Map::kPaper ? " (19): " : ": ")
                  << FormatMultipliers(values) << "; k_s of (18) = " << gain << " m\n";
    if (json) json->Set("closed_form", JsonValue::Object().Set("fixed_point", fixed)
                                           .Set("multipliers", MultipliersToJson(values))
                                           .Set("ks_eq18", gain));
  }

 private:
  models::HopperReturnMapSystem::Params params_;
  std::unique_ptr<models::HopperReturnMapSystem> map_;
};

void RegisterHopperMap(DiagramRegistry* registry) {
  registry->Register(
      {.name = "hopper-map",
       .description = "the coupled hoppers' return map (17) (or, with exact=1, the exact 5-D "
                      "section map) as a discrete-time system; one step per second",
       .parameters = Concat(HopperParameters(-2.0, "desired bottom k_b [m]"), {
                      {.name = "ks", .default_value = 0.1,
                       .description = "synchronization gain k_s [m]"},
                      {.name = "exact", .default_value = 0.0,
                       .description = "1: the exact 5-D map instead of (17)", .min = 0.0,
                       .max = 1.0, .sweepable = false, .integer = true},
                      MapDurationParameter(30.0, 5)}),
       .make = [](const ParameterValues& v) { return std::make_unique<HopperMapModel>(v); },
       .check = CheckHopperCoupling});
}

// ------------------------------------------------------------------------------------------
class JugglerMapModel final : public ModelBase {
 public:
  explicit JugglerMapModel(const ParameterValues& v) {
    const std::string why = CheckJugglingField(v);
    POINCARE_THROW_UNLESS(why.empty(), why);
    params_.field = {.kappa1 = v.at("kappa1"), .kappa2 = v.at("kappa2")};
    map_ = std::make_unique<models::JugglerReturnMapSystem>(params_);
    map_->set_name("map");
    duration_ = v.at("duration");
    AddTarget("kappa1", {{"kappa_1"}});
    AddTarget("kappa2", {{"kappa_2"}});
  }
  const System& get_system() const final { return *map_; }
  std::unique_ptr<Context> MakeContext() const final { return map_->CreateDefaultContext(); }
  LimitCycleFinderOptions MakeFinderOptions() const final {
    LimitCycleFinderOptions o;
    o.section = PoincareSection::AtDiscreteUpdate();
    o.template_on_section = true;
    return o;
  }
  void AddCycleReport(const LimitCycleSummary&, std::ostream* out, JsonValue* json) const final {
    const Eigen::VectorXcd pair = models::CalcOutOfPhaseMultipliers(params_.field);
    if (out) out->precision(10);
    if (out) *out << "  closed forms      out-of-phase multipliers (modulus q = 2 pi^2 kappa2/kappa1 = "
                  << models::CalcJugglingCouplingNumber(params_.field)
                  << "): " << FormatMultipliers(pair) << ", and 0\n";
    if (json) json->Set("closed_form", JsonValue::Object().Set("out_of_phase_multipliers",
                                                               MultipliersToJson(pair)));
  }

 private:
  models::JugglerReturnMapSystem::Params params_;
  std::unique_ptr<models::JugglerReturnMapSystem> map_;
};

void RegisterJugglerMap(DiagramRegistry* registry) {
  registry->Register(
      {.name = "juggler-map",
       .description = "the juggler's return map (10) as a discrete-time system; one step per "
                      "second",
       .parameters = {{.name = "kappa1", .default_value = 1.0,
                       .description = "phase velocity of the cycle [1/s]", .min = 0.0,
                       .min_open = true},
                      {.name = "kappa2", .default_value = 0.01,
                       .description = "field gain [1/s]"},
                      MapDurationParameter(30.0, 3)},
       .make = [](const ParameterValues& v) { return std::make_unique<JugglerMapModel>(v); },
       .check = CheckJugglingField});
}

// ------------------------------------------------------------------------------------------
class VanDerPolModel final : public ModelBase {
 public:
  explicit VanDerPolModel(const ParameterValues& v)
      : system_(v.at("mu"), v.at("x0"), 0.0), mu_(v.at("mu")) {
    system_.set_name("van_der_pol");
    duration_ = v.at("duration");
    AddTarget("mu", {{"mu"}});
  }
  const System& get_system() const final { return system_; }
  std::unique_ptr<Context> MakeContext() const final { return system_.CreateDefaultContext(); }
  LimitCycleFinderOptions MakeFinderOptions() const final {
    LimitCycleFinderOptions o;
    o.section = PoincareSection::AtFunction(
        "y=0", CrossingDirection::kFalling,
        [](const Context& c) { return c.CopyContinuousStateVector()[1]; });
    o.section.AddContinuousCoordinate("x");
    return o;
  }
  void AddCycleReport(const LimitCycleSummary&, std::ostream* out, JsonValue* json) const final {
    if (mu_ != 1.0) return;
    if (out) *out << "  literature (mu=1) period 6.663286859323130 s (Amore, arXiv:2111.12198)\n";
    if (json) json->Set("literature_period", 6.663286859323130189);
  }

 private:
  VanDerPolOscillator system_;
  double mu_;
};

void RegisterVanDerPol(DiagramRegistry* registry) {
  registry->Register(
      {.name = "van-der-pol",
       .description = "the Van der Pol oscillator x'' - mu (1 - x^2) x' + x = 0 (smooth)",
       .parameters = {{.name = "mu", .default_value = 1.0, .description = "nonlinearity [-]"},
                      {.name = "x0", .default_value = 2.4,
                       .description = "initial x, with x' = 0 [-]", .sweepable = false},
                      DurationParameter(20.0, 2, kVanDerPolSamplesPerSecond)},
       .make = [](const ParameterValues& v) { return std::make_unique<VanDerPolModel>(v); }});
}

// ------------------------------------------------------------------------------------------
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
    if (dynamic) o.plant = models::MakeSemiQuadDynamicDoubleSupportOptions();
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
  void AddCycleReport(const LimitCycleSummary& s, std::ostream* out, JsonValue* json) const final {
    const std::string note = CycleNote(s);
    if (out) *out << "  note              " << note << "\n";
    if (json) json->Set("note", note);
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
    r.json = walk.ToJson();
    r.text = FormatWalk(walk);
    r.plot_commands = PlotCommands(csv_path);
    r.plot_width = 1200;
    r.plot_height = 900;
    return r;
  }

 private:
  std::string CycleNote(const LimitCycleSummary& s) const {
    std::string note;
    if (walker_->options().plant.double_support == models::SemiQuadDoubleSupport::kKinematic)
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
    const std::string data = examples::GnuplotQuote(csv_path);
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
  void AddCycleReport(const LimitCycleSummary&, std::ostream* out, JsonValue* json) const final {
    const std::string note =
        "transverse LQR on the orbit of docs/transverse_linearization.md section 5 (Appendix "
        "B lines anchored at the switches, double support as a fixed displacement); section "
        "after the phase-4 landing, coordinates q1..q5";
    if (out) *out << "  note              " << note << "\n";
    if (json) json->Set("note", note);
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
    JsonValue errors = JsonValue::Array();
    for (double e : r.landing_errors) errors.Append(e);
    report.json.Set("controller", "transverse");
    report.json.Set("push_velocity_scale", push_);
    report.json.Set("steps_requested", steps_);
    report.json.Set("steps_completed", static_cast<int>(r.landing_errors.size()));
    report.json.Set("fell", !r.completed);
    report.json.Set("recovered", r.recovered);
    report.json.Set("landing_errors", std::move(errors));
    report.json.Set("message", r.message);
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

void RegisterSemiQuadWalker(DiagramRegistry* registry) {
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
}

}  // namespace

void RegisterBuiltinDiagrams(DiagramRegistry* registry) {
  RegisterSingleHopper(registry);
  RegisterCoupledHoppers(registry);
  RegisterJuggler(registry);
  RegisterHopperMap(registry);
  RegisterJugglerMap(registry);
  RegisterVanDerPol(registry);
  RegisterSemiQuadWalker(registry);
}

}  // namespace poincare::cli
