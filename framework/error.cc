#include "poincare/framework/error.h"

#include <cxxabi.h>

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <exception>
#include <new>
#include <stdexcept>

namespace poincare {
namespace internal {

void ThrowLogicError(const std::string& message) { throw std::logic_error(message); }
void ThrowRuntimeError(const std::string& message) { throw std::runtime_error(message); }
void ThrowInvalidArgument(std::string_view function, const std::string& what) {
  throw std::invalid_argument(std::string(function) + "(): " + what);
}
void ThrowLogicError(std::string_view function, const std::string& what) {
  throw std::logic_error(std::string(function) + "(): " + what);
}

void Abort(const char* condition, const char* file, int line) {
  std::fprintf(stderr,
               "poincare: internal error: the invariant '%s' failed at %s:%d. "
               "This is a bug in poincare; please report it with the program that "
               "triggered it.\n",
               condition, file, line);
  std::abort();
}

namespace {
template <typename E>
[[noreturn]] void ThrowNested(const std::string& where, const E& original) {
  std::throw_with_nested(E(where + ": " + original.what()));
}
}  // namespace

void RethrowWithContext(const std::string& where) {
  // The most derived standard classes first: a handler catches its class and derived ones.
  try {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::invalid_argument& e) {
    ThrowNested(where, e);
  } catch (const std::domain_error& e) {
    ThrowNested(where, e);
  } catch (const std::length_error& e) {
    ThrowNested(where, e);
  } catch (const std::out_of_range& e) {
    ThrowNested(where, e);
  } catch (const std::logic_error& e) {
    ThrowNested(where, e);
  } catch (const std::range_error& e) {
    ThrowNested(where, e);
  } catch (const std::overflow_error& e) {
    ThrowNested(where, e);
  } catch (const std::underflow_error& e) {
    ThrowNested(where, e);
  } catch (const std::runtime_error& e) {
    ThrowNested(where, e);
  } catch (const std::exception& e) {
    std::throw_with_nested(std::runtime_error(where + ": " + e.what()));
  }
}

std::string DemangleTypeName(const std::type_info& info) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> demangled(
      abi::__cxa_demangle(info.name(), nullptr, nullptr, &status), std::free);
  return status == 0 && demangled ? std::string(demangled.get()) : std::string(info.name());
}

}  // namespace internal

std::string FormatNumber(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

}  // namespace poincare
