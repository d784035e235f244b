#include "poincare/systems/adder.h"

#include <string>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"

namespace poincare {

Adder::Adder(int num_inputs, int size) {
  POINCARE_THROW_UNLESS(num_inputs >= 1, "Adder::Adder(): num_inputs is ", num_inputs,
                        "; expected at least 1.");
  POINCARE_THROW_UNLESS(size >= 1, "Adder::Adder(): size is ", size, "; expected at least 1.");
  for (int i = 0; i < num_inputs; ++i) DeclareVectorInputPort(internal::StrCat("u", i), size);
  DeclareVectorOutputPort(
      "sum", size,
      [](const LeafSystem& system, const LeafContext&, const double* const* inputs,
         double* sum) {
        // From zero, the inputs in order (as sum = 0; sum += u_i).
        const int n = system.num_input_ports(), size = system.get_output_port(0).size();
        for (int k = 0; k < size; ++k) {
          double s = 0.0;
          for (int i = 0; i < n; ++i) s += inputs[i][k];
          sum[k] = s;
        }
      },
      Prerequisites::Of({Source::kAllInputs}));
}

}  // namespace poincare
