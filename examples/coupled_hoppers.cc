// Two vertical hoppers synchronised out of phase by the reference field (16), as in
// Figure 2 of Klavins & Koditschek: omega = 6, beta = 0.1, k_b = -2, k_s = 0.1.
//
//   coupled_hoppers [--x1 M --v1 M/S --x2 M --v2 M/S | --random SEED] [--k_b M] [--k_s M]
//                   [--hops N] [--measured] [--csv FILE] [--plot FILE.png] [--json]
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <random>

#include "hybrid_example_flags.h"
#include "poincare/analysis/json.h"
#include "poincare/diagrams/coupled_hoppers.h"
#include "poincare/framework/output_file.h"

namespace poincare::examples {
namespace {

using Json = nlohmann::ordered_json;

using diagrams::CoupledHoppers;
using State = CoupledHoppers::InitialState;

// A random flight or compression state that some bottom with set-point k leads to.
State RandomState(std::mt19937* rng, double k) {
  std::uniform_real_distribution<double> height(-1.5, 10.0), velocity(-8.0, 8.0);
  for (;;) {
    State s{.height = height(*rng), .velocity = velocity(*rng), .set_point = k};
    if (s.height < 0.0 && s.velocity >= 0.0) s.velocity = -s.velocity - 0.1;  // compression
    try {
      models::VerticalHopper::ReconstructCycle({}, s, 0.0);
      return s;
    } catch (const std::exception&) {
      // unreachable from any bottom with this set-point: draw again
    }
  }
}

int DoMain(int argc, char** argv) {
  const Flags flags(
      argc, argv,
      {{"x1", true}, {"v1", true}, {"x2", true}, {"v2", true}, {"random", true}, {"k_b", true},
       {"k_s", true}, {"hops", true}, {"measured", false}, {"csv", true}, {"plot", true},
       {"json", false}},
      "coupled_hoppers [--x1 M --v1 M/S --x2 M --v2 M/S | --random SEED] [--k_b M (-2)] "
      "[--k_s M (0.1)] [--hops N (100)] [--measured] [--csv FILE] [--plot FILE.png] [--json]");
  if (flags.help()) {
    std::cout << flags.usage() << '\n';
    return 0;
  }
  CoupledHoppers::Params params;
  params.k_b = flags.GetDouble("k_b", -2.0);
  params.k_s = flags.GetDouble("k_s", 0.1);
  if (flags.Has("measured")) params.period_source = PhaseEstimator::PeriodSource::kMeasured;
  const int hops = flags.GetInt("hops", 100);
  if (hops < 1 || hops > 1000000) flags.Fail("--hops must be in 1 .. 1000000");
  if (flags.Has("random")) {
    if (flags.Has("x1") || flags.Has("x2") || flags.Has("v1") || flags.Has("v2"))
      flags.Fail("--random and --x1/--v1/--x2/--v2 exclude each other");
    std::mt19937 rng(static_cast<unsigned>(flags.GetInt("random", 0)));
    params.initial_states = {RandomState(&rng, params.k_b), RandomState(&rng, params.k_b)};
  } else {
    params.initial_states[0].height = flags.GetDouble("x1", params.initial_states[0].height);
    params.initial_states[0].velocity = flags.GetDouble("v1", params.initial_states[0].velocity);
    params.initial_states[1].height = flags.GetDouble("x2", params.initial_states[1].height);
    params.initial_states[1].velocity = flags.GetDouble("v2", params.initial_states[1].velocity);
    for (auto& s : params.initial_states) s.set_point = params.k_b;
  }
  std::unique_ptr<CoupledHoppers> hoppers;
  try {
    hoppers = std::make_unique<CoupledHoppers>(params);
  } catch (const std::logic_error& e) {
    flags.Fail(e.what());
  }
  SimulatorOptions options;
  options.integrator.relative_tolerance = 1e-12;
  options.integrator.absolute_tolerance = 1e-12;
  options.event_time_tolerance_sec = 1e-12;
  if (flags.Has("plot")) options.integrator.max_step_sec = 0.02;  // smooth flight curves
  Simulator simulator(hoppers->get_diagram(), options);
  if (flags.Has("plot")) simulator.EnableStateLogging();
  const std::vector<CoupledHoppers::Hop> result = hoppers->SimulateHops(&simulator, hops);
  const CoupledHoppers::Hop& last = result.back();
  const int to_1e3 = CoupledHoppers::CountHopsToPhaseTolerance(result, 1e-3);
  const int to_1e6 = CoupledHoppers::CountHopsToPhaseTolerance(result, 1e-6);

  if (flags.Has("csv")) {
    OutputFile file(flags.GetString("csv"), "--csv");
    std::ostream& csv = file.stream();
    csv << "hop,time_sec,phase_difference,bottom_height_1,bottom_height_2,period_1_sec,"
           "set_point_1\n";
    for (int n = 0; n < hops; ++n) {
      const auto& h = result[n];
      csv << n << ',' << h.time_sec << ',' << h.phase_difference << ',' << h.bottom_height_1
          << ',' << h.bottom_height_2 << ',' << h.period_1 << ',' << h.set_point_1 << '\n';
    }

    file.Commit();
  }
  if (flags.Has("plot")) {
    const TemporaryFile heights(TemporaryFolder(), ".dat"), phases(TemporaryFolder(), ".dat");
    const std::string png = flags.GetString("plot");
    const SignalLog& log = simulator.get_state_log();
    const bool written =
        WritePlotData(png, heights.path(),
                      [&](std::ostream& o) { WriteLogColumns(o, log, {0, 2}); }) &&
        WritePlotData(png, phases.path(), [&](std::ostream& p) {
          for (int n = 0; n < hops; ++n)
            p << n << ' ' << result[n].phase_difference << ' '
              << std::abs(result[n].phase_difference - 0.5) << '\n';
        });
    if (written)
      RunGnuplot(png,
                 "set multiplot layout 2,1\nset title 'two hoppers, omega = 6, beta = 0.1, "
                     "k_b = " + std::to_string(params.k_b) + ", k_s = " + std::to_string(params.k_s) +
                     "'\nset xlabel 't [s]'\nset ylabel 'x [m]'\nplot " + GnuplotQuote(heights.path()) +
                     " u 1:2 w l t 'hopper 1', '' u 1:3 w l t 'hopper 2'\n"
                     "set title 'phase difference at hopper 1 bottoms'\nset xlabel 'hop'\n"
                     "set ylabel 'phi_2'\nset y2label '|phi_2 - 1/2|'\nset logscale y2\n"
                     "set ytics nomirror\nset y2tics\nplot " + GnuplotQuote(phases.path()) +
                     " u 1:2 w lp t 'phi_2', '' u 1:3 axes x1y2 w l t '|phi_2 - 1/2|'\n"
                     "unset multiplot\n",
                 1200, 800);
  }
  if (flags.Has("json")) {
    Json report = Json::object();
    report["k_b"] = params.k_b;
    report["k_s"] = params.k_s;
    report["hops"] = hops;
    report["period_source"] = flags.Has("measured") ? "measured" : "model";
    Json initial = Json::array();
    for (const auto& s : params.initial_states)
      initial.push_back(Json::array({s.height, s.velocity}));
    report["initial_states"] = initial;
    report["phase_difference"] = last.phase_difference;
    report["bottom_heights"] = Json::array({last.bottom_height_1, last.bottom_height_2});
    report["period"] = last.period_1;
    report["hops_to_1e-3"] = to_1e3 < 0 ? Json() : Json(to_1e3);
    report["hops_to_1e-6"] = to_1e6 < 0 ? Json() : Json(to_1e6);
    report["events"] = static_cast<long long>(simulator.get_event_log().size());
    std::cout << DumpJson(report) << '\n';
  } else {
    std::printf("after %d hops: phase difference %.12f, bottoms (%.12f, %.12f) m, period %.12f s\n",
                hops, last.phase_difference, last.bottom_height_1, last.bottom_height_2,
                last.period_1);
    std::printf("hops to |phi_2 - 1/2| < 1e-3: %d; < 1e-6: %d\n", to_1e3, to_1e6);
  }
  return 0;
}

}  // namespace
}  // namespace poincare::examples

int main(int argc, char** argv) {
  namespace ex = poincare::examples;
  return ex::RunExampleMain("coupled_hoppers", ex::DoMain, argc, argv);
}
