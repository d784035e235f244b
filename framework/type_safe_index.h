#pragma once
/// @file
/// Indices that know what they index. An InputPortIndex, an OutputPortIndex, a
/// CacheEntryIndex and the other kinds below are each an int with a kind attached: an index
/// of one kind does not convert to another, so passing an output port's index where an input
/// port's is expected (or comparing the two) does not compile.
///
/// What still converts, and why: an index converts to int (it is used as a subscript and
/// printed in messages), and an int converts to an index (so that `get_input_port(0)` and
/// `FixInputPortValue(1, u)` read as before). A raw int carries no kind to check; two
/// indices do. An index is as cheap as the int it holds. A default-constructed index is
/// invalid (-1).

#include <concepts>

namespace poincare {

template <typename Kind>
class TypeSafeIndex {
 public:
  constexpr TypeSafeIndex() = default;
  // Implicit: an int names an index of whatever kind the callee expects (see @file).
  constexpr TypeSafeIndex(int index) : index_(index) {}  // NOLINT(runtime/explicit)
  /// An index of another kind is not one of this kind.
  template <typename Other>
    requires(!std::same_as<Other, Kind>)
  TypeSafeIndex(const TypeSafeIndex<Other>&) = delete;

  constexpr operator int() const { return index_; }  // NOLINT(runtime/explicit)
  constexpr int get() const { return index_; }
  constexpr bool is_valid() const { return index_ >= 0; }

  constexpr TypeSafeIndex& operator++() {
    ++index_;
    return *this;
  }
  constexpr TypeSafeIndex operator++(int) {
    TypeSafeIndex before = *this;
    ++index_;
    return before;
  }

  /// Indices of different kinds do not compare (each would otherwise compare as an int).
  template <typename Other>
    requires(!std::same_as<Other, Kind>)
  bool operator==(const TypeSafeIndex<Other>&) const = delete;
  template <typename Other>
    requires(!std::same_as<Other, Kind>)
  bool operator<(const TypeSafeIndex<Other>&) const = delete;
  template <typename Other>
    requires(!std::same_as<Other, Kind>)
  bool operator<=(const TypeSafeIndex<Other>&) const = delete;
  template <typename Other>
    requires(!std::same_as<Other, Kind>)
  bool operator>(const TypeSafeIndex<Other>&) const = delete;
  template <typename Other>
    requires(!std::same_as<Other, Kind>)
  bool operator>=(const TypeSafeIndex<Other>&) const = delete;

 private:
  int index_ = -1;
};

namespace index_kinds {
struct InputPort;
struct OutputPort;
struct CacheEntry;
struct DiscreteState;
struct AbstractState;
struct NumericParameter;
struct Guard;
struct Subsystem;
}  // namespace index_kinds

/// An input port of a system (System::get_input_port()).
using InputPortIndex = TypeSafeIndex<index_kinds::InputPort>;
/// An output port of a system (System::get_output_port()).
using OutputPortIndex = TypeSafeIndex<index_kinds::OutputPort>;
/// A cache entry of a leaf system (outputs' values are cache entries too); CacheIndex<T> is
/// the typed handle of one declared with LeafSystem::DeclareCacheEntry<T>().
using CacheEntryIndex = TypeSafeIndex<index_kinds::CacheEntry>;
/// A discrete-state group of a leaf system.
using DiscreteStateIndex = TypeSafeIndex<index_kinds::DiscreteState>;
/// An abstract state of a leaf system.
using AbstractStateIndex = TypeSafeIndex<index_kinds::AbstractState>;
/// A numeric parameter of a leaf system.
using NumericParameterIndex = TypeSafeIndex<index_kinds::NumericParameter>;
/// A guard of a leaf system, in declaration order.
using GuardIndex = TypeSafeIndex<index_kinds::Guard>;
/// A direct subsystem of a diagram.
using SubsystemIndex = TypeSafeIndex<index_kinds::Subsystem>;

}  // namespace poincare
