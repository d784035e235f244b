// The hoppers of Klavins and Koditschek (docs/seeds/klavins_koditschek.md) in the
// command-line tool: one hopper (single-hopper), two coupled by the reference field
// (coupled-hoppers), and the coupled hoppers' return map as a discrete-time system
// (hopper-map).
#include <cmath>
#include <memory>
#include <ostream>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "poincare/analysis/json.h"
#include "poincare/analysis/system_paths.h"
#include "poincare/cli/entries/builtin.h"
#include "poincare/cli/entries/support.h"
#include "poincare/diagrams/coupled_hoppers.h"
#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/models/hopper_analytic.h"
#include "poincare/models/hopper_return_map_system.h"
#include "poincare/models/vertical_hopper.h"
#include "poincare/studies/coupled_hoppers_section.h"
#include "poincare/systems/constant.h"

namespace poincare::cli {

using entries::Concat;
using entries::DurationParameter;
using entries::FormatMultipliers;
using entries::kPi;
using entries::MapDurationParameter;
using entries::ModelBase;
using entries::SortedByMagnitude;

namespace {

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

// Samples per simulated second at the defaults, measured: `poincare simulate NAME --set
// duration=100 --csv F` writes 9421 rows (single-hopper) and 14029 (coupled-hoppers).
constexpr double kSingleHopperSamplesPerSecond = 94.2;
constexpr double kCoupledHoppersSamplesPerSecond = 140.3;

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
  void AddCycleReport(const LimitCycleSummary&, std::ostream* out, Json* json) const final {
    const models::HopperParams p{.omega = params_.omega, .beta = params_.beta};
    const double T = models::CalcPeriod(p, k_b_, k_b_);
    const double mu = 1.0 / (1.0 - k_b_);
    if (out) out->precision(10);
    if (out) *out << "  closed form       period s_kb(kb) = " << T << " s (corrected eq. 14); "
                  << "multiplier f'(kb) = 1/(1 - kb) = " << mu << " (eq. 13)\n";
    if (json) (*json)["closed_form"] = {{"period", T}, {"multiplier", mu}};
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
  void AddCycleReport(const LimitCycleSummary& s, std::ostream* out, Json* json) const final {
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
      (*json)["phase_difference"] = phase;
      (*json)["closed_form"] = {{"period", T},
                                {"exact_map_multipliers", MultipliersToJson(exact)},
                                {"map17_multipliers", MultipliersToJson(map17)}};
    }
  }

 private:
  std::unique_ptr<diagrams::CoupledHoppers> hoppers_;
};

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
  void AddCycleReport(const LimitCycleSummary&, std::ostream* out, Json* json) const final {
    const Eigen::VectorXd fixed = models::HopperReturnMapSystem::CalcFixedPoint(params_);
    const Eigen::VectorXcd values = SortedByMagnitude(
        models::HopperReturnMapSystem::CalcMapJacobian(params_, fixed).eigenvalues());
    const double gain = models::CalcSynchronizationGain(params_.hopper, params_.coupling.k_b);
    if (out) out->precision(10);
    if (out) *out << "  closed forms      fixed point (T, 1/2, T), T = " << fixed[0]
                  << " s; multipliers of the analytic Jacobian"
                  << (params_.map == models::HopperReturnMapSystem::Map::kPaper ? " (19): " : ": ")
                  << FormatMultipliers(values) << "; k_s of (18) = " << gain << " m\n";
    if (json)
      (*json)["closed_form"] = {{"fixed_point", VectorToJson(fixed)},
                                {"multipliers", MultipliersToJson(values)},
                                {"ks_eq18", gain}};
  }

 private:
  models::HopperReturnMapSystem::Params params_;
  std::unique_ptr<models::HopperReturnMapSystem> map_;
};

}  // namespace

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

}  // namespace poincare::cli
