// The SemiQuad walking the Appendix B gait of the second seed (section 3.6;
// docs/semiquad_gait.md): the gait check (the reduced dynamics phase by phase, against the
// thesis's boundaries 0.2374 and 2.9369), then walks of the full diagram (the Simbody-built
// model, the virtual-constraint controller, the double support, optionally the DC motors):
//   - the thesis's PID (Appendix A.3) against references in time, motors off and on, with
//     the kinematic double support;
//   - computed torque with the kinematic double support;
//   - computed torque with the double support as dynamics (rear foot held, 3 dof, 4
//     torques), and its step-to-step cycle from the limit-cycle finder.
//
// Usage: semiquad_walker [--steps N] [--json]
//   --steps N   steps per walk (default 20)
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "hybrid_example_flags.h"
#include "poincare/studies/gait_check.h"
#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/studies/json.h"
#include "poincare/studies/semiquad_walk.h"

namespace poincare::examples {
namespace {

using Json = nlohmann::ordered_json;

struct WalkCase {
  std::string name;
  SemiQuadWalkOptions options;
};

std::vector<WalkCase> MakeCases(int steps) {
  std::vector<WalkCase> cases;
  const auto add = [&](const std::string& name, VirtualConstraintControlLaw law, bool motors,
                       bool dynamic) {
    WalkCase c{name, {}};
    c.options.walker = diagrams::MakeSemiQuadWalkerOptions(law, motors);
    if (dynamic) c.options.walker.plant = diagrams::MakeSemiQuadDynamicDoubleSupportOptions();
    c.options.steps = steps;
    cases.push_back(std::move(c));
  };
  add("pid_kinematic", VirtualConstraintControlLaw::kPidOnTimeReference, false, false);
  add("pid_kinematic_motors", VirtualConstraintControlLaw::kPidOnTimeReference, true, false);
  add("computed_torque_kinematic", VirtualConstraintControlLaw::kComputedTorque, false, false);
  add("computed_torque_dynamic", VirtualConstraintControlLaw::kComputedTorque, false, true);
  return cases;
}

int DoMain(int argc, char** argv) {
  const Flags flags(argc, argv, {{"steps", true}, {"json", false}},
                    "usage: semiquad_walker [--steps N] [--json]");
  if (flags.help()) {
    std::cout << flags.usage() << '\n';
    return 0;
  }
  const int steps = flags.GetInt("steps", 20);
  if (steps < 1) flags.Fail("--steps must be >= 1");

  const SemiQuadGaitCheck gait = CheckSemiQuadGait();
  std::vector<WalkCase> cases = MakeCases(steps);
  std::vector<SemiQuadWalkReport> walks;
  for (const WalkCase& c : cases) walks.push_back(SimulateSemiQuadWalk(c.options));

  // The step-to-step cycle through the dynamic double support.
  diagrams::SemiQuadWalkerOptions dynamic = cases.back().options.walker;
  AddSemiQuadNominalPhases(&dynamic);
  const diagrams::SemiQuadWalker walker(dynamic);
  const LimitCycleSummary cycle = FindLimitCycle(
      walker.get_diagram(), *MakeSemiQuadWalkStartContext(walker),
      MakeSemiQuadStepToStepFinderOptions(walker));

  bool ok = gait.ok && cycle.converged;
  for (const SemiQuadWalkReport& w : walks) ok = ok && !w.fell && w.steps_completed == steps;

  if (flags.Has("json")) {
    Json report = Json::object();
    report["gait_check"] = gait;
    Json walk_json = Json::object();
    for (std::size_t k = 0; k < cases.size(); ++k) walk_json[cases[k].name] = walks[k];
    report["walks"] = std::move(walk_json);
    report["dynamic_double_support_cycle"] = {{"converged", cycle.converged},
                                              {"period_sec", cycle.period_sec},
                                              {"spectral_radius", cycle.spectral_radius},
                                              {"message", cycle.message}};
    report["ok"] = ok;
    std::cout << DumpJson(report) << '\n';
    return ok ? 0 : 1;
  }
  std::cout << gait.FormatTable() << '\n';
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const SemiQuadWalkReport& w = walks[k];
    std::printf("%-27s %s\n", cases[k].name.c_str(), w.message.c_str());
    if (w.steps_completed < 2) continue;
    std::printf("%-27s step %.4f cm in %.4f s, min normal force %.2f N", "",
                100 * w.step_length_m, w.step_time_sec, w.min_normal_force_N);
    if (std::isfinite(w.min_rear_normal_force_N))
      std::printf(" (rear foot %.2f N%s)", w.min_rear_normal_force_N,
                  w.min_rear_normal_force_N < 0 ? ", a pull" : "");
    std::printf(", deviation growth %.4f\n", w.deviation_growth);
  }
  std::printf("step-to-step cycle, dynamic double support: %s\n", cycle.BriefReport().c_str());
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace poincare::examples

int main(int argc, char** argv) {
  namespace ex = poincare::examples;
  return ex::RunExampleMain("semiquad_walker", ex::DoMain, argc, argv);
}
