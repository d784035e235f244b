// The SemiQuad's Appendix B gait stabilized by transverse feedback (docs/transverse_linearization.md,
// section 5): the hybrid orbit of studies/semiquad_transverse.h, its transverse
// linearization checked against the nonlinear closed loop, the periodic Riccati solution,
// and the closed loops with the transverse LQR and with PD on y alone: step-to-step
// multipliers from the limit-cycle finder and the response to pushes in phase 4.
//
// Usage: semiquad_transverse [--json] [--plot PREFIX] [--skip-check]
//   --plot PREFIX writes PREFIX_gains.png (K(t) along the period) and PREFIX_x_perp.png
//   (|x_perp| after a push, both controllers) with gnuplot.
#include <cmath>
#include <complex>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "hybrid_example_flags.h"
#include "poincare/analysis/json.h"
#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/studies/semiquad_transverse.h"
#include "poincare/framework/output_file.h"
#include "poincare/framework/simulator.h"

namespace poincare::examples {
namespace {

using Json = nlohmann::ordered_json;

std::string Magnitudes(const Eigen::VectorXcd& values) {
  std::string out;
  char buf[32];
  for (int i = 0; i < values.size(); ++i) {
    std::snprintf(buf, sizeof(buf), "%s%.3g", i ? ", " : "", std::abs(values[i]));
    out += buf;
  }
  return out;
}

const char* Name(SemiQuadTransverseControl c) {
  return c == SemiQuadTransverseControl::kTransverseLqr ? "transverse_lqr" : "pd_on_y";
}

// |x_perp| along a run after a push in phase 4 (scale 0.5), for the plot.
void WriteTransverseHistory(const SemiQuadTransverseStudy& study, SemiQuadTransverseControl control,
                            const std::string& path) {
  const TransverseLinearization& lin = *study.linearization;
  SemiQuadTransverseLoop loop = MakeSemiQuadTransverseLoop(study, control);
  const TransverseCoefficients mid = lin.CalcCoefficientsInPhase(3, 0.5 * lin.phase_duration_sec(3));
  loop.plant->SetState(loop.context.get(), 3, mid.q, 0.5 * mid.v);
  Simulator simulator(*loop.diagram, std::move(loop.context),
                      {.integrator = {.relative_tolerance = 1e-10, .absolute_tolerance = 1e-10}});
  OutputFile out(path, "semiquad_transverse --plot");
  const double dt = 0.01;  // [s]
  for (double t = 0.0; t <= 3.0 * lin.period_sec(); t += dt) {
    if (t > 0.0 && !simulator.AdvanceTo(t).succeeded()) break;
    const Context& c = loop.diagram->GetSubsystemContext(*loop.controller, simulator.get_context());
    const Eigen::VectorXd& x = loop.controller->transverse_coordinates_output_port().Eval(c);
    out.stream() << t << ' ' << std::abs(x[0]) << ' ' << x.segment(1, 4).cwiseAbs().maxCoeff()
                 << ' ' << x.tail(4).cwiseAbs().maxCoeff() << '\n';
  }
  out.Commit();
}

int DoMain(int argc, char** argv) {
  const Flags flags(argc, argv, {{"json", false}, {"plot", true}, {"skip-check", false}},
                    "usage: semiquad_transverse [--json] [--plot PREFIX] [--skip-check]");
  if (flags.help()) {
    std::cout << flags.usage() << '\n';
    return 0;
  }
  const std::unique_ptr<SemiQuadTransverseStudy> study = MakeSemiQuadTransverseStudy();
  const TransverseLinearization& lin = *study->linearization;
  const PeriodicRiccatiSummary& ric = study->riccati->summary();

  // The linear prediction against the nonlinear closed loop at three amplitudes.
  Eigen::VectorXd d(9);
  d << 1.0, 0.2, -0.3, 0.1, 0.2, -0.2, 0.3, 0.1, -0.1;
  const std::vector<double> amplitudes = {1e-2, 1e-3, 1e-4};
  std::vector<std::vector<double>> ratios(2);
  const SemiQuadTransverseControl controls[2] = {SemiQuadTransverseControl::kPdOnY,
                                                 SemiQuadTransverseControl::kTransverseLqr};
  if (!flags.Has("skip-check")) {
    for (int c = 0; c < 2; ++c) {
      for (const double eps : amplitudes) {
        ratios[c].push_back(
            CheckSemiQuadLinearPrediction(*study, controls[c], d, eps, lin.period_sec())
                .error_over_amplitude);
      }
    }
  }

  // Multipliers (linear monodromy and limit-cycle finder) and pushes.
  const std::vector<double> scales = {3.0, 2.0, 0.5, 0.0, -0.5, -1.0};
  struct Result {
    Eigen::VectorXcd linear;
    LimitCycleSummary finder;
    std::vector<SemiQuadPushResponse> pushes;
  } results[2];
  for (int c = 0; c < 2; ++c) {
    const Eigen::MatrixXd monodromy = lin.CalcMonodromy(study->MakeGain(controls[c]));
    results[c].linear = monodromy.eigenvalues();
    SemiQuadTransverseLoop loop = MakeSemiQuadTransverseLoop(*study, controls[c]);
    results[c].finder = FindLimitCycle(*loop.diagram, *loop.context, loop.finder);
    for (const double s : scales) results[c].pushes.push_back(SimulateSemiQuadPush(*study, controls[c], s, 4));
  }

  if (flags.Has("plot")) {
    const std::string prefix = flags.GetString("plot");
    {
      OutputFile out(prefix + "_gains.dat", "semiquad_transverse --plot");
      const TransverseGainFunction K = study->MakeGain(SemiQuadTransverseControl::kTransverseLqr);
      for (int k = 0; k <= 1000; ++k) {
        const double t = lin.period_sec() * k / 1000.0;
        const auto [phase, tau] = lin.LocateTime(t);
        const Eigen::MatrixXd g = K(phase, tau);
        out.stream() << t << ' ' << g.col(0).norm() << ' ' << g.middleCols(1, 4).norm() << ' '
                     << g.rightCols(4).norm() << '\n';
      }
      out.Commit();
    }
    WriteTransverseHistory(*study, SemiQuadTransverseControl::kTransverseLqr, prefix + "_lqr.dat");
    WriteTransverseHistory(*study, SemiQuadTransverseControl::kPdOnY, prefix + "_pd.dat");
    RunGnuplot(prefix + "_gains.png",
               "set logscale y\nset xlabel 't [s]'\nset ylabel 'norm of K "
                   "columns'\nset title 'SemiQuad periodic LQR gains K(t), v = K x_perp'\nplot " +
                   GnuplotQuote(prefix + "_gains.dat") + " u 1:2 w l t 'K_I', '' u 1:3 w l t "
                   "'K_y', '' u 1:4 w l t \"K_y'\"\n",
               900, 500);
    RunGnuplot(prefix + "_x_perp.png",
               "set logscale y\nset xlabel 't [s]'\nset ylabel '|I|, max|y|'\n"
                   "set title 'SemiQuad after a push in phase 4 (velocities x 0.5)'\nplot " +
                   GnuplotQuote(prefix + "_lqr.dat") + " u 1:($2+1e-12) w l t '|I| transverse LQR', "
                   "'' u 1:($3+1e-12) w l t 'max|y| transverse LQR', " +
                   GnuplotQuote(prefix + "_pd.dat") + " u 1:($2+1e-12) w l t '|I| PD on y', '' u "
                   "1:($3+1e-12) w l t 'max|y| PD on y'\n",
               900, 500);
  }

  if (flags.Has("json")) {
    Json report = Json::object();
    Json phases = Json::array();
    for (int j = 0; j < 4; ++j) {
      phases.push_back({{"phase", j + 1},
                        {"theta_start", study->gait.theta_start[j]},
                        {"theta_end", study->gait.theta_end[j]},
                        {"thetadot_end", study->gait.theta_dot_end[j]},
                        {"duration", lin.phase_duration_sec(j)}});
    }
    report["period_sec"] = lin.period_sec();
    report["phases"] = std::move(phases);
    report["closure_error"] = lin.closure_error();
    report["riccati"] = {{"converged", ric.converged},
                         {"iterations", ric.num_iterations},
                         {"periodicity_error", ric.periodicity_error},
                         {"symmetry_error", ric.symmetry_error},
                         {"min_eigenvalue", ric.min_eigenvalue},
                         {"max_eigenvalue", ric.max_eigenvalue}};
    for (int c = 0; c < 2; ++c) {
      Json pushes = Json::array();
      for (std::size_t k = 0; k < scales.size(); ++k) {
        pushes.push_back(
            {{"velocity_scale", scales[k]},
             {"recovered", results[c].pushes[k].recovered},
             {"landings", static_cast<int>(results[c].pushes[k].landing_errors.size())},
             {"message", results[c].pushes[k].message}});
      }
      Json block = Json::object();
      block["linear_multipliers"] = MultipliersToJson(results[c].linear);
      block["finder_converged"] = results[c].finder.converged;
      block["finder_multipliers"] = MultipliersToJson(results[c].finder.multipliers);
      block["spectral_radius"] = results[c].finder.spectral_radius;
      block["period_sec"] = results[c].finder.period_sec;
      block["pushes"] = std::move(pushes);
      if (!ratios[c].empty()) block["error_over_amplitude"] = ratios[c];
      report[Name(controls[c])] = std::move(block);
    }
    std::cout << DumpJson(report) << '\n';
    return 0;
  }
  std::printf("SemiQuad hybrid orbit: period %.6f s (single support), closure %.1e\n",
              lin.period_sec(), lin.closure_error());
  for (int j = 0; j < 4; ++j) {
    std::printf("  phase %d: theta %.6f -> %.6f, theta' at the end %.5f rad/s, %.5f s\n", j + 1,
                study->gait.theta_start[j], study->gait.theta_end[j], study->gait.theta_dot_end[j],
                lin.phase_duration_sec(j));
  }
  std::cout << ric.BriefReport() << '\n';
  for (int c = 0; c < 2; ++c) {
    std::printf("%s:\n", Name(controls[c]));
    if (!ratios[c].empty()) {
      std::printf("  max |x_perp nl - lin| / eps at eps = 1e-2, 1e-3, 1e-4: %.4g, %.4g, %.4g\n",
                  ratios[c][0], ratios[c][1], ratios[c][2]);
    }
    std::printf("  |mu| linear monodromy: %s\n", Magnitudes(results[c].linear).c_str());
    std::printf("  limit-cycle finder: %s\n  |mu|: %s\n", results[c].finder.BriefReport().c_str(),
                Magnitudes(results[c].finder.multipliers).c_str());
    for (std::size_t k = 0; k < scales.size(); ++k) {
      const SemiQuadPushResponse& p = results[c].pushes[k];
      std::printf("  push (velocities x %.2f in phase 4): %s, %zu landings, last error %.2e; %s\n",
                  scales[k], p.recovered ? "recovered" : "NOT recovered", p.landing_errors.size(),
                  p.landing_errors.empty() ? -1.0 : p.landing_errors.back(), p.message.c_str());
    }
  }
  return 0;
}

}  // namespace
}  // namespace poincare::examples

int main(int argc, char** argv) {
  namespace ex = poincare::examples;
  return ex::RunExampleMain("semiquad_transverse", ex::DoMain, argc, argv);
}
