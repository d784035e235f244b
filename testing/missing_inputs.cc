#include "poincare/testing/internal/missing_inputs.h"

#include <Eigen/Core>

namespace poincare::testing::internal {

void FixMissingInputsToZero(const System& system, Context* context) {
  for (int i = 0; i < system.num_input_ports(); ++i) {
    const InputPort& input = system.get_input_port(i);
    if (input.HasValue(*context)) continue;
    if (input.get_data_type() == PortDataType::kVector)
      context->FixInputPortValue(i, Eigen::VectorXd::Zero(input.size()));
    else
      context->FixInputPortAbstractValue(i, input.abstract_model_value()->Clone());
  }
}

}  // namespace poincare::testing::internal
