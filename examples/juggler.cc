// Two balls juggled out of phase by one paddle (Klavins & Koditschek, section 2.2): the
// reference field sets each ball's phase velocity at its hit to
// R(phi_j) = kappa_1 - 2 pi kappa_2 sin(2 pi phi_j); from a nearly in-phase start the
// phase difference goes to 1/2 (map 10).
//
//   juggler [--kappa_1 HZ] [--kappa_2 HZ] [--restitution A] [--b1 M --v1 M/S --b2 M --v2 M/S]
//           [--hits N] [--csv FILE] [--plot FILE.png] [--json]
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "hybrid_example_flags.h"
#include "poincare/analysis/json.h"
#include "poincare/diagrams/two_ball_juggler.h"
#include "poincare/framework/output_file.h"

namespace poincare::examples {
namespace {

using Json = nlohmann::ordered_json;

using diagrams::TwoBallJuggler;

int CountToTolerance(const std::vector<TwoBallJuggler::Hit>& hits, double tolerance) {
  int n = static_cast<int>(hits.size());
  while (n > 0 && std::abs(hits[n - 1].phase_difference - 0.5) < tolerance) --n;
  return n == static_cast<int>(hits.size()) ? -1 : n;
}

int DoMain(int argc, char** argv) {
  const Flags flags(argc, argv,
                    {{"kappa_1", true}, {"kappa_2", true}, {"restitution", true}, {"b1", true},
                     {"v1", true}, {"b2", true}, {"v2", true}, {"hits", true}, {"csv", true},
                     {"plot", true}, {"json", false}},
                    "juggler [--kappa_1 HZ (1)] [--kappa_2 HZ (0.01)] [--restitution A (0.8)] "
                    "[--b1 M --v1 M/S --b2 M --v2 M/S] [--hits N (40)] [--csv FILE] "
                    "[--plot FILE.png] [--json]");
  if (flags.help()) {
    std::cout << flags.usage() << '\n';
    return 0;
  }
  TwoBallJuggler::Params params;
  params.kappa_1 = flags.GetDouble("kappa_1", params.kappa_1);
  params.kappa_2 = flags.GetDouble("kappa_2", params.kappa_2);
  params.restitution = flags.GetDouble("restitution", params.restitution);
  auto& s = params.initial_states;
  s[0] = {flags.GetDouble("b1", s[0].height), flags.GetDouble("v1", s[0].velocity)};
  s[1] = {flags.GetDouble("b2", s[1].height), flags.GetDouble("v2", s[1].velocity)};
  const int num_hits = flags.GetInt("hits", 40);
  if (num_hits < 1 || num_hits > 1000000) flags.Fail("--hits must be in 1 .. 1000000");
  if (!(params.kappa_1 > 0.0)) flags.Fail("--kappa_1 must be > 0");
  std::unique_ptr<TwoBallJuggler> juggler;
  try {
    juggler = std::make_unique<TwoBallJuggler>(params);
  } catch (const std::logic_error& e) {
    flags.Fail(e.what());
  }
  SimulatorOptions options;
  options.integrator.relative_tolerance = 1e-12;
  options.integrator.absolute_tolerance = 1e-12;
  options.event_time_tolerance_sec = 1e-12;
  // Flights are parabolas, which the integrator steps across in a few steps; for a smooth
  // plot the steps are capped (log_period_sec is not used: see docs/hybrid_events.md).
  if (flags.Has("plot")) options.integrator.max_step_sec = 0.01;
  Simulator simulator(juggler->get_diagram(), options);
  if (flags.Has("plot")) simulator.EnableStateLogging();
  const auto hits = juggler->SimulateHits(&simulator, num_hits);
  const int to_1e3 = CountToTolerance(hits, 1e-3), to_1e6 = CountToTolerance(hits, 1e-6);

  if (flags.Has("csv")) {
    OutputFile file(flags.GetString("csv"), "--csv");
    std::ostream& csv = file.stream();
    csv << "hit,time_sec,phase_difference,phase_velocity_1,phase_velocity_2\n";
    for (int n = 0; n < num_hits; ++n)
      csv << n << ',' << hits[n].time_sec << ',' << hits[n].phase_difference << ','
          << hits[n].phase_velocity_1 << ',' << hits[n].phase_velocity_2 << '\n';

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
          for (int n = 0; n < num_hits; ++n) p << n << ' ' << hits[n].phase_difference << '\n';
        });
    if (written)
      RunGnuplot(png,
                 "set multiplot layout 2,1\nset title 'two balls, one paddle (section 2.2)'\n"
                     "set xlabel 't [s]'\nset ylabel 'b [m]'\nplot " + GnuplotQuote(heights.path()) +
                     " u 1:2 w l t 'ball 1', '' u 1:3 w l t 'ball 2'\nset title 'phase of ball 2 "
                     "at the hits of ball 1 (x of map 10)'\nset xlabel 'hit'\nset ylabel 'phi_2'\n"
                     "set yrange [0:1]\nplot " + GnuplotQuote(phases.path()) +
                     " w lp notitle\nunset multiplot\n",
                 1200, 800);
  }
  const auto& last = hits.back();
  if (flags.Has("json")) {
    Json report = Json::object();
    report["kappa_1"] = params.kappa_1;
    report["kappa_2"] = params.kappa_2;
    report["restitution"] = params.restitution;
    report["hits"] = num_hits;
    report["phase_difference"] = last.phase_difference;
    report["phase_velocities"] = Json::array({last.phase_velocity_1, last.phase_velocity_2});
    report["hits_to_1e-3"] = to_1e3 < 0 ? Json() : Json(to_1e3);
    report["hits_to_1e-6"] = to_1e6 < 0 ? Json() : Json(to_1e6);
    std::cout << DumpJson(report) << '\n';
  } else {
    std::printf("after %d hits of ball 1: phase difference %.12f, phase velocities (%.12f, %.12f) 1/s\n",
                num_hits, last.phase_difference, last.phase_velocity_1, last.phase_velocity_2);
    std::printf("hits to |phi_2 - 1/2| < 1e-3: %d; < 1e-6: %d\n", to_1e3, to_1e6);
  }
  return 0;
}

}  // namespace
}  // namespace poincare::examples

int main(int argc, char** argv) {
  namespace ex = poincare::examples;
  return ex::RunExampleMain("juggler", ex::DoMain, argc, argv);
}
