#pragma once
/// @file
/// Mux: stacks several vector inputs into one output vector. Units: SI; each element keeps
/// the unit of the input it came from.

#include <vector>

#include "poincare/framework/leaf_system.h"

namespace poincare {

/// Concatenates its inputs: y = [u0; u1; ...; u(n-1)].
///
/// @system
/// name: Mux
/// input_ports:
/// - u0
/// - ...
/// - u(n-1)
/// output_ports:
/// - y
/// @endsystem
///
/// - Ports: `u<i>` of size input_sizes[i]; `y` of size sum(input_sizes), depending
///   directly on every input.
/// - State: none.
/// - Parameters: none.
/// - Units: elementwise those of the inputs.
class Mux final : public LeafSystem {
 public:
  /// @param input_sizes the size of each input (at least one input, each size >= 1).
  /// @throws std::exception if input_sizes is empty or holds a size < 1.
  explicit Mux(std::vector<int> input_sizes);

  const InputPort& input_port(int i) const { return get_input_port(i); }
  const OutputPort& output_port() const { return get_output_port(0); }

 private:
  // y = (u0, u1, ...) as VectorKernels (leaf_system.h): N scalar inputs, or any sizes.
  template <int N>
  static void CopyScalars(const LeafSystem& system, const LeafContext& context,
                          const double* const* inputs, double* y);
  static void CopyVectors(const LeafSystem& system, const LeafContext& context,
                          const double* const* inputs, double* y);

  std::vector<int> sizes_;  // of the inputs, read by the kernel without port lookups
};

}  // namespace poincare
