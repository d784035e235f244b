// The Van der Pol oscillator in the command-line tool (van-der-pol): its smooth example.
#include <ostream>

#include "poincare/cli/entries/builtin.h"
#include "poincare/cli/entries/support.h"
#include "poincare/cli/entries/van_der_pol.h"

namespace poincare::cli {

using entries::DurationParameter;
using entries::ModelBase;

namespace {

// Samples per simulated second at the defaults, measured: `poincare simulate van-der-pol
// --set duration=100 --csv F` writes 10927 rows.
constexpr double kVanDerPolSamplesPerSecond = 109.3;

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
  void AddCycleReport(const LimitCycleSummary&, std::ostream* out, Json* json) const final {
    if (mu_ != 1.0) return;
    if (out) *out << "  literature (mu=1) period 6.663286859323130 s (Amore, arXiv:2111.12198)\n";
    if (json) (*json)["literature_period"] = 6.663286859323130189;
  }

 private:
  VanDerPolOscillator system_;
  double mu_;
};

}  // namespace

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

}  // namespace poincare::cli
