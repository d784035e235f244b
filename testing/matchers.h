#pragma once
/// @file
/// GoogleTest matchers for poincare: vectors and matrices near each other (reporting the
/// worst element), sets of (complex) values near each other in any order, stable limit
/// cycles, failed checks and errors whose message matches a regular expression.
///
///   EXPECT_THAT(x, IsNear(expected, 1e-12));             // absolute tolerance
///   EXPECT_THAT(x, IsNear(expected, 1e-12, 1e-9));       // absolute + relative
///   EXPECT_THAT(multipliers, AreNearInAnyOrder(expected, 1e-6));
///   EXPECT_THAT(summary, IsStableLimitCycle());          // anything with is_stable(), spectral_radius
///   EXPECT_THAT(CheckStateJacobian(plant, *context), FailsWithMessage("disagrees"));
///   EXPECT_THAT([&] { builder.Build(); }, ThrowsWithMessage("unconnected input"));

#include <algorithm>
#include <cmath>
#include <complex>
#include <concepts>
#include <functional>
#include <limits>
#include <numeric>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace poincare::testing {

/// Matches an Eigen matrix or vector whose every element satisfies
/// |actual - expected| <= absolute_tolerance + relative_tolerance * |expected|. On a
/// mismatch it names the worst element, both values and the excess.
template <typename Expected>
class IsNearMatcher {
 public:
  using is_gtest_matcher = void;
  IsNearMatcher(Expected expected, double absolute_tolerance, double relative_tolerance)
      : expected_(std::move(expected)), abs_(absolute_tolerance), rel_(relative_tolerance) {}

  template <typename Actual>
  bool MatchAndExplain(const Actual& actual, ::testing::MatchResultListener* listener) const {
    if (actual.rows() != expected_.rows() || actual.cols() != expected_.cols()) {
      *listener << "has shape " << actual.rows() << "x" << actual.cols() << ", expected "
                << expected_.rows() << "x" << expected_.cols();
      return false;
    }
    double worst_excess = -1.0;
    Eigen::Index wr = 0, wc = 0;
    for (Eigen::Index r = 0; r < actual.rows(); ++r)
      for (Eigen::Index c = 0; c < actual.cols(); ++c) {
        const double a = actual(r, c), e = expected_(r, c);
        const double allowed = abs_ + rel_ * std::abs(e);
        const double excess = std::isnan(a) != std::isnan(e) ? INFINITY : std::abs(a - e) - allowed;
        if (excess > worst_excess) {
          worst_excess = excess;
          wr = r;
          wc = c;
        }
      }
    if (worst_excess > 0.0 || std::isnan(worst_excess)) {
      *listener << "worst element (" << wr << ", " << wc << ") is " << actual(wr, wc)
                << " vs expected " << expected_(wr, wc) << ": |difference| = "
                << std::abs(actual(wr, wc) - expected_(wr, wc)) << " exceeds the allowed "
                << abs_ + rel_ * std::abs(expected_(wr, wc));
      return false;
    }
    return true;
  }
  void DescribeTo(std::ostream* os) const {
    *os << "is elementwise within " << abs_ << " + " << rel_ << " * |expected| of\n"
        << expected_;
  }
  void DescribeNegationTo(std::ostream* os) const { *os << "is not near the expected value"; }

 private:
  Expected expected_;
  double abs_, rel_;
};

template <typename Derived>
IsNearMatcher<Eigen::MatrixXd> IsNear(const Eigen::MatrixBase<Derived>& expected,
                                      double absolute_tolerance,
                                      double relative_tolerance = 0.0) {
  return IsNearMatcher<Eigen::MatrixXd>(expected.eval(), absolute_tolerance, relative_tolerance);
}

namespace internal {

/// Pairs each of `expected` with a distinct element of `actual` (actual.size() >=
/// expected.size()) so that the largest |actual - expected| over the pairs is as small as
/// possible: exhaustively for up to 8 elements, greedily (nearest first) beyond. Returns
/// the chosen index into `actual` for each expected element.
inline std::vector<int> MatchNearest(const std::vector<std::complex<double>>& actual,
                                     const std::vector<std::complex<double>>& expected) {
  const int n = static_cast<int>(actual.size());
  const int m = static_cast<int>(expected.size());
  std::vector<int> best(m, -1);
  if (m == 0) return best;
  if (n <= 8) {
    // Enumerate the injective maps through permutations of the actual indices.
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    double best_cost = std::numeric_limits<double>::infinity();
    do {
      double cost = 0.0;
      for (int i = 0; i < m; ++i) cost = std::max(cost, std::abs(actual[order[i]] - expected[i]));
      if (cost < best_cost) {
        best_cost = cost;
        best.assign(order.begin(), order.begin() + m);
      }
    } while (std::next_permutation(order.begin(), order.end()));
    return best;
  }
  std::vector<char> used(n, 0);
  for (int i = 0; i < m; ++i) {
    int pick = -1;
    for (int j = 0; j < n; ++j)
      if (!used[j] && (pick < 0 || std::abs(actual[j] - expected[i]) <
                                       std::abs(actual[pick] - expected[i])))
        pick = j;
    used[pick] = 1;
    best[i] = pick;
  }
  return best;
}

/// The elements of an Eigen vector (real or complex) as complex numbers.
template <typename Vector>
std::vector<std::complex<double>> ToComplexList(const Vector& v) {
  std::vector<std::complex<double>> out;
  for (Eigen::Index i = 0; i < v.size(); ++i) out.emplace_back(std::complex<double>(v(i)));
  return out;
}

/// "[0.5, 0.2+0.1i, 0.2-0.1i]".
inline std::string FormatComplexList(const std::vector<std::complex<double>>& values) {
  std::ostringstream os;
  os << "[";
  for (size_t i = 0; i < values.size(); ++i) {
    if (i > 0) os << ", ";
    os << values[i].real();
    if (values[i].imag() != 0.0)
      os << (values[i].imag() < 0 ? "-" : "+") << std::abs(values[i].imag()) << "i";
  }
  os << "]";
  return os.str();
}

}  // namespace internal

/// Matches an Eigen vector (real or complex) whose elements pair one-to-one with the
/// expected values, in any order, with |actual - expected| <= tolerance for every pair (a
/// pairing that minimizes the worst distance is chosen). Made for eigenvalues and Floquet
/// multipliers, whose order a solver does not define. On a mismatch it names the worst pair.
class AreNearInAnyOrderMatcher {
 public:
  using is_gtest_matcher = void;
  AreNearInAnyOrderMatcher(std::vector<std::complex<double>> expected, double tolerance)
      : expected_(std::move(expected)), tolerance_(tolerance) {}

  template <typename Actual>
  bool MatchAndExplain(const Actual& actual, ::testing::MatchResultListener* listener) const {
    const std::vector<std::complex<double>> values = internal::ToComplexList(actual);
    if (values.size() != expected_.size()) {
      *listener << "has " << values.size() << " elements, expected " << expected_.size();
      return false;
    }
    const std::vector<int> match = internal::MatchNearest(values, expected_);
    double worst = -1.0;
    int worst_i = 0;
    for (size_t i = 0; i < expected_.size(); ++i) {
      const double d = std::abs(values[match[i]] - expected_[i]);
      if (!(d <= worst)) {
        worst = d;
        worst_i = static_cast<int>(i);
      }
    }
    if (worst <= tolerance_) return true;
    *listener << "is " << internal::FormatComplexList(values)
              << "; the best pairing leaves expected "
              << internal::FormatComplexList({expected_[worst_i]}) << " paired with "
              << internal::FormatComplexList({values[match[worst_i]]}) << " at distance "
              << worst << ", more than the tolerance " << tolerance_;
    return false;
  }
  void DescribeTo(std::ostream* os) const {
    *os << "pairs in any order, each within " << tolerance_ << ", with "
        << internal::FormatComplexList(expected_);
  }
  void DescribeNegationTo(std::ostream* os) const {
    *os << "does not pair in any order with " << internal::FormatComplexList(expected_);
  }

 private:
  std::vector<std::complex<double>> expected_;
  double tolerance_;
};

/// See AreNearInAnyOrderMatcher. `expected` is an Eigen vector, real or complex.
template <typename Derived>
AreNearInAnyOrderMatcher AreNearInAnyOrder(const Eigen::DenseBase<Derived>& expected,
                                           double tolerance) {
  return AreNearInAnyOrderMatcher(internal::ToComplexList(expected.derived()), tolerance);
}

namespace internal {
template <typename T>
concept HasIsStableMethod = requires(const T& s) {
  { s.is_stable() } -> std::convertible_to<bool>;
};
template <typename T>
concept HasIsStableMember = requires(const T& s) {
  { s.is_stable } -> std::convertible_to<bool>;
};
template <typename T>
concept HasSpectralRadiusMethod = requires(const T& s) {
  { s.spectral_radius() } -> std::convertible_to<double>;
};
template <typename T>
concept HasSpectralRadiusMember = requires(const T& s) {
  { s.spectral_radius } -> std::convertible_to<double>;
};
/// A limit-cycle summary: something with is_stable and spectral_radius, each a method or a
/// data member.
template <typename T>
concept LimitCycleSummary = (HasIsStableMethod<T> || HasIsStableMember<T>) &&
                            (HasSpectralRadiusMethod<T> || HasSpectralRadiusMember<T>);

template <LimitCycleSummary T>
bool GetIsStable(const T& s) {
  if constexpr (HasIsStableMethod<T>) {
    return s.is_stable();
  } else {
    return s.is_stable;
  }
}
template <LimitCycleSummary T>
double GetSpectralRadius(const T& s) {
  if constexpr (HasSpectralRadiusMethod<T>) {
    return s.spectral_radius();
  } else {
    return s.spectral_radius;
  }
}
}  // namespace internal

/// Matches a limit-cycle summary (any type with `is_stable` and `spectral_radius`, each a
/// method or a data member: the analysis library's LimitCycleFinder summary, or
/// ReturnMapEstimate from periodic_orbit_checks.h) that says the cycle is stable and whose
/// spectral radius is below `max_spectral_radius` (1 by default; pass less to demand a
/// margin). The explanation gives the spectral radius, the verdict, and the summary's
/// multipliers and BriefReport() when it has them.
class IsStableLimitCycleMatcher {
 public:
  using is_gtest_matcher = void;
  explicit IsStableLimitCycleMatcher(double max_spectral_radius)
      : max_spectral_radius_(max_spectral_radius) {}

  template <internal::LimitCycleSummary Summary>
  bool MatchAndExplain(const Summary& summary, ::testing::MatchResultListener* listener) const {
    const bool stable = internal::GetIsStable(summary);
    const double rho = internal::GetSpectralRadius(summary);
    *listener << "has spectral radius " << rho << " and is_stable() " << (stable ? "true" : "false");
    if constexpr (requires { summary.floquet_multipliers; }) {
      *listener << "; floquet_multipliers "
                << internal::FormatComplexList(internal::ToComplexList(summary.floquet_multipliers));
    } else if constexpr (requires { summary.multipliers; }) {
      *listener << "; multipliers "
                << internal::FormatComplexList(internal::ToComplexList(summary.multipliers));
    }
    if constexpr (requires { { summary.BriefReport() } -> std::convertible_to<std::string>; }) {
      *listener << "; report: " << std::string(summary.BriefReport());
    }
    if (stable && !(rho < 1.0))
      *listener << " (inconsistent: is_stable() should mean spectral radius < 1)";
    if (!stable && rho < 1.0)
      *listener << " (is_stable() is false although the spectral radius is below 1: the "
                   "summary may apply a stability margin or hold an unusable result)";
    return stable && rho < max_spectral_radius_;
  }
  void DescribeTo(std::ostream* os) const {
    *os << "is a stable limit cycle (is_stable() and spectral radius < " << max_spectral_radius_
        << ")";
  }
  void DescribeNegationTo(std::ostream* os) const {
    *os << "is not a stable limit cycle with spectral radius < " << max_spectral_radius_;
  }

 private:
  double max_spectral_radius_;
};

/// See IsStableLimitCycleMatcher.
inline IsStableLimitCycleMatcher IsStableLimitCycle(double max_spectral_radius = 1.0) {
  return IsStableLimitCycleMatcher(max_spectral_radius);
}

/// Matches a ::testing::AssertionResult (what the checks in consistency_checks.h return)
/// that is a failure whose message matches `regex` (POSIX extended syntax, as
/// ThrowsWithMessage). The explanation quotes the message.
///
///   EXPECT_THAT(CheckDirectFeedthrough(leaky), FailsWithMessage("no direct feedthrough"));
class FailsWithMessageMatcher {
 public:
  using is_gtest_matcher = void;
  explicit FailsWithMessageMatcher(std::string regex) : regex_(std::move(regex)) {}

  bool MatchAndExplain(const ::testing::AssertionResult& result,
                       ::testing::MatchResultListener* listener) const {
    const std::string message = result.message();
    *listener << "is a " << (result ? "success" : "failure") << " with the message \""
              << message << "\"";
    return !result && ::testing::Value(message, ::testing::ContainsRegex(regex_));
  }
  void DescribeTo(std::ostream* os) const {
    *os << "is a failure whose message matches the regular expression \"" << regex_ << "\"";
  }
  void DescribeNegationTo(std::ostream* os) const {
    *os << "is a success, or a failure whose message does not match \"" << regex_ << "\"";
  }

 private:
  std::string regex_;
};

/// See FailsWithMessageMatcher.
inline FailsWithMessageMatcher FailsWithMessage(std::string regex) {
  return FailsWithMessageMatcher(std::move(regex));
}

/// Matches a callable that throws a std::exception whose what() matches `regex`
/// (POSIX extended syntax as in gmock's ContainsRegex; a plain substring works too).
inline auto ThrowsWithMessage(const std::string& regex) {
  return ::testing::ThrowsMessage<std::exception>(::testing::ContainsRegex(regex));
}

}  // namespace poincare::testing
