// The command-line tool (cli/) against hostile input: options given twice,
// parameters the model cannot run, outputs that cannot be written, paths that try to be
// gnuplot code, runs too large to fit, interrupted sweeps, and the values it reports as
// unknown rather than as a number.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <streambuf>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/cli/cli.h"
#include "common/file_size_limit.h"
#include "cli/cli_runner.h"
#include "poincare/cli/entries/juggler.h"
#include "poincare/cli/entries/van_der_pol.h"

extern char** environ;

namespace poincare {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

using testing_cli::Cli;
using testing_cli::CliRun;

// A fresh folder for one test's files, removed afterwards.
class CliOutputsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("poincare_cli_outputs_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  static std::string Read(const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
  fs::path dir_;
};

// ---- options given twice (a sweep's column said one value while the results were for another)
TEST(CliArgumentsTest, AParameterSweptTwiceIsAUsageError) {
  const CliRun r = Cli({"sweep", "single-hopper", "--param", "kb=-2:-1:2", "--param",
                        "kb=-3:-2:2"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "poincare: --param kb is given twice; a parameter is one axis of the sweep\n");
  const CliRun both = Cli({"sweep", "single-hopper", "--set", "kb=-1", "--param", "kb=-2:-1:2"});
  EXPECT_EQ(both.status, 2);
  EXPECT_THAT(both.err, HasSubstr("kb is also given with --set kb=-1; give it once"));
}

TEST(CliArgumentsTest, AParameterSetTwiceOrAnOptionGivenTwiceIsAUsageError) {
  const CliRun r = Cli({"simulate", "single-hopper", "--set", "kb=-1", "--set", "kb=-2"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "poincare: --set kb is given twice (kb=-1 and kb=-2); give it once\n");
  const CliRun csv = Cli({"simulate", "van-der-pol", "--csv", "a.csv", "--csv", "b.csv"});
  EXPECT_EQ(csv.status, 2);
  EXPECT_EQ(csv.err, "poincare: option --csv is given twice\n");
}

// ---- a run the model cannot make, and a run that left the model's physics
TEST(CliArgumentsTest, AJugglingFieldGainThatSendsTheBallsDownIsRefused) {
  // R(phi) = kappa1 - 2 pi kappa2 sin(2 pi phi) > 0 needs |kappa2| < kappa1 / (2 pi) =
  // 0.159155 for kappa1 = 1 (docs/seeds/klavins_koditschek.md, section 3).
  const CliRun r = Cli({"simulate", "juggler", "--set", "kappa2=1e3", "--json"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_THAT(r.err, HasSubstr("kappa2 = 1000 is too large for kappa1 = 1"));
  EXPECT_THAT(r.err, HasSubstr("|kappa2| < kappa1 / (2 pi) = 0.159155"));
  EXPECT_EQ(Cli({"limit-cycle", "juggler-map", "--set", "kappa2=-0.2"}).status, 2);
  EXPECT_EQ(Cli({"simulate", "juggler", "--set", "kappa2=0.159"}).status, 0);
  // A sweep is checked at every grid point before it starts.
  const CliRun sweep = Cli({"sweep", "juggler", "--param", "kappa2=0.1:0.2:3"});
  EXPECT_EQ(sweep.status, 2);
  EXPECT_THAT(sweep.err, StartsWith("poincare: --param: at kappa2 = 0.2: kappa2 = 0.2 is too "
                                    "large for kappa1 = 1"));
}

TEST(CliArgumentsTest, ABallBelowThePaddleIsFoundInTheLog) {
  SignalLog log({"juggler/ball1/b", "juggler/ball1/bdot", "juggler/ball2/b", "juggler/ball2/bdot"});
  log.Add(0.0, Eigen::Vector4d(0.0, 4.9, 0.5, 1.0));
  log.Add(1.0, Eigen::Vector4d(1e-9, 4.9, -1e-9, -3.0));  // within the impact's tolerance
  EXPECT_EQ(cli::FindBallBelowPaddle(log), "");
  log.Add(2.0, Eigen::Vector4d(0.3, 1.0, -0.2, -9.0));
  log.Add(3.0, Eigen::Vector4d(0.2, 0.0, -1846.0, -90.0));
  EXPECT_EQ(cli::FindBallBelowPaddle(log),
            "juggler/ball2 went below the paddle (b = 0, where it should bounce) at t = 2 s and "
            "ends at b = -1846 m: an impact was missed");
}

// The generic simulate turns a run the simulator completed into a failure when the model's
// CheckRun() says the run left its physics.
class FallingModel final : public cli::CliModel {
 public:
  FallingModel() : system_(1.0, 2.4, 0.0) { system_.set_name("van_der_pol"); }
  const System& get_system() const final { return system_; }
  std::unique_ptr<Context> MakeContext() const final { return system_.CreateDefaultContext(); }
  LimitCycleFinderOptions MakeFinderOptions() const final { return {}; }
  void SetParameter(const std::string&, double, Context*) const final {}
  double default_duration_sec() const final { return 1.0; }
  std::string CheckRun(const SignalLog& log, const Context&) const final {
    return log.num_samples() > 0 ? "x went through the floor" : "";
  }

 private:
  cli::VanDerPolOscillator system_;
};

TEST(CliArgumentsTest, ARunThatLeftTheModelsPhysicsIsAFailure) {
  cli::DiagramRegistry registry;
  registry.Register({.name = "falling", .description = "test", .parameters = {},
                     .make = [](const cli::ParameterValues&) {
                       return std::make_unique<FallingModel>();
                     }});
  std::ostringstream out, err;
  EXPECT_EQ(cli::RunCli(registry, {"simulate", "falling", "--json"}, out, err), 1);
  EXPECT_THAT(out.str(), HasSubstr("\"succeeded\":false"));
  EXPECT_THAT(out.str(), HasSubstr("\"message\":\"x went through the floor\""));
  EXPECT_EQ(err.str(), "poincare: simulate falling: x went through the floor\n");
}

// ---- writers that check their streams
TEST_F(CliOutputsTest, AFullDeviceIsAFailureNotAWrittenFile) {
  const CliRun r = Cli({"simulate", "van-der-pol", "--csv", "/dev/full"});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "poincare: --csv: SignalLog::WriteCsv(): writing '/dev/full' failed: No space "
                   "left on device.\n");
  EXPECT_THAT(r.out, Not(HasSubstr("wrote")));
  const CliRun sweep = Cli({"sweep", "juggler-map", "--param", "kappa2=0.04:0.06:3", "--csv",
                            "/dev/full"});
  EXPECT_EQ(sweep.status, 1);
  EXPECT_THAT(sweep.err, HasSubstr("ParameterSweepResult::WriteCsv(): writing '/dev/full' failed"));
}

// An output stream whose every write fails.
class FailingBuffer : public std::streambuf {
 protected:
  int_type overflow(int_type) override { return traits_type::eof(); }
};

TEST_F(CliOutputsTest, AFailedStandardOutputIsAFailure) {
  FailingBuffer buffer;
  std::ostream out(&buffer);
  std::ostringstream err;
  EXPECT_EQ(cli::RunCli({"list"}, out, err), 1);
  EXPECT_THAT(err.str(), StartsWith("poincare: writing the output failed"));
}

TEST_F(CliOutputsTest, OutputsAreCheckedBeforeTheComputation) {
  // A sweep of 100000 points would run for minutes; the unwritable --csv stops it at once.
  const auto start = std::chrono::steady_clock::now();
  const CliRun r = Cli({"sweep", "van-der-pol", "--param", "mu=0.5:2:100000", "--csv",
                        Path("no/such/folder/t.csv")});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("the folder '" + Path("no/such/folder") + "' does not exist"));
  EXPECT_LT(seconds, 1.0);
  // /proc holds no new files, even for root.
  const CliRun proc = Cli({"simulate", "van-der-pol", "--plot", "/proc/v.png"});
  EXPECT_EQ(proc.status, 2);
  EXPECT_THAT(proc.err, HasSubstr("no file can be created in the folder '/proc'"));
}

// ---- --plot: data, never code
TEST_F(CliOutputsTest, APlotPathIsDataNotGnuplotCode) {
  // Relative to the test's folder, as a user would type it.
  const fs::path previous = fs::current_path();
  fs::current_path(dir_);
  const std::string hostile = "x.png'; system('touch PWNED'); set output 'y.png";
  const CliRun r = Cli({"simulate", "van-der-pol", "--plot", hostile});
  fs::current_path(previous);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(Path("PWNED")));
  EXPECT_FALSE(fs::exists(Path("y.png")));
  ASSERT_TRUE(fs::exists(Path(hostile)));  // the plot is at exactly that name
  EXPECT_EQ(Read(Path(hostile)).substr(1, 3), "PNG");
  EXPECT_EQ(Names().size(), 1u);  // and no temporary file is left beside it
  // A quote in a --csv that the plot reads is data too.
  const CliRun quoted = Cli({"simulate", "van-der-pol", "--csv", Path("it's.csv"), "--plot",
                             Path("it's.svg")});
  ASSERT_EQ(quoted.status, 0) << quoted.err;
  EXPECT_THAT(Read(Path("it's.svg")), HasSubstr("<svg"));
  // A line break would end gnuplot's line: refused before the run.
  const CliRun newline = Cli({"simulate", "van-der-pol", "--plot", Path("a\nb.png")});
  EXPECT_EQ(newline.status, 2);
  EXPECT_THAT(newline.err, HasSubstr("contains a control character"));
  // A --csv without a plot: the same refusal, in words about the file name.
  const CliRun bell = Cli({"simulate", "van-der-pol", "--csv", Path("a\ab.csv")});
  EXPECT_EQ(bell.status, 2);
  EXPECT_THAT(bell.err, HasSubstr("the file name contains a control character"));
  EXPECT_THAT(bell.err, ::testing::Not(HasSubstr("gnuplot")));
}

TEST_F(CliOutputsTest, ThePlotFormatComesFromTheExtension) {
  ASSERT_EQ(Cli({"simulate", "van-der-pol", "--plot", Path("v.pdf")}).status, 0);
  EXPECT_EQ(Read(Path("v.pdf")).substr(0, 4), "%PDF");
  ASSERT_EQ(Cli({"sweep", "juggler-map", "--param", "kappa2=0.04:0.06:3", "--plot",
                 Path("s.svg")}).status, 0);
  EXPECT_THAT(Read(Path("s.svg")), HasSubstr("<svg"));
  const CliRun jpg = Cli({"simulate", "van-der-pol", "--plot", Path("v.jpg")});
  EXPECT_EQ(jpg.status, 2);
  EXPECT_EQ(jpg.err, "poincare: --plot " + Path("v.jpg") +
                         ": the format is chosen from the extension: .png, .svg or .pdf\n");
}

TEST_F(CliOutputsTest, APlotThatGnuplotCouldNotFinishIsAFailureAndLeavesNoFile) {
  // A file-size limit (inherited by gnuplot) makes its writes past 8 kB fail, as a full disk
  // would; gnuplot still exits with success, with a truncated PNG (a sweep's plot: ~25 kB).
  CliRun r{};
  {
    const test::ScopedFileSizeLimit limit(8 * 1024);
    ASSERT_TRUE(limit.ok());
    r = Cli({"sweep", "juggler-map", "--param", "kappa2=0.04:0.06:3", "--plot", Path("s.png")});
  }
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr("--plot " + Path("s.png") + ": gnuplot's output is incomplete ("));
  EXPECT_TRUE(Names().empty());  // neither the truncated plot nor its temporary file
}

TEST_F(CliOutputsTest, CsvAndPlotOfTheSameFileAreRefused) {
  const CliRun r = Cli({"simulate", "van-der-pol", "--csv", Path("d.png"), "--plot",
                        (dir_ / "." / "d.png").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("are the same file; the plot would overwrite the data"));
  EXPECT_TRUE(Names().empty());
}

// ---- bounds, refused before starting
TEST(CliArgumentsTest, RunsTooLargeToFitAreRefusedWithTheLimit) {
  // 1 GiB of log at 109.3 samples/s of 2 values, with a margin of 4 (cli.h): 43000 s.
  const CliRun duration = Cli({"simulate", "van-der-pol", "--set", "duration=1e300"});
  EXPECT_EQ(duration.status, 2);
  EXPECT_EQ(duration.err, "poincare: --set duration=1e300: duration must be <= 43000\n");
  const CliRun grid = Cli({"sweep", "juggler-map", "--param", "kappa1=1:2:100000", "--param",
                           "kappa2=0:0.01:100000"});
  EXPECT_EQ(grid.status, 2);
  EXPECT_THAT(grid.err, HasSubstr("the sweep's grid has 1e+10 points or more; at most 100000"));
  // Four axes of 1e5 (1e20 points) would overflow a 64-bit count.
  const CliRun four = Cli({"sweep", "coupled-hoppers", "--param", "omega=5:6:100000", "--param",
                           "beta=0:0.1:100000", "--param", "kb=-3:-2:100000", "--param",
                           "ks=0:0.1:100000"});
  EXPECT_EQ(four.status, 2);
  EXPECT_THAT(four.err, HasSubstr("at most 100000"));
  const CliRun count = Cli({"sweep", "juggler-map", "--param", "kappa2=0:0.01:1e6"});
  EXPECT_EQ(count.status, 2);
  EXPECT_THAT(count.err, HasSubstr("COUNT must be a whole number from 1 to 100000"));
}

// ---- smaller: help, empty values, choices, non-finite numbers, unmeasured values
TEST(CliArgumentsTest, HelpOfAnUnknownCommandIsAUsageError) {
  const CliRun r = Cli({"help", "nosuch"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "poincare: help: unknown command 'nosuch'; the commands are list, simulate, "
                   "limit-cycle, sweep, graph, gait-check, help\n");
  EXPECT_EQ(Cli({"help", "sweep"}).status, 0);
}

TEST(CliArgumentsTest, EmptyValuesAreRefused) {
  for (const std::string option : {"--jacobian", "--csv", "--plot"}) {
    const std::string command = option == "--jacobian" ? "limit-cycle" : "simulate";
    const CliRun r = Cli({command, "van-der-pol", option, ""});
    EXPECT_EQ(r.status, 2) << option;
    EXPECT_EQ(r.err, "poincare: option " + option + " needs a value; it is empty\n");
    EXPECT_EQ(Cli({command, "van-der-pol", option + "="}).status, 2) << option;
  }
}

TEST(CliArgumentsTest, AWholeNumberParameterRefusesAFraction) {
  const CliRun r = Cli({"simulate", "hopper-map", "--set", "exact=0.5"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "poincare: --set exact=0.5: exact must be a whole number\n");
  EXPECT_EQ(Cli({"simulate", "hopper-map", "--set", "exact=1"}).status, 0);
  EXPECT_EQ(Cli({"simulate", "semiquad-walker", "--set", "steps=1.5"}).status, 2);
}

TEST(CliArgumentsTest, NonFiniteNumbersAreCalledSo) {
  EXPECT_EQ(Cli({"simulate", "van-der-pol", "--set", "mu=inf"}).err,
            "poincare: --set mu=inf: 'inf' is not finite\n");
  EXPECT_EQ(Cli({"simulate", "van-der-pol", "--set", "mu=-inf"}).err,
            "poincare: --set mu=-inf: '-inf' is not finite\n");
  EXPECT_EQ(Cli({"simulate", "van-der-pol", "--set", "mu=nan"}).err,
            "poincare: --set mu=nan: 'nan' is not a number\n");
  EXPECT_EQ(Cli({"simulate", "van-der-pol", "--set", "mu=1e400"}).err,
            "poincare: --set mu=1e400: '1e400' is out of the range of a double (nonzero "
            "magnitudes from about 4.9e-324 to 1.8e308)\n");
  // Below the smallest subnormal: refused too, not read as 0.
  EXPECT_EQ(Cli({"simulate", "van-der-pol", "--set", "mu=1e-400"}).status, 2);
}

TEST(CliArgumentsTest, ASweepRangeThatOverflowsIsAUsageError) {
  // Both bounds are finite doubles, their difference (the Linspace step's numerator) is not.
  const CliRun r = Cli({"sweep", "van-der-pol", "--param", "mu=-1e308:1e308:3", "--threads", "1"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "poincare: --param mu=-1e308:1e308:3: the range STOP - START overflows a "
                   "double; give bounds whose difference is below about 1.8e308\n");
}

TEST(CliArgumentsTest, ParametersHaveNoPlaceholderLimits) {
  // omega had "must be <= 1e+300", a bound of no model; the hopper has none above.
  const CliRun r = Cli({"simulate", "single-hopper", "--set", "omega=1e308"});
  EXPECT_THAT(r.err, Not(HasSubstr("1e+300")));
  const CliRun list = Cli({"list"});
  EXPECT_THAT(list.out, Not(HasSubstr("1e+300")));
  EXPECT_THAT(list.out, HasSubstr("compression spring frequency [rad/s] {> 0}"));
  EXPECT_THAT(list.out, HasSubstr("simulate: length of the run [s] {(0, 43000]}"));
}

TEST(CliArgumentsTest, StepMeasuresOfAShortWalkAreNullWithTheReason) {
  // One step: no two landings to measure a step between (a fall has the same report).
  const CliRun r = Cli({"simulate", "semiquad-walker", "--set", "steps=1", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\"step_length\":null,\"step_time\":null,\"speed\":null,"
                               "\"step_measures_unavailable\":\"the walk completed 1 step; step "
                               "length, step time and speed need two landings of the back "
                               "foot\""));
  EXPECT_THAT(r.out, Not(HasSubstr("-1,")));
  const CliRun text = Cli({"simulate", "semiquad-walker", "--set", "steps=1"});
  EXPECT_THAT(text.out, HasSubstr("step length       not measured: the walk completed 1 step"));
}

// ---- an interrupted sweep keeps its points
// Starts the executable with `args`, sends `signal_number` after `delay`, and returns its
// wait status.
int RunAndSignal(const std::vector<std::string>& args, int signal_number, double delay_sec) {
  std::vector<std::string> argv_text = {POINCARE_CLI_PATH};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  std::this_thread::sleep_for(std::chrono::duration<double>(delay_sec));
  kill(pid, signal_number);
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

TEST_F(CliOutputsTest, AnInterruptedSweepKeepsItsPointsAndExitsWithTheSignalsStatus) {
  // 5000 points of about 20 ms each: far from done after 1.5 s.
  for (const int signal_number : {SIGINT, SIGTERM}) {
    const std::string csv = Path("sweep_" + std::to_string(signal_number) + ".csv");
    const int status = RunAndSignal({"sweep", "van-der-pol", "--param", "mu=0.5:2:5000",
                                     "--threads", "1", "--csv", csv},
                                    signal_number, 1.5);
    ASSERT_TRUE(WIFEXITED(status)) << "ended by a signal: " << status;
    EXPECT_EQ(WEXITSTATUS(status), 128 + signal_number);  // 130, 143
    const std::string text = Read(csv);
    const long rows = std::count(text.begin(), text.end(), '\n') - 1;  // less the header
    EXPECT_GT(rows, 5);
    EXPECT_LT(rows, 5000);
    EXPECT_THAT(text, StartsWith("mu,converged,"));
  }
}

TEST_F(CliOutputsTest, AnInterruptedSimulationWritesNothingAndLeavesNoTemporaryFile) {
  // 40000 s of van-der-pol take about 30 s; stopped after 1 s.
  const int status = RunAndSignal({"simulate", "van-der-pol", "--set", "duration=40000",
                                   "--csv", Path("v.csv"), "--plot", Path("v.png")},
                                  SIGINT, 1.0);
  ASSERT_TRUE(WIFEXITED(status)) << "ended by a signal: " << status;
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_TRUE(Names().empty());
}

// `poincare list > /dev/full`
TEST(CliArgumentsTest, TheExecutableFailsWhenItsStandardOutputIsFull) {
  std::string command = std::string(POINCARE_CLI_PATH) + " list > /dev/full 2>/dev/null";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
}

}  // namespace
}  // namespace poincare
