// How the tool and the examples end on an error (cli/exit_status.h): the status and the one
// line each kind of error gives.
#include "poincare/cli/exit_status.h"

#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace poincare::cli {
namespace {

// The status and the error stream of `body`'s exception, reported as a program's main does.
template <typename Body>
std::pair<int, std::string> Report(Body body) {
  std::ostringstream err;
  try {
    body();
  } catch (...) {
    const int status = ReportCurrentException("prog", err);
    return {status, err.str()};
  }
  return {0, err.str()};
}

TEST(ExitStatusTest, AUsageErrorIsStatusTwo) {
  const auto [status, err] = Report([] { ThrowUsageError("--hops ", 0, ": must be >= ", 1); });
  EXPECT_EQ(status, kExitUsage);
  EXPECT_EQ(status, 2);
  EXPECT_EQ(err, "prog: --hops 0: must be >= 1\n");
}

TEST(ExitStatusTest, AnyOtherExceptionIsStatusOne) {
  EXPECT_EQ(Report([] { throw RunError("no cycle"); }),
            std::make_pair(1, std::string("prog: no cycle\n")));
  // A library's std::invalid_argument (a URDF file that cannot be read) is a failed run,
  // not a mistake in the command line.
  EXPECT_EQ(Report([] { throw std::invalid_argument("cannot open"); }).first, kExitRunFailed);
}

TEST(ExitStatusTest, TheMessageIsOneLine) {
  EXPECT_EQ(Report([] { throw UsageError("unknown diagram 'a\nb\x07'"); }).second,
            "prog: unknown diagram 'a\\nb\\x07'\n");
}

TEST(ExitStatusTest, AUsageErrorIsAnInvalidArgument) {
  // So that code catching std::invalid_argument (a bad argument) sees it as one.
  EXPECT_THROW(ThrowUsageError("x"), std::invalid_argument);
}

}  // namespace
}  // namespace poincare::cli
