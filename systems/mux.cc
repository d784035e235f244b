#include "poincare/systems/mux.h"

#include <string>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"

namespace poincare {

Mux::Mux(std::vector<int> input_sizes) {
  POINCARE_THROW_UNLESS(!input_sizes.empty(), "Mux::Mux(): input_sizes is empty; give the "
                        "size of each input (at least one).");
  int total = 0;
  for (int i = 0; i < static_cast<int>(input_sizes.size()); ++i) {
    POINCARE_THROW_UNLESS(input_sizes[i] >= 1, "Mux::Mux(): input_sizes[", i, "] is ",
                          input_sizes[i], "; expected at least 1.");
    DeclareVectorInputPort(internal::StrCat("u", i), input_sizes[i]);
    total += input_sizes[i];
  }
  DeclareVectorOutputPort(
      "y", total,
      [](const LeafSystem& system, const LeafContext&, const double* const* inputs, double* y) {
        for (int i = 0; i < system.num_input_ports(); ++i) {
          const int size = system.get_input_port(i).size();
          for (int k = 0; k < size; ++k) y[k] = inputs[i][k];
          y += size;
        }
      },
      Prerequisites::Of({Source::kAllInputs}));
}

}  // namespace poincare
