#pragma once
/// @file
/// How the command-line tool and the examples end on an error, in one place: a usage error
/// (a mistake in the command line, found before anything runs) exits with status 2, a run
/// that failed with 1, each said as one line "program: message" on the error stream. The
/// tool (cli.cc) and the examples (examples/hybrid_example_flags.h) both report through
/// ReportCurrentException(); messages are formatted as the library's are (error.h).

#include <cstdio>
#include <ostream>
#include <stdexcept>
#include <string>

#include "poincare/framework/error.h"

namespace poincare::cli {

/// The exit status of a command that ran and failed.
inline constexpr int kExitRunFailed = 1;
/// The exit status of a usage error.
inline constexpr int kExitUsage = 2;

/// A usage error (exit status kExitUsage). A std::invalid_argument, the standard type of a
/// bad argument, so that code that catches those sees it as one.
class UsageError : public std::invalid_argument {
 public:
  explicit UsageError(const std::string& message) : std::invalid_argument(message) {}
};

/// A command that ran and failed (exit status kExitRunFailed).
class RunError : public std::runtime_error {
 public:
  explicit RunError(const std::string& message) : std::runtime_error(message) {}
};

/// Throws a UsageError whose message is `args` streamed one after the other.
template <typename... Args>
[[noreturn]] void ThrowUsageError(const Args&... args) {
  throw UsageError(internal::StrCat(args...));
}

/// `message` as one line: control characters (a line break echoed from the command line)
/// written as escapes ("\n", "\x07").
inline std::string OneLine(const std::string& message) {
  std::string out;
  for (char c : message) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (u < 0x20 || u == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02x", u);
      out += hex;
    } else {
      out += c;
    }
  }
  return out;
}

/// Call only inside a catch block. Writes "program: message" (one line) to `err` for the
/// exception being handled and returns its exit status: kExitUsage for a UsageError,
/// kExitRunFailed for any other std::exception. Anything else is rethrown.
inline int ReportCurrentException(const std::string& program, std::ostream& err) {
  try {
    throw;
  } catch (const UsageError& e) {
    err << program << ": " << OneLine(e.what()) << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    err << program << ": " << OneLine(e.what()) << "\n";
    return kExitRunFailed;
  }
}

}  // namespace poincare::cli
