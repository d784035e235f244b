// The two-ball juggler of Klavins and Koditschek (docs/seeds/klavins_koditschek.md) in the
// command-line tool: the hybrid diagram (juggler) and its return map (10) as a
// discrete-time system (juggler-map).
#include <cmath>
#include <memory>
#include <ostream>
#include <sstream>

#include "poincare/analysis/json.h"
#include "poincare/cli/entries/builtin.h"
#include "poincare/cli/entries/juggler.h"
#include "poincare/cli/entries/support.h"
#include "poincare/diagrams/two_ball_juggler.h"
#include "poincare/models/juggler_analytic.h"
#include "poincare/models/juggler_return_map_system.h"

namespace poincare::cli {

using entries::DurationParameter;
using entries::FormatMultipliers;
using entries::kPi;
using entries::MapDurationParameter;
using entries::ModelBase;

namespace {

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

// Samples per simulated second at the defaults, measured: `poincare simulate juggler --set
// duration=100 --csv F` writes 1001 rows.
constexpr double kJugglerSamplesPerSecond = 10.0;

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
  void AddCycleReport(const LimitCycleSummary& s, std::ostream* out, Json* json) const final {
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
      (*json)["phase_difference"] = phase;
      (*json)["closed_form"] = {{"out_of_phase_multipliers", MultipliersToJson(pair)},
                                {"max_stable_kappa_ratio", models::kMaxStableJugglingGainRatio}};
    }
  }

 private:
  double phase_;
  std::unique_ptr<diagrams::TwoBallJuggler> juggler_;
};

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
  void AddCycleReport(const LimitCycleSummary&, std::ostream* out, Json* json) const final {
    const Eigen::VectorXcd pair = models::CalcOutOfPhaseMultipliers(params_.field);
    if (out) out->precision(10);
    if (out) *out << "  closed forms      out-of-phase multipliers (modulus q = 2 pi^2 kappa2/kappa1 = "
                  << models::CalcJugglingCouplingNumber(params_.field)
                  << "): " << FormatMultipliers(pair) << ", and 0\n";
    if (json) (*json)["closed_form"] = {{"out_of_phase_multipliers", MultipliersToJson(pair)}};
  }

 private:
  models::JugglerReturnMapSystem::Params params_;
  std::unique_ptr<models::JugglerReturnMapSystem> map_;
};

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

}  // namespace poincare::cli
