#pragma once
/// @file
/// Error reporting for poincare, in three levels (STYLE.md rule 7):
///  - POINCARE_THROW_UNLESS(cond, message): a caller's mistake; throws std::logic_error.
///  - POINCARE_THROW_RUNTIME_UNLESS(cond, message): not a mistake but an outcome of a run: the
///    state or an input left the set where a model is defined (a set-point at or above 1, a
///    ball that an impact would send downward); throws std::runtime_error.
///  - POINCARE_DEMAND(cond): an internal invariant; always checked; aborts with a message.
///  - POINCARE_ASSERT(cond): an expensive internal invariant; checked in debug builds only.
/// Messages say the function, what is wrong, where, expected against actual, and the fix.
///
/// The analysis tools that run simulations (ReturnMap, FindLimitCycle, the sweeps and basins)
/// tell the two apart: a std::runtime_error thrown during a run is a failed simulation (a
/// status with the message), a std::logic_error propagates (docs/architecture.md, "Errors").

#include <sstream>
#include <string>
#include <string_view>
#include <typeinfo>

namespace poincare {

namespace internal {
/// Concatenates any streamable values into a string.
template <typename... Args>
std::string StrCat(const Args&... args) {
  std::ostringstream out;
  out.precision(17);
  (out << ... << args);
  return out.str();
}

[[noreturn]] void ThrowLogicError(const std::string& message);
[[noreturn]] void ThrowRuntimeError(const std::string& message);
/// Throws std::invalid_argument("function(): what"): an argument outside the domain of a
/// closed-form function (the models' analytic maps).
[[noreturn]] void ThrowInvalidArgument(std::string_view function, const std::string& what);
/// Throws std::logic_error("function(): what"): an assumption of a closed form that the
/// arguments break (the hoppers' alternation).
[[noreturn]] void ThrowLogicError(std::string_view function, const std::string& what);
[[noreturn]] void Abort(const char* condition, const char* file, int line);

/// The demangled name of a C++ type, for messages ("double", "poincare::HopperMode").
std::string DemangleTypeName(const std::type_info& info);

/// Call only inside a catch block. Rethrows the exception being handled with `where` put
/// before its message ("where: original message"), keeping its standard type
/// (std::invalid_argument stays std::invalid_argument, any other std::logic_error or
/// std::runtime_error keeps its own class; other std::exceptions become std::runtime_error)
/// and nesting the original (std::rethrow_if_nested reaches it). std::bad_alloc and
/// exceptions not derived from std::exception are rethrown unchanged.
[[noreturn]] void RethrowWithContext(const std::string& where);
}  // namespace internal

/// Formats a number the way messages and reports print it (shortest round-trip form).
std::string FormatNumber(double value);

}  // namespace poincare

#define POINCARE_THROW_UNLESS(condition, ...)                                  \
  do {                                                                         \
    if (!(condition)) {                                                        \
      ::poincare::internal::ThrowLogicError(                                   \
          ::poincare::internal::StrCat(__VA_ARGS__));                          \
    }                                                                          \
  } while (false)

#define POINCARE_THROW_RUNTIME_UNLESS(condition, ...)                          \
  do {                                                                         \
    if (!(condition)) {                                                        \
      ::poincare::internal::ThrowRuntimeError(                                 \
          ::poincare::internal::StrCat(__VA_ARGS__));                          \
    }                                                                          \
  } while (false)

#define POINCARE_DEMAND(condition)                                             \
  do {                                                                         \
    if (!(condition)) {                                                        \
      ::poincare::internal::Abort(#condition, __FILE__, __LINE__);             \
    }                                                                          \
  } while (false)

#ifdef NDEBUG
#define POINCARE_ASSERT(condition) \
  do {                             \
  } while (false)
#else
#define POINCARE_ASSERT(condition) POINCARE_DEMAND(condition)
#endif
