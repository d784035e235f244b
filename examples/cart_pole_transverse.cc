// The cart-pole oscillating about its upright under the virtual holonomic constraint
// x = -k1 theta - k3 theta^3 (models/cart_pole.h; Shiriaev, Perram and Canudas-de-Wit 2005),
// orbitally stabilized by transverse feedback (systems/transverse_feedback_controller.h) with
// the gains of the periodic Riccati equation (analysis/periodic_riccati.h). Prints the
// multipliers of the orbit with PD on y alone ("without") and with the transverse LQR
// ("with"): from the linear transverse system and from the limit-cycle finder on the
// nonlinear closed loop; and I after a few periods from a perturbed start.
//
//   cart_pole_transverse [--k1 M] [--k3 M] [--theta0 RAD] [--q_i W] [--q_y W] [--q_ydot W]
//                        [--r W] [--kp W] [--kd W] [--periods N] [--json]
#include <cmath>
#include <complex>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "hybrid_example_flags.h"
#include "poincare/analysis/json.h"
#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/analysis/periodic_riccati.h"
#include "poincare/analysis/transverse_linearization.h"
#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/simulator.h"
#include "poincare/models/cart_pole.h"
#include "poincare/systems/transverse_feedback_controller.h"

namespace poincare::examples {
namespace {

using Json = nlohmann::ordered_json;

struct Loop {
  std::unique_ptr<Diagram> diagram;
  TransverseFeedbackController* controller = nullptr;
};

Loop MakeLoop(TransverseFeedbackSchedule schedule) {
  DiagramBuilder builder;
  auto* plant = builder.AddNamedSystem("cart_pole", std::make_unique<models::CartPole>());
  Loop loop;
  loop.controller = builder.AddNamedSystem(
      "controller", std::make_unique<TransverseFeedbackController>(
                        plant->MakeManipulatorDynamics(), std::move(schedule)));
  builder.Connect(plant->state_output_port(), loop.controller->state_input_port());
  builder.Connect(loop.controller->torque_output_port(), plant->force_input_port());
  loop.diagram = builder.Build("cart_pole_transverse");
  return loop;
}

Eigen::VectorXcd Sorted(const Eigen::VectorXcd& values) {
  Eigen::VectorXcd out = values;
  std::sort(out.data(), out.data() + out.size(),
            [](const auto& a, const auto& b) { return std::abs(a) > std::abs(b); });
  return out;
}

Json ToJson(const Eigen::VectorXcd& values) {
  Json array = Json::array();
  for (Eigen::Index i = 0; i < values.size(); ++i)
    array.push_back({{"re", values[i].real()}, {"im", values[i].imag()}, {"abs", std::abs(values[i])}});
  return array;
}

std::string Format(const Eigen::VectorXcd& values) {
  std::string out;
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    char buffer[96];
    std::snprintf(buffer, sizeof buffer, "%s%.6g%+.6gi (|mu| = %.6g)", i ? ", " : "",
                  values[i].real(), values[i].imag(), std::abs(values[i]));
    out += buffer;
  }
  return out;
}

struct Result {
  Eigen::VectorXcd linear;
  LimitCycleSummary finder;
  Eigen::VectorXd x_perp_start, x_perp_end;
};

Result Analyse(const TransverseLinearization& lin, const TransverseGainFunction& gain,
               const Eigen::MatrixXd& linear_monodromy, int periods) {
  Result result;
  result.linear = Sorted(linear_monodromy.eigenvalues());
  Loop loop = MakeLoop(MakeTransverseFeedbackSchedule(lin, gain));
  // The limit-cycle finder on the section theta = 0, theta' > 0 (coordinates x, x', theta').
  auto context = loop.diagram->CreateDefaultContext();
  const TransverseCoefficients start = lin.CalcCoefficientsInPhase(0, 0.0);
  context->GetMutableLeafContext(0).SetContinuousState(
      (Eigen::Vector4d() << start.q, start.v).finished());
  LimitCycleFinderOptions options;
  options.section =
      PoincareSection::AtFunction("upright", CrossingDirection::kRising,
                                  [](const Context& c) { return c.CopyContinuousStateVector()[1]; })
          .AddContinuousCoordinate(0)
          .AddContinuousCoordinate(2)
          .AddContinuousCoordinate(3);
  result.finder = FindLimitCycle(*loop.diagram, *context, options);
  // A perturbed start: x_perp = (0.3, 0.05, -0.1) lifted by (2.43).
  const Eigen::VectorXd x0 =
      lin.CalcStateFromTransverseCoordinates(0, 0.0, Eigen::Vector3d(0.3, 0.05, -0.1));
  auto run = loop.diagram->CreateDefaultContext();
  run->GetMutableLeafContext(0).SetContinuousState(x0);
  result.x_perp_start = lin.CalcTransverseCoordinates(0, x0.head(2), x0.tail(2));
  Simulator simulator(*loop.diagram, std::move(run),
                      {.integrator = {.relative_tolerance = 1e-10, .absolute_tolerance = 1e-10}});
  const SimulatorStatus status = simulator.AdvanceTo(periods * lin.period_sec());
  if (!status.succeeded()) throw std::runtime_error(status.FormatMessage());
  result.x_perp_end = loop.controller->transverse_coordinates_output_port().Eval(
      loop.diagram->GetSubsystemContext(*loop.controller, simulator.get_context()));
  return result;
}

int DoMain(int argc, char** argv) {
  const Flags flags(argc, argv,
                    {{"k1", true}, {"k3", true}, {"theta0", true}, {"q_i", true}, {"q_y", true},
                     {"q_ydot", true}, {"r", true}, {"kp", true}, {"kd", true}, {"periods", true},
                     {"json", false}},
                    "cart_pole_transverse [--k1 M (1.5)] [--k3 M (1)] [--theta0 RAD (0.4)] "
                    "[--q_i W (1)] [--q_y W (10)] [--q_ydot W (1)] [--r W (1)] [--kp W (16)] "
                    "[--kd W (6)] [--periods N (6)] [--json]");
  if (flags.help()) {
    std::cout << flags.usage() << '\n';
    return 0;
  }
  const double k1 = flags.GetDouble("k1", 1.5);          // [m/rad]
  const double k3 = flags.GetDouble("k3", 1.0);          // [m/rad^3]
  const double theta0 = flags.GetDouble("theta0", 0.4);  // [rad], the turning point
  const Eigen::Vector3d q(flags.GetDouble("q_i", 1.0), flags.GetDouble("q_y", 10.0),
                          flags.GetDouble("q_ydot", 1.0));
  const double r = flags.GetDouble("r", 1.0);
  const double kp = flags.GetDouble("kp", 16.0), kd = flags.GetDouble("kd", 6.0);
  const int periods = flags.GetInt("periods", 6);
  if (!(q.minCoeff() >= 0.0) || !(r > 0.0)) flags.Fail("the weights must be >= 0 (r > 0)");
  if (!(theta0 > 0.0)) flags.Fail("--theta0 must be > 0");
  if (periods < 1 || periods > 1000) flags.Fail("--periods must be in 1 .. 1000");

  const models::CartPole plant;
  auto derivatives = [plant_params = plant.params()](
                         const Eigen::Ref<const Eigen::VectorXd>& qq,
                         const Eigen::Ref<const Eigen::VectorXd>& v,
                         const Eigen::Ref<const Eigen::VectorXd>& a, Eigen::MatrixXd* dq,
                         Eigen::MatrixXd* dv) {
    models::CartPole(plant_params).CalcInverseDynamicsDerivatives(qq, v, a, dq, dv);
  };
  const TransverseLinearization lin = TransverseLinearization::MakeSmooth(
      ReducedDynamics(plant.MakeManipulatorDynamics(),
                      models::CartPole::MakeBalancingConstraint(k1, k3)),
      theta0, 0.0, derivatives);
  PeriodicRiccatiOptions riccati_options;
  riccati_options.state_weight = q.asDiagonal();
  riccati_options.input_weight = Eigen::MatrixXd::Constant(1, 1, r);
  const PeriodicRiccati riccati(lin, riccati_options);
  if (!riccati.summary().converged) throw std::runtime_error(riccati.summary().message);

  const Eigen::MatrixXd pd = (Eigen::MatrixXd(1, 3) << 0.0, -kp, -kd).finished();
  const TransverseGainFunction pd_gain = [pd](int, double) { return pd; };
  const Result without = Analyse(lin, pd_gain, lin.CalcMonodromy(pd_gain), periods);
  const Result with = Analyse(lin, riccati.MakeGainFunction(),
                              riccati.summary().monodromy_matrix, periods);

  if (flags.Has("json")) {
    Json report = Json::object();
    report["k1"] = k1;
    report["k3"] = k3;
    report["theta0"] = theta0;
    report["period_sec"] = lin.period_sec();
    report["riccati"] = {{"converged", riccati.summary().converged},
                         {"iterations", riccati.summary().num_iterations},
                         {"periodicity_error", riccati.summary().periodicity_error},
                         {"min_eigenvalue", riccati.summary().min_eigenvalue},
                         {"max_eigenvalue", riccati.summary().max_eigenvalue}};
    auto block = [&](const Result& res) {
      return Json{{"linear_multipliers", ToJson(res.linear)},
                  {"finder_converged", res.finder.converged},
                  {"finder_multipliers", ToJson(res.finder.multipliers)},
                  {"x_perp_start", VectorToJson(res.x_perp_start)},
                  {"x_perp_end", VectorToJson(res.x_perp_end)}};
    };
    report["periods"] = periods;
    report["without_transverse_controller"] = block(without);
    report["with_transverse_controller"] = block(with);
    std::cout << DumpJson(report) << '\n';
    return 0;
  }
  std::printf("cart-pole, x = -%g theta - %g theta^3, orbit from rest at theta = %g rad: "
              "period %.10f s\n", k1, k3, theta0, lin.period_sec());
  std::cout << riccati.summary().BriefReport() << "\n\n";
  auto print = [&](const char* title, const Result& res) {
    std::cout << title << "\n  linear transverse system: " << Format(res.linear)
              << "\n  limit-cycle finder:       " << Format(res.finder.multipliers) << "  ["
              << to_string(res.finder.termination_type) << "]\n  x_perp = (I, y, y') from "
              << res.x_perp_start.transpose() << " to " << res.x_perp_end.transpose()
              << " after " << periods << " periods\n";
  };
  print("without the transverse controller (PD on y alone, v = -kp y - kd y'):", without);
  print("with the transverse controller (v = K(tau) x_perp, periodic LQR):", with);
  return 0;
}

}  // namespace
}  // namespace poincare::examples

int main(int argc, char** argv) {
  namespace ex = poincare::examples;
  return ex::RunExampleMain("cart_pole_transverse", ex::DoMain, argc, argv);
}
