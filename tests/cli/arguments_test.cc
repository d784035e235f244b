// The command line of the tool (cli/arguments.h, cli/parameters.h): the options' form
// through CLI11, parameter files (--params FILE.json) and their errors, --help for every
// command, and entries (diagrams and gaits) that come from a registry, not from the
// commands.
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli/cli_runner.h"
#include "poincare/cli/cli.h"
#include "poincare/cli/entries/van_der_pol.h"
#include "poincare/framework/output_file.h"

namespace poincare {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing_cli::Cli;
using testing_cli::CliRun;

// A usage error: status 2, nothing on the output, one line on the error stream.
void ExpectUsageError(const CliRun& r, const std::string& message) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "poincare: " + message + "\n");
}

TEST(CliArgumentsFormTest, AValueMissingAtTheEndNamesItsOption) {
  ExpectUsageError(Cli({"simulate", "van-der-pol", "--csv"}), "option --csv needs a value");
  ExpectUsageError(Cli({"simulate", "van-der-pol", "--set"}), "option --set needs a value");
  ExpectUsageError(Cli({"simulate", "van-der-pol", "--params"}), "option --params needs a value");
}

TEST(CliArgumentsFormTest, FlagsTakeNoValueAndUnknownOptionsAreNamed) {
  ExpectUsageError(Cli({"limit-cycle", "van-der-pol", "--json=1"}), "option --json takes no value");
  ExpectUsageError(Cli({"limit-cycle", "van-der-pol", "--verbose=no"}),
                   "option --verbose takes no value");
  ExpectUsageError(Cli({"simulate", "van-der-pol", "--nosuch=3"}),
                   "unknown option '--nosuch'; see 'poincare simulate --help'");
  ExpectUsageError(Cli({"list", "-x"}), "unknown option '-x'; see 'poincare list --help'");
  ExpectUsageError(Cli({"graph", "van-der-pol", "--csv", "g.csv"}),
                   "option --csv is not used by 'graph'");
  ExpectUsageError(Cli({"simulate", "van-der-pol", "x"}),
                   "unexpected argument 'x' (the diagram is 'van-der-pol')");
  ExpectUsageError(Cli({"simulate", ""}), "an empty argument where a name was expected");
}

TEST(CliArgumentsFormTest, OptionsTakeTheirValueAttachedOrNext) {
  const CliRun attached = Cli({"graph", "van-der-pol", "--set=mu=2"});
  const CliRun next = Cli({"graph", "van-der-pol", "--set", "mu=2"});
  EXPECT_EQ(attached.status, 0) << attached.err;
  EXPECT_EQ(attached.out, next.out);
}

TEST(CliArgumentsFormTest, EveryCommandHasItsHelp) {
  for (const std::string command :
       {"list", "simulate", "limit-cycle", "sweep", "graph", "gait-check", "help"}) {
    for (const std::string flag : {"--help", "-h"}) {
      const CliRun r = Cli({command, flag});
      EXPECT_EQ(r.status, 0) << command;
      EXPECT_THAT(r.out, StartsWith("usage: poincare ")) << command;
      EXPECT_EQ(r.err, "") << command;
    }
  }
  // A command's help lists the parameters options: --set and --params.
  EXPECT_THAT(Cli({"limit-cycle", "--help"}).out, HasSubstr("--params FILE"));
  // gait-check's help lists the registered gaits.
  EXPECT_THAT(Cli({"gait-check", "--help"}).out, HasSubstr("gaits:\n  semiquad\n"));
}

// ---- parameter files
class CliParamsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("poincare_cli_params_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // Writes `text` to a file of the test's folder; returns its path.
  std::string File(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    OutputFile file(path, "CliParamsTest::File()");  // checked, then renamed into place
    file.stream() << text;
    file.Commit();
    return path;
  }
  fs::path dir_;
};

TEST_F(CliParamsTest, AFileGivesWhatTheSameSetsGive) {
  const std::string file = File("p.json", R"({"kb": -1, "omega": 5.5})");
  const CliRun from_file = Cli({"limit-cycle", "single-hopper", "--params", file, "--json"});
  const CliRun from_sets = Cli({"limit-cycle", "single-hopper", "--set", "kb=-1", "--set",
                                "omega=5.5", "--json"});
  ASSERT_EQ(from_file.status, 0) << from_file.err;
  EXPECT_THAT(from_file.out, HasSubstr(R"("parameters":{"omega":5.5,"beta":0.1,"kb":-1,)"));
  // The same run: the same JSON but for the wall time.
  auto without_time = [](std::string json) {
    const size_t at = json.find("\"wall_time");
    return at == std::string::npos ? json : json.substr(0, at);
  };
  EXPECT_EQ(without_time(from_file.out), without_time(from_sets.out));
}

TEST_F(CliParamsTest, AFileAndSetsCombineButGiveEachParameterOnce) {
  const std::string file = File("p.json", R"({"kb": -1})");
  const CliRun both = Cli({"graph", "single-hopper", "--params", file, "--set", "omega=5"});
  EXPECT_EQ(both.status, 0) << both.err;
  ExpectUsageError(Cli({"graph", "single-hopper", "--params", file, "--set", "kb=-2"}),
                   "kb is given twice (in --params " + file + " and with --set kb=-2); give it "
                   "once");
  ExpectUsageError(Cli({"sweep", "single-hopper", "--params", file, "--param", "kb=-2:-1:2"}),
                   "--param kb=-2:-1:2: kb is also given with --params " + file + "; give it once");
}

TEST_F(CliParamsTest, AKeyGivenTwiceInTheFileIsAUsageError) {
  // JSON parsers keep the last of two equal keys: it must not pass as the value given.
  const std::string file = File("dup.json", R"({"kb": -1, "kb": -3})");
  ExpectUsageError(Cli({"graph", "single-hopper", "--params", file}),
                   "--params " + file + ": the key 'kb' is given twice; give each parameter once");
}

TEST_F(CliParamsTest, ChoicesAreTheirNamesAsStrings) {
  const std::string file = File("walker.json", R"({"controller": "computed-torque", "steps": 1})");
  const CliRun r = Cli({"graph", "semiquad-walker", "--params", file});
  EXPECT_EQ(r.status, 0) << r.err;
  ExpectUsageError(Cli({"graph", "semiquad-walker", "--params",
                        File("bad.json", R"({"controller": 1})")}),
                   "--params " + (dir_ / "bad.json").string() + ": controller must be one of "
                   "pid, computed-torque, transverse (a string), not 1");
}

TEST_F(CliParamsTest, AMissingFileOrAFolderIsAUsageError) {
  const std::string missing = (dir_ / "nope.json").string();
  ExpectUsageError(Cli({"graph", "van-der-pol", "--params", missing}),
                   "--params " + missing + ": cannot read it (No such file or directory)");
  ExpectUsageError(Cli({"graph", "van-der-pol", "--params", dir_.string()}),
                   "--params " + dir_.string() + ": is a folder, not a file");
}

TEST_F(CliParamsTest, MalformedJsonSaysWhereItIsWrong) {
  // Line 2, column 9: the closing brace where a value is expected.
  const std::string file = File("bad.json", "{\n  \"mu\": }\n");
  const CliRun r = Cli({"graph", "van-der-pol", "--params", file});
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, StartsWith("poincare: --params " + file + ": not valid JSON: parse error at "
                                "line 2, column 9: syntax error while parsing value"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // A number a double cannot hold is refused by the reader too.
  const CliRun huge = Cli({"graph", "van-der-pol", "--params", File("huge.json", R"({"mu": 1e400})")});
  EXPECT_EQ(huge.status, 2);
  EXPECT_THAT(huge.err, HasSubstr("not valid JSON: number overflow"));
}

TEST_F(CliParamsTest, WrongTypesAndUnknownNamesAreNamed) {
  const std::string where = "--params " + (dir_ / "p.json").string() + ": ";
  ExpectUsageError(Cli({"graph", "van-der-pol", "--params", File("p.json", "[1, 2]")}),
                   where + "expected an object of parameter names to values, like {\"kb\": "
                   "-1.5}; it is an array");
  ExpectUsageError(Cli({"graph", "van-der-pol", "--params", File("p.json", R"({"mu": "2"})")}),
                   where + "mu must be a number, not the string \"2\"");
  ExpectUsageError(Cli({"graph", "van-der-pol", "--params", File("p.json", R"({"mu": true})")}),
                   where + "mu must be a number, not true");
  ExpectUsageError(Cli({"graph", "van-der-pol", "--params", File("p.json", R"({"omega": 3})")}),
                   where + "diagram 'van-der-pol' has no parameter 'omega'; its parameters are mu, "
                   "x0, duration");
  ExpectUsageError(Cli({"graph", "hopper-map", "--params", File("p.json", R"({"exact": 0.5})")}),
                   where + "exact must be a whole number");
}

// ---- entries from a registry
TEST(CliRegistryTest, GaitsComeFromTheRegistry) {
  cli::DiagramRegistry registry;
  registry.RegisterGait({.name = "hop", .description = "a test gait", .run = [] {
                           cli::CliGaitReport report;
                           report.ok = false;
                           report.message = "phase 2 does not end";
                           report.json["phases"] = cli::Json::array();
                           report.text = "table\n";
                           return report;
                         }});
  std::ostringstream out, err;
  EXPECT_EQ(cli::RunCli(registry, {"gait-check", "hop", "--json"}, out, err), 1);
  EXPECT_EQ(out.str(), R"({"phases":[],"command":"gait-check","gait":"hop"})"
                       "\n");
  EXPECT_EQ(err.str(), "poincare: gait-check hop: phase 2 does not end\n");
  std::ostringstream out2, err2;
  EXPECT_EQ(cli::RunCli(registry, {"gait-check", "semiquad"}, out2, err2), 2);
  EXPECT_EQ(err2.str(), "poincare: unknown gait 'semiquad'; the gaits are hop\n");
  std::ostringstream out3, err3;
  EXPECT_EQ(cli::RunCli(cli::DiagramRegistry(), {"gait-check", "hop"}, out3, err3), 2);
  EXPECT_EQ(err3.str(), "poincare: unknown gait 'hop'; the gaits are none\n");
}

TEST(CliRegistryTest, ANameIsRegisteredOnce) {
  cli::DiagramRegistry registry;
  auto run = [] { return cli::CliGaitReport{}; };
  registry.RegisterGait({.name = "hop", .description = "", .run = run});
  EXPECT_THROW(registry.RegisterGait({.name = "hop", .description = "", .run = run}),
               std::logic_error);
  EXPECT_THROW(registry.RegisterGait({.name = "", .description = "", .run = run}),
               std::logic_error);
  EXPECT_THROW(registry.RegisterGait({.name = "walk", .description = "", .run = {}}),
               std::logic_error);
}

}  // namespace
}  // namespace poincare
