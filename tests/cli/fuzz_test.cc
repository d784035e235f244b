// A fuzz-style test of the command-line tool's argument parser (cli/): thousands of
// generated argument vectors (random tokens, truncated and mutated valid command lines,
// unknown options, bad and huge numbers, empty strings, control characters, invalid UTF-8).
// None may crash or throw out of RunCli(); each must end with status 0 (a legitimate run,
// nothing on the error stream), or 1 or 2 with exactly one line "poincare: ..." on the error
// stream; a usage error (2) prints nothing on the output. Seeded, so a failure repeats.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "poincare/cli/cli.h"

namespace poincare {
namespace {

namespace fs = std::filesystem;

// The diagrams whose commands finish in milliseconds (the walker's are left out: a valid
// generated command line would run it for seconds).
const std::vector<std::string> kDiagrams = {"van-der-pol", "juggler-map", "hopper-map",
                                            "single-hopper", "juggler", "coupled-hoppers"};

class ArgumentFuzzer {
 public:
  ArgumentFuzzer(unsigned seed, std::string folder) : rng_(seed), folder_(std::move(folder)) {
    const std::string long_name(5000, 'a');
    commands_ = {"list", "simulate", "limit-cycle", "sweep", "graph", "gait-check", "help", "",
                 "simulat", "LIST", "--help", "-h", "help\xff", "sweep\n"};
    names_ = kDiagrams;
    names_.insert(names_.end(), {"", "nosuch", "semiquad", "\xc3\xbcn\xc3\xaf" "c\xc3\xb8" "d\xc3\xa9",
                                 "../no_such_folder/x", long_name, "-", "--", "van-der-pol\t",
                                 "\xff\xfe", "simulate"});
    options_ = {"--set", "--param", "--csv", "--plot", "--json", "--verbose", "--threads",
                "--jacobian", "--help", "-h", "--nosuch", "--set=", "--param=", "-x", "---set",
                "--json=1", "--verbose=no", "--", "--csv=", "--plot="};
    values_ = {"mu=1", "mu=", "=1", "mu", "mu=1e400", "mu=inf", "mu=-inf", "mu=nan", "mu=-0",
               "mu=0x10", "mu=1e-400", "mu=2.5.3", "mu= 1", "mu=1 ", "x0=0", "duration=1e300",
               "duration=-1", "duration=0.5", "duration=1e-300", "kappa2=1e3", "kappa2=-0.2",
               "kb=0", "kb=-1e300", "ks=3", "exact=0.5", "exact=1", "exact=2", "omega=1e308",
               "omega=0", "beta=-1", "phase=1", "mu=0.5:2:3", "mu=1:2", "mu=1:2:0", "mu=1:2:1e9",
               "mu=a:b:c", "mu=1:2:3:4", "mu=::", "mu=1:2:", "kappa2=0.04:0.06:2",
               "kappa1=1:2:100000", "kb=-2:-1:2", "omega=5:6:2", "x0=1:2:2", "exact=0:1:2",
               "mu=1:1:1", "\xc3\xbcn\xc3\xaf=1", "mu=\xff", "a\nb", "", "fd", "variational",
               "central-differences", "0", "1", "2", "1024", "1025", "-1", "1.5", "1e9", "nan",
               std::string(400, '9'), "/dev/full", "/dev/null", "/proc/x.csv", "x.jpg", folder_ + "/x.PNG",
               folder_ + "/f.csv", folder_ + "/p.png", folder_ + "/p.svg", folder_ + "/q'; system('x').png",
               folder_ + "/no/such/f.csv", folder_};
  }

  // One generated argument vector.
  std::vector<std::string> Next() {
    switch (Pick(4)) {
      case 0:
        return RandomTokens();
      case 1:
        return Truncate(ValidLine());
      case 2:
        return Mutate(ValidLine());
      default:
        return Mutate(Mutate(RandomStructured()));
    }
  }

 private:
  size_t Pick(size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng_); }
  const std::string& From(const std::vector<std::string>& pool) { return pool[Pick(pool.size())]; }
  const std::string& AnyToken() {
    switch (Pick(4)) {
      case 0:
        return From(commands_);
      case 1:
        return From(names_);
      case 2:
        return From(options_);
      default:
        return From(values_);
    }
  }

  std::vector<std::string> RandomTokens() {
    std::vector<std::string> args;
    const size_t n = Pick(9);
    for (size_t i = 0; i < n; ++i) args.push_back(AnyToken());
    return args;
  }

  // COMMAND NAME then option-value pairs, from the pools.
  std::vector<std::string> RandomStructured() {
    std::vector<std::string> args = {From(commands_), From(names_)};
    const size_t n = Pick(5);
    for (size_t i = 0; i < n; ++i) {
      args.push_back(From(options_));
      if (Pick(4) != 0) args.push_back(From(values_));
    }
    return args;
  }

  // A command line that would run (fast), to be cut or mutated.
  std::vector<std::string> ValidLine() {
    const std::string& diagram = From(kDiagrams);
    switch (Pick(5)) {
      case 0:
        return {"simulate", diagram, "--json"};
      case 1:
        return {"limit-cycle", "juggler-map", "--set", "kappa2=0.02", "--jacobian", "fd"};
      case 2:
        return {"sweep", "juggler-map", "--param", "kappa2=0.04:0.06:2", "--threads", "2",
                "--csv", folder_ + "/s.csv"};
      case 3:
        return {"graph", diagram, "--set", diagram == "van-der-pol" ? "mu=2" : "kappa2=0.01"};
      default:
        return {"list", "--json"};
    }
  }

  // Paths are cut or changed only as whole tokens: a byte changed in /dev/full would name
  // a new file in /dev.
  static bool IsPath(const std::string& token) { return token.find('/') != std::string::npos; }

  std::vector<std::string> Truncate(std::vector<std::string> args) {
    args.resize(Pick(args.size() + 1));
    if (!args.empty() && !IsPath(args.back()) && Pick(2) == 0) {
      std::string& last = args.back();
      last = last.substr(0, Pick(last.size() + 1));
    }
    return args;
  }

  std::vector<std::string> Mutate(std::vector<std::string> args) {
    if (args.empty()) return {AnyToken()};
    const size_t at = Pick(args.size());
    switch (Pick(5)) {
      case 0:
        args[at] = AnyToken();
        break;
      case 1:
        args.insert(args.begin() + static_cast<long>(at), AnyToken());
        break;
      case 2:
        args.erase(args.begin() + static_cast<long>(at));
        break;
      case 3:
        args.push_back(args[at]);  // an option or value repeated
        break;
      default: {
        std::string& a = args[at];  // flip a byte
        if (!a.empty() && !IsPath(a)) a[Pick(a.size())] = static_cast<char>(Pick(256));
      }
    }
    return args;
  }

  std::mt19937 rng_;
  std::string folder_;
  std::vector<std::string> commands_, names_, options_, values_;
};

std::string Show(const std::vector<std::string>& args) {
  std::string out;
  for (const std::string& a : args) out += " [" + a.substr(0, 60) + "]";
  return out;
}

TEST(CliFuzzTest, GeneratedArgumentVectorsEndCleanly) {
  const fs::path folder = fs::temp_directory_path() / ("poincare_cli_fuzz_" + std::to_string(::getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder);
  // Relative names given to --csv and --plot land in the folder.
  const fs::path previous = fs::current_path();
  fs::current_path(folder);
  ArgumentFuzzer fuzzer(20261220u, folder.string());
  constexpr int kCases = 20000;  // about 3 s
  int by_status[3] = {0, 0, 0};
  for (int k = 0; k < kCases; ++k) {
    const std::vector<std::string> args = fuzzer.Next();
    std::ostringstream out, err;
    int status = -1;
    try {
      status = cli::RunCli(args, out, err);
    } catch (...) {
      ADD_FAILURE() << "RunCli threw on" << Show(args);
      continue;
    }
    const std::string e = err.str();
    ASSERT_TRUE(status >= 0 && status <= 2) << status << " on" << Show(args);
    ++by_status[status];
    if (status == 0) {
      EXPECT_EQ(e, "") << Show(args);
      continue;
    }
    EXPECT_EQ(e.rfind("poincare: ", 0), 0u) << e << " on" << Show(args);
    EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e << " on" << Show(args);
    EXPECT_EQ(e.back(), '\n') << Show(args);
    if (status == 2) {
      EXPECT_EQ(out.str(), "") << Show(args);
    }
  }
  // Most generated vectors are malformed, some run (measured: 16616 usage errors, 3384 runs).
  EXPECT_GT(by_status[2], kCases / 2);
  EXPECT_GT(by_status[0], 20);
  std::cout << "fuzz: " << by_status[0] << " ran, " << by_status[1] << " failed, "
            << by_status[2] << " usage errors of " << kCases << "\n";
  fs::current_path(previous);
  // No temporary file is left in the folder.
  for (const auto& e : fs::directory_iterator(folder))
    EXPECT_NE(e.path().filename().string().rfind(".", 0), 0u) << e.path();
  fs::remove_all(folder);
}

}  // namespace
}  // namespace poincare
