// The command-line tool `poincare` (cli/): its commands through RunCli(), its error
// messages and exit statuses, its JSON, and the executable itself.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/cli/cli.h"
#include "cli/cli_runner.h"

namespace poincare {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

using testing_cli::Cli;
using testing_cli::CliRun;

// The first match of `pattern` in `text`; a failed search fails the test and returns an
// empty match.
std::smatch SearchOrFail(const std::string& text, const std::string& pattern) {
  std::smatch match;
  if (!std::regex_search(text, match, std::regex(pattern)))
    ADD_FAILURE() << "no match for " << pattern << " in:\n" << text;
  return match;
}

// (re, im) of the first multiplier in the table of `poincare limit-cycle`'s report (the row
// "     1  RE + IMi  |mu| = ..."); (NaN, NaN) if the table is not there.
std::pair<double, double> FirstMultiplierOfTheReport(const std::string& report) {
  const std::smatch m = SearchOrFail(report, "\n +1 +([-0-9.e]+) [+-] ([0-9.e]+)i");
  if (m.empty()) return {std::nan(""), std::nan("")};
  return {std::stod(m[1].str()), std::stod(m[2].str())};
}

TEST(CliTest, ListsTheBuiltInDiagrams) {
  const CliRun r = Cli({"list"});
  EXPECT_EQ(r.status, 0);
  for (const char* name : {"single-hopper", "coupled-hoppers", "juggler", "hopper-map",
                           "juggler-map", "van-der-pol", "semiquad-walker"})
    EXPECT_THAT(r.out, HasSubstr(name));
  EXPECT_THAT(Cli({"list", "--json"}).out, StartsWith("{\"diagrams\":[{\"name\":\"single-hopper\""));
}

TEST(CliTest, CoupledHoppersReportHasTheMultipliersAndTheClosedForms) {
  const CliRun r = Cli({"limit-cycle", "coupled-hoppers"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("FindLimitCycle: CONVERGENCE"));
  EXPECT_THAT(r.out, HasSubstr("period            3.29688885"));  // a - b k_b + c
  // The exact 5-D section map's pair is 0.510209551 +- 0.336770172i (docs/limit_cycles.md,
  // tests/models/hopper_analytic_test.cc). The diagram's multipliers come from a
  // central-difference Jacobian of a return map simulated at 1e-12: their error against the
  // exact map is 3e-8 (re) and 1.4e-7 (im) with Dormand-Prince 5(4), 4e-9 and 2.6e-8 with
  // DOP853 (docs/performance.md, section 6); 5e-7 bounds both.
  const std::pair<double, double> mu1 = FirstMultiplierOfTheReport(r.out);
  EXPECT_NEAR(mu1.first, 0.510209551, 5e-7);
  EXPECT_NEAR(mu1.second, 0.336770172, 5e-7);
  EXPECT_THAT(r.out, HasSubstr("phi_2 = 0.5"));
  EXPECT_THAT(r.out, HasSubstr("spectral radius   0.61133"));
  EXPECT_THAT(r.out, HasSubstr(": stable"));
}

TEST(CliTest, LimitCycleJsonHasTheDocumentedFields) {
  const CliRun r = Cli({"limit-cycle", "van-der-pol", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* key : {"\"converged\":true", "\"period\":6.6632868593", "\"fixed_point\":[",
                          "\"multipliers\":[{\"re\":0.00085969", "\"spectral_radius\":",
                          "\"stable\":true", "\"iterations\":", "\"simulations\":",
                          "\"trivial_multiplier\":{\"re\":1"})
    EXPECT_THAT(r.out, HasSubstr(key));
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1);  // one JSON object, one line
}

TEST(CliTest, SetChangesParametersAndSweepTabulates) {
  const CliRun hopper = Cli({"limit-cycle", "single-hopper", "--set", "kb=-1", "--json"});
  ASSERT_EQ(hopper.status, 0) << hopper.err;
  // The exact multiplier is 1/(1 - k_b) = 0.5; the diagram's is 0.5 + 1.0e-8 with
  // Dormand-Prince 5(4) and 0.5 - 4e-9 with DOP853 (central differences at 1e-12).
  const std::smatch first = SearchOrFail(hopper.out, "\"multipliers\":\\[\\{\"re\":([-0-9.e+]+)");
  if (!first.empty()) {
    EXPECT_NEAR(std::stod(first[1].str()), 0.5, 5e-8);
  }

  const CliRun sweep = Cli({"sweep", "juggler-map", "--param", "kappa2=0.04:0.06:3", "--threads", "2"});
  ASSERT_EQ(sweep.status, 0) << sweep.err;
  EXPECT_THAT(sweep.out, HasSubstr("3 points on 2 threads"));
  const CliRun json = Cli({"sweep", "juggler-map", "--param=kappa2=0.04:0.06:3", "--json"});
  EXPECT_THAT(json.out, HasSubstr("\"axes\":[\"kappa2\"]"));
  // kappa_2 / kappa_1 = 0.06 > 1 / (2 pi^2): unstable.
  EXPECT_THAT(json.out, HasSubstr("\"stable\":false"));
}

TEST(CliTest, WrongNamesValuesAndRangesAreOneLineErrors) {
  struct Case {
    std::vector<std::string> args;
    int status;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"frobnicate"}, 2, "poincare: unknown command 'frobnicate'; the commands are list"},
      {{"gait-check"}, 2, "poincare: gait-check needs a gait name; the gaits are semiquad"},
      {{"limit-cycle", "hoppers"}, 2,
       "poincare: unknown diagram 'hoppers'; the diagrams are single-hopper, coupled-hoppers"},
      {{"limit-cycle", "van-der-pol", "--set", "omega=3"}, 2,
       "poincare: diagram 'van-der-pol' has no parameter 'omega'; its parameters are mu, x0, "
       "duration"},
      {{"simulate", "coupled-hoppers", "--set", "kb=deep"}, 2,
       "poincare: --set kb=deep: 'deep' is not a number"},
      {{"limit-cycle", "coupled-hoppers", "--set", "kb=0.5"}, 2,
       "poincare: --set kb=0.5: kb must be < 0"},
      {{"limit-cycle", "coupled-hoppers", "--set", "ks=3"}, 2,
       "poincare: diagram 'coupled-hoppers': kb + |ks| = 1 must be < 1"},
      {{"sweep", "hopper-map", "--param", "ks=0:1"}, 2,
       "poincare: --param ks=0:1: expected NAME=START:STOP:COUNT"},
      {{"sweep", "hopper-map", "--param", "exact=0:1:2"}, 2, "cannot be swept"},
      {{"sweep", "hopper-map"}, 2, "sweep needs at least one --param"},
      {{"simulate", "juggler", "--jacobian", "fd"}, 2,
       "poincare: option --jacobian is not used by 'simulate'"},
      {{"limit-cycle", "van-der-pol", "--threads", "0"}, 2, "must be an integer from 1 to 1024"},
      {{"limit-cycle", "van-der-pol", "--set", "x0=0"}, 1,
       "poincare: limit-cycle van-der-pol: FindLimitCycle(): from the template context to the "
       "section: ReturnMap: no return"},
  };
  for (const Case& c : cases) {
    const CliRun r = Cli(c.args);
    EXPECT_EQ(r.status, c.status) << c.args[0];
    EXPECT_THAT(r.err, HasSubstr(c.message));
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

// The walker's commands run a short walk: two steps (about 0.6 s at the default 1e-8).
TEST(CliTest, ChoiceParametersTakeTheirNamesAndListThem) {
  const CliRun list = Cli({"list"});
  EXPECT_THAT(list.out, HasSubstr("controller      pid  the joint control law (one of: pid, "
                                  "computed-torque, transverse)"));
  EXPECT_THAT(list.out, HasSubstr("(one of: off, on)"));
  EXPECT_THAT(Cli({"list", "--json"}).out,
              HasSubstr("{\"name\":\"controller\",\"default\":\"pid\",\"description\":\"the joint "
                        "control law\",\"sweepable\":false,\"choices\":[\"pid\","
                        "\"computed-torque\",\"transverse\"]}"));
  EXPECT_THAT(Cli({"simulate", "semiquad-walker", "--help"}).out,
              HasSubstr("(one of: pid, computed-torque, transverse)"));
}

TEST(CliTest, AWrongChoiceIsAOneLineErrorListingTheValidOnes) {
  const CliRun r = Cli({"simulate", "semiquad-walker", "--set", "controller=lqr"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "poincare: --set controller=lqr: controller must be one of pid, "
                   "computed-torque, transverse\n");
  const CliRun push = Cli({"simulate", "semiquad-walker", "--set", "push=2"});
  EXPECT_EQ(push.status, 2);
  EXPECT_THAT(push.err, HasSubstr("push = 2 is offered with controller=transverse only"));
  const CliRun sweep = Cli({"sweep", "semiquad-walker", "--param", "motors=0:1:2"});
  EXPECT_EQ(sweep.status, 2);
  EXPECT_THAT(sweep.err, HasSubstr("cannot be swept"));
}

TEST(CliTest, SemiQuadWalkJsonHasTheWalkAndItsSteps) {
  const CliRun r = Cli({"simulate", "semiquad-walker", "--set", "steps=2", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* key : {"\"controller\":\"pid\"", "\"motors\":false", "\"steps_completed\":2",
                          "\"fell\":false", "\"step_length\":0.01", "\"step_time\":3.",
                          "\"speed\":", "\"min_normal_force\":", "\"max_abs_integral\":[",
                          "\"steps\":[{\"step\":1,", "\"theta_deviation\":",
                          "\"thetadot_deviation\":", "\"parameters\":{\"controller\":\"pid\"",
                          "\"succeeded\":true"})
    EXPECT_THAT(r.out, HasSubstr(key));
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1);
}

TEST(CliTest, SemiQuadWalkUnderComputedTorqueWithMotorsLandsOnTheNominal) {
  const CliRun r = Cli({"simulate", "semiquad-walker", "--set", "steps=2", "--set",
                        "controller=computed-torque", "--set", "motors=on"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("controller = computed-torque, motors = on, steps = 2"));
  EXPECT_THAT(r.out, HasSubstr("walked 2 steps"));
  // The nominal step: 0.140357 m - 0.121734 m (docs/semiquad_model.md), 3.0798 s with the
  // 0.5 s double support (tests/studies/semiquad_walk_test.cc).
  EXPECT_THAT(r.out, HasSubstr("step length       0.0186"));
  EXPECT_THAT(r.out, HasSubstr("step time 3.079"));
}

TEST(CliTest, SemiQuadWalkWithTheDynamicDoubleSupportReportsTheRearFootsPull) {
  const CliRun r = Cli({"simulate", "semiquad-walker", "--set", "steps=2", "--set",
                        "controller=computed-torque", "--set", "double_support=dynamic"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("double_support = dynamic"));
  EXPECT_THAT(r.out, HasSubstr("walked 2 steps"));
  // 2.58 s single support + the 2 s dynamic double support (docs/semiquad_gait.md); the
  // held rear foot pulls 11.81 N at the end of it.
  EXPECT_THAT(r.out, HasSubstr("step time 4.579"));
  EXPECT_THAT(r.out, HasSubstr("rear foot in double support -11.8"));
  EXPECT_THAT(r.out, HasSubstr("a pull"));
}

TEST(CliTest, SemiQuadTransverseRefusesADoubleSupportOfTheWalker) {
  const CliRun r = Cli({"simulate", "semiquad-walker", "--set", "controller=transverse", "--set",
                        "double_support=dynamic"});
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("leave double_support and ds_duration unset"));
}

TEST(CliTest, SemiQuadWalkWritesItsCsvWithTheNominalAndPlotsIt) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::string csv = (dir / "cli_test_semiquad.csv").string();
  const std::string png = (dir / "cli_test_semiquad.png").string();
  std::filesystem::remove(png);
  const CliRun r = Cli({"simulate", "semiquad-walker", "--set", "steps=1", "--set",
                        "controller=computed-torque", "--csv", csv, "--plot", png});
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream file(csv);
  std::string header;
  std::getline(file, header);
  EXPECT_THAT(header, StartsWith("time,mode,q1,"));
  EXPECT_THAT(header, HasSubstr(",stance_fz,rear_fx,rear_fz,theta_nominal,thetadot_nominal"));
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
}

TEST(CliTest, APlotThatCannotBeWrittenIsRefusedBeforeTheRun) {
  const CliRun r = Cli({"simulate", "semiquad-walker", "--set", "steps=1", "--set",
                        "controller=computed-torque", "--plot", "/nonexistent/dir/walk.png"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "poincare: --plot /nonexistent/dir/walk.png: cannot write "
                   "'/nonexistent/dir/walk.png': the folder '/nonexistent/dir' does not exist\n");
  EXPECT_EQ(r.out, "");  // nothing ran
}

// The transverse LQR's step-to-step cycle (docs/transverse_linearization.md, section 5):
// period 2.58566263574 s of single support, all multipliers below 1e-6 (measured 6.0e-7).
TEST(CliTest, SemiQuadTransverseStepToStepCycleIsStable) {
  const CliRun r = Cli({"limit-cycle", "semiquad-walker", "--set", "controller=transverse",
                        "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* key : {"\"converged\":true", "\"period\":2.58566", "\"stable\":true",
                          "\"multipliers\":[{\"re\":", "\"note\":\"transverse LQR"})
    EXPECT_THAT(r.out, HasSubstr(key));
  const size_t at = r.out.find("\"spectral_radius\":");
  ASSERT_NE(at, std::string::npos);
  EXPECT_LT(std::stod(r.out.substr(at + 18)), 1e-5);
}

TEST(CliTest, SemiQuadStepToStepCycleOfComputedTorqueIsConstant) {
  const CliRun r = Cli({"limit-cycle", "semiquad-walker", "--set", "controller=computed-torque",
                        "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* key : {"\"converged\":true", "\"period\":3.079", "\"fixed_point\":[2.790",
                          "\"multipliers\":[{\"re\":", "\"spectral_radius\":", "\"stable\":true",
                          "\"iterations\":", "\"simulations\":", "\"note\":\"the kinematic double "
                          "support puts the robot at the phase-3 start"})
    EXPECT_THAT(r.out, HasSubstr(key));
  // The map is constant: its multipliers are integration noise (measured 1.0e-8).
  const size_t at = r.out.find("\"spectral_radius\":");
  ASSERT_NE(at, std::string::npos);
  EXPECT_LT(std::stod(r.out.substr(at + 18)), 1e-2);
}

TEST(CliTest, GaitCheckReproducesTheThesisPhaseBoundaries) {
  const CliRun r = Cli({"gait-check", "semiquad", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* key : {"\"phases\":[{\"phase\":1,", "\"theta_start\":", "\"thetadot_start\":",
                          "\"theta_end\":", "\"thetadot_end\":", "\"duration\":",
                          "\"min_normal_force\":", "\"max_abs_integral\":", "\"ok\":true"})
    EXPECT_THAT(r.out, HasSubstr(key));
  // Phase 1 rests at 2.936873 and phase 3 at 0.237408 (docs/semiquad_gait.md; the thesis
  // prints 2.9369 and 0.2374).
  auto theta_end = [&](int phase) {
    const size_t at = r.out.find("{\"phase\":" + std::to_string(phase) + ",");
    const size_t key = r.out.find("\"theta_end\":", at);
    return std::stod(r.out.substr(key + 12));
  };
  EXPECT_NEAR(theta_end(1), 2.936873, 1e-6);
  EXPECT_NEAR(theta_end(3), 0.237408, 1e-6);
  const CliRun table = Cli({"gait-check", "semiquad"});
  ASSERT_EQ(table.status, 0) << table.err;
  EXPECT_THAT(table.out, HasSubstr("SemiQuad Appendix B gait, reduced dynamics"));
  EXPECT_THAT(table.out, HasSubstr("0.237408"));
  EXPECT_THAT(table.out, HasSubstr("2.936873"));
  EXPECT_EQ(Cli({"gait-check", "biped"}).err, "poincare: unknown gait 'biped'; the gaits are semiquad\n");
}

TEST(CliTest, HelpAndGraph) {
  EXPECT_THAT(Cli({}).out, HasSubstr("usage: poincare COMMAND"));
  EXPECT_THAT(Cli({"--help"}).out, HasSubstr("limit-cycle NAME"));
  EXPECT_THAT(Cli({"sweep", "--help"}).out, HasSubstr("--param P=A:B:N"));
  EXPECT_THAT(Cli({"help", "limit-cycle"}).out, HasSubstr("--jacobian M"));
  const CliRun graph = Cli({"graph", "coupled-hoppers"});
  EXPECT_EQ(graph.status, 0);
  EXPECT_THAT(graph.out, StartsWith("digraph \"coupled_hoppers\""));
  EXPECT_THAT(graph.out, HasSubstr("hopper1"));
}

TEST(CliTest, TheExecutableRunsAndReportsErrorsWithItsStatus) {
  // Runs the built binary (its path comes from the build).
  auto run = [](const std::string& args, int* status) {
    std::string output;
    FILE* pipe = popen((std::string(POINCARE_CLI_PATH) + " " + args + " 2>&1").c_str(), "r");
    if (pipe == nullptr) return output;
    std::array<char, 4096> buffer;
    while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
    *status = WEXITSTATUS(pclose(pipe));
    return output;
  };
  int status = -1;
  EXPECT_THAT(run("limit-cycle juggler-map", &status), HasSubstr("CONVERGENCE"));
  EXPECT_EQ(status, 0);
  EXPECT_THAT(run("limit-cycle nope", &status), HasSubstr("unknown diagram 'nope'"));
  EXPECT_EQ(status, 2);
}

}  // namespace
}  // namespace poincare
