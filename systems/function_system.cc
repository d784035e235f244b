#include "poincare/systems/function_system.h"

#include <string>
#include <vector>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"

namespace poincare {

namespace {
void CheckSizes(int input_size, int output_size) {
  POINCARE_THROW_UNLESS(input_size >= 0, "FunctionSystem::FunctionSystem(): input_size is ",
                        input_size, "; expected 0 (no input) or more.");
  POINCARE_THROW_UNLESS(output_size >= 1, "FunctionSystem::FunctionSystem(): output_size is ",
                        output_size, "; expected at least 1.");
}
}  // namespace

FunctionSystem::FunctionSystem(int input_size, int output_size, OutputFunction output)
    : output_(std::move(output)) {
  CheckSizes(input_size, output_size);
  POINCARE_THROW_UNLESS(static_cast<bool>(output_), "FunctionSystem::FunctionSystem(): the "
                        "output function is empty.");
  if (input_size > 0) DeclareVectorInputPort("u", input_size);
  Prerequisites prerequisites = Prerequisites::Of({Source::kTime});
  if (input_size > 0) prerequisites.AndInput(0);
  DeclareVectorOutputPort(
      "y", output_size,
      [this, output_size](const LeafContext& context, Eigen::VectorXd* y) {
        *y = output_(context.get_time(), EvalInput(context));
        CheckSize("the output function", *y, output_size);
      },
      std::move(prerequisites));
}

FunctionSystem::FunctionSystem(const Eigen::VectorXd& initial_state, int input_size,
                               int output_size, DerivativeFunction derivative,
                               StateOutputFunction output)
    : derivative_(std::move(derivative)), state_output_(std::move(output)) {
  POINCARE_THROW_UNLESS(initial_state.size() >= 1, "FunctionSystem::FunctionSystem(): the "
                        "initial state is empty; the state form needs at least one state (use "
                        "the static form FunctionSystem(m, p, f) for none).");
  CheckSizes(input_size, output_size);
  POINCARE_THROW_UNLESS(static_cast<bool>(derivative_), "FunctionSystem::FunctionSystem(): the "
                        "derivative function is empty.");
  POINCARE_THROW_UNLESS(static_cast<bool>(state_output_), "FunctionSystem::FunctionSystem(): "
                        "the output function is empty.");
  std::vector<std::string> names;
  for (Eigen::Index i = 0; i < initial_state.size(); ++i) names.push_back(internal::StrCat("x", i));
  DeclareContinuousState(initial_state, std::move(names));
  if (input_size > 0) DeclareVectorInputPort("u", input_size);
  DeclareVectorOutputPort(
      "y", output_size,
      [this, output_size](const LeafContext& context, Eigen::VectorXd* y) {
        *y = state_output_(context.get_time(), context.get_continuous_state());
        CheckSize("the output function", *y, output_size);
      },
      Prerequisites::Of({Source::kTime, Source::kContinuousState}));
}

const Eigen::VectorXd& FunctionSystem::EvalInput(const LeafContext& context) const {
  return num_input_ports() > 0 ? get_input_port(0).Eval(context) : empty_input_;
}

void FunctionSystem::CheckSize(const char* what, const Eigen::VectorXd& value,
                               Eigen::Index expected) const {
  POINCARE_THROW_UNLESS(value.size() == expected, "FunctionSystem: ", what, " of system '",
                        GetPathName(), "' returned a vector of size ", value.size(),
                        "; expected size ", expected, ".");
}

void FunctionSystem::DoCalcTimeDerivatives(const LeafContext& context,
                                           DerivativeOutput* derivatives) const {
  if (!derivative_) return;  // The static form has no state; `derivatives` is empty.
  const Eigen::VectorXd value =
      derivative_(context.get_time(), context.get_continuous_state(), EvalInput(context));
  CheckSize("the derivative function", value, num_continuous_states());
  *derivatives = value;
}

}  // namespace poincare
