// The single vertical hopper of Klavins & Koditschek, section 3.1 and Figure 3:
// omega = 6, beta = 0.1, k_b = -1.5. Prints successive bottoms x_b and periods, and their
// closed forms f(x_b) (eq. 13) and s(x_b) (corrected eq. 14).
//
//   single_hopper [--x0 M] [--k_b M] [--hops N] [--csv FILE] [--plot FILE.png] [--json]
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "hybrid_example_flags.h"
#include "poincare/analysis/json.h"
#include "poincare/framework/output_file.h"
#include "poincare/framework/simulator.h"
#include "poincare/models/vertical_hopper.h"

namespace poincare::examples {
namespace {

using Json = nlohmann::ordered_json;

int DoMain(int argc, char** argv) {
  const Flags flags(argc, argv,
                    {{"x0", true}, {"k_b", true}, {"hops", true}, {"csv", true}, {"plot", true},
                     {"json", false}},
                    "single_hopper [--x0 M (first bottom, default -0.3)] [--k_b M (-1.5)] "
                    "[--hops N (12)] [--csv FILE] [--plot FILE.png] [--json]");
  if (flags.help()) {
    std::cout << flags.usage() << '\n';
    return 0;
  }
  const double x0 = flags.GetDouble("x0", -0.3);      // [m]
  const double k_b = flags.GetDouble("k_b", -1.5);    // [m], Figure 3
  const int hops = flags.GetInt("hops", 12);
  if (!(x0 < 0.0)) flags.Fail("--x0 must be a bottom, < 0");
  if (!(k_b < 0.0)) flags.Fail("--k_b must be < 0");
  if (hops < 1 || hops > 100000) flags.Fail("--hops must be in 1 .. 100000");

  models::VerticalHopper hopper;  // omega = 6 rad/s, beta = 0.1, gravity = 9.81 m/s^2
  hopper.set_name("hopper");
  hopper.set_default_state({.height = x0, .velocity = 0.0, .set_point = k_b});
  auto context = hopper.CreateDefaultContext();
  context->FixInputPortValue(hopper.set_point_input_port().get_index(),
                             Eigen::VectorXd::Constant(1, k_b));
  SimulatorOptions options;
  options.integrator.relative_tolerance = 1e-12;
  options.integrator.absolute_tolerance = 1e-12;
  options.event_time_tolerance_sec = 1e-12;
  Simulator simulator(hopper, std::move(context), options);
  simulator.EnableStateLogging();
  const models::VerticalHopper::Params params;

  std::vector<double> bottoms{x0}, times{0.0};
  for (int n = 0; n < hops; ++n) {
    simulator.StopAtGuard("bottom");
    const SimulatorStatus status = simulator.AdvanceTo(times.back() + 1e3);
    if (status.reason() != SimulatorStatus::Reason::kReachedGuard)
      throw std::runtime_error(status.FormatMessage());
    bottoms.push_back(hopper.GetCycle(simulator.get_context()).bottom_height);
    times.push_back(status.time_sec());
  }
  double map_error = 0.0, period_error = 0.0;
  Json bottoms_json = Json::array(), periods_json = Json::array();
  std::optional<OutputFile> csv;
  if (flags.Has("csv")) {
    csv.emplace(flags.GetString("csv"), "--csv");
    csv->stream() << "hop,bottom_time_sec,bottom_height,next_bottom,f_of_bottom,period_sec,"
                     "s_of_bottom\n";
  }
  for (int n = 0; n < hops; ++n) {
    const double f = (1.0 - k_b) * bottoms[n] / (1.0 - bottoms[n]);  // eq. (13)
    const double s = models::VerticalHopper::CalcPeriod(params, k_b, bottoms[n]);
    const double period = times[n + 1] - times[n];
    map_error = std::max(map_error, std::abs(bottoms[n + 1] - f));
    period_error = std::max(period_error, std::abs(period - s));
    bottoms_json.push_back(bottoms[n]);
    periods_json.push_back(period);
    if (csv)
      csv->stream() << n << ',' << times[n] << ',' << bottoms[n] << ',' << bottoms[n + 1] << ','
                    << f << ',' << period << ',' << s << '\n';
  }
  if (csv) csv->Commit();
  if (flags.Has("plot")) {
    const std::string png = flags.GetString("plot");
    const TemporaryFile orbit(TemporaryFolder(), ".dat"), cobweb(TemporaryFolder(), ".dat");
    const SignalLog& log = simulator.get_state_log();
    const bool written =
        WritePlotData(png, orbit.path(), [&](std::ostream& o) {
          for (int i = 0; i < log.num_samples(); ++i)
            o << log.sample(i)[0] << ' ' << log.sample(i)[1] << '\n';
        }) &&
        WritePlotData(png, cobweb.path(), [&](std::ostream& c) {
          for (int n = 0; n < hops; ++n)
            c << bottoms[n] << ' ' << bottoms[n] << '\n'
              << bottoms[n] << ' ' << bottoms[n + 1] << '\n';
        });
    const double lo = std::min(x0, k_b) * 1.2;
    if (written)
      RunGnuplot(png,
          "set multiplot layout 1,2\n"
          "set title 'orbit (omega = 6, beta = 0.1, k_b = " + std::to_string(k_b) + ")'\n"
          "set xlabel 'x [m]'\nset ylabel \"x' [m/s]\"\nplot " + GnuplotQuote(orbit.path()) +
              " w l notitle\n"
          "set title 'return map f(x_b) = (1 - k_b) x_b / (1 - x_b), eq. (13)'\n"
          "set xlabel 'x_b [m]'\nset ylabel 'f(x_b) [m]'\nset xrange [" + std::to_string(lo) +
              ":0]\nset yrange [" + std::to_string(lo) + ":0]\nk=" + std::to_string(k_b) +
              "\nplot (1-k)*x/(1-x) t 'f', x t 'identity' dt 2, " + GnuplotQuote(cobweb.path()) +
              " w l t 'iterates'\nunset multiplot\n",
          1200, 500);
  }
  if (flags.Has("json")) {
    Json report = Json::object();
    report["omega"] = params.omega;
    report["beta"] = params.beta;
    report["k_b"] = k_b;
    report["bottom_heights"] = bottoms_json;
    report["periods"] = periods_json;
    report["final_bottom_height"] = bottoms.back();
    report["max_map_error"] = map_error;
    report["max_period_error"] = period_error;
    std::cout << DumpJson(report) << '\n';
  } else {
    std::printf("hop  bottom x_b [m]        period [s]        |x_b' - f(x_b)|  |T - s(x_b)|\n");
    for (int n = 0; n < hops; ++n)
      std::printf("%3d  %-20.15g  %-16.12g  %.2e         %.2e\n", n, bottoms[n],
                  times[n + 1] - times[n],
                  std::abs(bottoms[n + 1] - (1.0 - k_b) * bottoms[n] / (1.0 - bottoms[n])),
                  std::abs(times[n + 1] - times[n] -
                           models::VerticalHopper::CalcPeriod(params, k_b, bottoms[n])));
    std::printf("fixed point k_b = %g m; last bottom %.15g m\n", k_b, bottoms.back());
  }
  return 0;
}

}  // namespace
}  // namespace poincare::examples

int main(int argc, char** argv) {
  namespace ex = poincare::examples;
  return ex::RunExampleMain("single_hopper", ex::DoMain, argc, argv);
}
