#pragma once
/// @file
/// What a cached computation (an output port, a cache entry) depends on. The cache of a
/// Context invalidates an entry exactly when one of its prerequisites changes, and
/// DiagramBuilder::Build() reads them to decide direct feedthrough (an output whose
/// prerequisites include an input depends on it directly) and to find algebraic loops.

#include <bit>
#include <cstdint>
#include <initializer_list>
#include <vector>

#include "poincare/framework/type_safe_index.h"

namespace poincare {

/// The sources of values in a LeafContext that a computation may read.
enum class Source : std::uint32_t {
  kTime = 1u << 0,
  kContinuousState = 1u << 1,
  kDiscreteState = 1u << 2,
  kAbstractState = 1u << 3,
  kParameters = 1u << 4,
  kAllInputs = 1u << 5,  ///< Every input port of the system.
};
/// The number of Sources (bits 0 .. kNumSources - 1), and the Sources that are the system's
/// own values (every Source but kAllInputs).
inline constexpr int kNumSources = std::countr_zero(static_cast<std::uint32_t>(Source::kAllInputs)) + 1;
inline constexpr int kNumOwnSources = kNumSources - 1;

/// A set of prerequisites: sources, specific input ports and other cache entries of the
/// same system. The default-constructed set is empty (a constant).
class Prerequisites {
 public:
  Prerequisites() = default;

  /// Everything the system can read: time, all state, parameters and every input. This is
  /// the default for outputs and cache entries; it is always correct but implies direct
  /// feedthrough from every input.
  static Prerequisites All() {
    Prerequisites p;
    p.sources_ = (1u << kNumSources) - 1u;
    return p;
  }
  /// Nothing: the value is a constant of the system.
  static Prerequisites None() { return {}; }
  /// Time, continuous, discrete and abstract state, and parameters, but no input: an
  /// output declared with this has no direct feedthrough.
  static Prerequisites AllButInputs() {
    Prerequisites p;
    p.sources_ = (1u << kNumOwnSources) - 1u;
    return p;
  }
  /// The listed sources.
  static Prerequisites Of(std::initializer_list<Source> sources) {
    Prerequisites p;
    for (Source s : sources) p.sources_ |= static_cast<std::uint32_t>(s);
    return p;
  }
  /// Adds one input port (by index).
  Prerequisites& AndInput(InputPortIndex input_port_index) {
    input_ports_.push_back(input_port_index);
    return *this;
  }
  /// Adds one cache entry of the same system (by index).
  Prerequisites& AndCacheEntry(CacheEntryIndex cache_index) {
    cache_entries_.push_back(cache_index);
    return *this;
  }
  /// Adds a source.
  Prerequisites& And(Source source) {
    sources_ |= static_cast<std::uint32_t>(source);
    return *this;
  }

  bool depends_on(Source source) const {
    return (sources_ & static_cast<std::uint32_t>(source)) != 0;
  }
  bool depends_on_input(InputPortIndex input_port_index) const {
    if (depends_on(Source::kAllInputs)) return true;
    for (InputPortIndex i : input_ports_)
      if (i == input_port_index) return true;
    return false;
  }
  const std::vector<InputPortIndex>& input_ports() const { return input_ports_; }
  const std::vector<CacheEntryIndex>& cache_entries() const { return cache_entries_; }

 private:
  std::uint32_t sources_ = 0;
  std::vector<InputPortIndex> input_ports_;
  std::vector<CacheEntryIndex> cache_entries_;
};

}  // namespace poincare
